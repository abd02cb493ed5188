"""Write docs/results/*.md from the measurements' JSON kept beside them (docs/results/*.json).

    python benchmarks/results.py            # every result page that has its JSON

Each JSON holds what a benchmark or command measured plus ``meta``: the machine, the
commit and the command that produced it; each page is regenerated, never edited by hand.
A page with its own renderer (PAGES) is written by it; any other JSON is a record page:
``{"title", "about", "sections": [{"title", "meta", "text": [...], "tables": [{"caption",
"columns", "rows"}], "figures": [{"alt", "file"}], "notes": [...]}]}``, each section with
its own ``meta`` (figures are files in docs/img/).
"""

from __future__ import annotations

import json
import math
import pathlib
import sys

POSE = ("x", "y", "z", "phi")
RESULTS = pathlib.Path(__file__).resolve().parent.parent / "docs" / "results"


def _cell(v) -> str:
    if v is None:
        return "-"
    if isinstance(v, float):
        if not math.isfinite(v):
            return "nan"
        return f"{v:.4f}" if abs(v) < 10 else f"{v:.2f}"
    return str(v)


def _meta_lines(meta: dict) -> list[str]:
    return [f"Machine: {meta['machine']}. Commit: `{meta['commit']}`. Command:", "",
            f"    {meta['command']}", ""]


def camera(doc: dict) -> str:
    """The calibration table of `branchguard camera calibrate --json`."""
    frames = list(doc["rows"][0]["real"])
    out = ["# Camera calibration: simulated frames beside real AI-deck frames", "",
           *_meta_lines(doc["meta"]),
           f"{doc['n']} {doc.get('generator', 'synth-5')} {doc['split']} frames "
           f"(seed {doc['seed']}; lens blur sd {doc.get('blur_sigma_px', 1.2):g} px) "
           "against the two "
           "real frames shipped in src/branchguard/data/realframes; the span is the real "
           f"frames' widened by {doc['widen']:.0%} of its width (half each side); docs/camera.md "
           "defines each statistic.", "",
           "| statistic | " + " | ".join(frames) + " | span (widened) | simulated median "
           "(p10-p90) | inside |", "|" + "---|" * (len(frames) + 4)]
    for r in doc["rows"]:
        inside = {True: "yes", False: "**no**", None: "-"}[r["inside"]]
        out.append(f"| {r['statistic']} | " + " | ".join(_cell(r["real"][f]) for f in frames)
                   + f" | {_cell(r['span'][0])}..{_cell(r['span'][1])} | "
                   f"{_cell(r['sim_median'])} ({_cell(r['sim_p10'])}-{_cell(r['sim_p90'])}) | "
                   f"{inside} |")
    sig = ", ".join(f"{k} {v:.1f} px" for k, v in doc["vignette_sigma_px"].items())
    out += ["", f"Vignette sd fitted to the real frames: {sig}.",
            "All checked statistics inside." if doc["all_inside"] else
            "Not all checked statistics are inside.", ""]
    out += [f"- {note}" for note in doc.get("notes", [])]
    return "\n".join(out + ([""] if doc.get("notes") else []))


