"""How widely a dataset's labels spread, beside the real PULP-Frontnet test set's.

    python benchmarks/label_spread.py data/synth6-test.h5 data/synth6-val-s61.h5 [--near 3.5]

The spread of an output is the MAE a constant guess scores on it: the mean for x, y and z,
the circular mean for phi (errors wrapped), over the frames whose head is in view, on all
of them and on those no farther than ``--near`` metres. The ICRA'23 NAS paper (Table I)
publishes the same for the real test set ("a mean predictor"): 0.46 / 0.61 / 0.17 m and
0.55 rad. A network's MAE means little without it: a simulated test set with a wider
spread than the real one scores a network worse for the same skill. Records
docs/results/data.json (section "Label spread") unless ``--no-record``.
"""

from __future__ import annotations

import argparse
import json
import math
import pathlib
import sys

import numpy as np

ROOT = pathlib.Path(__file__).resolve().parent.parent
RESULTS = ROOT / "docs" / "results" / "data.json"
TITLE = "Label spread against the real test set"
# ICRA'23 NAS (Cereda et al.), Table I: the mean predictor on the real test set
REAL_MEAN_PREDICTOR = (0.46, 0.61, 0.17, 0.55)


def spread(poses: np.ndarray) -> list[float]:
    """A constant guess's MAE per output: the mean for x, y, z; phi's circular mean."""
    from branchguard.train.metrics import wrap

    xyz = np.abs(poses[:, :3] - poses[:, :3].mean(axis=0)).mean(axis=0)
    phi = poses[:, 3]
    centre = math.atan2(float(np.sin(phi).mean()), float(np.cos(phi).mean()))
    return [float(v) for v in xyz] + [float(np.abs(wrap(phi - centre)).mean())]


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("data", nargs="+", help="Dataset files (.h5/.npz).")
    ap.add_argument("--near", type=float, default=3.5, help="Also over frames with x <= this.")
    ap.add_argument("--no-record", action="store_true")
    args = ap.parse_args(argv)
    from branchguard.cli.camera import run_meta
    from branchguard.data.loaders import load_dataset
    from branchguard.errors import BranchguardError

    rows = [["real test set (ICRA'23 Table I)", "", *REAL_MEAN_PREDICTOR]]
    for path in args.data:
        try:
            ds = load_dataset(path)
        except (BranchguardError, OSError) as e:
            print(f"error: {e}", file=sys.stderr)
            return 2
        y = ds.poses[np.asarray(ds.visible, bool)].astype(np.float64)
        if not len(y):
            print(f"error: {path}: no frame shows the subject", file=sys.stderr)
            return 2
        near = y[y[:, 0] <= args.near]
        name = pathlib.Path(path).name
        rows.append([name, f"all ({len(y)})", *(round(v, 3) for v in spread(y))])
        if len(near):
            rows.append([name, f"x <= {args.near:g} m ({len(near)})",
                         *(round(v, 3) for v in spread(near))])
    for r in rows:
        print(" | ".join(str(v) for v in r))
    if args.no_record:
        return 0
    meta = run_meta() | {"command": "python benchmarks/label_spread.py " + " ".join(
        argv if argv is not None else sys.argv[1:])}
    sec = {"title": TITLE, "meta": meta,
           "text": ["The MAE a constant guess scores per output (the mean; phi's circular "
                    "mean, errors wrapped), over the frames whose head is in view: the labels' "
                    "spread, beside what the ICRA'23 NAS paper (Table I) publishes for PULP-"
                    "Frontnet's real test set's mean predictor."],
           "tables": [{"columns": ["labels", "frames", "x (m)", "y (m)", "z (m)", "phi (rad)"],
                       "rows": rows}]}
    doc = json.loads(RESULTS.read_text())
    doc["sections"] = [s for s in doc["sections"] if s["title"] != TITLE] + [sec]
    RESULTS.write_text(json.dumps(doc, indent=1) + "\n")
    print(f"recorded in {RESULTS.relative_to(ROOT)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
