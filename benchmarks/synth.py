"""How long the data generator takes: the acceptance command, timed from the shell.

    python benchmarks/synth.py                          # synth-5 to synth-7, 200 frames
    python benchmarks/synth.py --generators synth-5 --n 2000 --no-record

Runs ``branchguard dataset synth --n N --seed 5 --out FILE`` (the default 2 workers) as a
new process per generator, so the wall time includes the interpreter's start, the imports,
the worker processes and (synth-6, synth-7) anny's cached model build, as a user sees it.
A generator that fails (a mesh generator without the `people` extra) gets its error line in
the table. Records docs/results/data.json (section "Rendering speed") with the machine,
commit and command unless ``--no-record``; then ``python benchmarks/results.py`` writes the page.
"""

from __future__ import annotations

import argparse
import json
import os
import pathlib
import subprocess
import sys
import tempfile
import time

ROOT = pathlib.Path(__file__).resolve().parent.parent
RESULTS = ROOT / "docs" / "results" / "data.json"
TITLE = "Rendering speed"


def render(generator: str, n: int, workers: int, work: str) -> dict:
    out = os.path.join(work, f"{generator}.h5")
    cmd = [sys.executable, "-m", "branchguard", "dataset", "synth", "--n", str(n), "--seed",
           "5", "--out", out, "--generator", generator, "--workers", str(workers)]
    t0 = time.perf_counter()
    p = subprocess.run(cmd, capture_output=True, text=True, cwd=ROOT)
    wall = time.perf_counter() - t0
    if p.returncode != 0:
        return {"generator": generator, "error": (p.stderr.strip().splitlines() or ["?"])[-1]}
    return {"generator": generator, "frames": n, "workers": workers, "wall_s": wall,
            "frames_per_s": n / wall}


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--generators", default="synth-5,synth-6,synth-7")
    ap.add_argument("--n", type=int, default=200)
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--no-record", action="store_true")
    args = ap.parse_args(argv)
    rows = []
    with tempfile.TemporaryDirectory() as work:
        for g in args.generators.split(","):
            r = render(g, args.n, args.workers, work)
            rows.append(r)
            print(json.dumps(r))
    if args.no_record:
        return 0
    from branchguard.cli.camera import run_meta

    meta = run_meta() | {"command": "python benchmarks/synth.py " + " ".join(argv or
                                                                            sys.argv[1:])}
    limit = 60.0 * args.n / 200
    table = [[r["generator"], r.get("frames"), r.get("workers"),
              round(r["wall_s"], 1) if "wall_s" in r else r["error"],
              round(r["frames_per_s"], 2) if "wall_s" in r else None,
              ("met" if r["wall_s"] < limit else "not met") if "wall_s" in r else None]
             for r in rows]
    sec = {"title": TITLE, "meta": meta,
           "text": [f"`branchguard dataset synth --n {args.n} --seed 5 --out FILE --generator G "
                    f"--workers {args.workers}`, each in a new process: the wall time includes "
                    "the start, the imports, the worker processes and (mesh people) anny's cached "
                    "model build. The target: 200 frames in under a minute on 2 cores."],
           "tables": [{"columns": ["generator", "frames", "workers", "wall s", "frames/s",
                                   f"under {limit:.0f} s"], "rows": table}]}
    doc = json.loads(RESULTS.read_text()) if RESULTS.exists() else {
        "title": "Synthetic data", "about": "The generators and their parameters: "
        "docs/data.md.", "sections": []}
    doc["sections"] = [s for s in doc["sections"] if s["title"] != TITLE] + [sec]
    RESULTS.write_text(json.dumps(doc, indent=1) + "\n")
    print(f"recorded in {RESULTS.relative_to(ROOT)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
