"""Closed-loop flight speed: simulated seconds per wall-clock second for each predictor.

    python benchmarks/flight.py [--seconds 20] [--path stand] [--json out.json]

Each predictor flies the same flight (model timing, no video) in this process; the mbv2 flight
includes its fog process. The number that matters for a user is how long the control
experiment takes: 3 predictors x 3 flights x the whole path (docs/flight.md records that run).
"""

from __future__ import annotations

import argparse
import json
import os
import tempfile
import time

from threadpoolctl import threadpool_limits


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seconds", type=float, default=20.0)
    ap.add_argument("--path", default="stand", help="stand or follow")
    ap.add_argument("--predictors", default="mocap,frontnet,mbv2")
    ap.add_argument("--json", default=None)
    args = ap.parse_args()
    from branchguard.flightsim.flight import FlightConfig, run_flight

    rows = []
    with tempfile.TemporaryDirectory() as work, threadpool_limits(1):
        for name in args.predictors.split(","):
            cfg = FlightConfig(name, duration_s=args.seconds, path=args.path,
                               out=os.path.join(work, name), video=False, progress=False)
            t0 = time.perf_counter()
            s = run_flight(cfg)
            wall = time.perf_counter() - t0
            rows.append({"predictor": name, "sim_s": s["duration_s"], "wall_s": round(wall, 2),
                         "sim_per_wall": round(s["duration_s"] / wall, 3),
                         "frames": s["timing"]["frames"], "crashed": s["crashed"]})
            print(f"{name:9s} {s['duration_s']:.0f} sim s in {wall:.1f} s wall: "
                  f"{s['duration_s'] / wall:.2f} sim s per wall s ({s['timing']['frames']} "
                  f"frames{', crashed' if s['crashed'] else ''})", flush=True)
    if args.json:
        with open(args.json, "w") as f:
            json.dump({"rows": rows, "seconds": args.seconds, "path": args.path}, f, indent=2)


if __name__ == "__main__":
    main()
