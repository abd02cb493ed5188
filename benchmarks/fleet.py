"""The fog for a fleet: throughput and reply latency against the number of edges, for the
local pool and Ray Serve pools, and what killing a replica or a node costs.

    python benchmarks/fleet.py --edges 1,2,4,8,16,32,64,96 --fps 10 --seconds 10 \\
        --pools local,local/int8,ray:1,ray:2 --rounds 3 --json runs/bench/fleet.json \\
        --plot docs/img/fleet.png
    python benchmarks/fleet.py --faults --replicas 2|1 --json runs/bench/fleet-faults.json
    python benchmarks/fleet.py --overhead          # what one Serve call costs here

Edges are the simulated edges of benchmarks/edges.py (the real EdgeRuntime, recorded
tensors, every branch of every reply checked bit for bit), at ``--fps`` frames/s each with
the 250 ms deadline. One fog at a time, per pool spec (``local`` or ``ray:R``, each with an
optional ``/BACKEND``; default ``--backend`` native, the fog's default; one compute thread
per replica), the edge counts in turn; ``--rounds`` repeats the whole sequence (every fog
started afresh, the engine's rate measured first in each round), because this machine's
speed drifts by tens of percent between minutes and the fleet issue's criteria are ratios
of numbers measured minutes apart. Reported per row: frames/s answered in time,
p50/p95/p99 reply latency, late replies, declined frames, mismatches, and the cores the
gateway, Ray's own processes (raylet, GCS, Serve controller) and the replicas used during
the edges' active window (read from /proc); then per round and as medians: the local
pools' saturated rate as a share of the engine's, the Ray pools' as a share of the local
pool's of the same backend, and the p50 latency Ray adds at 8 edges.
"""

from __future__ import annotations

import argparse
import functools
import json
import os
import sys
import tempfile
import threading
import time

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from edges import recorded_tensors, run_edges, start_time, summarize  # noqa: E402
from fleet_report import (  # noqa: E402
    HEADER,
    criteria,
    engine_rates,
    medians,
    plot,
    print_criteria,
    table_row,
)

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")
TICK = os.sysconf("SC_CLK_TCK")


def cpu_seconds() -> dict:
    """CPU seconds so far of the gateway (``fog serve``) and of Ray's processes on this
    machine: system (raylet, GCS, Serve controller) and replicas."""
    out = {"gateway": 0.0, "ray_system": 0.0, "replicas": 0.0}
    for pid in os.listdir("/proc"):
        if not pid.isdigit():
            continue
        try:
            with open(f"/proc/{pid}/cmdline", "rb") as f:
                cmd = f.read().replace(b"\0", b" ").decode(errors="replace")
            with open(f"/proc/{pid}/stat") as f:
                fields = f.read().rsplit(")", 1)[1].split()
        except OSError:
            continue
        cpu = (int(fields[11]) + int(fields[12])) / TICK  # utime + stime
        if "ServeReplica" in cmd:
            out["replicas"] += cpu
        elif "branchguard fog serve" in cmd:
            out["gateway"] += cpu
        elif any(k in cmd for k in ("raylet", "gcs_server", "ServeController", "ray::",
                                    "dashboard", "log_monitor", "monitor.py")):
            out["ray_system"] += cpu
    return out


@functools.cache
def _engine(model: str, backend: str, device: str, batch: int):
    """One warmed engine and a batch of input per configuration, for every rate measured."""
    from branchguard.engine import Engine, load_model

    qm = load_model(model)
    e = Engine(qm, backend, device, threads=1)
    x = np.zeros((batch, *qm.trunk.out_shape), np.int8)
    for _ in range(3):
        e.branches(x)
    return e, x


def engine_rate(model: str, backend: str, batch: int = 16, device: str = "cpu") -> float:
    """Frames/s of all branches at ``batch`` on the engine, one thread (the local pool's
    ceiling)."""
    e, x = _engine(model, backend, device, batch)
    ts = []
    for _ in range(15):
        t0 = time.perf_counter()
        e.branches(x)
        ts.append(time.perf_counter() - t0)
    return batch / float(np.median(ts))


def parse_pool(spec: str, backend: str, device: str = "cpu") -> tuple[list[str], str, str]:
    """``local``, ``ray:R``, either with ``/BACKEND`` (default ``backend``): the fog's pool
    arguments, its engine backend and device (``device`` for torch pools, else the CPU)."""
    pool, _, be = spec.partition("/")
    be = be or backend
    dev = device if be == "torch" else "cpu"
    fog = ["--backend", be, "--device", dev]
    if pool == "local":
        return ["--pool", "local", *fog], be, dev
    kind, _, replicas = pool.partition(":")
    if kind != "ray" or not replicas.isdigit():
        raise SystemExit(f"--pools: {spec!r} is not local, ray:R, local/BACKEND or ray:R/BACKEND")
    return ["--pool", "ray", "--replicas", replicas, *fog], be, dev


