"""The exported C: bit-exactness on many frames, host speed per stage against the Python
backends, and retired RV32IMC instructions per stage beside the planner's GAP8 model.

    python benchmarks/firmware.py [--frames 3] [--exact-frames 1000] [--json out.json]

1. The shared library (cc -O3, through ctypes) against the int8 engine on every stage of
   --exact-frames frames (random, saturated, rendered): mismatches must be 0.
2. Host time per stage (medians of 20 calls, one thread): C, the fast and int8 backends.
3. The shipped model's C for rv32imc/ilp32 (-O2) under qemu-riscv32 with the instruction-
   counting plugin on rendered frames, every output byte checked against the engine.
"""

from __future__ import annotations

import argparse
import json
import os
import tempfile

import numpy as np


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--frames", type=int, default=3)
    ap.add_argument("--exact-frames", type=int, default=1000)
    ap.add_argument("--interop", type=int, default=300, help="frames of the C edge against "
                    "the Python fog, over TCP and over CPX with a tamper-one fog (0: skip)")
    ap.add_argument("--skip-rv32", action="store_true")
    ap.add_argument("--json", default=None)
    args = ap.parse_args()
    from branchguard.engine import Engine, load_model
    from branchguard.firmware import riscv
    from branchguard.firmware.export import export_c
    from branchguard.flightsim.timing import layer_work, stage_seconds
    from branchguard.planner.profiles import load_device
    from branchguard.sim.sources import synth_sequence

    model = load_model("models/mbv2-8.bgm")
    interop_result = interop(model, args.interop) if args.interop else None
    exact, host = exactness_and_speed(model, args.exact_frames) if args.exact_frames \
        else (None, None)
    if args.skip_rv32:
        return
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
            json.dump({"frames": args.frames, "rows": table, "total": total, "exact": exact,
                       "host_ms": host, "interop": interop_result}, f, indent=2)


def interop(model, n: int) -> dict:
    """The C edge (make) against `fog serve`: n frames over TCP (accumulators compared with
    the engine's), then over CPX against a fog that alters one branch per reply in the
    middle third of the run; then authenticated (--key-file on both sides, K = N), directly
    and through `attack proxy --mode tamper-one`, which has no key and flips a ciphertext bit
    of every reply from the middle of the run on."""
    import contextlib
    import subprocess

    from threadpoolctl import threadpool_limits

    from branchguard.engine import Engine, fastest_cpu_backend
    from branchguard.firmware.export import export_c
    from branchguard.protocol.crypto import write_key
    from branchguard.sim.launch import ServerProcess, fog_process
    from branchguard.sim.sources import synth_sequence

    rng = np.random.default_rng(9)
    images = rng.integers(0, 256, (n, 96, 160), dtype=np.uint8)
    k = min(60, n)
    images[:k] = np.stack([im for im, _ in synth_sequence(k, seed=6)])
    out = {}
    with tempfile.TemporaryDirectory() as d:
        export_c(model, d)
        subprocess.run(["make", "-s", "-j2", "-C", d, "bg_edge"], check=True)
        images.tofile(f"{d}/frames.u8")
        key = f"{d}/psk.key"
        write_key(key)
        a, b = n // 3, 2 * n // 3
        tamper = ("--malicious", "tamper-one", "--set", "magnitude=lsb", "--from-frame", str(a),
                  "--to-frame", str(b))
        auth = ("--key-file", key)
        for name, transport, fog_extra, edge_extra, proxy in (
                ("tcp", "tcp", (), (), False),
                ("cpx-tamper-one", "cpx", tamper, (), False),
                ("tcp-auth", "tcp", auth, (*auth, "--verify", "8"), False),
                ("tcp-auth-proxy-tamper-one", "tcp", auth, (*auth, "--verify", "8"), True)):
            with contextlib.ExitStack() as stack:
                fog = stack.enter_context(fog_process("models/mbv2-8.bgm", d, "--transport",
                                                      transport, *fog_extra))
                port = fog.port
                if proxy:
                    px = stack.enter_context(ServerProcess(
                        ["attack", "proxy", "--listen", "127.0.0.1:0", "--upstream",
                         f"127.0.0.1:{fog.port}", "--mode", "tamper-one", "--from-frame",
                         str(a), "--model", "models/mbv2-8.bgm"], d, "proxy"))
                    port = px.port
                subprocess.run([f"{d}/bg_edge", "--fog", f"127.0.0.1:{port}", "--frames",
                                f"{d}/frames.u8", "--transport", transport, "--deadline-ms",
                                "2000", "--json", f"{d}/{name}.json", *edge_extra], check=True)
                touched = len(px.events("touched")) if proxy else None
            with open(f"{d}/{name}.json") as f:
                rep = json.load(f)
            recs = rep.pop("records")
            alarms = [r["seq"] for r in recs if r["state"] == "ALARM"]
            row = {**rep, "alarms": len(alarms),
                   "alarms_outside_attack": sum(not a <= s < b for s in alarms) if fog_extra
                   == tamper else len(alarms), "last_state": recs[-1]["state"]}
            if name in ("tcp", "tcp-auth"):
                with threadpool_limits(1):
                    e = Engine(model, fastest_cpu_backend())
                    row["acc_equal"] = sum(
                        r["acc"] == [int(v) for v in e.head(e.branches(e.trunk(im[None])))[0]]
                        for im, r in zip(images, recs, strict=True))
            if fog_extra == tamper:
                row["first_alarm"] = alarms[0] if alarms else None
                row["attack_frames"] = [a, b]
            if proxy:
                row["proxy_touched"] = touched
                row["touched_all_rejected"] = touched == rep["auth_failures"] and \
                    rep["mismatches"] == 0
            out[name] = row
            print(name, row)
    return out


