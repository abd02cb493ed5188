"""Train/validation curves of training runs, from their log.csv files.

    python benchmarks/curves.py runs/mbv2-8 runs/frontnet --out docs/img/curves.png
"""

from __future__ import annotations

import argparse
import csv
import os


def main() -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    ap = argparse.ArgumentParser()
    ap.add_argument("runs", nargs="+")
    ap.add_argument("--out", default="docs/img/curves.png")
    args = ap.parse_args()
    fig, axes = plt.subplots(1, 2, figsize=(11, 4))
    for run in args.runs:
        with open(os.path.join(run, "log.csv")) as f:
            rows = list(csv.DictReader(f))
        ep = [int(r["epoch"]) for r in rows]
        name = os.path.basename(run.rstrip("/"))
        line = axes[0].plot(ep, [float(r["train_loss"]) for r in rows], label=f"{name} train")[0]
        axes[0].plot(ep, [float(r["val_loss"]) for r in rows], "--", color=line.get_color(),
                     label=f"{name} val")
        axes[1].plot(ep, [float(r["val_r2_mean"]) for r in rows], "o-", label=name)
    axes[0].set_xlabel("epoch")
    axes[0].set_ylabel("summed L1 loss")
    axes[0].legend()
    axes[1].set_xlabel("epoch")
    axes[1].set_ylabel("validation mean R2")
    axes[1].legend()
    fig.tight_layout()
    fig.savefig(args.out, dpi=100)
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
