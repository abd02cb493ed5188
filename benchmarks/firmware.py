"""Retired RV32IMC instructions per stage of the exported C, beside the planner's GAP8 model.

    python benchmarks/firmware.py [--frames 3] [--json out.json]

Builds the shipped model's C for rv32imc/ilp32 (-O2), runs it under qemu-riscv32 with the
instruction-counting plugin on rendered follow-me frames, checks every output byte against
the engine, and prints instructions per stage, per MAC, and the planner's GAP8 cycles.
"""

from __future__ import annotations

import argparse
import json
import tempfile

import numpy as np


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--frames", type=int, default=3)
    ap.add_argument("--json", default=None)
    args = ap.parse_args()
    from branchguard.engine import Engine, load_model
    from branchguard.firmware import riscv
    from branchguard.firmware.export import export_c
    from branchguard.planner.profiles import load_device
    from branchguard.sim.sources import synth_sequence
    from branchguard.sim.timing import layer_work, stage_seconds

    model = load_model("models/mbv2-8.bgm")
    images = np.stack([im for im, _ in synth_sequence(args.frames, seed=11)])
    gap8 = load_device("gap8")
    with tempfile.TemporaryDirectory() as d:
        export_c(model, d)
        exe, plugin, mark = riscv.build(d)
        out, marks, total = riscv.run(exe, plugin, mark, images)
    e = Engine(model, "fast")
    expect = b""
    for im in images:
        t = e.trunk(im[None])
        expect += t.tobytes() + b"".join(e.branch(t, k).tobytes() for k in range(8))
        expect += e.head(e.branches(t)).astype("<i4").tobytes()
        expect += e.fallback(im[None]).astype("<i4").tobytes()
    assert out == expect, "RV32 output differs from the engine"
    rows = riscv.stage_counts(model, marks)
    stages = {"trunk": model.trunk, "branch0": model.branches[0], "head": model.head,
              "fallback": model.fallback}
    table = []
    for name, stage in stages.items():
        insns = [r[name] for r in rows]
        macs = sum(w for k, w in layer_work(stage) if k not in ("pool", "add"))
        cycles = stage_seconds(stage, gap8) * gap8.frequency_hz
        table.append({"stage": name, "rv32imc_insns": int(np.median(insns)),
                      "min": min(insns), "max": max(insns), "macs": macs,
                      "insns_per_mac": round(float(np.median(insns)) / macs, 2),
                      "gap8_model_cycles": round(cycles), "ratio": round(
                          float(np.median(insns)) / cycles, 1)})
    print(f"{args.frames} frames, outputs identical to the engine; total {total:,} insns")
    print("| stage | RV32IMC instructions | per MAC | planner GAP8 cycles | ratio |")
    print("|---|---|---|---|---|")
    for r in table:
        print(f"| {r['stage']} | {r['rv32imc_insns']:,} | {r['insns_per_mac']} | "
              f"{r['gap8_model_cycles']:,} | {r['ratio']}x |")
    if args.json:
        with open(args.json, "w") as f:
            json.dump({"frames": args.frames, "rows": table, "total": total}, f, indent=2)


if __name__ == "__main__":
    main()
