"""Bit-exactness of every backend against the reference on whole models.

    python benchmarks/exactness.py --model models/mbv2-8.bgm --frames 1000 --threads 1
    python benchmarks/exactness.py --model models/mbv2-8.bgm --frames 1000 --threads 2
    python benchmarks/exactness.py --backends fast,native:all --arm64 200
    python benchmarks/exactness.py --backends int8,c,c-pulp

``native:PATH`` runs the native backend on one instruction-set path (``native:all``: every
path this CPU has, one after another); ``--arm64 N`` also runs the first N frames through the
ARM64 paths (NEON with and without the dot-product extension) under qemu-aarch64
(engine/native/crossrun.py), in batches of 8. ``c`` and ``c-pulp`` are the C edge: the model
exported as C (``export c``, the portable kernels or the PULP kernels with every layer from
64 kB L1 tiles, 8 cores' slices in turn), built with the host's cc -O3 as a shared library and
called through ctypes one frame at a time; their outputs enter the same digest as the
engine's backends.

The reference (deliberately slow, obvious int64 code) runs once per frame, sharded over
``--workers`` processes, and its outputs are cached under runs/exactness/ by model
fingerprint, frame count and seed, so the run with the other thread count reuses them.
Then every backend runs every frame at batch 1 and at batch 8 and each stage output (trunk,
each branch, all branches grouped, head, fallback) is compared with the reference's; the
grouped output is compared with the concatenation of the reference's branches, which is
what the spec defines it to be (section 8). A SHA-256 over each backend's outputs lets runs
on other thread counts or machines be compared by one line. Exit status 1 on any mismatch.
"""

from __future__ import annotations

import argparse
import hashlib
import os
import sys
import time

STAGES = ("trunk", "branch", "branches", "head", "fallback")


def _reference_chunk(args: tuple) -> dict:
    """Reference outputs for frames [start, stop) in batches of 8 (one worker process)."""
    import numpy as np

    from branchguard.engine import Engine, load_model

    path, images = args
    qm = load_model(path)
    e = Engine(qm, "reference")
    out = {k: [] for k in STAGES}
    for s in range(0, len(images), 8):
        x = images[s:s + 8]
        t = e.trunk(x)
        per = np.stack([e.branch(t, i) for i in range(qm.num_branches)], axis=1)
        merged = per.reshape(len(x), -1, *per.shape[3:])
        for k, v in (("trunk", t), ("branch", per), ("branches", merged),
                     ("head", e.head(merged)), ("fallback", e.fallback(x))):
            out[k].append(v)
    return {k: np.concatenate(v) for k, v in out.items()}


def reference_outputs(path: str, images, fingerprint: str, seed: int, workers: int) -> dict:
    import multiprocessing as mp

    import numpy as np
    from tqdm import tqdm

    cache = os.path.join("runs", "exactness",
                         f"reference-{fingerprint[:16]}-{len(images)}-seed{seed}.npz")
    if os.path.exists(cache):
        with np.load(cache) as z:
            return {k: z[k] for k in STAGES}
    chunk = 40  # frames per task: fine enough for the progress bar
    tasks = [(path, images[s:s + chunk]) for s in range(0, len(images), chunk)]
    t0 = time.time()
    env = {"OMP_NUM_THREADS": "1", "OPENBLAS_NUM_THREADS": "1", "MKL_NUM_THREADS": "1"}
    os.environ.update(env)  # inherited by the workers
    with mp.get_context("spawn").Pool(workers) as pool:
        parts = list(tqdm(pool.imap(_reference_chunk, tasks), total=len(tasks),
                          desc="reference", unit="chunk"))
    ref = {k: np.concatenate([p[k] for p in parts]) for k in STAGES}
    print(f"reference: {len(images)} frames in {time.time() - t0:.0f} s on {workers} "
          "worker(s)")
    os.makedirs(os.path.dirname(cache), exist_ok=True)
    np.savez(cache + ".partial.npz", **ref)
    os.replace(cache + ".partial.npz", cache)
    return ref


