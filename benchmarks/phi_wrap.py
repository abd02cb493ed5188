"""phi's errors with and without wrapping, for the shipped models on one test set.

    python benchmarks/phi_wrap.py --data data/synth-test.h5

Three ways per model: the plain difference on every frame (what branchguard reported
before 2026-12-16), the wrapped difference on every frame, and the wrapped difference on
the frames whose subject is in view (what `evaluate` reports now).
"""

from __future__ import annotations

import argparse

import numpy as np

MODELS = (("MobileNetV2-8, float", "models/mbv2-8-float.pt", "split"),
          ("MobileNetV2-8, integer", "models/mbv2-8.bgm", "split"),
          ("PULP-Frontnet 160x32, float", "models/frontnet-160x32-float.pt", "split"),
          ("PULP-Frontnet 160x32, integer", "models/mbv2-8.bgm", "fallback"))


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--data", default="data/synth-test.h5")
    ap.add_argument("--threads", type=int, default=1)
    args = ap.parse_args()
    import torch
    from threadpoolctl import threadpool_limits

    from branchguard.data.loaders import load_dataset
    from branchguard.train.evaluate import predict_any
    from branchguard.train.metrics import pose_metrics, r2_score, visible_only

    torch.set_num_threads(args.threads)
    ds = load_dataset(args.data)
    print(f"{args.data}: {len(ds)} frames, {int(ds.visible.sum())} with the subject in view")
    print("| model | plain R2 phi | plain MAE phi | wrapped R2 phi (all) | wrapped MAE phi (all) "
          "| wrapped R2 phi (in view) | wrapped MAE phi (in view) | mean R2 (in view) |")
    print("|---|---|---|---|---|---|---|---|")
    for name, path, part in MODELS:
        with threadpool_limits(args.threads):
            pred = predict_any(path, ds, part)[:, :4]
        plain_r2 = float(r2_score(ds.poses[:, 3], pred[:, 3])[0])
        plain_mae = float(np.abs(pred[:, 3] - ds.poses[:, 3]).mean())
        every = pose_metrics(ds.poses, pred)
        seen = pose_metrics(*visible_only(ds, pred))
        print(f"| {name} | {plain_r2:.3f} | {plain_mae:.3f} | {every['r2']['phi']:.3f} | "
              f"{every['mae']['phi']:.3f} | {seen['r2']['phi']:.3f} | {seen['mae']['phi']:.3f} "
              f"| {seen['r2']['mean']:.3f} |", flush=True)


if __name__ == "__main__":
    main()
