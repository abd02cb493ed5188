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
    ap.add_argument("--profile", default=None, metavar="TOML",
                    help="also write a planner device profile from the counts "
                         "(src/branchguard/planner/profiles/gap8-spike.toml)")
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
            tiled = pulp.run_spike(pulp.build_stage(plan, x, y, os.path.join(d, name + "-t"),
                                                    tools, args.harts, tiled=True),
                                   good, tools, args.harts, timeout_s=3600)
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
                   "per_kind": _per_kind(plan, per_frame),
                   "tiled": _tiled_row(tiled, args.frames, cycles),
                   "seconds": round(time.time() - t0, 1)}
            rows.append(row)
            failed |= run.mismatches > 0 or tiled.mismatches > 0 or \
                (uses_sdot and control.mismatches == 0)
            print(f"{name}: {row['busiest_core_insns']:,} busiest-core instructions a frame "
                  f"(model {row['gap8_model_cycles']:,} cycles, {row['ratio_to_model']}x), "
                  f"{row['insns_per_mac']} per MAC, imbalance {row['imbalance']}, "
                  f"{run.mismatches} mismatches, control {control.mismatches}; from L1 "
                  f"tiles {row['tiled']['busiest_core_insns']:,} "
                  f"({tiled.mismatches} mismatches), DMA "
                  f"{row['tiled']['dma_in_bytes'] + row['tiled']['dma_out_bytes']:,} bytes",
                  flush=True)
    meta = run_meta() | {"command": "python benchmarks/pulp_spike.py " + " ".join(sys.argv[1:])}
    if args.profile:
        with open(args.profile, "w") as f:
            f.write(profile(rows, meta["commit"]))
    if args.json:
        with open(args.json, "w") as f:
            json.dump({"meta": meta, "model": args.model, "harts": args.harts,
                       "frames": args.frames, "rows": rows}, f, indent=1)
    return 1 if failed else 0


def _tiled_row(run, frames: int, cycles: float) -> dict:
    """The tiled build's numbers per frame: compute (each tile's busiest hart, summed), the
    DMA's bytes and 2-D transfers, hart 0's copying instructions (what the DMA does instead
    of a core), the most L1 a tile used."""
    dma = run.dma.sum(axis=0) / frames
    return {"mismatches": run.mismatches, "busiest_core_insns": round(float(dma[4])),
            "ratio_to_model": round(float(dma[4]) / cycles, 3),
            "dma_in_bytes": round(float(dma[0])), "dma_out_bytes": round(float(dma[1])),
            "transfers": round(float(dma[2])), "copy_insns": round(float(dma[3])),
            "l1_peak_bytes": run.l1_peak}


def _step_work(plans) -> list[tuple[str, int] | None]:
    """(planner layer kind, work) of each exported step, in the steps' order (a residual's
    body, then its add; a flatten is no step: C-order memory is already flat)."""
    from branchguard.engine.prepare import FlattenPlan, ResidualPlan
    from branchguard.planner.work import plan_work

    out: list = []
    for p in plans:
        if isinstance(p, FlattenPlan):
            continue
        if isinstance(p, ResidualPlan):
            out += _step_work(p.body)
        out.append(plan_work(p))
    return out


def _per_kind(plan, per_frame: np.ndarray) -> dict:
    """Per planner layer kind: the busiest-core instructions (each step's busiest hart) and
    the work (MACs, or elements for pool and add) of the stage's steps of that kind."""
    steps = _step_work(plan.ops)
    if len(steps) != len(per_frame):
        raise RuntimeError(f"{len(steps)} plan steps, {len(per_frame)} counted")
    out: dict[str, dict] = {}
    for w, row in zip(steps, per_frame, strict=True):
        if w is None:
            continue
        d = out.setdefault(w[0], {"insns": 0, "work": 0})
        d["insns"] += round(float(row.max()))
        d["work"] += int(w[1])
    return out


def profile(rows: list[dict], commit: str) -> str:
    """A planner device profile from the counts: per layer kind, work per busiest-core
    instruction over every stage, at one instruction per cycle (labelled as such)."""
    from branchguard.kinds import LAYER_KINDS

    tot: dict[str, list[int]] = {}
    for r in rows:
        for k, d in r["per_kind"].items():
            t = tot.setdefault(k, [0, 0])
            t[0] += d["insns"]
            t[1] += d["work"]
    rates = {k: round(tot[k][1] / tot[k][0], 4) for k in LAYER_KINDS if k in tot and tot[k][0]}
    lines = ["# GAP8-class cluster from instruction counts, not cycles: the PULP kernels",
             "# (firmware/c/pulp) under spike on 8 harts of RV32IMC + CORE-V, per layer kind the",
             "# work (MACs; elements for pool and add) per instruction of the busiest core, every",
             "# stage of the shipped model; at 1 instruction per cycle, no stalls, no DMA",
             f"# (benchmarks/pulp_spike.py at {commit}; docs/firmware.md says what it leaves out).",
             'name = "gap8-spike"',
             'description = "GAP8 cluster as counted under spike (instructions at 1 per cycle)"',
             "frequency_hz = 170e6",
             "layer_overhead_cycles = 0      # inside the counts", "", "[rate]"]
    for k in LAYER_KINDS:
        lines.append(f"{k} = {rates.get(k, 1.0)}" + ("" if k in rates else
                                                      "   # no layer of this kind counted"))
    return "\n".join(lines) + "\n"


if __name__ == "__main__":
    sys.exit(main())