class CEdge:
    """The exported C (firmware/ctypes_lib.CModel) behind the engine's batch interface. C has
    no batch: each frame runs alone, once; the batch-8 pass reads the batch-1 pass's outputs
    (memoised by stage and input bytes), so both passes enter the digest as for the engine."""

    def __init__(self, qm, kernels: str, workdir: str):
        from branchguard.firmware.ctypes_lib import CModel

        self.c, self.n, self.memo = CModel(qm, workdir, kernels=kernels, cores=8), \
            qm.num_branches, {}

    def _each(self, stage: str, xs, k: int = -1):
        import numpy as np

        fn = {"trunk": self.c.trunk, "head": self.c.head, "fallback": self.c.fallback,
              "branch": lambda x: self.c.branch(k, x)}[stage]
        out = []
        for x in xs:
            key = (stage, k, x.tobytes())
            if key not in self.memo:
                self.memo[key] = fn(x)
            out.append(self.memo[key])
        return np.stack(out)

    def trunk(self, x):
        return self._each("trunk", x)

    def branch(self, t, i: int):
        return self._each("branch", t, i)

    def branches(self, t):
        import numpy as np

        return np.concatenate([self.branch(t, k) for k in range(self.n)], axis=1)

    def head(self, b):
        return self._each("head", b)

    def fallback(self, x):
        return self._each("fallback", x)


def make_engines(qm, names: list[str], threads: int, workdir: str) -> dict:
    from branchguard.engine import Engine

    out = {}
    for b in names:
        if b in ("c", "c-pulp"):
            kernels = "pulp" if b == "c-pulp" else "c"
            out[b] = CEdge(qm, kernels, os.path.join(workdir, b))
        else:
            out[b] = Engine(qm, b.split(":")[0], threads=threads)
    return out


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--model", default="models/mbv2-8.bgm")
    ap.add_argument("--frames", type=int, default=1000)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--threads", type=int, default=1)
    ap.add_argument("--workers", type=int, default=os.cpu_count() or 1,
                    help="processes for the reference pass")
    ap.add_argument("--backends", default="fast,torch,int8,native",
                    help="comma-separated: fast, torch, int8, native[:ISA|:all], c, c-pulp")
    ap.add_argument("--json", default=None, metavar="FILE",
                    help="also write the rows and the machine, commit and command (for "
                         "docs/results/exactness.md: python benchmarks/results.py)")
    ap.add_argument("--arm64", type=int, default=0, metavar="N",
                    help="also the ARM64 paths on the first N frames, under qemu-aarch64")
    args = ap.parse_args()
    if os.environ.get("_BG_THREADS") != str(args.threads):
        # BLAS reads its thread count at import: re-exec with it set for numpy and torch.
        env = dict(os.environ, _BG_THREADS=str(args.threads),
                   OMP_NUM_THREADS=str(args.threads), OPENBLAS_NUM_THREADS=str(args.threads),
                   MKL_NUM_THREADS=str(args.threads), NUMBA_NUM_THREADS=str(args.threads))
        os.execve(sys.executable, [sys.executable, *sys.argv], env)

    import tempfile

    import numpy as np

    from branchguard.engine import load_model

    qm = load_model(args.model)
    images = np.random.default_rng(args.seed).integers(0, 256, (args.frames, 96, 160),
                                                       dtype=np.uint8)
    ref = reference_outputs(args.model, images, qm.fingerprint, args.seed, args.workers)
    names = []
    for b in args.backends.split(","):
        if b == "native:all":
            from branchguard.engine import native

            names += [f"native:{p}" for p in native.supported_isas()]
        else:
            names.append(b)
    if "torch" in names or "int8" in names:
        import torch

        torch.set_num_threads(args.threads)
    n_out = 3 + qm.num_branches + 1  # trunk, branches, grouped, head, fallback
    failed, rows = False, []
    print(f"model {qm.fingerprint[:16]}, {args.frames} frames, {args.threads} thread(s), "
          f"{n_out} stage outputs per frame and batch size")
    with tempfile.TemporaryDirectory(prefix="bg-exactness-") as workdir:
        for name, e in make_engines(qm, names, args.threads, workdir).items():
            rows.append(_compare(name, e, images, ref, qm.num_branches))
            failed |= rows[-1]["mismatches"] > 0
    if args.arm64:
        failed |= _arm64(qm, images[:args.arm64], ref, args.arm64, rows)
    if args.json:
        _write_json(args, qm, rows)
    sys.exit(1 if failed else 0)


