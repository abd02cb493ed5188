"""Bit-exactness of every backend against the reference on whole models.

    python benchmarks/exactness.py --model models/mbv2-8.bgm --frames 1000 --threads 1
    python benchmarks/exactness.py --model models/mbv2-8.bgm --frames 1000 --threads 2

For batch sizes 1 and 8 it counts stage outputs (trunk, each branch, all branches, head,
fallback) that differ from the reference, and prints a SHA-256 of all outputs, so runs with
different thread counts (or machines, or ports) can be compared by one line.
"""

from __future__ import annotations

import argparse
import hashlib
import os
import sys


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--model", default="models/mbv2-8.bgm")
    ap.add_argument("--frames", type=int, default=1000)
    ap.add_argument("--threads", type=int, default=1)
    ap.add_argument("--backends", default="fast,torch")
    args = ap.parse_args()
    if os.environ.get("_BG_THREADS") != str(args.threads):
        # BLAS reads its thread count at import: re-exec with it set for numpy and torch.
        env = dict(os.environ, _BG_THREADS=str(args.threads),
                   OMP_NUM_THREADS=str(args.threads), OPENBLAS_NUM_THREADS=str(args.threads),
                   MKL_NUM_THREADS=str(args.threads))
        os.execve(sys.executable, [sys.executable, *sys.argv], env)

    import numpy as np

    from branchguard.engine import Engine, load_model

    qm = load_model(args.model)
    engines = {"reference": Engine(qm, "reference")}
    for b in args.backends.split(","):
        engines[b] = Engine(qm, b)
    if "torch" in engines:
        import torch

        torch.set_num_threads(args.threads)
    rng = np.random.default_rng(0)
    images = rng.integers(0, 256, (args.frames, 96, 160), dtype=np.uint8)
    digests = {name: hashlib.sha256() for name in engines}
    mismatches = {name: 0 for name in engines if name != "reference"}
    compared = 0
    for batch in (1, 8):
        for s in range(0, args.frames, batch):
            x = images[s:s + batch]
            outs = {}
            for name, e in engines.items():
                t = e.trunk(x)
                per = [e.branch(t, i) for i in range(qm.num_branches)]
                merged = e.branches(t)
                outs[name] = [t, *per, merged, e.head(merged), e.fallback(x)]
                for o in outs[name]:
                    digests[name].update(np.ascontiguousarray(o).tobytes())
            for name in mismatches:
                mismatches[name] += sum(not np.array_equal(a, b) for a, b in
                                        zip(outs["reference"], outs[name], strict=True))
            compared += len(outs["reference"])
    print(f"model {qm.fingerprint[:16]}, {args.frames} frames x batch 1 and 8, "
          f"{args.threads} thread(s), {compared} stage outputs per backend")
    for name, d in digests.items():
        extra = "" if name == "reference" else f", mismatches vs reference: {mismatches[name]}"
        print(f"  {name:<9} sha256 {d.hexdigest()[:32]}{extra}")
    sys.exit(1 if any(mismatches.values()) else 0)


if __name__ == "__main__":
    main()
