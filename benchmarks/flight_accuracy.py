"""Pose accuracy where a flight needs it: per distance bin, and "subject in view".

    python benchmarks/flight_accuracy.py --data data/flight-test.h5 \
        --model mbv2-int=models/mbv2-8.bgm:split --model frontnet-int=models/mbv2-8.bgm:fallback

For each model: R2 and wrapped MAE over the frames with the subject in view; the mean x
error (bias: prediction - truth) and MAE of x in the distance bins 0.5-0.75, 0.75-1,
1-1.3, 1.3-1.7, 1.7-2.5 and 2.5-3.5 m (true x); and for 5-output models the visibility
accuracy. A model without the visibility output says "in view" on every frame, which is
scored too (its accuracy is the share of frames in view).
"""

from __future__ import annotations

import argparse
import json

import numpy as np

BINS = ((0.5, 0.75), (0.75, 1.0), (1.0, 1.3), (1.3, 1.7), (1.7, 2.5), (2.5, 3.5))


def per_bin(truth: np.ndarray, pred: np.ndarray) -> list[dict]:
    out = []
    for lo, hi in BINS:
        m = (truth[:, 0] >= lo) & (truth[:, 0] < hi)
        err = pred[m, 0] - truth[m, 0]
        out.append({"bin": [lo, hi], "n": int(m.sum()),
                    "x_bias": float(err.mean()) if m.any() else None,
                    "x_mae": float(np.abs(err).mean()) if m.any() else None})
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--data", required=True)
    ap.add_argument("--model", action="append", required=True,
                    help="NAME=PATH[:split|fallback]")
    ap.add_argument("--threads", type=int, default=1)
    ap.add_argument("--json", default=None)
    args = ap.parse_args()
    import torch
    from threadpoolctl import threadpool_limits

    from branchguard.data.loaders import load_dataset
    from branchguard.train.evaluate import predict_any
    from branchguard.train.metrics import pose_metrics, visibility_metrics, visible_only

    torch.set_num_threads(args.threads)
    ds = load_dataset(args.data)
    print(f"{args.data}: {len(ds)} frames, {int(ds.visible.sum())} with the subject in view "
          f"({ds.meta.get('generator', '?')}, seed {ds.meta.get('seed', '?')})")
    results = {}
    for spec in args.model:
        name, _, rest = spec.partition("=")
        path, _, part = rest.partition(":")
        with threadpool_limits(args.threads):
            pred = predict_any(path, ds, part or "split")
        logit = pred[:, 4] if pred.shape[1] == 5 else np.full(len(pred), 1.0)
        seen = visibility_metrics(ds.visible, logit)
        truth, p = visible_only(ds, pred)
        m = pose_metrics(truth, p)
        results[name] = {"pose": m, "bins": per_bin(truth, p), "visibility": seen,
                         "outputs": int(pred.shape[1])}
        print(f"\n{name} ({path}, {part or 'split'}, {pred.shape[1]} outputs): mean R2 "
              f"{m['r2']['mean']:.3f} (x {m['r2']['x']:.3f} y {m['r2']['y']:.3f} z "
              f"{m['r2']['z']:.3f} phi {m['r2']['phi']:.3f}); MAE x {m['mae']['x']:.3f} "
              f"y {m['mae']['y']:.3f} z {m['mae']['z']:.3f} phi {m['mae']['phi']:.3f}; "
              f"visibility accuracy {seen['accuracy']:.3f}")
        for b in results[name]["bins"]:
            if b["n"]:
                print(f"  x in {b['bin'][0]:.2f}-{b['bin'][1]:.2f} m: n {b['n']:4d}, bias "
                      f"{b['x_bias']:+.3f} m, MAE {b['x_mae']:.3f} m")
    if args.json:
        with open(args.json, "w") as f:
            json.dump(results, f, indent=2)


if __name__ == "__main__":
    main()
