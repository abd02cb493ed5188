"""Multi-seed comparison: Frontnet, MobileNetV2 N=1 and multi-branch N in {2, 4, 8}.

Trains each model with several seeds on the same data and draws the paper's figure:
box plots of parameters, operations and R2 per output on a held-out test set.

    python benchmarks/compare_models.py --data data/synth-train.h5 --test data/synth-test.h5 \
        --seeds 0,1 --epochs 1 --max-train 1000 --out runs/compare
"""

from __future__ import annotations

import argparse
import json
import os

import numpy as np

CONFIGS = [("Frontnet", {"arch": "frontnet"}),
           ("MBv2 N=1", {"arch": "mbv2", "branches": 1}),
           ("MBv2 N=2", {"arch": "mbv2", "branches": 2}),
           ("MBv2 N=4", {"arch": "mbv2", "branches": 4}),
           ("MBv2 N=8", {"arch": "mbv2", "branches": 8})]


def main() -> None:
    from branchguard.data.loaders import load_dataset
    from branchguard.models import summarize
    from branchguard.train.metrics import pose_metrics
    from branchguard.train.trainer import TrainConfig, load_checkpoint, predict, train

    ap = argparse.ArgumentParser()
    ap.add_argument("--data", default="data/synth-train.h5")
    ap.add_argument("--test", default="data/synth-test.h5")
    ap.add_argument("--seeds", default="0,1")
    ap.add_argument("--epochs", type=int, default=1)
    ap.add_argument("--max-train", type=int, default=1000, help="0: every training frame")
    ap.add_argument("--test-frames", type=int, default=500)
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--out", default="runs/compare")
    ap.add_argument("--replot", action="store_true",
                    help="only redraw OUT/compare.png from OUT/compare.json")
    args = ap.parse_args()
    if args.replot:
        with open(os.path.join(args.out, "compare.json")) as f:
            saved = json.load(f)
        figure(saved["results"], os.path.join(args.out, "compare.png"), budget(saved["budget"]))
        return
    test = load_dataset(args.test)
    test = test.subset(np.arange(min(args.test_frames, len(test))))
    results = []
    for name, cfg in CONFIGS:
        for seed in (int(s) for s in args.seeds.split(",")):
            out = os.path.join(args.out, f"{name.replace(' ', '').replace('=', '')}-s{seed}")
            tc = TrainConfig(**cfg, data=args.data, epochs=args.epochs, seed=seed,
                             max_train=args.max_train, threads=args.threads, out=out)
            train(tc, progress=False)
            model, _ = load_checkpoint(os.path.join(out, "best.pt"))
            m = pose_metrics(test.poses, predict(model, test.images))
            s = summarize(model)
            results.append({"model": name, "seed": seed, "macs": s["macs"]["total"],
                            "params": s["params"]["total"], "r2": m["r2"]})
            print(f"{name:<9} seed {seed}: MMAC {s['macs']['total'] / 1e6:6.2f}  params "
                  f"{s['params']['total'] / 1e6:5.3f} M  R2 " +
                  " ".join(f"{k} {v:+.3f}" for k, v in m["r2"].items()), flush=True)
    os.makedirs(args.out, exist_ok=True)
    with open(os.path.join(args.out, "compare.json"), "w") as f:
        json.dump({"budget": vars(args), "results": results}, f, indent=2)
    figure(results, os.path.join(args.out, "compare.png"), budget(vars(args)))


def budget(b: dict) -> str:
    frames = f"the first {b['max_train']}" if b["max_train"] else "all"
    return (f"seeds {b['seeds']}, {b['epochs']} epoch(s) on {frames} training frames, "
            f"R2 on {b['test_frames']} test frames")


def figure(results: list[dict], path: str, title: str = "") -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    names = [n for n, _ in CONFIGS]
    panels = [("params", "parameters [M]", 1e-6), ("macs", "operations [MMAC]", 1e-6)] + \
        [(k, f"R2 {k}", 1.0) for k in ("x", "y", "z", "phi")]
    fig, axes = plt.subplots(1, len(panels), figsize=(3.2 * len(panels), 3.6))
    for ax, (key, label, scale) in zip(axes, panels, strict=True):
        data = [[(r[key] if key in r else r["r2"][key]) * scale for r in results
                 if r["model"] == n] for n in names]
        ax.boxplot(data)
        ax.set_xticks(range(1, len(names) + 1), names, rotation=45, ha="right")
        ax.set_title(label)
    if title:
        fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


if __name__ == "__main__":
    main()
