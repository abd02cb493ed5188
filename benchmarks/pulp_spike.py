"""The edge at GAP8 speed, counted: the PULP kernels (firmware/c/pulp) built bare-metal for
RV32IMC + CORE-V and run on 8 harts of spike, per stage of the shipped model, on whole frames;
every output byte checked against the engine; retired instructions per hart and per step.

    python benchmarks/pulp_spike.py --frames 100 --json docs/results/pulp.json
    python benchmarks/results.py                       # docs/results/pulp.md

A stage's time on the cluster is the sum over its steps of the busiest hart's instructions
in that step (the harts wait at a barrier after each step): that critical path, at one
instruction per cycle, is set beside the planner's GAP8 cycle model (planner/profiles,
gap8.toml) and beside the mean hart's work (the imbalance is their ratio). The negative
control runs the first frame of every stage against the extension library whose cv.sdotsp.b
is wrong: each stage with dot products must then differ. Needs the tools of
branchguard.firmware.pulp.find_tools (exit 2 with the reason where they are missing).
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import tempfile
import time

import numpy as np


def _stages(model, frames: int):
    """(name, plan, inputs, expected outputs) per stage, the engine's bytes."""
    from branchguard.engine import Engine
    from branchguard.engine.prepare import prepare
    from branchguard.sim.sources import synth_sequence

    e = Engine(model, "fast")
    images = np.stack([im for im, _ in synth_sequence(frames, seed=11)])
    x8 = (images.astype(np.int16) - 128).astype(np.int8)[:, None]
    t = e.trunk(images)
    merged = e.branches(t)
    yield "trunk", model.plans["trunk"], x8, t
    for k in range(model.num_branches):
        yield f"branch{k}", prepare(model.branches[k]), t, e.branch(t, k)
    yield "head", model.plans["head"], merged, e.head(merged)
    yield "fallback", model.plans["fallback"], x8, e.fallback(images)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--model", default="models/mbv2-8.bgm")
    ap.add_argument("--frames", type=int, default=100)
    ap.add_argument("--harts", type=int, default=8)
    ap.add_argument("--json", default=None)
    args = ap.parse_args()
    from branchguard.cli.camera import run_meta
    from branchguard.engine import load_model
    from branchguard.errors import BranchguardError
    from branchguard.firmware import pulp
    from branchguard.flightsim.timing import layer_work, stage_seconds
    from branchguard.planner.profiles import load_device

    if not 1 <= args.harts <= 8 or args.frames < 1:
        print("error: --harts must be 1..8 and --frames at least 1", file=sys.stderr)
        return 2
    try:
        tools = pulp.find_tools()
    except BranchguardError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    model = load_model(args.model)
    gap8 = load_device("gap8")
    stage_ops = {"trunk": model.trunk, "head": model.head, "fallback": model.fallback,
                 **{f"branch{k}": b for k, b in enumerate(model.branches)}}
    rows, failed = [], False
    with tempfile.TemporaryDirectory() as d:
        good = pulp.build_extension(d, tools)
        wrong = pulp.build_extension(d, tools, wrong=True)
        for name, plan, x, y in _stages(model, args.frames):
            t0 = time.time()
            elf = pulp.build_stage(plan, x, y, os.path.join(d, name), tools, args.harts)
            run = pulp.run_spike(elf, good, tools, args.harts, timeout_s=3600)
            one = pulp.build_stage(plan, x[:1], y[:1], os.path.join(d, name + "-1"), tools,
                                   args.harts)
            control = pulp.run_spike(one, wrong, tools, args.harts)
            per_frame = run.counts / args.frames
            critical = float(per_frame.max(axis=1).sum())
            mean = float(per_frame.sum() / args.harts)
            stage = stage_ops[name]
            macs = sum(w for k, w in layer_work(stage) if k not in ("pool", "add"))
            cycles = stage_seconds(stage, gap8) * gap8.frequency_hz
            uses_sdot = "conv" in run.kinds or "linear" in run.kinds
            row = {"stage": name, "frames": args.frames, "mismatches": run.mismatches,
                   "negative_control_mismatches": control.mismatches,
                   "busiest_core_insns": round(critical), "mean_core_insns": round(mean),
                   "imbalance": round(critical / mean, 3), "macs": macs,
                   "insns_per_mac": round(float(per_frame.sum()) / macs, 3),
                   "gap8_model_cycles": round(cycles),
                   "ratio_to_model": round(critical / cycles, 3),
                   "per_kind": _per_kind(run.kinds, per_frame),
                   "seconds": round(time.time() - t0, 1)}
            rows.append(row)
            failed |= run.mismatches > 0 or (uses_sdot and control.mismatches == 0)
            print(f"{name}: {row['busiest_core_insns']:,} busiest-core instructions a frame "
                  f"(model {row['gap8_model_cycles']:,} cycles, {row['ratio_to_model']}x), "
                  f"{row['insns_per_mac']} per MAC, imbalance {row['imbalance']}, "
                  f"{run.mismatches} mismatches, control {control.mismatches}", flush=True)
    if args.json:
        meta = run_meta() | {"command": "python benchmarks/pulp_spike.py "
                             + " ".join(sys.argv[1:])}
        with open(args.json, "w") as f:
            json.dump({"meta": meta, "model": args.model, "harts": args.harts,
                       "frames": args.frames, "rows": rows}, f, indent=1)
    return 1 if failed else 0


def _per_kind(kinds: list[str], per_frame: np.ndarray) -> dict:
    out: dict[str, int] = {}
    for k, row in zip(kinds, per_frame, strict=True):
        out[k] = out.get(k, 0) + round(float(row.max()))
    return out


if __name__ == "__main__":
    sys.exit(main())