class CpuWindow:
    """CPU seconds used between two wall-clock moments (the edges' active window, without
    their start-up), per process kind, sampled by a timer thread."""

    def __init__(self, t0: float, t1: float):
        self.samples: list[dict] = []
        self.t0, self.t1 = t0, t1
        self.thread = threading.Thread(target=self._run, daemon=True)
        self.thread.start()

    def _run(self) -> None:
        for t in (self.t0, self.t1):
            time.sleep(max(0.0, t - time.time()))
            self.samples.append(cpu_seconds())

    def cores(self) -> dict:
        self.thread.join(timeout=30)
        if len(self.samples) < 2:
            return {}
        a, b = self.samples
        return {k: (b[k] - a[k]) / (self.t1 - self.t0) for k in a}


def load(args, recorded: str, tmp: str) -> list[dict]:
    """Every pool with every edge count, ``args.rounds`` times (each round starts every fog
    afresh and first measures the engine's rate), one fog at a time."""
    from branchguard.sim.launch import fog_process

    rows = []
    for rnd in range(args.rounds):
        pools = [(spec, *parse_pool(spec, args.backend, args.device))
                 for spec in args.pools.split(",")]
        rates = {be: engine_rate(args.model, be, device=dev)
                 for be, dev in dict.fromkeys(p[2:] for p in pools)}
        print(f"round {rnd + 1}/{args.rounds}: engine, all branches, batch 16, 1 thread: " +
              ", ".join(f"{be} {r:.1f} frames/s" for be, r in rates.items()) +
              f"; load average {os.getloadavg()[0]:.2f}", flush=True)
        for spec, fog_args, backend, device in pools:
            print(f"pool {spec}: starting the fog", flush=True)
            with fog_process(args.model, tmp, *fog_args) as fog:
                for m in [int(e) for e in args.edges.split(",")]:
                    # rows that may saturate the pool: the engine's rate just before and
                    # just after (the fog idle), against the machine's drift
                    near = m * args.fps >= 0.25 * rates[backend]
                    before = engine_rate(args.model, backend, device=device) if near else None
                    start = start_time(m)
                    window = CpuWindow(start + 0.5, start + args.seconds - 0.5)
                    res = run_edges(ROOT, args.model, recorded, fog.port, m, args.seconds,
                                    args.fps, args.deadline_ms, tmp, start=start)
                    cores = window.cores()
                    after = engine_rate(args.model, backend, device=device) if near else None
                    row = {"round": rnd, "pool": spec, "backend": backend,
                           "engine_rate": (before + after) / 2 if near else rates[backend],
                           "engine_before": before, "engine_after": after,
                           **summarize(res, args.seconds),
                           **{f"{k}_cores": v for k, v in cores.items()}}
                    rows.append(row)
                    print(table_row(row), flush=True)
                    time.sleep(1.0)
    return rows


def faults(args, recorded: str, tmp: str) -> dict:
    """8 edges at 10 frames/s for 36 s. With ``--replicas 2``: two Ray nodes of 1 CPU, a
    replica on each; kill a replica at 8 s, remove the worker node at 18 s, add a node back
    at 24 s. With ``--replicas 1``: one node, kill the only replica at 8 s. Frames lost and
    time to recover, per event."""
    import ray
    from ray.cluster_utils import Cluster

    from branchguard.fleet.ray_pool import RAY_SYSTEM_CONFIG
    from branchguard.sim.launch import fog_process

    two = args.replicas == 2
    cluster = Cluster(initialize_head=True, head_node_args={
        "num_cpus": 1 if two else 2, "include_dashboard": False,
        "_system_config": RAY_SYSTEM_CONFIG})
    worker = cluster.add_node(num_cpus=1) if two else None
    ray.init(address=cluster.address, log_to_driver=False, configure_logging=False)
    events: dict[str, float] = {}
    try:
        with fog_process(args.model, tmp, "--backend", args.backend, "--pool", "ray", "--replicas",
                         str(args.replicas), "--ray-address", cluster.address) as fog:
            out: list = []
            t_start = start_time(8)

            def drive():
                out.extend(run_edges(ROOT, args.model, recorded, fog.port, 8, 36.0, 10.0,
                                     args.deadline_ms, tmp, trace=True, start=t_start))
            th = threading.Thread(target=drive)
            th.start()

            def at(t: float) -> None:
                time.sleep(max(0.0, t_start + t - time.time()))
            at(8.0)
            replica = next(a for a in ray.util.list_named_actors(all_namespaces=True)
                           if "SERVE_REPLICA" in a["name"])
            events["replica killed"] = time.time()
            ray.kill(ray.get_actor(replica["name"], namespace=replica["namespace"]),
                     no_restart=True)
            if two:
                at(18.0)
                events["worker node removed"] = time.time()
                cluster.remove_node(worker)
                at(24.0)
                events["node added"] = time.time()
                cluster.add_node(num_cpus=1)
            th.join()
    finally:
        ray.shutdown()
        cluster.shutdown()
    trace = sorted(t for r in out for t in r["trace"])
    times = np.array([t for t, _ in trace])
    served = np.array([s for _, s in trace])
    t0 = times[0]

    def window(a: float, b: float) -> tuple[int, int]:
        sel = (times >= a) & (times < b)
        return int(sel.sum()), int(served[sel].sum())
    base_n, base_s = window(t0 + 2, events["replica killed"])
    base_rate = base_s / max(1e-9, events["replica killed"] - t0 - 2)
    report = {"replicas": args.replicas, "edges": 8, "fps": 10.0,
              "before_served_per_s": base_rate,
              "mismatches": sum(r["mismatches"] for r in out), "events": {}}
    for name, t in events.items():
        # recovered: the first 1 s window from t on that serves >= 90 % of the rate before
        recovered = None
        for k in range(0, 200):
            a = t + 0.25 * k
            n, s = window(a, a + 1.0)
            if s >= 0.9 * base_rate:
                recovered = a - t
                break
        n, s = window(t, t + (recovered or 0.0) + 1.0)
        report["events"][name] = {"at_s": t - t0, "recovered_after_s": recovered,
                                  "frames_not_served_until_recovered": n - s}
    return report


