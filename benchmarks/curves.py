"""Train/validation curves of training runs, from their log.csv files.

    python benchmarks/curves.py runs/mbv2-8 runs/frontnet --out docs/img/curves.png

A run trained in stages (``train --init`` from the previous stage's checkpoint) is given as
its run folders joined by ``+``; its epochs are counted on, and a dotted line marks where
each later stage (new data, fresh optimizer) began:

    python benchmarks/curves.py models/runs/mbv2-8+models/runs/mbv2-8-b ...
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
        rows, ep, starts = [], [], []
        for stage in run.split("+"):
            with open(os.path.join(stage, "log.csv")) as f:
                stage_rows = list(csv.DictReader(f))
            offset = ep[-1] if ep else 0
            if ep:
                starts.append(offset + 0.5)
            rows += stage_rows
            ep += [offset + int(r["epoch"]) for r in stage_rows]
        name = os.path.basename(run.split("+")[0].rstrip("/"))
        line = axes[0].plot(ep, [float(r["train_loss"]) for r in rows], label=f"{name} train")[0]
        axes[0].plot(ep, [float(r["val_loss"]) for r in rows], "--", color=line.get_color(),
                     label=f"{name} val")
        axes[1].plot(ep, [float(r["val_r2_mean"]) for r in rows], "o-", color=line.get_color(),
                     label=name)
        for x in starts:
            for ax in axes:
                ax.axvline(x, color=line.get_color(), linestyle=":", linewidth=1)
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
