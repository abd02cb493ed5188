"""Simulated edges for the load benchmarks (overload.py, fleet.py).

Every simulated edge is the real ``EdgeRuntime`` of the tree under test (its protocol,
deadline, reconnect and backoff logic) with the computation replaced by recorded tensors:
the trunk tensors of 16 frames and their expected branch bytes are computed once, so an
edge costs almost no CPU and still checks the fog's replies bit for bit (``verify``
branches of every reply; all N by default). Edges run as threads of a few client
processes that all start at the same moment.

    python benchmarks/edges.py SPEC_JSON      # one client process (used by run_edges)
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import threading
import time

import numpy as np

RECORDED = 16


def recorded_tensors(model_path: str, cache_dir: str) -> str:
    """An .npz of RECORDED trunk tensors and their expected all-branch bytes (cached)."""
    from branchguard.engine import Engine, load_model

    qm = load_model(model_path)
    path = os.path.join(cache_dir, f"edges-{qm.fingerprint[:16]}.npz")
    if not os.path.exists(path):
        engine = Engine(qm, "fast")
        images = np.random.default_rng(0).integers(0, 256, (RECORDED, 96, 160), dtype=np.uint8)
        trunks = np.concatenate([engine.trunk(im[None]) for im in images])
        branches = np.stack([engine.branches(t[None])[0] for t in trunks])
        os.makedirs(cache_dir, exist_ok=True)
        np.savez(path, trunks=trunks, branches=branches)
    return path


def _recorded_engine(trunks: np.ndarray, branches: np.ndarray, n: int, outputs: int):
    """An Engine class whose calls the edge makes are answered from the recording: frame r
    (an image filled with r) has trunk tensor r and its branches; the head and the fallback
    answer zeros of the model's width (4, or 5 with the visibility output)."""

    class RecordedEngine:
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
            return np.zeros((1, outputs), np.int32)

        def fallback(self, images):
            return np.zeros((1, outputs), np.int32)

    return RecordedEngine


def _fly(edge_mod, qm, spec: dict, k: int, verify: int) -> dict:
    """Edge k of this client: connect at the common start, then frames at --fps for
    --seconds (each edge at its own phase of the period), counted by what became of them."""
    images = [np.full((96, 160), r, np.uint8) for r in range(RECORDED)]
    cfg = edge_mod.EdgeConfig("127.0.0.1", spec["port"], verify=verify,
                              deadline_ms=spec["deadline_ms"], name=f"bench-{spec['first'] + k}")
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
    # independent drones share no clock: each starts at its own phase of the period
    next_t = time.monotonic() + float(np.random.default_rng(spec["first"] + k).uniform(0, period))
    end = time.monotonic() + spec["seconds"]
    out = {"frames": 0, "fog": 0, "mismatches": 0, "declined": 0, "late": 0, "lat_ms": [],
           "first_error": first_error, "first_fog_s": None, "trace": []}
    t0, i = time.monotonic(), k
    while (now := time.monotonic()) < end:
        if now < next_t:
            time.sleep(next_t - now)
        rec = edge.step(images[i % RECORDED])
        i += 1
        out["frames"] += 1
        if spec.get("trace"):  # (wall time, 1 when the fog served the frame in time)
            out["trace"].append((time.time(), int(rec.source == "fog")))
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
        elif rec.error.startswith(("late", "no reply")):
            out["late"] += 1
        next_t = max(next_t + period, time.monotonic() - period) if period else 0.0
    edge.close()
    out["reconnects"] = edge.reconnects
    return out


def _client(spec: dict) -> None:
    import branchguard.runtime.edge as edge_mod
    from branchguard.engine import load_model

    qm = load_model(spec["model"])
    data = np.load(spec["recorded"])
    outputs = 5 if getattr(qm, "visibility", False) else 4   # an older tree has no visibility
    edge_mod.Engine = _recorded_engine(data["trunks"], data["branches"], qm.num_branches,
                                       outputs)
    results = [None] * spec["edges"]
    verify = spec.get("verify") or qm.num_branches

    def run(k: int) -> None:
        results[k] = _fly(edge_mod, qm, spec, k, verify)

    threads = [threading.Thread(target=run, args=(k,)) for k in range(spec["edges"])]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    with open(spec["out"], "w") as f:
        json.dump(results, f)


def env_for(src: str) -> dict:
    """The environment that runs the tree ``src`` (its src/ first on the path)."""
    return dict(os.environ, PYTHONPATH=os.path.join(os.path.abspath(src), "src"),
                PYTHONUNBUFFERED="1", OMP_NUM_THREADS="1", OPENBLAS_NUM_THREADS="1")


def run_edges(src: str, model: str, recorded: str, port: int, edges: int, seconds: float,
              fps: float, deadline_ms: float, tmp: str, until_first: bool = False,
              verify: int = 0, trace: bool = False, start: float | None = None) -> list[dict]:
    """``edges`` edges in up to 4 client processes, all starting at the same moment
    (``start``, wall-clock seconds; default: when every client has had time to import and
    load); ``verify`` 0 checks every branch of every reply."""
    procs, outs = [], []
    per = -(-edges // min(4, edges))
    start = start_time(edges) if start is None else start
    first = 0
    while first < edges:
        count = min(per, edges - first)
        out = os.path.join(tmp, f"client-{time.monotonic_ns()}.json")
        spec = {"model": model, "recorded": recorded, "port": port, "edges": count,
                "first": first, "seconds": seconds, "fps": fps, "deadline_ms": deadline_ms,
                "start": start, "out": out, "until_first": until_first, "verify": verify,
                "trace": trace}
        procs.append(subprocess.Popen([sys.executable, __file__, json.dumps(spec)],
                                      env=env_for(src)))
        outs.append(out)
        first += count
    for p in procs:
        p.wait(timeout=seconds + 300)
    results = []
    for out in outs:
        with open(out) as f:
            results.extend(json.load(f))
    return results


def start_time(edges: int) -> float:
    """When ``edges`` edges started now can all be running (client imports and loads)."""
    return time.time() + 2.0 + 0.05 * edges


def jain(x: list[float]) -> float:
    """Jain's fairness index: 1 when every value is equal, 1/n when one has everything."""
    x = np.asarray(x, float)
    return float(x.sum() ** 2 / (len(x) * (x ** 2).sum())) if (x ** 2).sum() > 0 else 0.0


def summarize(results: list[dict], seconds: float, capacity: float | None = None) -> dict:
    lat = [v for r in results for v in r["lat_ms"]]
    good = [r["fog"] / seconds for r in results]
    total = sum(good)

    def pct(q):
        return float(np.percentile(lat, q)) if lat else None
    return {"edges": len(results), "offered": sum(r["frames"] for r in results) / seconds,
            "goodput": total, "share": total / capacity if capacity else None,
            "jain": jain(good), "p50_ms": pct(50), "p95_ms": pct(95), "p99_ms": pct(99),
            "declined": sum(r["declined"] for r in results) / seconds,
            "late": sum(r.get("late", 0) for r in results),
            "reconnects": sum(r["reconnects"] for r in results),
            "mismatches": sum(r["mismatches"] for r in results),
            "min_edge": min(good), "max_edge": max(good)}


def burners(k: int) -> list[subprocess.Popen]:
    """``k`` processes that spin on the CPU: the machine shared with other work."""
    return [subprocess.Popen([sys.executable, "-c", "while True: pass"]) for _ in range(k)]


if __name__ == "__main__":
    _client(json.loads(sys.argv[1]))
