"""How well do float models see the subject on flat and on patterned surfaces?

    python benchmarks/textures.py --n 600 --seed 77 \
        --model models/frontnet-160x32-float.pt --model models/mbv2-8-float.pt \
        --figure docs/img/textures.png

Renders ``--n`` frames of each set from the same scenes (synth-3's draws, seed ``--seed``):
**flat** (synth-3), **train bank** (synth-4: patterns from the bank the synth-4 training
sets use) and **flight bank** (the same scenes with the held-out bank that only
`fly --world textured` shows, docs/data.md), and scores each model on the frames with the
head in view and the subject nearer than 3.5 m: MAE of x, y, z and phi (wrapped), and the
robust spread of the x error (1.4826 x its median absolute deviation). The flight bank
against the train bank is the test of patterns never seen in training. ``--figure`` draws
example frames of the three sets. Writes a markdown table on stdout.
"""

from __future__ import annotations

import argparse
import dataclasses
import os
import sys

import numpy as np

SETS = ("flat", "train bank", "flight bank")


def render(n: int, seed: int) -> dict[str, tuple[np.ndarray, np.ndarray, np.ndarray]]:
    from tqdm import tqdm

    from branchguard.data.synth import SynthRenderer, default_ranges

    r4 = default_ranges("synth-4")
    ranges = {"flat": default_ranges("synth-3"), "train bank": r4,
              "flight bank": dataclasses.replace(r4, texture_bank="flight")}
    out = {}
    for name in SETS:
        rend = SynthRenderer(seed, ranges[name], version="synth-4")
        rows = [rend.render(i) for i in tqdm(range(n), desc=f"rendering {name}", leave=False)]
        rend.world.close()
        out[name] = (np.stack([r[0] for r in rows]), np.stack([r[1] for r in rows]),
                     np.array([r[2] for r in rows], bool))
    return out


def score(model_path: str, frames: dict) -> dict:
    from branchguard.train.trainer import load_checkpoint, predict

    model, _ = load_checkpoint(model_path)
    result = {}
    for name, (images, poses, visible) in frames.items():
        keep = visible & (poses[:, 0] < 3.5)
        err = (predict(model, images)[:, :4] - poses)[keep]
        err[:, 3] = (err[:, 3] + np.pi) % (2 * np.pi) - np.pi
        x = err[:, 0]
        result[name] = {"mae": np.abs(err).mean(0).round(3).tolist(),
                        "robust_sd_x": round(float(1.4826 * np.median(np.abs(x - np.median(x)))),
                                             3),
                        "frames": int(keep.sum())}
    return result


def figure(frames: dict, path: str, per_set: int = 4) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(len(SETS), per_set, figsize=(2.4 * per_set, 1.6 * len(SETS)))
    for row, name in zip(axes, SETS, strict=True):
        images, poses, visible = frames[name]
        picks = [i for i in range(len(images)) if visible[i] and poses[i, 0] < 3.5][:per_set]
        for ax, i in zip(row, picks, strict=False):
            ax.imshow(images[i], cmap="gray", vmin=0, vmax=255)
            ax.set_xticks([])
            ax.set_yticks([])
        row[0].set_ylabel(name, fontsize=9)
    fig.suptitle("the same scenes: flat (synth-3), training patterns (synth-4), held-out "
                 "patterns (textured flights)", fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=90)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--n", type=int, default=600)
    ap.add_argument("--seed", type=int, default=77)
    ap.add_argument("--model", action="append", help="a float checkpoint (.pt); repeatable")
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--figure", default=None, help="write example frames here (.png)")
    args = ap.parse_args()
    models = args.model or ["models/frontnet-160x32-float.pt", "models/mbv2-8-float.pt"]
    missing = [m for m in models if not os.path.exists(m)]
    if missing or not 1 <= args.n <= 100_000 or not 1 <= args.threads <= 64:
        print(f"error: {missing[0]}: no such checkpoint" if missing else
              "error: --n must be in [1, 100000] and --threads in [1, 64]", file=sys.stderr)
        return 2
    import torch
    from threadpoolctl import threadpool_limits

    torch.set_num_threads(args.threads)
    with threadpool_limits(args.threads):
        frames = render(args.n, args.seed)
        if args.figure:
            figure(frames, args.figure)
        print("| model | " + " | ".join(f"{s}: x / y / z / phi MAE, robust sd x" for s in SETS)
              + " |")
        print("|---|" + "---|" * len(SETS))
        for m in models:
            r = score(m, frames)
            cells = [" / ".join(f"{v:.3f}" for v in r[s]["mae"]) + f", {r[s]['robust_sd_x']:.3f}"
                     for s in SETS]
            print(f"| {m} | " + " | ".join(cells) + " |")
        counts = ", ".join(f"{s}: {r[s]['frames']}" for s in SETS)
        print(f"\n{args.n} frames per set, seed {args.seed}; scored where the head is in view "
              f"and x < 3.5 m ({counts} frames)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
