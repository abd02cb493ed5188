"""benchmarks/results.py writes each docs/results page from its JSON, and the pages in the
tree are what their JSON says (regenerating them changes nothing)."""

import json
import pathlib

from tests.benchmark_tools import load_tool

RESULTS = pathlib.Path(__file__).parent.parent / "docs" / "results"


def test_every_page_is_what_its_json_renders():
    results = load_tool("results")
    pages = sorted(RESULTS.glob("*.json"))
    assert pages, "no result JSON kept"
    for src in pages:
        doc = json.loads(src.read_text())
        metas = [doc["meta"]] if "meta" in doc else [s["meta"] for s in doc["sections"]]
        for meta in metas:
            assert {"machine", "commit", "command"} <= set(meta), src.name
        assert (RESULTS / f"{src.stem}.md").read_text() == results.render(src.stem, doc), \
            f"docs/results/{src.stem}.md is stale: run python benchmarks/results.py"


def test_every_results_page_has_its_json():
    """No page edited by hand: each .md under docs/results comes from a .json beside it."""
    for page in RESULTS.glob("*.md"):
        assert page.with_suffix(".json").exists(), f"{page.name} has no JSON"


def test_a_record_page_renders_its_sections_and_tables():
    results = load_tool("results")
    doc = {"title": "T", "sections": [
        {"title": "S", "meta": {"machine": "m", "commit": "c", "command": "run it"},
         "text": ["para"], "tables": [{"caption": "cap", "columns": ["a", "b"],
                                       "rows": [[1, 0.5], ["x", None]]}], "notes": ["n"],
         "figures": [{"alt": "f", "file": "f.png"}]}]}
    page = results.render("whatever", doc)
    assert page.startswith("# T\n") and "## S" in page and "    run it" in page
    assert "| a | b |" in page and "| 1 | 0.5 |" in page and "| x | - |" in page
    assert "- n" in page and "![f](../img/f.png)" in page


def test_the_exactness_page_says_when_digests_differ():
    results = load_tool("results")
    doc = {"meta": {"machine": "m", "commit": "c", "command": "x"}, "model": "m.bgm",
           "fingerprint": "ab", "frames": 3, "seed": 0, "threads": 1,
           "rows": [{"backend": "fast", "outputs": 39, "mismatches": 0, "sha256": "aa"},
                    {"backend": "int8", "outputs": 39, "mismatches": 2, "sha256": "bb"}]}
    page = results.exactness(doc)
    assert "2 different digests" in page and "**2 mismatches**" in page


def test_the_models_page_shows_every_row_and_the_published_one():
    results = load_tool("results")
    row = {"mae": dict.fromkeys(("x", "y", "z", "phi"), 0.25),
           "r2": dict.fromkeys(("x", "y", "z", "phi", "mean"), 0.5),
           "bias": dict.fromkeys(("x", "y", "z", "phi"), -0.1), "n": 7, "seen_share": 0.9,
           "said_seen_without_subject": 0.2}
    doc = {"meta": {"machine": "m", "commit": "c", "command": "x"}, "data": "t.h5",
           "generator": "synth-5", "split": "test",
           "rows": {"A, float": row, "B, integer": row},
           "real": {"B, integer": {"f1": {"seen": True, "pose": [2.0, 0, 0, 0]},
                                   "f2": {"seen": False, "pose": [1.0, 0, 0, 0]}}},
           "published": {"name": "P", "mae": dict.fromkeys(("x", "y", "z", "phi"), 0.2),
                         "r2": dict.fromkeys(("x", "y", "z", "phi"), 0.6)}}
    page = results.models(doc)
    assert "| A, float | 7 | 0.250 |" in page and "| B, integer | 7 |" in page
    assert "| P | - | 0.20 |" in page and "**not seen** (x 1.00 m)" in page
    assert "Within the real test set's spread" not in page  # no near rows in this JSON
    spread = {"all": {"mae": dict.fromkeys(("x", "y", "z", "phi"), 1.0), "n": 10},
              "near": {"mae": dict.fromkeys(("x", "y", "z", "phi"), 0.5), "n": 8}}
    doc |= {"near_m": 3.5, "near_rows": {"A, float": row | {"n": 5}}, "spread": spread}
    doc["published"]["mean_predictor_mae"] = dict.fromkeys(("x", "y", "z", "phi"), 0.4)
    page = results.models(doc)
    assert "x <= 3.5 m" in page and "20.0% of its frames" in page  # 2 of 10 farther
    assert "| A, float | 5 | 0.250 |" in page
    assert "| this test set, x <= 3.5 m | 8 | 0.500 |" in page
    assert "| this test set, all frames with the head in view | 10 | 1.000 |" in page
    assert "| the real test set (ICRA'23 NAS, Table I) | - | 0.40 |" in page
    doc["cross"] = [{"models": "new pair", "generator": "synth-6", "commit": "abc",
                     "nets": {"A, float": {"x_all": 0.61, "x_near": 0.42, "r2_mean": 0.3}}},
                    {"models": "old pair", "generator": "synth-5", "commit": "def",
                     "nets": {"A, float": {"x_all": 0.71, "x_near": 0.52, "r2_mean": 0.2}}}]
    page = results.models(doc)
    assert "| new pair | synth-6 | A, float | 0.610 / 0.420 | 0.300 | `abc` |" in page
    assert "| old pair | synth-5 | A, float | 0.710 / 0.520 | 0.200 | `def` |" in page
