"""The training labels of synth-1 and synth-2 beside the states follow-me flights visit.

    python benchmarks/label_distribution.py --flights runs/flights/*/flight.json \
        --n 4000 --out docs/img/label-distribution.png

Labels are computed from each generator's scene draws with the renderer's pose and
visibility labels (no image is rendered); flight states are the `frames` (truth, visible)
and `rows` (drone pitch and roll) of `fly`'s flight.json files (docs/flight.md).
"""

from __future__ import annotations

import argparse
import json
import math

import numpy as np


def synth_labels(version: str, n: int, seed: int = 0) -> dict:
    from branchguard.data import synth
    from branchguard.data.world import World

    ranges = synth.default_ranges(version)
    sample = synth.sample_scene if version == "synth-1" else synth.sample_flight_scene
    world = World()
    poses, visible, tilt = [], [], []
    for i in range(n):
        scene = sample(seed, i, ranges)
        world.set_subject(scene["subject"])
        poses.append(world.label(scene["drone"]))
        visible.append(world.visible(scene["drone"]))
        tilt.append((scene["drone"].pitch, scene["drone"].roll))
    world.close()
    return {"poses": np.array(poses), "visible": np.array(visible, bool),
            "tilt": np.degrees(np.array(tilt))}


def flight_labels(paths: list[str]) -> dict:
    poses, visible, tilt = [], [], []
    for path in paths:
        with open(path) as f:
            flight = json.load(f)
        for fr in flight["frames"]:
            poses.append(fr["truth"])
            visible.append(bool(fr.get("visible", True)))
        tilt += [(r["drone"][4], r["drone"][5]) for r in flight["rows"] if not r["crashed"]]
    return {"poses": np.array(poses), "visible": np.array(visible, bool),
            "tilt": np.degrees(np.array(tilt))}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--flights", nargs="+", required=True, help="flight.json files")
    ap.add_argument("--n", type=int, default=4000, help="label draws per generator")
    ap.add_argument("--out", default="docs/img/label-distribution.png")
    args = ap.parse_args()
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    sets = {"synth-1 (before)": synth_labels("synth-1", args.n),
            "synth-2 (now)": synth_labels("synth-2", args.n),
            f"flights ({len(args.flights)})": flight_labels(args.flights)}
    panels = [("x (forward) [m]", lambda d: d["poses"][:, 0], np.linspace(-2, 4, 61)),
              ("bearing atan2(y, x) [deg]",
               lambda d: np.degrees(np.arctan2(d["poses"][:, 1], d["poses"][:, 0])),
               np.linspace(-180, 180, 73)),
              ("phi [rad]", lambda d: d["poses"][:, 3], np.linspace(-math.pi, math.pi, 49)),
              ("camera pitch [deg]", lambda d: d["tilt"][:, 0], np.linspace(-25, 25, 51)),
              ("camera roll [deg]", lambda d: d["tilt"][:, 1], np.linspace(-25, 25, 51))]
    fig, axes = plt.subplots(1, len(panels) + 1, figsize=(4 * (len(panels) + 1), 3.4))
    for ax, (title, value, bins) in zip(axes, panels, strict=False):
        for name, d in sets.items():
            ax.hist(value(d), bins=bins, density=True, histtype="step", lw=1.5, label=name)
        ax.set_title(title)
    axes[-1].bar(range(len(sets)), [d["visible"].mean() for d in sets.values()],
                 color=["C0", "C1", "C2"])
    axes[-1].set_xticks(range(len(sets)), [n.split(" ")[0] for n in sets], fontsize=8)
    axes[-1].set_title("head in view (fraction)")
    axes[0].legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(args.out, dpi=80)
    for name, d in sets.items():
        x = d["poses"][:, 0]
        print(f"{name}: n {len(x)}, x 5/50/95th {np.percentile(x, [5, 50, 95]).round(2)}, "
              f"in view {d['visible'].mean():.1%}, |phi| < 56 deg "
              f"{(np.abs(d['poses'][:, 3]) < math.radians(56)).mean():.0%}, "
              f"99th |pitch| {np.percentile(np.abs(d['tilt'][:, 0]), 99):.1f} deg, "
              f"99th |roll| {np.percentile(np.abs(d['tilt'][:, 1]), 99):.1f} deg")
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
