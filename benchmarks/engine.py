"""Engine speed: the exact integer backends against what a user would otherwise run.

    python benchmarks/engine.py --threads 1,2 --json runs/bench/engine.json

Contenders (each in its own process, so no two thread pools share one):
- ``pytorch-fp32``: the float checkpoint in PyTorch eager, branches one after another
  (BatchNorm unfolded): the old baseline, kept as a row;
- ``ort-fp32`` and ``ort-int8``: ONNX Runtime on the .bgm's float equivalent (BatchNorm
  folded, the N branches merged into grouped convolutions) and on ONNX Runtime's own static
  quantization of it (QDQ, u8 activations x s8 weights, per-channel): benchmarks/ort_contenders.py;
- the branchguard backends (``--backends``, default ``native,int8``): exact, and checked
  here against the reference before anything is timed.

Every round asks each contender in turn for a burst of calls of the same stage and batch,
so all of them see the same machine state, with a pause before each burst so that the
previous contender's threads have stopped spinning (``--pause-ms``, and on Linux then until
no other thread is runnable, at most 1 s more: ONNX Runtime's workers spin ~75 ms after a
call here, longer when the VM is slow, and took a core from the next contender); each child
times its own calls (wall
and CPU time). The table reports the median over rounds of each burst's median, and the
median CPU/wall ratio, which must be about the thread count (it exposes a backend that
uses more threads than it was given, or fewer). The integer peak is
ONNX Runtime's MatMulInteger (u8 x s8) on a 1024^3 product with the same threads, and each
stage's share of it counts the stage's multiply-accumulates (two ops each) per second.
"""

from __future__ import annotations

import argparse
import json
import multiprocessing as mp
import os
import platform
import statistics
import sys
import tempfile
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
STAGES = ("trunk", "all branches", "one branch", "head")
FLOAT_STAGES = ("trunk", "all branches")  # what the ONNX graphs cover


def _threads(n: int) -> None:
    """Before any pool starts: exactly ``n`` threads for every runtime this process loads."""
    for var in ("OMP_NUM_THREADS", "MKL_NUM_THREADS", "OPENBLAS_NUM_THREADS",
                "NUMBA_NUM_THREADS"):
        os.environ[var] = str(n)


def _macs(plan) -> int:
    """Multiply-accumulates of one sample through a prepared stage."""
    from branchguard.engine.prepare import ConvPlan, LinearPlan, ResidualPlan

    total = 0
    for p in plan.ops if hasattr(plan, "ops") else plan:
        if isinstance(p, ResidualPlan):
            total += _macs(p.body)
        elif isinstance(p, ConvPlan):
            total += int(np.prod(p.out_shape)) * p.terms
        elif isinstance(p, LinearPlan):
            total += p.op.weight.size
    return total


def _inputs(model_path: str, batch: int) -> dict:
    """The same inputs in every process: images, trunk tensor and branch tensors (fast)."""
    from branchguard.engine import Engine, load_model

    rng = np.random.default_rng(batch)
    images = rng.integers(0, 256, (batch, 96, 160), dtype=np.uint8)
    e = Engine(load_model(model_path), "fast")
    t = e.trunk(images)
    return {"images": images, "t": t, "b": e.branches(t)}


def _digest(a) -> str:
    import hashlib

    return hashlib.sha256(np.ascontiguousarray(a).tobytes()).hexdigest()


def _expected(model_path: str, data: dict) -> dict:
    """The fast backend's output digest per (stage, batch): what every exact backend must give."""
    from branchguard.engine import Engine, load_model

    e = Engine(load_model(model_path), "fast")
    out = {}
    for b, d in data.items():
        out[("trunk", b)] = _digest(d["t"])
        out[("all branches", b)] = _digest(d["b"])
        out[("one branch", b)] = _digest(e.branch(d["t"], 0))
        out[("head", b)] = _digest(e.head(d["b"]))
    return out


