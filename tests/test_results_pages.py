"""benchmarks/results.py writes each docs/results page from its JSON, and the pages in the
tree are what their JSON says (regenerating them changes nothing)."""

import json
import pathlib

from tests.benchmark_tools import load_tool

RESULTS = pathlib.Path(__file__).parent.parent / "docs" / "results"


def test_every_page_is_what_its_json_renders():
    results = load_tool("results")
    pages = [p for p in RESULTS.glob("*.json") if p.stem in results.PAGES]
    assert pages, "no result JSON kept"
    for src in pages:
        doc = json.loads(src.read_text())
        assert {"machine", "commit", "command"} <= set(doc["meta"]), src.name
        assert (RESULTS / f"{src.stem}.md").read_text() == results.PAGES[src.stem](doc), \
            f"docs/results/{src.stem}.md is stale: run python benchmarks/results.py"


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
