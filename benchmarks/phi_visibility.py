"""Can a network see which way a synth-5 person faces? Each scene rendered twice, everything
equal (room, light, drone, pose of the body, the sensor's noise) but the subject turned to face
the drone (phi = 0) or away from it (phi = pi); measured on a crop around the head and
shoulders (or, --crop body, down the upper body):

    python benchmarks/phi_visibility.py --scenes 120 [--split test] [--people mesh] \
        [--crop head|body] [--json out.json]

- the pair's difference: mean |facing - away| in the crop (grey levels), beside the floor of
  the same scene rendered twice with another noise seed;
- a linear classifier (ridge on the crop's pixels, 5-fold cross-validated): the share of
  crops it tells facing from away (0.5: no cue a linear model can find);
- both per subject. A cue at the noise floor is one no network can learn from these
  frames, however it is trained (docs/data.md: phi in synth-5)."""

from __future__ import annotations

import argparse
import json
import math
import sys
from dataclasses import replace

import numpy as np

# crops (rows, columns, rows above the head centre): the head and shoulders, or the upper body
# (head, shoulders, arms and torso: 64 rows reach the hips at 2 m, the chest at 1 m)
CROPS = {"head": (28, 28, 28 // 3), "body": (64, 40, 6)}


def _scene_pair(renderer, index: int, crop: tuple = CROPS["head"]):
    """(facing crop, away crop, noise-floor crop pair, subject) or None when the head is not
    well inside the frame at 1-2.5 m."""
    from branchguard.data.camera import project
    from branchguard.data.world import camera_axes

    sc = renderer.scene(index)
    subj, drone = sc["subject"], sc["drone"]
    if not 1.0 <= math.hypot(subj.x - drone.x, subj.y - drone.y) <= 2.5:
        return None
    still = dict(sc, speed=0.0, turn_rate=0.0, rates=(0.0, 0.0, 0.0), velocity=(0.0, 0.0, 0.0),
                 bystanders=[])
    images = []
    for phi, noise in ((0.0, 0), (math.pi, 0), (0.0, 1)):
        yaw = phi + drone.yaw + math.pi               # data/world.py: phi = yaw_s - yaw_d - pi
        s = dict(still, subject=replace(subj, yaw=yaw),
                 exposure=replace(sc["exposure"],
                                  noise_seed=sc["exposure"].noise_seed + 7919 * noise))
        image, _, seen = renderer.render(index, s)
        if not seen:
            return None
        images.append(image.astype(np.float64))
    head = renderer.world.head_position()
    fwd, left, up = camera_axes(drone)
    v = np.asarray(head) - np.array([drone.x, drone.y, drone.z])
    col, row = project(renderer.camera.profile, sc["exposure"].row_offset, -float(left @ v),
                       -float(up @ v), float(fwd @ v))
    h, w, above = crop
    if not (np.isfinite(row) and np.isfinite(col)):
        return None
    r0, c0 = int(row) - above, int(col) - w // 2
    if r0 < 0 or c0 < 0 or r0 + h > images[0].shape[0] or c0 + w > images[0].shape[1]:
        return None
    crops = [im[r0:r0 + h, c0:c0 + w] for im in images]
    return crops[0], crops[1], crops[2], subj.person


def _ridge_cv(x: np.ndarray, y: np.ndarray, folds: int = 5, lam: float = 10.0,
              seed: int = 0) -> float:
    """Cross-validated accuracy of a ridge classifier (pairs kept in one fold)."""
    n = len(x) // 2
    order = np.random.default_rng(seed).permutation(n)
    right = 0
    for f in range(folds):
        test_pairs = order[f::folds]
        test = np.zeros(len(x), bool)
        test[np.concatenate([2 * test_pairs, 2 * test_pairs + 1])] = True
        xt, yt = x[~test], y[~test]
        mu, sd = xt.mean(0), xt.std(0) + 1e-6
        a = np.hstack([(xt - mu) / sd, np.ones((len(xt), 1))])
        w = np.linalg.solve(a.T @ a + lam * np.eye(a.shape[1]), a.T @ (2 * yt - 1))
        b = np.hstack([(x[test] - mu) / sd, np.ones((test.sum(), 1))])
        right += int(((b @ w > 0) == (y[test] > 0.5)).sum())
    return right / len(x)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scenes", type=int, default=120, help="scenes tried (those with the "
                                                            "head well in view are kept)")
    ap.add_argument("--split", default="test", choices=("train", "test"))
    ap.add_argument("--seed", type=int, default=3)
    ap.add_argument("--people", default="capsule", choices=("capsule", "mesh"),
                    help="capsule: synth-5's people; mesh: synth-6's (the people extra)")
    ap.add_argument("--crop", default="head", choices=tuple(CROPS),
                    help="head: 28 x 28 around the head and shoulders; body: 64 x 40 from "
                         "just above the head down the body (arms and torso)")
    ap.add_argument("--json", default=None)
    args = ap.parse_args()
    if args.scenes < 10:
        print("error: --scenes must be at least 10", file=sys.stderr)
        return 2
    from threadpoolctl import threadpool_limits
    from tqdm import tqdm

    from branchguard.cli.camera import run_meta
    from branchguard.data.synth5 import LabRanges, LabRenderer

    if args.people == "mesh":
        from branchguard.data.meshpeople import require_anny
        from branchguard.errors import BranchguardError

        try:
            require_anny()
        except BranchguardError as exc:
            print(f"error: {exc}", file=sys.stderr)
            return 2
    renderer = LabRenderer(args.seed, LabRanges(split=args.split), people=args.people)
    pairs = []
    with threadpool_limits(1):
        for i in tqdm(range(args.scenes), desc="rendering pairs", unit="scene"):
            got = _scene_pair(renderer, i, CROPS[args.crop])
            if got is not None:
                pairs.append(got)
    renderer.world.close()
    if len(pairs) < 10:
        print(f"error: only {len(pairs)} scenes had the head well in view; ask for more "
              "--scenes", file=sys.stderr)
        return 2
    face = np.stack([p[0] for p in pairs])
    away = np.stack([p[1] for p in pairs])
    again = np.stack([p[2] for p in pairs])
    who = np.array([p[3] for p in pairs])
    x = np.empty((2 * len(pairs), face[0].size))
    x[0::2], x[1::2] = face.reshape(len(pairs), -1), away.reshape(len(pairs), -1)
    y = np.tile([1.0, 0.0], len(pairs))
    rows = []
    for name, sel in [("all", np.ones(len(pairs), bool))] + \
            [(f"subject {s}", who == s) for s in sorted(set(who))]:
        rows_of = np.sort(np.concatenate([2 * np.flatnonzero(sel), 2 * np.flatnonzero(sel) + 1]))
        rows.append({"subjects": name, "scenes": int(sel.sum()),
                     "facing_vs_away_grey": round(float(np.abs(face[sel] - away[sel]).mean()), 3),
                     "noise_floor_grey": round(float(np.abs(face[sel] - again[sel]).mean()), 3),
                     "linear_accuracy": round(_ridge_cv(x[rows_of], y[rows_of]), 3)
                     if sel.sum() >= 10 else None})
    print("| subjects | scenes | mean abs(facing - away) (grey) | noise floor (grey) | linear "
          "classifier, 5-fold |")
    print("|---|---|---|---|---|")
    for r in rows:
        acc = "-" if r["linear_accuracy"] is None else f"{r['linear_accuracy']:.2f}"
        print(f"| {r['subjects']} | {r['scenes']} | {r['facing_vs_away_grey']:.2f} | "
              f"{r['noise_floor_grey']:.2f} | {acc} |")
    if args.json:
        meta = run_meta() | {"command": "python benchmarks/phi_visibility.py "
                             + " ".join(sys.argv[1:])}
        with open(args.json, "w") as f:
            json.dump({"meta": meta, "split": args.split, "seed": args.seed,
                       "people": args.people, "crop": list(CROPS[args.crop][:2]),
                       "crop_kind": args.crop,
                       "rows": rows}, f, indent=1)
    return 0


if __name__ == "__main__":
    sys.exit(main())