def _contender(name: str, threads: int, args: dict, conn) -> None:
    """A child process: build the contender, then answer ("time", stage, batch) with one
    timed call, until ("stop",)."""
    _threads(threads)
    sys.path.insert(0, HERE)
    try:
        calls = _build(name, threads, args)
        conn.send(("ready", None))
    except Exception as exc:  # the parent reports it and leaves this contender out
        conn.send(("error", f"{type(exc).__name__}: {exc}"))
        return
    while True:
        msg = conn.recv()
        if msg[0] == "stop":
            return
        kind, stage, batch, n = msg
        fn = calls.get((stage, batch))
        if fn is None:
            conn.send(None)
            continue
        if kind == "cpu":  # calls back to back for >= n ms: CPU time / wall time
            c0, t0, k = time.process_time(), time.perf_counter(), 0
            while time.perf_counter() - t0 < n / 1000 or k < 3:
                fn()
                k += 1
            conn.send((time.process_time() - c0) / (time.perf_counter() - t0))
            continue
        timed, digest = [], None
        pool0 = _pool_stats(name)
        for _ in range(n):
            t0 = time.perf_counter()
            out = fn()
            timed.append(time.perf_counter() - t0)
            digest = digest or _digest(out)
        pool1 = _pool_stats(name)
        conn.send((timed, digest, pool0 and {k: pool1[k] - pool0[k] for k in pool0}))


def _pool_stats(name: str) -> dict | None:
    """The native backend's worker-pool counters (how often the second thread really took
    part), None for every other contender."""
    if name != "native":
        return None
    from branchguard.engine import native

    return native.pool_stats()


def _build(name: str, threads: int, args: dict) -> dict:
    from branchguard.engine import load_model

    data = args["data"]  # computed once by the parent, the same bytes for every contender
    calls = {}
    if name == "pytorch-fp32":
        import torch

        from branchguard.train.trainer import images_to_tensor, load_checkpoint

        torch.set_num_threads(threads)
        net, _ = load_checkpoint(args["ckpt"])
        net.eval()
        for b, d in data.items():
            x = images_to_tensor(d["images"])
            with torch.no_grad():
                tf = net.trunk(x)
                bf = net.run_branches(tf)

            def run(f, *a):
                def go():
                    with torch.no_grad():
                        return f(*a).numpy()
                return go
            calls[("trunk", b)] = run(net.trunk, x)
            calls[("all branches", b)] = run(net.run_branches, tf)
            calls[("one branch", b)] = run(net.branches[0], tf)
            calls[("head", b)] = run(net.head, bf)
    elif name.startswith("ort-"):
        import ort_contenders

        from branchguard.engine import reference

        kind = name.split("-", 1)[1]
        for b, d in data.items():
            for stage, key, x in (("trunk", "trunk", reference.image_to_int8(d["images"])),
                                  ("all branches", "branches", d["t"])):
                sess = ort_contenders.session(args["onnx"][key][kind], threads)
                xf = x.astype(np.float32)
                calls[(stage, b)] = (lambda s, v: lambda: s.run(None, {"x": v})[0])(sess, xf)
    else:
        from threadpoolctl import threadpool_limits

        from branchguard.engine import Engine

        threadpool_limits(threads)
        e = Engine(load_model(args["model"]), name, threads=threads)
        e.warm_up()
        for b, d in data.items():
            calls[("trunk", b)] = (lambda v: lambda: e.trunk(v))(d["images"])
            calls[("all branches", b)] = (lambda v: lambda: e.branches(v))(d["t"])
            calls[("one branch", b)] = (lambda v: lambda: e.branch(v, 0))(d["t"])
            calls[("head", b)] = (lambda v: lambda: e.head(v))(d["b"])
    for fn in calls.values():  # warm every call (kernel choice, first-touch memory)
        fn()
        fn()
    return calls


def _peak(threads: int, conn) -> None:
    """ONNX Runtime's MatMulInteger u8 x s8 on 1024^3, ``threads`` threads: GOPS."""
    _threads(threads)
    sys.path.insert(0, HERE)
    import onnx
    import ort_contenders
    from onnx import TensorProto, helper

    n = 1024
    g = helper.make_graph(
        [helper.make_node("MatMulInteger", ["a", "b"], ["y"])], "mm",
        [helper.make_tensor_value_info("a", TensorProto.UINT8, [n, n]),
         helper.make_tensor_value_info("b", TensorProto.INT8, [n, n])],
        [helper.make_tensor_value_info("y", TensorProto.INT32, [n, n])])
    m = helper.make_model(g, opset_imports=[helper.make_opsetid("", 13)])
    m.ir_version = 8
    path = os.path.join(tempfile.mkdtemp(), "mm.onnx")
    onnx.save(m, path)
    s = ort_contenders.session(path, threads)
    rng = np.random.default_rng(0)
    a = rng.integers(0, 256, (n, n), dtype=np.uint8)
    b = rng.integers(-128, 128, (n, n), dtype=np.int8)
    for _ in range(3):
        s.run(None, {"a": a, "b": b})
    ts = []
    for _ in range(10):
        t0 = time.perf_counter()
        s.run(None, {"a": a, "b": b})
        ts.append(time.perf_counter() - t0)
    conn.send(2 * n**3 / min(ts) / 1e9)


