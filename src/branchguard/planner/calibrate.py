"""`branchguard plan calibrate`: measure the host and loopback profiles on this machine.

Host: every layer of an integer model is timed on the fast engine (one thread, median of
repeats) with its real input; per layer kind a least-squares line time = overhead + work /
rate gives the profile. Loopback: TCP ping-pong on 127.0.0.1 at several message sizes gives
latency and bandwidth.
"""

from __future__ import annotations

import socket
import statistics
import threading
import time

import numpy as np

from branchguard.engine.prepare import ResidualPlan, StagePlan
from branchguard.kinds import LAYER_KINDS
from branchguard.planner.work import plan_work


def _timed(fn, x, repeat: int) -> float:
    fn(x)
    ts = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn(x)
        ts.append(time.perf_counter() - t0)
    return statistics.median(ts)


def _layer_samples(plans, x, repeat: int, out: list) -> np.ndarray:
    """Time every layer of ``plans`` on its real input; (kind, work, seconds) into ``out``."""
    from branchguard.engine.fast import compile_op

    for p in plans:
        f = compile_op(p)
        w = plan_work(p)      # the planner's work (kinds.layer_work): one definition
        if isinstance(p, ResidualPlan):
            n = len(out)
            _layer_samples(p.body, x, repeat, out)
            body_t = sum(t for _, _, t in out[n:])
            out.append((*w, max(_timed(f, x, repeat) - body_t, 1e-7)))
        elif w is not None:
            out.append((*w, _timed(f, x, repeat)))
        x = f(x)
    return x


def calibrate_host(model, repeat: int = 15) -> dict:
    """Profile dict (TOML-ready) for the fast engine from the layers of ``model``."""
    from threadpoolctl import threadpool_limits

    samples: list[tuple[str, int, float]] = []
    rng = np.random.default_rng(0)
    with threadpool_limits(1):
        img = rng.integers(-128, 128, (1, *model.trunk.in_shape)).astype(np.int8)
        plans: dict[str, StagePlan] = model.plans
        t = _layer_samples(plans["trunk"].ops, img, repeat, samples)
        b = _layer_samples(plans["branch0"].ops, t, repeat, samples)
        n = model.num_branches
        _layer_samples(plans["head"].ops, np.concatenate([b] * n, axis=1), repeat, samples)
    rate, overhead = {}, []
    for kind in LAYER_KINDS:
        pts = [(w, s) for k, w, s in samples if k == kind]
        if len(pts) >= 2 and len({w for w, _ in pts}) >= 2:
            w, s = np.array(pts, dtype=np.float64).T
            slope, icept = np.polyfit(w, s * 1e9, 1)  # ns = icept + w * slope
            slope = max(slope, 1e-6)
            overhead.append(max(icept, 0.0))
            rate[kind] = float(1.0 / slope)
        elif pts:
            w, s = pts[0]
            rate[kind] = float(w / max(s * 1e9, 1.0))
        else:
            rate[kind] = 1.0
    return {"name": "host", "description": "branchguard fast engine, 1 thread, calibrated "
                                          f"{time.strftime('%Y-%m-%d')}",
            "frequency_hz": 1e9, "layer_overhead_cycles": float(np.median(overhead or [0.0])),
            "rate": rate}


def calibrate_loopback(sizes=(16, 8192, 65536, 262144), repeat: int = 50) -> dict:
    """Latency and bandwidth of TCP on 127.0.0.1, from a ping-pong of several sizes."""
    server = socket.create_server(("127.0.0.1", 0))
    port = server.getsockname()[1]

    def echo():
        conn, _ = server.accept()
        with conn:
            conn.setsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY, 1)
            for size in sizes:
                for _ in range(repeat + 1):
                    got = 0
                    while got < size:
                        got += len(conn.recv(size - got))
                    conn.sendall(b"k")
    th = threading.Thread(target=echo, daemon=True)
    th.start()
    one_way = []
    with socket.create_connection(("127.0.0.1", port)) as c:
        c.setsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY, 1)
        for size in sizes:
            msg = bytes(size)
            ts = []
            for i in range(repeat + 1):
                t0 = time.perf_counter()
                c.sendall(msg)
                c.recv(1)
                if i:
                    ts.append(time.perf_counter() - t0)
            one_way.append((size, statistics.median(ts)))
    th.join(5)
    server.close()
    size, secs = np.array(one_way, dtype=np.float64).T
    slope, icept = np.polyfit(size, secs, 1)
    bps = 8.0 / max(slope, 1e-12)
    return {"name": "loopback", "description": f"TCP loopback, calibrated "
                                               f"{time.strftime('%Y-%m-%d')}",
            "up_bits_per_s": float(bps), "down_bits_per_s": float(bps),
            "latency_s": float(max(icept, 0.0)), "mtu_bytes": 65536,
            "packet_overhead_bytes": 16}


def to_toml(d: dict) -> str:
    lines, tables = [], []
    for k, v in d.items():
        if isinstance(v, dict):
            tables.append((k, v))
        else:
            lines.append(f"{k} = {v!r}" if not isinstance(v, str) else f'{k} = "{v}"')
    for name, t in tables:
        lines.append(f"\n[{name}]")
        lines += [f"{k} = {v!r}" for k, v in t.items()]
    return "\n".join(lines) + "\n"
