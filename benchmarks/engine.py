"""Engine speed: exact integer backends vs PyTorch float32 eager on the same float branches.

    python benchmarks/engine.py --model models/mbv2-8.bgm --ckpt models/mbv2-8-float.pt

Prints one table (median of repeated runs, milliseconds per call).
"""

from __future__ import annotations

import argparse
import platform
import statistics
import time

import numpy as np


def timed(fn, repeat: int) -> float:
    fn()  # warm-up
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return 1000 * statistics.median(times)


def bench_batch(batch, engines, float_model, rng, repeat) -> list[tuple]:
    import torch

    from branchguard.train.trainer import images_to_tensor

    images = rng.integers(0, 256, (batch, 96, 160), dtype=np.uint8)
    x = images_to_tensor(images)
    with torch.no_grad():
        t_float = float_model.trunk(x)
        b_float = float_model.run_branches(t_float)
        calls = {"trunk": lambda: float_model.trunk(x),
                 "one branch": lambda: float_model.branches[0](t_float),
                 "all branches": lambda: float_model.run_branches(t_float),
                 "head": lambda: float_model.head(b_float)}
        float_ms = {k: timed(v, repeat) for k, v in calls.items()}
    t_int = engines["fast"].trunk(images)
    b_int = engines["fast"].branches(t_int)
    rows = []
    for name, e in engines.items():
        calls = {"trunk": lambda e=e: e.trunk(images),
                 "one branch": lambda e=e: e.branch(t_int, 0),
                 "all branches": lambda e=e: e.branches(t_int),
                 "head": lambda e=e: e.head(b_int)}
        for stage, fn in calls.items():
            ms = timed(fn, repeat)
            rows.append((batch, stage, name, ms, float_ms[stage], ms / float_ms[stage]))
    return rows


def main() -> None:
    import torch

    from branchguard.engine import Engine, load_model
    from branchguard.train.trainer import load_checkpoint

    ap = argparse.ArgumentParser()
    ap.add_argument("--model", default="models/mbv2-8.bgm")
    ap.add_argument("--ckpt", default="models/mbv2-8-float.pt")
    ap.add_argument("--repeat", type=int, default=20)
    ap.add_argument("--threads", type=int, default=torch.get_num_threads())
    args = ap.parse_args()
    torch.set_num_threads(args.threads)
    qm = load_model(args.model)
    float_model, _ = load_checkpoint(args.ckpt)
    engines = {"fast": Engine(qm, "fast"), "torch": Engine(qm, "torch")}
    rng = np.random.default_rng(0)
    rows = []
    for batch in (1, 8):
        rows += bench_batch(batch, engines, float_model, rng, args.repeat)
    print(f"machine: {platform.processor() or platform.machine()}, {torch.get_num_threads()} "
          f"torch threads, numpy {np.__version__}, torch {torch.__version__}")
    print(f"{'batch':>5} {'stage':<13} {'exact backend':<13} {'exact ms':>9} {'float32 ms':>10} "
          f"{'ratio':>6}")
    for batch, stage, name, ms, fms, ratio in rows:
        print(f"{batch:>5} {stage:<13} {name:<13} {ms:>9.2f} {fms:>10.2f} {ratio:>6.2f}")


if __name__ == "__main__":
    main()
