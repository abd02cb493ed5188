"""The fog under overload: goodput, fairness and reply latency against the number of edges.

    python benchmarks/overload.py --backend fast --edges 1,2,4,8,16,32 --seconds 10
    python benchmarks/overload.py --backend int8 --src /tmp/bg-before   # another source tree

Every simulated edge is the real ``EdgeRuntime`` of the tree under test (its protocol,
deadline, reconnect and backoff logic) with the computation replaced by recorded tensors:
the trunk tensors of 16 frames and their expected branch bytes are computed once, so an
edge costs almost no CPU and still checks every reply bit for bit. Edges send at a fixed
frame rate (``--fps``, the camera's 15 by default) with the default 250 ms deadline, from
a few client processes; each edge count gets a fresh fog process.

- capacity: frames/s the fog answers when 16 edges (a full batch) send back to back with no
  deadline (and, for a fog that sheds by a budget, a budget of 60 s);
- goodput: replies that arrived before the edge's deadline and verified, per second;
- fairness: Jain's index of the edges' goodputs (1 = equal shares, 1/M = one edge gets all);
- p95: 95th percentile of send-to-reply time of those replies;
- busy: frames an edge flew without the fog because it was declined or waiting as a DECLINE
  asked;
- fresh edge: after the largest load stops, seconds until a new edge's first timely reply.

``--burn K`` runs K processes that spin on the CPU while the edges run (started after the
fog's warm-up): the machine shared with other work, as when real edge processes compute
beside the fog on one small machine.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import threading
import time

import numpy as np

RECORDED = 16


def recorded_tensors(model_path: str, cache_dir: str) -> str:
    """An .npz of RECORDED trunk tensors and their expected all-branch bytes (cached)."""
    from branchguard.engine import Engine, load_model

    qm = load_model(model_path)
    path = os.path.join(cache_dir, f"overload-{qm.fingerprint[:16]}.npz")
    if not os.path.exists(path):
        engine = Engine(qm, "fast")
        images = np.random.default_rng(0).integers(0, 256, (RECORDED, 96, 160), dtype=np.uint8)
        trunks = np.concatenate([engine.trunk(im[None]) for im in images])
        branches = np.stack([engine.branches(t[None])[0] for t in trunks])
        os.makedirs(cache_dir, exist_ok=True)
        np.savez(path, trunks=trunks, branches=branches)
    return path


# ---- client processes: run with the tree under test on PYTHONPATH ------------------------

def _client(spec: dict) -> None:
    import branchguard.runtime.edge as edge_mod
    from branchguard.engine import load_model

    qm = load_model(spec["model"])
    data = np.load(spec["recorded"])
    trunks, branches = data["trunks"], data["branches"]
    n = qm.num_branches

    class RecordedEngine:
        """The engine calls the edge makes, answered from the recording."""

        def __init__(self, model, backend="fast", *args, **kwargs):
            self.current = 0

        def warm_up(self):
            pass

        def trunk(self, images):
            self.current = int(images[0, 0, 0])
            return trunks[self.current][None]

        def branch(self, t, i):
            c = branches.shape[1] // n
            return branches[self.current][i * c:(i + 1) * c][None]

        def head(self, b):
            return np.zeros((1, 4), np.int32)

        def fallback(self, images):
            return np.zeros((1, 4), np.int32)

    edge_mod.Engine = RecordedEngine
    images = [np.full((96, 160), r, np.uint8) for r in range(RECORDED)]
    results = [None] * spec["edges"]

    def run(k: int) -> None:
        cfg = edge_mod.EdgeConfig("127.0.0.1", spec["port"], deadline_ms=spec["deadline_ms"],
                                  name=f"bench-{spec['first'] + k}")
        edge = edge_mod.EdgeRuntime(qm, cfg)
        while time.time() < spec["start"]:
            time.sleep(0.001)
        try:
            edge.connect()
        except Exception as exc:  # noqa: BLE001 - a refusal or no fog: fly on the fallback
            first_error = str(exc)
        else:
            first_error = ""
        period = 1.0 / spec["fps"] if spec["fps"] else 0.0
        next_t, end = time.monotonic(), time.monotonic() + spec["seconds"]
        out = {"frames": 0, "fog": 0, "mismatches": 0, "declined": 0, "lat_ms": [],
               "first_error": first_error, "first_fog_s": None}
        t0, i = time.monotonic(), k
        while (now := time.monotonic()) < end:
            if now < next_t:
                time.sleep(next_t - now)
            rec = edge.step(images[i % RECORDED])
            i += 1
            out["frames"] += 1
            out["mismatches"] += rec.match is False
            if rec.source == "fog":
                out["fog"] += 1
                out["lat_ms"].append(rec.ms.get("tx", 0.0) + rec.ms.get("wait", 0.0))
                if out["first_fog_s"] is None:
                    out["first_fog_s"] = time.monotonic() - t0
                    if spec.get("until_first"):
                        break
            elif "declin" in rec.error or "busy" in rec.error:
                out["declined"] += 1
            next_t = max(next_t + period, time.monotonic() - period) if period else 0.0
        edge.close()
        out["reconnects"] = edge.reconnects
        results[k] = out

    threads = [threading.Thread(target=run, args=(k,)) for k in range(spec["edges"])]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    with open(spec["out"], "w") as f:
        json.dump(results, f)


# ---- orchestration ------------------------------------------------------------------------

def _env(src: str) -> dict:
    env = dict(os.environ, PYTHONPATH=os.path.join(os.path.abspath(src), "src"),
               PYTHONUNBUFFERED="1", OMP_NUM_THREADS="1", OPENBLAS_NUM_THREADS="1")
    return env


def start_fog(src: str, model: str, backend: str, tmp: str, *extra: str):
    """A fog of the tree ``src`` (sim.launch; a tree older than --events is started with
    --port-file)."""
    from branchguard.sim.launch import fog_process

    with open(os.path.join(src, "src", "branchguard", "cli", "runtime.py")) as f:
        has_events = "--events" in f.read()
    return fog_process(model, tmp, "--backend", backend, "--threads", "1", *extra,
                       env=_env(src), events=has_events)


def run_edges(src: str, model: str, recorded: str, port: int, edges: int, seconds: float,
              fps: float, deadline_ms: float, tmp: str, until_first: bool = False) -> list[dict]:
    """``edges`` edges in up to 4 client processes, all starting at the same moment."""
    procs, outs = [], []
    per = -(-edges // min(4, edges))
    start = time.time() + 2.0 + 0.05 * edges  # time for every client to import and load
    first = 0
    while first < edges:
        count = min(per, edges - first)
        out = os.path.join(tmp, f"client-{time.monotonic_ns()}.json")
        spec = {"model": model, "recorded": recorded, "port": port, "edges": count,
                "first": first, "seconds": seconds, "fps": fps, "deadline_ms": deadline_ms,
                "start": start, "out": out, "until_first": until_first}
        procs.append(subprocess.Popen([sys.executable, __file__, "--client", json.dumps(spec)],
                                      env=_env(src)))
        outs.append(out)
        first += count
    for p in procs:
        p.wait(timeout=seconds + 300)
    results = []
    for out in outs:
        with open(out) as f:
            results.extend(json.load(f))
    return results


def burners(k: int) -> list[subprocess.Popen]:
    return [subprocess.Popen([sys.executable, "-c", "while True: pass"]) for _ in range(k)]


def jain(x: list[float]) -> float:
    x = np.asarray(x, float)
    return float(x.sum() ** 2 / (len(x) * (x ** 2).sum())) if (x ** 2).sum() > 0 else 0.0


def summarize(results: list[dict], seconds: float, capacity: float | None) -> dict:
    lat = [v for r in results for v in r["lat_ms"]]
    good = [r["fog"] / seconds for r in results]
    total = sum(good)
    return {"edges": len(results), "offered": sum(r["frames"] for r in results) / seconds,
            "goodput": total, "share": total / capacity if capacity else None,
            "jain": jain(good), "p95_ms": float(np.percentile(lat, 95)) if lat else None,
            "declined": sum(r["declined"] for r in results) / seconds,
            "reconnects": sum(r["reconnects"] for r in results),
            "mismatches": sum(r["mismatches"] for r in results),
            "min_edge": min(good), "max_edge": max(good)}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--client", help=argparse.SUPPRESS)
    ap.add_argument("--model", default="models/mbv2-8.bgm")
    ap.add_argument("--backend", default="fast")
    ap.add_argument("--src", default=os.path.join(os.path.dirname(__file__), ".."),
                    help="source tree under test (its src/ goes on PYTHONPATH)")
    ap.add_argument("--edges", default="1,2,4,8,16,32")
    ap.add_argument("--seconds", type=float, default=10.0)
    ap.add_argument("--fps", type=float, default=15.0, help="frames/s per edge; 0: back to "
                    "back, each edge sending its next frame when the last one is done")
    ap.add_argument("--deadline-ms", type=float, default=250.0)
    ap.add_argument("--burn", type=int, default=0, help="CPU-spinning processes beside the fog")
    ap.add_argument("--json", help="also write the rows here")
    args = ap.parse_args()
    if args.client:
        _client(json.loads(args.client))
        return
    from threadpoolctl import threadpool_limits

    threadpool_limits(1)
    model = os.path.abspath(args.model)
    edge_counts = [int(e) for e in args.edges.split(",")]
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        recorded = recorded_tensors(model, "runs/bench")
        # capacity is raw throughput: a fog that sheds by a budget gets one no edge reaches
        with open(os.path.join(args.src, "src", "branchguard", "cli", "runtime.py")) as f:
            no_budget = ["--budget-ms", "60000"] if "budget_ms" in f.read() else []
        fog = start_fog(args.src, model, args.backend, tmp, *no_budget)
        spinning = burners(args.burn)
        try:
            cap = run_edges(args.src, model, recorded, fog.port, 16, args.seconds, 0.0, 10_000,
                            tmp)
        finally:
            for p in spinning:
                p.kill()
            fog.stop()
        capacity = sum(r["fog"] for r in cap) / args.seconds
        print(f"tree {os.path.abspath(args.src)}; backend {args.backend}; {args.fps:g} fps per "
              f"edge; {args.burn} CPU burners; capacity "
              f"{capacity:.1f} frames/s (16 edges back to back, no deadline); load average "
              f"{os.getloadavg()[0]:.2f}", flush=True)
        print("| edges | offered/s | goodput/s | of capacity | Jain | p95 ms | per edge min-max "
              "| busy/s | reconnects | mismatches |")
        print("|---|---|---|---|---|---|---|---|---|---|", flush=True)
        fresh = None
        for m in edge_counts:
            fog = start_fog(args.src, model, args.backend, tmp)
            spinning = burners(args.burn)
            try:
                res = run_edges(args.src, model, recorded, fog.port, m, args.seconds, args.fps,
                                args.deadline_ms, tmp)
                if m == max(edge_counts):
                    # the load stops; a fresh edge asks for service (bounded: 60 s)
                    t0 = time.monotonic()
                    one = run_edges(args.src, model, recorded, fog.port, 1, 60.0, args.fps,
                                    args.deadline_ms, tmp, until_first=True)[0]
                    fresh = one["first_fog_s"]
                    fresh_total = time.monotonic() - t0
            finally:
                for p in spinning:
                    p.kill()
                fog.stop()
            row = summarize(res, args.seconds, capacity)
            rows.append(row)
            p95 = "-" if row["p95_ms"] is None else f"{row['p95_ms']:.1f}"
            print(f"| {m} | {row['offered']:.1f} | {row['goodput']:.1f} | "
                  f"{100 * row['share']:.0f} % | {row['jain']:.2f} | {p95} | "
                  f"{row['min_edge']:.1f}-{row['max_edge']:.1f} | {row['declined']:.1f} | "
                  f"{row['reconnects']} | {row['mismatches']} |", flush=True)
        print(f"fresh edge after {max(edge_counts)} edges stopped: first timely reply after "
              f"{'never (60 s)' if fresh is None else f'{fresh:.2f} s'} "
              f"({fresh_total:.1f} s with process start)")
    if args.json:
        with open(args.json, "w") as f:
            json.dump({"backend": args.backend, "src": os.path.abspath(args.src),
                       "fps": args.fps, "burn": args.burn,
                       "capacity": capacity, "rows": rows, "fresh_edge_s": fresh}, f, indent=1)


if __name__ == "__main__":
    main()