def exactness_and_speed(model, n: int) -> tuple[dict, dict]:
    import time

    from threadpoolctl import threadpool_limits

    from branchguard.engine import Engine
    from branchguard.firmware.ctypes_lib import CModel, count_mismatches
    from branchguard.sim.sources import synth_sequence

    rng = np.random.default_rng(2026)
    images = rng.integers(0, 256, (n, 96, 160), dtype=np.uint8)
    images[0], images[1] = 0, 255
    k = min(100, n - 2)
    images[2:2 + k] = np.stack([im for im, _ in synth_sequence(k, seed=12)])
    with tempfile.TemporaryDirectory() as d, threadpool_limits(1):
        c = CModel(model, d)
        engines = {"fast": Engine(model, "fast", threads=1),
                   "int8": Engine(model, "int8", threads=1)}
        e = engines["int8"]
        bad = count_mismatches(c, e, images)
        print(f"C library vs the int8 engine: {n} frames, every stage, {bad} mismatches")
        pulp = CModel(model, os.path.join(d, "pulp"), kernels="pulp", cores=8)
        bad_pulp = count_mismatches(pulp, e, images)
        print(f"PULP kernels (8 cores' slices in turn) vs the int8 engine: {n} frames, every "
              f"stage, {bad_pulp} mismatches")
        bad += bad_pulp
        im = images[2]
        t = e.trunk(im[None])
        b = e.branches(t)
        calls = {"C": {"trunk": lambda: c.trunk(im), "branch": lambda: c.branch(0, t[0]),
                       "head": lambda: c.head(b[0]), "fallback": lambda: c.fallback(im)}}
        for name, eng in engines.items():
            calls[name] = {"trunk": lambda eng=eng: eng.trunk(im[None]),
                           "branch": lambda eng=eng: eng.branch(t, 0),
                           "head": lambda eng=eng: eng.head(b),
                           "fallback": lambda eng=eng: eng.fallback(im[None])}
        host: dict = {}
        for who, fns in calls.items():
            host[who] = {}
            for stage, fn in fns.items():
                fn()
                ts = []
                for _ in range(20):
                    t0 = time.perf_counter()
                    fn()
                    ts.append(1000 * (time.perf_counter() - t0))
                host[who][stage] = round(float(np.median(ts)), 3)
    print("| host, 1 thread, ms per frame | trunk | one branch | head | fallback |")
    print("|---|---|---|---|---|")
    for who, row in host.items():
        print(f"| {who} | {row['trunk']} | {row['branch']} | {row['head']} | "
              f"{row['fallback']} |")
    return {"frames": n, "mismatches": bad}, host


if __name__ == "__main__":
    main()
