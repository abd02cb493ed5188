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
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from edges import burners, env_for, recorded_tensors, run_edges, summarize  # noqa: E402


def start_fog(src: str, model: str, backend: str, tmp: str, *extra: str):
    """A fog of the tree ``src`` (sim.launch; a tree older than --events is started with
    --port-file)."""
    from branchguard.sim.launch import fog_process

    with open(os.path.join(src, "src", "branchguard", "cli", "runtime.py")) as f:
        has_events = "def event_writer" in f.read()
    return fog_process(model, tmp, "--backend", backend, "--threads", "1", *extra,
                       env=env_for(src), events=has_events)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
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
                            tmp, verify=1)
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
                                args.deadline_ms, tmp, verify=1)
                if m == max(edge_counts):
                    # the load stops; a fresh edge asks for service (bounded: 60 s)
                    t0 = time.monotonic()
                    one = run_edges(args.src, model, recorded, fog.port, 1, 60.0, args.fps,
                                    args.deadline_ms, tmp, until_first=True, verify=1)[0]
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