def models(doc: dict) -> str:
    """The held-out table of benchmarks/held_out.py --json."""
    pub = doc["published"]
    out = ["# The shipped networks on held-out people in a held-out room", "",
           *_meta_lines(doc["meta"]),
           f"Test set: `{doc['data']}` ({doc['generator']}, split {doc['split']}: subjects "
           "14-16 in lab-c, never in training); the frames with the head in view. MAE in m "
           "(phi in rad, on the circle), R2, bias = mean(predicted - true); 'seen' = share of "
           "those frames the network says show the subject; 'false' = share of frames "
           "without the subject it says show one.", "",
           "| network | n | MAE x | MAE y | MAE z | MAE phi | R2 x | R2 y | R2 z | R2 phi | "
           "R2 mean | bias x | seen | false |", "|" + "---|" * 14]
    for name, r in doc["rows"].items():
        m, q, b = r["mae"], r["r2"], r["bias"]
        out.append(f"| {name} | {r['n']} | " + " | ".join(f"{m[k]:.3f}" for k in POSE)
                   + " | " + " | ".join(f"{q[k]:.3f}" for k in (*POSE, "mean"))
                   + f" | {b['x']:+.3f} | {r['seen_share']:.1%} | "
                   f"{r['said_seen_without_subject']:.1%} |")
    m, q = pub["mae"], pub["r2"]
    out.append(f"| {pub['name']} | - | " + " | ".join(f"{m[k]:.2f}" for k in POSE)
               + " | " + " | ".join(f"{q[k]:.2f}" for k in POSE)
               + f" | {sum(q.values()) / 4:.2f} | - | - | - |")
    if "near_rows" in doc:
        out += _models_near(doc)
    out += ["", "On the two real AI-deck frames (a person is in view in each):", "",
            "| network | " + " | ".join(next(iter(doc["real"].values()))) + " |",
            "|" + "---|" * (1 + len(next(iter(doc["real"].values()))))]
    for name, frames in doc["real"].items():
        out.append(f"| {name} | " + " | ".join(
            ("seen" if v["seen"] else "**not seen**") + f" (x {v['pose'][0]:.2f} m)"
            for v in frames.values()) + " |")
    if "previous" in doc:
        out += ["", f"Earlier files ({doc['previous']['about']}), on the same test "
                "set:", "", "| network | MAE x | MAE y | MAE z | MAE phi | R2 mean | seen |",
                "|---|---|---|---|---|---|---|"]
        for name, r in doc["previous"]["rows"].items():
            out.append(f"| {name} | " + " | ".join(f"{r['mae'][k]:.3f}" for k in POSE)
                       + f" | {r['r2']['mean']:.3f} | {r['seen_share']:.1%} |")
    if "cross" in doc:
        out += _models_cross(doc)
    return "\n".join(out + [""])


def _models_cross(doc: dict) -> list[str]:
    """Which people the networks were trained on against which they are tested on."""
    out = ["", "Across person models: each pair's networks on each generator's held-out test "
           f"split (the same seed, scenes and camera; capsule-and-sphere people in synth-5, "
           f"anny's mesh people in synth-6). x MAE in m on all frames with the head in view / "
           f"within x <= {doc['near_m']} m; R2 mean on all of them.", "",
           "| models | test set | network | x MAE (all / near) | R2 mean | commit |",
           "|---|---|---|---|---|---|"]
    for row in doc["cross"]:
        for name, n in row["nets"].items():
            out.append(f"| {row['models']} | {row['generator']} | {name} | "
                       f"{n['x_all']:.3f} / {n['x_near']:.3f} | {n['r2_mean']:.3f} | "
                       f"`{row['commit']}` |")
    return out


def _models_near(doc: dict) -> list[str]:
    """The same networks within the real test set's spread (x <= near_m), beside the mean
    predictor's MAE there, on the whole set and on the real test set."""
    near, pub, sp = doc["near_m"], doc["published"], doc["spread"]
    far = 1 - sp["near"]["n"] / sp["all"]["n"]
    out = ["", f"Within the real test set's spread: the same frames with x <= {near} m (the "
           f"synthetic test set also has subjects up to 7 m away, {far:.1%} of its frames "
           "with the head in view, which the real one has not). The mean predictor (every "
           "frame answered with the labels' mean) shows how widely the labels spread: its MAE "
           "on the real test set is the published one.",
           "", "| network | n | MAE x | MAE y | MAE z | MAE phi | R2 x | R2 y | R2 z | R2 phi | "
           "R2 mean | bias x | seen |", "|" + "---|" * 13]
    for name, r in doc["near_rows"].items():
        m, q, b = r["mae"], r["r2"], r["bias"]
        out.append(f"| {name} | {r['n']} | " + " | ".join(f"{m[k]:.3f}" for k in POSE)
                   + " | " + " | ".join(f"{q[k]:.3f}" for k in (*POSE, "mean"))
                   + f" | {b['x']:+.3f} | {r['seen_share']:.1%} |")
    out += ["", "| mean predictor | n | MAE x | MAE y | MAE z | MAE phi |",
            "|---|---|---|---|---|---|"]
    for label, r in ((f"this test set, x <= {near} m", sp["near"]),
                     ("this test set, all frames with the head in view", sp["all"])):
        out.append(f"| {label} | {r['n']} | " + " | ".join(f"{r['mae'][k]:.3f}" for k in POSE)
                   + " |")
    out.append("| the real test set (ICRA'23 NAS, Table I) | - | " + " | ".join(
        f"{pub['mean_predictor_mae'][k]:.2f}" for k in POSE) + " |")
    return out


