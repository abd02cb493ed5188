"""Runtime on loopback: e2e latency by stage, protocol overhead, fog throughput vs edges.

    python benchmarks/runtime.py --model models/mbv2-8.bgm --frames 1000 --verify 2

1. One edge against a fog process: per-stage latency medians (trunk, TX, verify, wait = fog
   compute + RX, fog compute as reported by the fog, head) and e2e p50/p95.
2. Protocol + serialisation cost per frame (building the TRUNK message, parsing the
   BRANCHES reply), measured sans-IO, as a share of the measured e2e.
3. Fog throughput (frames/s over all edges) with 1, 2, 4 and 8 concurrent edge processes
   that send trunk tensors back to back.
"""

from __future__ import annotations

import argparse
import multiprocessing as mp
import os
import socket
import statistics
import tempfile
import time

import numpy as np


def stage_latency(model_path: str, port: int, frames: int, verify: int) -> dict:
    from branchguard.engine import load_model
    from branchguard.runtime.edge import EdgeConfig, EdgeRuntime

    qm = load_model(model_path)
    edge = EdgeRuntime(qm, EdgeConfig("127.0.0.1", port, verify=verify, deadline_ms=5000))
    edge.connect()
    images = np.random.default_rng(0).integers(0, 256, (frames, 96, 160), dtype=np.uint8)
    recs = [edge.step(im) for im in images]
    edge.close()
    out = {}
    for key in ("trunk", "serialize", "tx", "verify", "wait", "fog", "head", "e2e"):
        vals = [r.ms[key] for r in recs if key in r.ms]
        out[key] = statistics.median(vals)
    e2e = [r.ms["e2e"] for r in recs]
    out["e2e_p95"] = float(np.percentile(e2e, 95))
    out["fps"] = frames / (recs[-1].t - recs[0].t) if frames > 1 else 0.0
    out["mismatches"] = sum(r.match is False for r in recs)
    return out


def protocol_cost(model_path: str, repeat: int = 2000) -> float:
    """Milliseconds per frame to build a TRUNK and parse a BRANCHES message (sans-IO)."""
    from branchguard.engine import load_model
    from branchguard.protocol import Accept, Branches, Connection, Hello, Role, Trunk

    qm = load_model(model_path)
    t_shape, b_shape = tuple(qm.trunk.out_shape), tuple(qm.branches[0].out_shape)
    fp = bytes.fromhex(qm.fingerprint)
    edge, fog = Connection(Role.EDGE), Connection(Role.FOG)
    fog.receive_data(edge.send(Hello(fp, qm.num_branches, t_shape, b_shape)))
    fog.next_event()
    edge.receive_data(fog.send(Accept(fp, qm.num_branches)))
    edge.next_event()
    t = np.zeros(t_shape, np.int8)
    replies = []
    for seq in range(1, repeat + 1):
        fog.receive_data(edge.send(Trunk(seq, t.tobytes())))
        fog.next_event()
        replies.append(fog.send(Branches(seq, bytes(fog.branches_bytes))))
    edge2, fog2 = Connection(Role.EDGE), Connection(Role.FOG)
    fog2.receive_data(edge2.send(Hello(fp, qm.num_branches, t_shape, b_shape)))
    fog2.next_event()
    edge2.receive_data(fog2.send(Accept(fp, qm.num_branches)))
    edge2.next_event()
    t0 = time.perf_counter()
    for seq in range(1, repeat + 1):
        edge2.send(Trunk(seq, t.tobytes()))
        edge2.receive_data(replies[seq - 1])
        ev = edge2.next_event()
        np.frombuffer(ev.data, np.int8)
    return 1000 * (time.perf_counter() - t0) / repeat


def _client(port: int, model_path: str, seconds: float, q) -> None:
    from branchguard.engine import load_model
    from branchguard.protocol import NEED_DATA, Connection, Hello, Role, Trunk

    qm = load_model(model_path)
    conn = Connection(Role.EDGE)
    sock = socket.create_connection(("127.0.0.1", port))
    sock.sendall(conn.send(Hello(bytes.fromhex(qm.fingerprint), qm.num_branches,
                                 tuple(qm.trunk.out_shape), tuple(qm.branches[0].out_shape))))

    def wait():
        while (ev := conn.next_event()) is NEED_DATA:
            conn.receive_data(sock.recv(1 << 16))
        return ev
    wait()
    t = np.random.default_rng(port).integers(-128, 128, qm.trunk.out_shape).astype(np.int8)
    done, end = 0, time.perf_counter() + seconds
    while time.perf_counter() < end:
        sock.sendall(conn.send(Trunk(conn.next_trunk_seq, t.tobytes())))
        wait()
        done += 1
    sock.close()
    q.put(done)


def throughput(model_path: str, port: int, edges: int, seconds: float) -> float:
    ctx = mp.get_context("spawn")
    q = ctx.Queue()
    procs = [ctx.Process(target=_client, args=(port, model_path, seconds, q))
             for _ in range(edges)]
    for p in procs:
        p.start()
    total = sum(q.get(timeout=seconds + 120) for _ in procs)
    for p in procs:
        p.join()
    return total / seconds


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--model", default="models/mbv2-8.bgm")
    ap.add_argument("--frames", type=int, default=300)
    ap.add_argument("--backend", default="int8")
    ap.add_argument("--verify", type=int, default=1, help="branches the edge verifies (K)")
    ap.add_argument("--seconds", type=float, default=8.0)
    args = ap.parse_args()
    from branchguard.sim.launch import fog_process

    # a long budget: this measures throughput, not shedding (benchmarks/overload.py)
    with tempfile.TemporaryDirectory() as tmp, fog_process(
            args.model, tmp, "--backend", args.backend, "--budget-ms", "60000") as fog:
        lat = stage_latency(args.model, fog.port, args.frames, args.verify)
        proto = protocol_cost(args.model)
        rates = {n: throughput(args.model, fog.port, n, args.seconds) for n in (1, 2, 4, 8)}
    print(f"machine: {os.cpu_count()} cores; fog backend {args.backend}; {args.frames} frames, "
          f"K = {args.verify}")
    print("stage medians [ms]: " + ", ".join(f"{k} {lat[k]:.2f}" for k in
                                             ("trunk", "serialize", "tx", "verify", "wait", "fog",
                                              "head", "e2e")))
    print(f"e2e p95 {lat['e2e_p95']:.2f} ms; edge rate {lat['fps']:.1f} frames/s; "
          f"mismatches {lat['mismatches']}")
    print(f"protocol + serialisation: {proto:.3f} ms per frame = "
          f"{100 * proto / lat['e2e']:.2f} % of e2e")
    print("fog throughput: " + ", ".join(f"{n} edge(s) {r:.1f} frames/s" for n, r in
                                         rates.items()))


if __name__ == "__main__":
    main()