def overhead(args) -> dict:
    """What one Serve call costs here: a no-op deployment, then RayPool.compute (the
    gateway's path: direct gRPC, router on this loop), the same call as a Ray actor task
    (an ordinary handle) and the local engine, at batch 1 and 8 (medians of 50 sequential
    calls)."""
    import asyncio

    import ray
    from ray import serve

    from branchguard.engine import Engine, load_model
    from branchguard.fleet.ray_pool import RayPool

    qm = load_model(args.model)
    pool = RayPool(args.model, qm.fingerprint, 1, args.backend)

    @serve.deployment(ray_actor_options={"num_cpus": 0})
    class Noop:
        async def __call__(self, x):
            return x
    noop = serve.run(Noop.bind(), name="noop", route_prefix=None)
    local = Engine(qm, args.backend, threads=1)

    async def median(call) -> float:
        for _ in range(5):
            await call()
        ts = []
        for _ in range(50):
            t0 = time.perf_counter()
            await call()
            ts.append(time.perf_counter() - t0)
        return 1000 * float(np.median(ts))

    async def local_call(x):
        local.branches(x)

    async def run() -> dict:
        out = {"noop_ms": await median(lambda: noop.remote(1))}
        for b in (1, 8):
            x = np.zeros((b, *qm.trunk.out_shape), np.int8)
            out[f"ray_b{b}_ms"] = await median(lambda x=x: pool.compute(x))
            out[f"ray_actor_b{b}_ms"] = await median(lambda x=x: pool.handle.compute.remote(0, x))
            out[f"local_b{b}_ms"] = await median(lambda x=x: local_call(x))
        return out
    try:
        return asyncio.run(run())
    finally:
        serve.delete("noop")
        pool.close()
        ray.shutdown()


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--model", default=os.path.join(ROOT, "models", "mbv2-8.bgm"))
    ap.add_argument("--edges", default="1,2,4,8,16,32,64")
    ap.add_argument("--fps", type=float, default=10.0)
    ap.add_argument("--seconds", type=float, default=10.0)
    ap.add_argument("--deadline-ms", type=float, default=250.0)
    ap.add_argument("--pools", default="local,ray:1,ray:2",
                    help="comma-separated: local or ray:R, each optionally /BACKEND")
    ap.add_argument("--rounds", type=int, default=1,
                    help="repeat every pool and edge count this often (medians reported)")
    ap.add_argument("--faults", action="store_true", help="the fault run instead of the load")
    ap.add_argument("--overhead", action="store_true", help="what one Serve call costs here")
    ap.add_argument("--replicas", type=int, default=2, choices=(1, 2), help="--faults: replicas")
    ap.add_argument("--json")
    ap.add_argument("--plot")
    ap.add_argument("--backend", default="native",
                    help="the fogs' engine backend where a pool names none")
    ap.add_argument("--device", default="cpu",
                    help="where pools of the torch backend compute: cpu or cuda (a Ray "
                         "replica then reserves one GPU), e.g. --pools local/torch,ray:1/torch "
                         "--device cuda")
    args = ap.parse_args()
    args.model = os.path.abspath(args.model)
    with tempfile.TemporaryDirectory() as tmp:
        recorded = recorded_tensors(args.model, os.path.join(ROOT, "runs", "bench"))
        if args.faults or args.overhead:
            result = faults(args, recorded, tmp) if args.faults else overhead(args)
            print(json.dumps(result, indent=1))
        else:
            print(HEADER, flush=True)
            rows = load(args, recorded, tmp)
            med = medians(rows)
            if args.rounds > 1:
                print(f"\nmedians over {args.rounds} rounds:\n{HEADER}")
                for row in med:
                    print(table_row(row))
            crit = criteria(rows)
            print_criteria(crit)
            result = {"fps": args.fps, "seconds": args.seconds, "rounds": args.rounds,
                      "rows": rows, "medians": med, "criteria": crit}
            if args.plot:
                plot(med, args.plot, args.deadline_ms, engine_rates(rows))
    if args.json:
        with open(args.json, "w") as f:
            json.dump(result, f, indent=1)


if __name__ == "__main__":
    main()