def exactness(doc: dict) -> str:
    """The table of benchmarks/exactness.py --json."""
    out = ["# Bit-exactness: every backend against the reference", "",
           *_meta_lines(doc["meta"]),
           f"Model `{doc['model']}` (fingerprint {doc['fingerprint']}...), {doc['frames']} "
           f"random uint8 frames (seed {doc['seed']}), {doc['threads']} thread(s). Each backend "
           "runs every frame at batch 1 and again at batch 8; every stage output (trunk, each "
           "branch, all branches grouped, head, fallback) is compared with the pure-Python "
           "reference's (docs/integer-spec.md)."
           + (" `c` and `c-pulp` are the C edge (the model exported as C with the portable "
              "or the PULP kernels, cc -O3, one frame at a time through ctypes; its batch-8 "
              "pass stacks the batch-1 outputs)." if any(r["backend"].startswith("c")
                                                         for r in doc["rows"]) else ""), "",
           "| backend | outputs compared | mismatches | sha256 of all outputs (first 32 hex) |",
           "|---|---|---|---|"]
    for r in doc["rows"]:
        out.append(f"| {r['backend']} | {r['outputs']:,} | {r['mismatches']} | "
                   f"`{r['sha256']}` |")
    digests = {r["sha256"] for r in doc["rows"] if "qemu" not in r["backend"]}
    bad = sum(r["mismatches"] for r in doc["rows"])
    out += ["", ("One digest for every backend run on all frames; " if len(digests) == 1 else
                 f"{len(digests)} different digests; ")
            + ("0 mismatches in all." if bad == 0 else f"**{bad} mismatches**."), ""]
    return "\n".join(out)


def _as_written(v) -> str:
    """A record's value as it was transcribed (its digits are the measurement's)."""
    return "-" if v is None else str(v)


def _table(t: dict) -> list[str]:
    out = [t["caption"], ""] if t.get("caption") else []
    out += ["| " + " | ".join(_as_written(c) for c in t["columns"]) + " |",
            "|" + "---|" * len(t["columns"])]
    out += ["| " + " | ".join(_as_written(v) for v in row) + " |" for row in t["rows"]]
    return out + [""]


def sections(doc: dict) -> str:
    """A record page: sections of measured tables, each with its machine, commit, command."""
    out = [f"# {doc['title']}", ""] + ([doc["about"], ""] if doc.get("about") else [])
    for sec in doc["sections"]:
        out += [f"## {sec['title']}", "", *_meta_lines(sec["meta"])]
        for para in sec.get("text", []):
            out += [para, ""]
        for t in sec.get("tables", []):
            out += _table(t)
        for fig in sec.get("figures", []):
            out += [f"![{fig['alt']}](../img/{fig['file']})", ""]
        for note in sec.get("notes", []):
            out.append(f"- {note}")
        if sec.get("notes"):
            out.append("")
    return "\n".join(out)