def _runnable() -> int | None:
    """Linux's count of runnable threads (this one included), None elsewhere."""
    try:
        with open("/proc/stat") as f:
            for line in f:
                if line.startswith("procs_running"):
                    return int(line.split()[1])
    except OSError:
        pass
    return None


def _quiet(pause: float, most: float = 1.0) -> None:
    """``pause`` seconds, then until this thread is the only runnable one (the previous
    contender's workers have stopped spinning) or ``most`` seconds more have passed."""
    time.sleep(pause)
    t0 = time.perf_counter()
    while (_runnable() or 1) > 1 and time.perf_counter() - t0 < most:
        time.sleep(0.002)


def run_threads(threads: int, args: dict, contenders: list[str], repeat: int,
                burst: int, pause: float) -> dict:
    ctx = mp.get_context("spawn")
    procs, conns = {}, {}
    for name in contenders:
        parent, child = ctx.Pipe()
        p = ctx.Process(target=_contender, args=(name, threads, args, child), daemon=True)
        p.start()
        status, err = parent.recv()
        if status != "ready":
            print(f"  {name}: left out ({err})", file=sys.stderr)
            p.join(5)
            continue
        procs[name], conns[name] = p, parent
    parent, child = ctx.Pipe()
    pk = ctx.Process(target=_peak, args=(threads, child), daemon=True)
    pk.start()
    peak = parent.recv()
    pk.join(10)
    rows = []
    load = [os.getloadavg()[0]]
    for batch in args["batches"]:
        for stage in STAGES:
            names = [n for n in conns if not n.startswith("ort") or stage in FLOAT_STAGES]
            digests, pools = {}, {}
            times = {n: [] for n in names}
            for _ in range(repeat):
                for n in names:
                    # a burst of calls back to back after a pause, so that the previous
                    # contender's threads have stopped spinning; the burst's median is warm
                    _quiet(pause)
                    conns[n].send(("burst", stage, batch, burst))
                    r = conns[n].recv()
                    if r is None:
                        times.pop(n, None)
                        continue
                    if n in times:
                        tv = sorted(r[0])
                        times[n].append(tv[len(tv) // 2])
                        digests[n] = r[1]
                        for k, v in (r[2] or {}).items():
                            pools.setdefault(n, {}).setdefault(k, 0)
                            pools[n][k] += v
            cpu = {}
            for n in times:  # the thread check: the kernel's CPU clock of a whole process
                time.sleep(pause)  # is only exact over many milliseconds, not per call
                conns[n].send(("cpu", stage, batch, 300))
                cpu[n] = conns[n].recv()
            for n in times:
                if not n.startswith(("ort", "pytorch")) and \
                        digests.get(n) != args["expected"][(stage, batch)]:
                    raise SystemExit(f"{n} differs from the reference on {stage}, batch {batch}")
            macs = args["macs"][stage] * batch
            for n, tv in times.items():
                ms = 1000 * statistics.median(tv)
                rows.append({"threads": threads, "batch": batch, "stage": stage, "contender": n,
                             "ms": ms, "cpu_per_wall": cpu[n],
                             "gops": 2 * macs / (ms / 1000) / 1e9,
                             "peak_share": 2 * macs / (ms / 1000) / 1e9 / peak,
                             **({"pool": pools[n]} if n in pools and threads > 1 else {})})
            load.append(os.getloadavg()[0])
    for n, c in conns.items():
        c.send(("stop",))
        procs[n].join(10)
    return {"threads": threads, "peak_gops": peak, "load": [min(load), max(load)],
            "rows": rows}


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--model", default="models/mbv2-8.bgm")
    ap.add_argument("--ckpt", default="models/mbv2-8-float.pt")
    ap.add_argument("--repeat", type=int, default=20, help="rounds over the contenders")
    ap.add_argument("--burst", type=int, default=5, help="calls per contender per round")
    ap.add_argument("--pause-ms", type=float, default=100,
                    help="pause before each burst: the previous contender's threads sleep")
    ap.add_argument("--threads", default="1,2", help="comma-separated thread counts")
    ap.add_argument("--batches", default="1,8")
    ap.add_argument("--backends", default="native,int8",
                    help="branchguard backends, comma-separated (fast, torch, int8, native)")
    ap.add_argument("--no-float", action="store_true", help="leave PyTorch and ONNX Runtime out")
    ap.add_argument("--json", help="also write everything here")
    args = ap.parse_args()
    sys.path.insert(0, HERE)
    from branchguard.engine import load_model
    from branchguard.engine.model import merge_branches
    from branchguard.engine.prepare import prepare

    qm = load_model(args.model)
    merged = prepare(merge_branches(qm.branches), "branches")
    macs = {"trunk": _macs(qm.plans["trunk"]), "all branches": _macs(merged),
            "one branch": _macs(qm.plans["branch0"]), "head": _macs(qm.plans["head"])}
    batches = [int(b) for b in args.batches.split(",")]
    data = {b: _inputs(args.model, b) for b in batches}
    shared = {"model": args.model, "ckpt": args.ckpt, "batches": batches, "macs": macs,
              "data": data, "expected": _expected(args.model, data)}
    contenders = args.backends.split(",")
    if not args.no_float:
        import ort_contenders

        from branchguard.engine import reference

        work = tempfile.mkdtemp(prefix="bg-onnx-")
        calib = _inputs(args.model, 16)
        shared["onnx"] = {
            "trunk": ort_contenders.build(qm.plans["trunk"], "trunk",
                                          reference.image_to_int8(calib["images"]).astype(
                                              np.float32), work),
            "branches": ort_contenders.build(merged, "branches",
                                             calib["t"].astype(np.float32), work)}
        contenders = ["pytorch-fp32", "ort-fp32", "ort-int8", *contenders]
    results = [run_threads(int(t), shared, contenders, args.repeat, args.burst,
                           args.pause_ms / 1000)
               for t in args.threads.split(",")]
    import onnxruntime
    import torch

    print(f"machine: {platform.processor() or platform.machine()}, {os.cpu_count()} cores, "
          f"numpy {np.__version__}, torch {torch.__version__}, onnxruntime "
          f"{onnxruntime.__version__}; MMAC per sample: "
          + ", ".join(f"{k} {v / 1e6:.1f}" for k, v in macs.items()))
    for res in results:
        print(f"\n{res['threads']} thread(s): integer peak (ONNX Runtime MatMulInteger u8s8 "
              f"1024^3) {res['peak_gops']:.0f} GOPS; load average {res['load'][0]:.2f}-"
              f"{res['load'][1]:.2f}")
        print(f"{'batch':>5} {'stage':<13} {'contender':<13} {'ms':>8} {'cpu/wall':>8} "
              f"{'GOPS':>7} {'of peak':>8}")
        for r in res["rows"]:
            pool = r.get("pool")
            # the share of the bursts' calls each worker joined (1.00: all of them; a cold
            # worker left them to the caller because another process had the core)
            joins = "" if not pool or not pool["jobs"] else \
                f"  pool joined {pool['joined'] / pool['jobs'] / (res['threads'] - 1):.2f}" + \
                (f", cold {pool['cold']}" if pool["cold"] else "")
            print(f"{r['batch']:>5} {r['stage']:<13} {r['contender']:<13} {r['ms']:>8.3f} "
                  f"{r['cpu_per_wall']:>8.2f} {r['gops']:>7.1f} {100 * r['peak_share']:>7.2f}%"
                  + joins)
    if args.json:
        os.makedirs(os.path.dirname(os.path.abspath(args.json)), exist_ok=True)
        with open(args.json, "w") as f:
            json.dump({"macs": macs, "results": results,
                       "machine": platform.processor() or platform.machine(),
                       "cores": os.cpu_count()}, f, indent=2)


if __name__ == "__main__":
    main()
