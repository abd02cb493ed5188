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
    e = Engine(model, "reference")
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
def test_shipped_model_in_c_matches_the_engine(tmp_path):
    model = load_model("models/mbv2-8.bgm")
    exe, report = _build(model, tmp_path, ["-O2"])
    images = np.random.default_rng(0).integers(0, 256, (2, 96, 160), dtype=np.uint8)
    images[1] = 0                                     # saturating inputs too
    got = subprocess.run([str(exe)], input=images.tobytes(), capture_output=True,
                         check=True).stdout
    assert got == _expected(model, images)
    assert report["fingerprint"] == model.fingerprint
    stages = {r["stage"]: r for r in report["stages"]}
    assert set(stages) == {"trunk", "head", "fallback", *(f"branch{i}" for i in range(8))}
    assert report["arena_bytes"] == max(r["peak_activation_bytes"] for r in stages.values())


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
    assert trunk["activations_in"] in ("L1", "L2", "HyperRAM")
