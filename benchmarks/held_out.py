"""Both networks on held-out people in a held-out room, float and integer, and on the two
real AI-deck frames, beside the real PULP-Frontnet's published figures.

    python benchmarks/held_out.py --data data/synth5-test.h5 --json docs/results/models.json
    python benchmarks/results.py          # docs/results/models.md from that JSON

Scores the frames with the head in view (MAE, R2 with phi on the circle, bias) and the share
of them each network says show the subject; on the real frames (a person is in view in
each) whether each network sees the subject. Exit status 2 on a bad argument.
"""

from __future__ import annotations

import argparse
import json
import os
import sys

# ICRA'23 NAS paper, Table I: PULP-Frontnet 160x32 on its real test set (unseen subjects)
PUBLISHED = {"name": "real PULP-Frontnet 160x32 on real test frames (ICRA'23 NAS, Table I)",
             "mae": {"x": 0.19, "y": 0.18, "z": 0.09, "phi": 0.44},
             "r2": {"x": 0.80, "y": 0.65, "z": 0.55, "phi": 0.26}}


def _meta(argv: list[str]) -> dict:
    from branchguard.cli.camera import run_meta

    return run_meta() | {"command": "python benchmarks/held_out.py " + " ".join(argv)}


def score(model: str, ds, part: str) -> dict:
    import numpy as np

    from branchguard.train.evaluate import predict_any
    from branchguard.train.metrics import pose_metrics, visible_only

    pred = predict_any(model, ds, part)
    truth, p = visible_only(ds, pred)
    m = pose_metrics(truth, p)
    m["bias"] = dict(zip(("x", "y", "z", "phi"),
                         (float(v) for v in (p[:, :4] - truth).mean(axis=0)), strict=True))
    m["seen_share"] = float((p[:, 4] > 0).mean()) if p.shape[1] == 5 else 1.0
    m["said_seen_without_subject"] = float((pred[~ds.visible.astype(bool), 4] > 0).mean()) \
        if pred.shape[1] == 5 and (~ds.visible.astype(bool)).any() else 0.0
    return {k: m[k] for k in ("mae", "r2", "bias", "n", "seen_share",
                              "said_seen_without_subject")} | {"model": model, "part": part,
                                                                 "frames": len(np.asarray(pred))}


def real_frames(model: str, part: str, folder: str) -> dict:
    import numpy as np

    from branchguard.cli.camera import read_frames
    from branchguard.data.loaders import PoseDataset
    from branchguard.train.evaluate import predict_any

    frames = read_frames(folder)
    ds = PoseDataset(np.stack(list(frames.values())), np.zeros((len(frames), 4), np.float32))
    pred = predict_any(model, ds, part)
    return {name: {"seen": bool(row[4] > 0) if len(row) == 5 else True,
                   "pose": [round(float(v), 3) for v in row[:4]]}
            for name, row in zip(frames, pred, strict=True)}


def main(argv: list[str]) -> int:
    from branchguard.cli.camera import DEFAULT_REAL

    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--data", required=True, help="held-out test set (synth-5 --split test)")
    ap.add_argument("--split-float", default="models/mbv2-8-float.pt")
    ap.add_argument("--fallback-float", default="models/frontnet-160x32-float.pt")
    ap.add_argument("--model", default="models/mbv2-8.bgm", help="the integer model file")
    ap.add_argument("--real", default=DEFAULT_REAL, help="folder of real frames")
    ap.add_argument("--json", required=True)
    args = ap.parse_args(argv)
    for path in (args.data, args.split_float, args.fallback_float, args.model):
        if not os.path.exists(path):
            print(f"error: {path}: no such file", file=sys.stderr)
            return 2
    from branchguard.data.loaders import load_dataset

    ds = load_dataset(args.data)
    rows = {"MobileNetV2-8, float": score(args.split_float, ds, "split"),
            "MobileNetV2-8, integer": score(args.model, ds, "split"),
            "Frontnet, float": score(args.fallback_float, ds, "split"),
            "Frontnet, integer": score(args.model, ds, "fallback")}
    real = {"MobileNetV2-8, integer": real_frames(args.model, "split", args.real),
            "Frontnet, integer": real_frames(args.model, "fallback", args.real)}
    doc = {"meta": _meta(argv), "data": args.data, "generator": ds.meta.get("generator"),
           "split": ds.meta.get("ranges", {}).get("split"), "rows": rows, "real": real,
           "published": PUBLISHED}
    with open(args.json, "w") as f:
        json.dump(doc, f, indent=1)
    for name, r in rows.items():
        print(f"{name:24s} MAE x {r['mae']['x']:.3f} y {r['mae']['y']:.3f} z {r['mae']['z']:.3f}"
              f" phi {r['mae']['phi']:.3f}  R2 mean {r['r2']['mean']:.3f}  seen "
              f"{r['seen_share']:.1%}")
    for name, frames in real.items():
        print(f"{name}: real frames seen: " + ", ".join(f"{k} {'yes' if v['seen'] else 'no'}"
                                                       for k, v in frames.items()))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
