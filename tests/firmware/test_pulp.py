"""The PULP-NN-style kernels (firmware/c/pulp) built for the host: every golden vector, per
op, on 1 and on 8 cores (each step's slices run one after another: the bytes a cluster
writes), bit for bit with every engine backend."""

import ctypes
import shutil
import subprocess

import numpy as np
import pytest

from branchguard.engine.golden import cases, load
from branchguard.engine.prepare import prepare
from branchguard.firmware.export import export_stage_c

from .test_golden_c import GOLDEN

FLAGS = ["-std=gnu11", "-O1", "-fno-strict-aliasing", "-Wall", "-Wextra", "-Werror", "-shared",
         "-fPIC"]
pytestmark = pytest.mark.skipif(shutil.which("gcc") is None, reason="needs gcc")
SOURCES = ("bg_pulp.c", "bg_cluster.c", "bg_model.c", "bg_kernels.c", "bg_stage_data.c")


def _build(stage, tmp_path):
    export_stage_c(prepare(stage), str(tmp_path), kernels="pulp")
    lib = tmp_path / "libpulp.so"
    subprocess.run(["gcc", *FLAGS, "-o", str(lib), *(str(tmp_path / f) for f in SOURCES)],
                   check=True)
    run = ctypes.CDLL(str(lib)).bg_stage_run_cores
    run.restype = ctypes.c_int
    return run


@pytest.mark.parametrize("name", sorted(cases()))
def test_pulp_kernels_reproduce_the_golden_vector_on_1_and_8_cores(name, tmp_path):
    stage, x, expected = load(GOLDEN, name)
    run = _build(stage, tmp_path)
    for cores in (1, 3, 8):
        for xi, want in zip(x, expected, strict=True):
            xi = np.ascontiguousarray(xi, np.int8)
            got = np.full_like(want, 0x55)
            assert run(xi.ctypes.data_as(ctypes.c_void_p), got.ctypes.data_as(ctypes.c_void_p),
                       cores) == 0
            assert np.array_equal(got, want), f"{name} on {cores} cores"


def test_a_wrong_dot_product_is_caught(tmp_path):
    """The check can fail: the same build with the dot product's second operand read as
    unsigned (a plausible slip) gives other bytes on the golden convolution."""
    stage, x, expected = load(GOLDEN, "conv3x3_s1")
    export_stage_c(prepare(stage), str(tmp_path), kernels="pulp")
    simd = tmp_path / "bg_simd.h"
    text = simd.read_text()
    slip = text.replace("(int32_t)(int8_t)(b >> (8 * i))", "(int32_t)(uint8_t)(b >> (8 * i))")
    assert slip != text
    simd.write_text(slip)
    lib = tmp_path / "libpulp.so"
    subprocess.run(["gcc", *FLAGS, "-o", str(lib), *(str(tmp_path / f) for f in SOURCES)],
                   check=True)
    run = ctypes.CDLL(str(lib)).bg_stage_run_cores
    xi = np.ascontiguousarray(x[0], np.int8)
    got = np.empty_like(expected[0])
    run(xi.ctypes.data_as(ctypes.c_void_p), got.ctypes.data_as(ctypes.c_void_p), 8)
    assert not np.array_equal(got, expected[0])


def test_the_32_bit_requantization_is_the_specs_on_every_shift(tmp_path):
    """rq() works on 32-bit words (mul, mulh, a carry, two shifts); against the exact
    floor((acc M + 2^(S-1)) / 2^S) clamped, for every shift 1..62, extreme accumulators and
    multipliers, values far outside int32 before the clamp."""
    stage, _, _ = load(GOLDEN, "pointwise_relu6")
    _build(stage, tmp_path)
    f = ctypes.CDLL(str(tmp_path / "libpulp.so")).bgp_requant
    f.restype = ctypes.c_int32
    f.argtypes = [ctypes.c_int32, ctypes.c_int32, ctypes.c_int, ctypes.c_int, ctypes.c_int]
    rng = np.random.default_rng(7)
    accs = [0, 1, -1, 2**31 - 1, -2**31, 2**20, -2**20, *rng.integers(-2**31, 2**31, 60)]
    mults = [0, 1, 2**30, 2**31 - 1, *rng.integers(0, 2**31, 20)]
    for s in range(1, 63):
        for acc in accs:
            for m in mults:
                if abs(int(acc) * int(m)) >= 2**62:
                    continue                  # outside section 4's bound
                for lo, hi in ((-128, 127), (0, 127)):
                    want = min(max((int(acc) * int(m) + (1 << (s - 1))) >> s, lo), hi)
                    assert f(int(acc), int(m), s, lo, hi) == want, (acc, m, s, lo, hi)
