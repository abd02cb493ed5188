"""The exported C computes, bit for bit, what the engine computes (docs/firmware.md)."""

import shutil
import subprocess

import numpy as np
import pytest

from branchguard.engine import Engine, load_model
from branchguard.firmware.export import export_c

pytestmark = pytest.mark.skipif(shutil.which("gcc") is None, reason="needs gcc")
FLAGS = ["-std=c99", "-Wall", "-Wextra", "-pedantic", "-Werror"]


def _build(model, out, extra=()):
    report = export_c(model, str(out))
    exe = out / "run"
    srcs = [str(out / f) for f in ("bg_run_frames.c", "bg_model_data.c", "bg_model.c",
                                   "bg_kernels.c")]
    subprocess.run(["gcc", *FLAGS, *extra, "-o", str(exe), *srcs], check=True)
    return exe, report


def _expected(model, images) -> bytes:
    e = Engine(model, "fast")                 # equal to the reference: tests/engine
    out = b""
    for im in images:
        t = e.trunk(im[None])
        out += t.tobytes()
        out += b"".join(e.branch(t, k).tobytes() for k in range(model.num_branches))
        out += e.head(e.branches(t)).astype("=i4").tobytes()
        if model.fallback is not None:
            out += e.fallback(im[None]).astype("=i4").tobytes()
    return out


@pytest.mark.slow
def test_random_model_with_undefined_behaviour_checks(int_model, tmp_path):
    """Random weights reach negative accumulators, both clamps and every shift; the C
    sanitizer aborts on any signed overflow or bad shift."""
    exe, _ = _build(int_model, tmp_path, ["-O1", "-fsanitize=undefined",
                                          "-fno-sanitize-recover=all"])
    rng = np.random.default_rng(1)
    images = rng.integers(0, 256, (3, 96, 160), dtype=np.uint8)
    images[2] = 255
    got = subprocess.run([str(exe)], input=images.tobytes(), capture_output=True,
                         check=True).stdout
    assert got == _expected(int_model, images)


def test_memory_plan_reuses_dead_tensors(int_model, tmp_path):
    report = export_c(int_model, str(tmp_path))
    trunk = next(r for r in report["stages"] if r["stage"] == "trunk")
    m = int_model.plans["trunk"]
    every = sum(int(np.prod(p.out_shape)) for p in m.ops) + int(np.prod(m.in_shape))
    assert trunk["peak_activation_bytes"] < every      # not one buffer per tensor
    # the smallest GAP8 memory that holds the peak: 64 kB L1, 512 kB L2, 8 MB HyperRAM
    peak = trunk["peak_activation_bytes"]
    want = "L1" if peak <= 65536 else "L2" if peak <= 524288 else "HyperRAM"
    assert trunk["activations_in"] == want, (peak, trunk["activations_in"])


@pytest.mark.slow
def test_c_library_through_ctypes_matches_the_engine_on_80_frames(tmp_path):
    """Every stage of the shipped model, 80 frames (random, saturated and rendered)."""
    from threadpoolctl import threadpool_limits

    from branchguard.firmware.ctypes_lib import CModel
    from branchguard.sim.sources import synth_sequence

    model = load_model("models/mbv2-8.bgm")
    c = CModel(model, str(tmp_path))
    report = export_c(model, str(tmp_path / "again"))
    assert report["fingerprint"] == model.fingerprint
    stages = {r["stage"]: r for r in report["stages"]}
    assert set(stages) == {"trunk", "head", "fallback", *(f"branch{i}" for i in range(8))}
    assert report["arena_bytes"] == max(r["peak_activation_bytes"] for r in stages.values())
    rng = np.random.default_rng(7)
    images = rng.integers(0, 256, (80, 96, 160), dtype=np.uint8)
    images[0], images[1] = 0, 255
    images[2:22] = np.stack([im for im, _ in synth_sequence(20, seed=4)])
    from branchguard.engine import fastest_cpu_backend
    from branchguard.firmware.ctypes_lib import count_mismatches

    with threadpool_limits(1):
        e = Engine(model, fastest_cpu_backend())     # exact: tests/engine checks it
        assert count_mismatches(c, e, images) == 0


@pytest.mark.slow
def test_the_pulp_kernels_match_the_engine_on_whole_frames(tmp_path):
    """The shipped model on the PULP kernels (export c with kernels="pulp", each step's 8
    slices one after another): every stage, 24 frames, the engine's bytes."""
    from threadpoolctl import threadpool_limits

    from branchguard.engine import fastest_cpu_backend
    from branchguard.firmware.ctypes_lib import CModel, count_mismatches
    from branchguard.sim.sources import synth_sequence

    model = load_model("models/mbv2-8.bgm")
    c = CModel(model, str(tmp_path), kernels="pulp", cores=8)
    images = np.random.default_rng(8).integers(0, 256, (24, 96, 160), dtype=np.uint8)
    images[0], images[1] = 0, 255
    images[2:14] = np.stack([im for im, _ in synth_sequence(12, seed=5)])
    with threadpool_limits(1):
        assert count_mismatches(c, Engine(model, fastest_cpu_backend()), images) == 0


@pytest.mark.skipif(shutil.which("clang") is None, reason="clang not installed")
def test_every_c_file_is_clean_with_clang(int_model, tmp_path):
    export_c(int_model, str(tmp_path))
    for f in ("bg_kernels.c", "bg_model.c", "bg_model_data.c", "bg_protocol.c", "bg_cpx.c",
              "bg_edge.c", "bg_run_frames.c", "bg_vectors.c"):
        subprocess.run(["clang", *FLAGS, "-O0", "-c", "-o", str(tmp_path / (f + ".o")),
                        str(tmp_path / f)], check=True)


def test_export_refuses_a_corrupt_model_file_in_one_line(tmp_path):
    import pathlib
    import sys

    good = pathlib.Path("models/mbv2-8.bgm").read_bytes()
    bad = tmp_path / "bad.bgm"
    bad.write_bytes(good[:len(good) // 2])                  # truncated tensor data
    r = subprocess.run([sys.executable, "-m", "branchguard", "export", "c", str(bad), "--out",
                        str(tmp_path / "c")], capture_output=True, text=True, timeout=60)
    assert r.returncode == 2 and r.stderr.count("\n") == 1 and "bad.bgm" in r.stderr
    assert not (tmp_path / "c").exists()                     # nothing written