def pulp(doc: dict) -> str:
    """The table of benchmarks/pulp_spike.py --json."""
    out = ["# The edge's kernels on the target instruction set: 8 harts of spike", "",
           *_meta_lines(doc["meta"]),
           f"Model `{doc['model']}`, {doc['frames']} rendered frames, {doc['harts']} harts. "
           "Busiest core: the sum over the stage's steps of the busiest hart's retired "
           "instructions in that step (the harts meet at a barrier after each step), per "
           "frame; at one instruction per cycle it compares with the planner's GAP8 cycle "
           "model. Imbalance: busiest / mean hart. Control: output bytes that differ on the "
           "first frame with the extension library whose cv.sdotsp.b is wrong (docs/firmware.md).",
           "", "| stage | MMAC | busiest core | per MAC (all harts) | planner GAP8 cycles | "
           "ratio | imbalance | mismatches | control |", "|" + "---|" * 9]
    for r in doc["rows"]:
        out.append(f"| {r['stage']} | {r['macs'] / 1e6:.2f} | {r['busiest_core_insns']:,} | "
                   f"{r['insns_per_mac']:.2f} | {r['gap8_model_cycles']:,} | "
                   f"{r['ratio_to_model']:.3f} | {r['imbalance']:.3f} | {r['mismatches']} | "
                   f"{r['negative_control_mismatches']} |")
    if all("tiled" in r for r in doc["rows"]):
        out += ["", "The same stages computed from GAP8's 64 kB L1 in the tiles `export c "
                "--kernels pulp` plans (c/pulp/bg_tiled.c): hart 0 does the DMA's copies "
                "between barriers, counted apart; busiest core: the sum over tiles of each "
                "tile's busiest hart (a barrier follows every tile). DMA bytes and 2-D "
                "transfers per frame; copying: hart 0's instructions for the copies (the DMA "
                "does them on GAP8, overlapped with the compute when double-buffered); L1: "
                "the most one tile used (single-buffered).", "",
                "| stage | busiest core, tiled | ratio to planner | L2 -> L1 bytes | "
                "L1 -> L2 bytes | transfers | copying | L1 peak | mismatches |",
                "|" + "---|" * 9]
        for r in doc["rows"]:
            t = r["tiled"]
            out.append(f"| {r['stage']} | {t['busiest_core_insns']:,} | "
                       f"{t['ratio_to_model']:.3f} | {t['dma_in_bytes']:,} | "
                       f"{t['dma_out_bytes']:,} | {t['transfers']:,} | {t['copy_insns']:,} | "
                       f"{t['l1_peak_bytes']:,} | {t['mismatches']} |")
    kinds = [k for k in ("conv", "pointwise", "depthwise", "linear", "pool", "add")
             if any(k in r["per_kind"] for r in doc["rows"])]
    out += ["", "Busiest-core instructions per frame by the planner's layer kind (work per "
            "instruction in brackets: MACs, elements for pool and add):", "",
            "| stage | " + " | ".join(kinds) + " |", "|" + "---|" * (len(kinds) + 1)]
    for r in doc["rows"]:
        cells = []
        for k in kinds:
            d = r["per_kind"].get(k)
            cells.append("-" if d is None else
                         f"{d['insns']:,} ({d['work'] / max(d['insns'], 1):.2f})")
        out.append(f"| {r['stage']} | " + " | ".join(cells) + " |")
    return "\n".join(out + [""])


PAGES = {"camera": camera, "models": models, "exactness": exactness, "pulp": pulp}


def render(name: str, doc: dict) -> str:
    """The page for docs/results/NAME.json: its own renderer, or the record page."""
    if name in PAGES:
        return PAGES[name](doc)
    if "sections" not in doc:
        raise ValueError(f"docs/results/{name}.json has no renderer and no 'sections'")
    return sections(doc)


def main() -> int:
    wrote = 0
    for src in sorted(RESULTS.glob("*.json")):
        name = src.stem
        (RESULTS / f"{name}.md").write_text(render(name, json.loads(src.read_text())))
        print(f"wrote {RESULTS / f'{name}.md'}")
        wrote += 1
    if not wrote:
        print(f"no result JSON in {RESULTS}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
