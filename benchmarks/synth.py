"""Synthetic data generation speed (frames per second), one and two worker processes.

    python benchmarks/synth.py --n 2000
"""

from __future__ import annotations

import argparse
import os
import time


def main() -> None:
    from branchguard.data.synth import generate

    ap = argparse.ArgumentParser()
    ap.add_argument("--n", type=int, default=2000)
    args = ap.parse_args()
    print(f"machine: {os.cpu_count()} cores")
    print(f"{'workers':>7} {'frames':>7} {'seconds':>8} {'frames/s':>9}")
    for workers in (1, 2):
        t0 = time.perf_counter()
        count = sum(len(im) for im, _, _ in generate(args.n, seed=0, workers=workers))
        dt = time.perf_counter() - t0
        print(f"{workers:>7} {count:>7} {dt:>8.2f} {count / dt:>9.1f}")


if __name__ == "__main__":
    main()
