"""Both networks on held-out people in a held-out room, float and integer, and on the two
real AI-deck frames, beside the real PULP-Frontnet's published figures.

    python benchmarks/held_out.py --data data/synth5-test.h5 --json docs/results/models.json
    python benchmarks/results.py          # docs/results/models.md from that JSON
    python benchmarks/held_out.py --data data/synth6-test.h5 --json docs/results/models.json \
        --label "synth-6 pair" --previous "synth-5 pair=runs/s5pair-on-s6test.json" \
        --cross "synth-5 pair=runs/s5pair-on-s5test.json" \
        --cross "synth-5 pair=runs/s5pair-on-s6test.json" \
        --cross "synth-6 pair=runs/s6pair-on-s5test.json"

``--previous LABEL=FILE``: an earlier held_out.py run of other model files on the same test
set, whose rows are kept beside these. ``--cross LABEL=FILE`` (repeatable): other runs, on
this or another test set, tabulated before this one (each network's x MAE on all frames and
within NEAR_M, and its mean R2): which people a network was trained on against which it is
tested on.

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
             "r2": {"x": 0.80, "y": 0.65, "z": 0.55, "phi": 0.26},
             # the same table's mean predictor: how widely the real test labels spread
             "mean_predictor_mae": {"x": 0.46, "y": 0.61, "z": 0.17, "phi": 0.55}}
# the synthetic test set's subjects beyond this distance (one that walked on: synth-5's
# far_fraction) have no counterpart in the real test set; within it the labels spread as the
# real ones do (mean-predictor MAE, benchmarks/held_out.py's "spread" rows)
NEAR_M = 3.5


def _meta(argv: list[str]) -> dict:
    import shlex

    from branchguard.cli.camera import run_meta

    return run_meta() | {"command": "python benchmarks/held_out.py " + shlex.join(argv)}


def _scored(ds, near_m: float | None):
    """The frames scored: the head in view, and x <= ``near_m`` when given."""
    import numpy as np

    keep = np.asarray(ds.visible, bool)
    return keep & (ds.poses[:, 0] <= near_m) if near_m is not None else keep


def _scores(ds, pred, near_m: float | None) -> dict:
    from branchguard.train.metrics import pose_metrics

    keep = _scored(ds, near_m)
    truth, p = ds.poses[keep], pred[keep]
    m = pose_metrics(truth, p)
    m["bias"] = dict(zip(("x", "y", "z", "phi"),
                         (float(v) for v in (p[:, :4] - truth).mean(axis=0)), strict=True))
    m["seen_share"] = float((p[:, 4] > 0).mean()) if p.shape[1] == 5 else 1.0
    without = ~ds.visible.astype(bool)
    m["said_seen_without_subject"] = float((pred[without, 4] > 0).mean()) \
        if pred.shape[1] == 5 and without.any() else 0.0
    return {k: m[k] for k in ("mae", "r2", "bias", "n", "seen_share",
                              "said_seen_without_subject")}


def spread(ds, near_m: float | None) -> dict:
    """The MAE of the mean predictor (every frame answered with the test labels' mean; phi's
    circular mean) on the scored frames: how widely the labels spread."""
    import numpy as np

    keep = _scored(ds, near_m)
    t = ds.poses[keep].astype(np.float64)
    mae = {k: float(np.abs(t[:, i] - t[:, i].mean()).mean()) for i, k in enumerate("xyz")}
    phi0 = np.angle(np.exp(1j * t[:, 3]).mean())
    mae["phi"] = float(np.abs(np.angle(np.exp(1j * (t[:, 3] - phi0)))).mean())
    return {"mae": mae, "n": int(keep.sum())}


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


def _cross_row(label: str, doc: dict) -> dict:
    """One run's networks in the cross table: x MAE on all frames and within near_m, R2 mean."""
    return {"models": label, "data": doc["data"], "generator": doc["generator"],
            "commit": doc["meta"]["commit"],
            "nets": {name: {"x_all": r["mae"]["x"], "x_near": doc["near_rows"][name]["mae"]["x"],
                            "r2_mean": r["r2"]["mean"]} for name, r in doc["rows"].items()}}


def main(argv: list[str]) -> int:
    from branchguard.cli.camera import DEFAULT_REAL

    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--data", required=True, help="held-out test set (synth-5 --split test)")
    ap.add_argument("--split-float", default="models/mbv2-8-float.pt")
    ap.add_argument("--fallback-float", default="models/frontnet-160x32-float.pt")
    ap.add_argument("--model", default="models/mbv2-8.bgm", help="the integer model file")
    ap.add_argument("--real", default=DEFAULT_REAL, help="folder of real frames")
    ap.add_argument("--json", required=True)
    ap.add_argument("--label", default="shipped", help="these model files' name in --cross")
    ap.add_argument("--previous", default=None, metavar="LABEL=FILE")
    ap.add_argument("--cross", action="append", default=[], metavar="LABEL=FILE")
    args = ap.parse_args(argv)
    others = {}
    for spec in [args.previous] * (args.previous is not None) + args.cross:
        label, _, path = spec.partition("=")
        if not (label and path):
            print(f"error: {spec!r}: expected LABEL=FILE", file=sys.stderr)
            return 2
        try:
            with open(path) as f:
                others[spec] = (label, json.load(f))
        except (OSError, ValueError) as e:
            print(f"error: {path}: {e}", file=sys.stderr)
            return 2
    for path in (args.data, args.split_float, args.fallback_float, args.model):
        if not os.path.exists(path):
            print(f"error: {path}: no such file", file=sys.stderr)
            return 2
    from branchguard.data.loaders import load_dataset

    ds = load_dataset(args.data)
    import numpy as np

    from branchguard.train.evaluate import predict_any

    nets = {"MobileNetV2-8, float": (args.split_float, "split"),
            "MobileNetV2-8, integer": (args.model, "split"),
            "Frontnet, float": (args.fallback_float, "split"),
            "Frontnet, integer": (args.model, "fallback")}
    rows, near = {}, {}
    for name, (path, part) in nets.items():
        pred = np.asarray(predict_any(path, ds, part))
        rows[name] = _scores(ds, pred, None) | {"model": path, "part": part}
        near[name] = _scores(ds, pred, NEAR_M) | {"model": path, "part": part}
    real = {"MobileNetV2-8, integer": real_frames(args.model, "split", args.real),
            "Frontnet, integer": real_frames(args.model, "fallback", args.real)}
    doc = {"meta": _meta(argv), "data": args.data, "generator": ds.meta.get("generator"),
           "split": ds.meta.get("ranges", {}).get("split"), "rows": rows, "real": real,
           "published": PUBLISHED, "near_m": NEAR_M, "near_rows": near,
           "spread": {"all": spread(ds, None), "near": spread(ds, NEAR_M)}}
    if args.previous:
        label, old = others[args.previous]
        doc["previous"] = {"about": label, "rows": old["rows"], "commit": old["meta"]["commit"]}
    elif os.path.exists(args.json):  # an earlier model's rows, kept beside the new ones
        with open(args.json) as f:
            old = json.load(f)
        if "previous" in old:
            doc["previous"] = old["previous"]
    if args.cross:
        doc["cross"] = [_cross_row(*others[spec]) for spec in args.cross] + [
            _cross_row(args.label, doc)]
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
