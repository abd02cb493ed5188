"""Engine speed: exact integer backends vs PyTorch float32 eager on the same float branches.

    python benchmarks/engine.py --model models/mbv2-8.bgm --ckpt models/mbv2-8-float.pt \
        --threads 1 --json runs/bench/engine-1.json

Each repetition times the float32 call and then every exact backend's call back to back, so
all of them see the same machine state (other load, clock); the table reports medians
(milliseconds per call) and the ratio of medians. ``--threads`` sets torch's threads, the
BLAS threads (threadpoolctl) and Numba's, so every contestant uses the same cores.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import statistics
import time

import numpy as np

STAGES = ("trunk", "one branch", "all branches", "head")


def interleaved(calls: dict, repeat: int) -> dict:
    """Median ms of each call, timed round-robin ``repeat`` times after two warm-ups."""
    for fn in calls.values():
        fn()
        fn()
    times = {k: [] for k in calls}
    for _ in range(repeat):
        for k, fn in calls.items():
            t0 = time.perf_counter()
            fn()
            times[k].append(time.perf_counter() - t0)
    return {k: 1000 * statistics.median(v) for k, v in times.items()}


def bench_batch(batch, engines, float_model, rng, repeat) -> list[dict]:
    import torch

    from branchguard.train.trainer import images_to_tensor

    images = rng.integers(0, 256, (batch, 96, 160), dtype=np.uint8)
    x = images_to_tensor(images)
    ref = engines["fast"]
    t_int = ref.trunk(images)
    b_int = ref.branches(t_int)
    for name, e in engines.items():  # every backend must agree before it is timed
        assert np.array_equal(e.trunk(images), t_int), name
        assert np.array_equal(e.branches(t_int), b_int), name
    rows = []
    with torch.no_grad():
        t_float = float_model.trunk(x)
        b_float = float_model.run_branches(t_float)
        float_calls = {"trunk": lambda: float_model.trunk(x),
                       "one branch": lambda: float_model.branches[0](t_float),
                       "all branches": lambda: float_model.run_branches(t_float),
                       "head": lambda: float_model.head(b_float)}
        for stage in STAGES:
            calls = {"float32": float_calls[stage]}
            for name, e in engines.items():
                calls[name] = {"trunk": lambda e=e: e.trunk(images),
                               "one branch": lambda e=e: e.branch(t_int, 0),
                               "all branches": lambda e=e: e.branches(t_int),
                               "head": lambda e=e: e.head(b_int)}[stage]
            ms = interleaved(calls, repeat)
            for name in engines:
                rows.append({"batch": batch, "stage": stage, "backend": name, "ms": ms[name],
                             "float32_ms": ms["float32"], "ratio": ms[name] / ms["float32"]})
    return rows


def main() -> None:
    import torch
    from threadpoolctl import threadpool_limits

    from branchguard.engine import BACKENDS, Engine, load_model
    from branchguard.train.trainer import load_checkpoint

    ap = argparse.ArgumentParser()
    ap.add_argument("--model", default="models/mbv2-8.bgm")
    ap.add_argument("--ckpt", default="models/mbv2-8-float.pt")
    ap.add_argument("--repeat", type=int, default=30)
    ap.add_argument("--threads", type=int, default=1)
    ap.add_argument("--backends", default="fast,torch,int8",
                    help="comma-separated, from " + ", ".join(BACKENDS[1:]))
    ap.add_argument("--json", help="also write the rows here")
    args = ap.parse_args()
    qm = load_model(args.model)
    float_model, _ = load_checkpoint(args.ckpt)
    # every engine computes with exactly args.threads threads (it sets BLAS, OpenMP, torch
    # and Numba itself); the float32 baseline gets the same torch and BLAS threads
    engines = {name: Engine(qm, name, threads=args.threads) for name in args.backends.split(",")}
    threadpool_limits(args.threads)
    torch.set_num_threads(args.threads)
    rng = np.random.default_rng(0)
    rows = []
    for batch in (1, 8):
        rows += bench_batch(batch, engines, float_model, rng, args.repeat)
    print(f"machine: {platform.processor() or platform.machine()}, {os.cpu_count()} cores, "
          f"{args.threads} thread(s), numpy {np.__version__}, torch {torch.__version__}")
    print(f"{'batch':>5} {'stage':<13} {'exact backend':<13} {'exact ms':>9} {'float32 ms':>10} "
          f"{'ratio':>6}")
    for r in rows:
        print(f"{r['batch']:>5} {r['stage']:<13} {r['backend']:<13} {r['ms']:>9.2f} "
              f"{r['float32_ms']:>10.2f} {r['ratio']:>6.2f}")
    if args.json:
        os.makedirs(os.path.dirname(os.path.abspath(args.json)), exist_ok=True)
        with open(args.json, "w") as f:
            json.dump({"threads": args.threads, "rows": rows}, f, indent=2)


if __name__ == "__main__":
    main()