def _compare(name: str, e, images, ref: dict, n_branches: int) -> dict:
    """Every frame at batch 1 and at batch 8 through backend ``e``: each stage output against
    the reference's, and one SHA-256 over all of them in order."""
    import numpy as np
    from tqdm import tqdm

    if name.startswith("native:"):
        from branchguard.engine import native

        native.set_isa(name.split(":")[1])
    digest, mismatches, compared = hashlib.sha256(), 0, 0
    for batch in (1, 8):
        for s in tqdm(range(0, len(images), batch), desc=f"{name} batch {batch}", leave=False):
            x = images[s:s + batch]
            t = e.trunk(x)
            per = [e.branch(t, i) for i in range(n_branches)]
            merged = e.branches(t)
            outs = [(t, ref["trunk"][s:s + batch])]
            outs += [(p, ref["branch"][s:s + batch, i]) for i, p in enumerate(per)]
            outs += [(merged, ref["branches"][s:s + batch]),
                     (e.head(merged), ref["head"][s:s + batch]),
                     (e.fallback(x), ref["fallback"][s:s + batch])]
            for got, want in outs:
                digest.update(np.ascontiguousarray(got).tobytes())
                mismatches += not (got.dtype == want.dtype and np.array_equal(got, want))
            compared += len(outs)
    print(f"  {name:<6} {compared} outputs (batch 1 and 8), mismatches vs reference: "
          f"{mismatches}, sha256 {digest.hexdigest()[:32]}")
    return {"backend": name, "outputs": compared, "mismatches": mismatches,
            "sha256": digest.hexdigest()[:32]}


def _write_json(args, qm, rows: list[dict]) -> None:
    import json

    from branchguard.cli.camera import run_meta

    meta = run_meta() | {"command": "python benchmarks/exactness.py " + " ".join(sys.argv[1:])}
    doc = {"meta": meta, "model": args.model, "fingerprint": qm.fingerprint[:16],
           "frames": args.frames, "seed": args.seed, "threads": args.threads, "rows": rows}
    with open(args.json, "w") as f:
        json.dump(doc, f, indent=1)


def _arm64(qm, images, ref, n: int, rows: list[dict]) -> bool:
    """The ARM64 paths under qemu on the first n frames: trunk, all branches, head, fallback,
    each stage fed the reference's input; True on any mismatch."""
    import numpy as np

    from branchguard.engine.native import NativeStage
    from branchguard.engine.native.crossrun import CrossRunner
    from branchguard.engine.ops import merge_branches
    from branchguard.engine.prepare import prepare

    run = CrossRunner.find("aarch64")
    if run is None:
        print("  arm64: skipped (needs aarch64-linux-gnu-gcc and qemu-aarch64)")
        return False
    stages = {"trunk": NativeStage(qm.plans["trunk"]),
              "branches": NativeStage(prepare(merge_branches(qm.branches))),
              "head": NativeStage(qm.plans["head"]), "fallback": NativeStage(qm.plans["fallback"])}
    bad = False
    for isa, cpu in (("neon", "max"), ("neon-nodot", "cortex-a53")):
        digest, mismatches, compared, t0 = hashlib.sha256(), 0, 0, time.time()
        for s in range(0, n, 8):
            x = images[s:s + 8]
            ins = {"trunk": x, "branches": ref["trunk"][s:s + 8],
                   "head": ref["branches"][s:s + 8], "fallback": x}
            for k, st in stages.items():
                got = run(st, ins[k], isa, cpu, images=k in ("trunk", "fallback"))
                digest.update(np.ascontiguousarray(got).tobytes())
                mismatches += not np.array_equal(got, ref[k][s:s + 8])
                compared += 1
        bad |= mismatches > 0
        rows.append({"backend": f"native:{isa} (qemu-aarch64 -cpu {cpu}, first {n} frames)",
                     "outputs": compared, "mismatches": mismatches,
                     "sha256": digest.hexdigest()[:32]})
        print(f"  arm64 {isa} (qemu -cpu {cpu}, ran {run.last_isa}): {n} frames, {compared} "
              f"stage outputs (batch 8), mismatches vs reference: {mismatches}, "
              f"sha256 {digest.hexdigest()[:32]} ({time.time() - t0:.0f} s)")
    return bad


if __name__ == "__main__":
    main()
