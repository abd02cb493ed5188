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
SOURCES = ("bg_pulp.c", "bg_cluster.c", "bg_tiled.c", "bg_model.c", "bg_kernels.c",
           "bg_stage_data.c")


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


TILED = SOURCES


class Dma(ctypes.Structure):
    _fields_ = [("in_bytes", ctypes.c_uint32), ("out_bytes", ctypes.c_uint32),
                ("transfers", ctypes.c_uint32), ("l1_peak", ctypes.c_uint32)]


def _build_tiled(plan, d, l1):
    export_stage_c(plan, str(d), kernels="pulp", l1_bytes=l1)
    lib = d / "libtiled.so"
    subprocess.run(["gcc", *FLAGS, f"-DBGP_L1_BYTES={l1}", "-o", str(lib),
                    *(str(d / f) for f in TILED)], check=True)
    run = ctypes.CDLL(str(lib)).bg_stage_run_tiled
    run.restype = ctypes.c_int
    return run


def _tiled(run, xi, want, cores):
    xi = np.ascontiguousarray(xi, np.int8)
    got, dma = np.full_like(want, 0x55), Dma()
    r = run(xi.ctypes.data_as(ctypes.c_void_p), got.ctypes.data_as(ctypes.c_void_p), cores,
            ctypes.byref(dma))
    return r, got, dma


@pytest.mark.parametrize("name", sorted(cases()))
def test_tiled_from_l1_reproduces_the_golden_vector(name, tmp_path):
    """Every step computed from L1 in the planned tiles (c/pulp/bg_tiled.c), at 1, 4 and
    64 kB of L1 (one tile a layer, or many; the smallest where the plan finds one)."""
    from branchguard.errors import BranchguardError

    stage, x, expected = load(GOLDEN, name)
    transfers = {}
    for l1 in (1024, 4096, 65536):
        try:
            run = _build_tiled(prepare(stage), tmp_path / str(l1), l1)
        except BranchguardError as exc:
            assert "no tiling" in str(exc) or "does not fit" in str(exc)
            continue
        for cores in (1, 8):
            for xi, want in zip(x, expected, strict=True):
                r, got, dma = _tiled(run, xi, want, cores)
                assert r == 0 and np.array_equal(got, want), f"{name}, {l1} B, {cores} cores"
                assert 0 < dma.l1_peak <= l1 and dma.in_bytes > 0 and dma.out_bytes > 0
        transfers[l1] = dma.transfers
    assert 65536 in transfers and transfers[65536] <= min(transfers.values())


def test_the_shipped_model_runs_tiled_from_64_kb_bit_exact(tmp_path):
    """Trunk, a branch, the head and the fallback of the shipped model from 64 kB of L1, on
    8 cores, against the engine."""
    from branchguard.engine import Engine, load_model

    model = load_model("models/mbv2-8.bgm")
    engine = Engine(model)
    rng = np.random.default_rng(3)
    images = rng.integers(0, 256, (2, 96, 160), dtype=np.uint8)
    x8 = (images.astype(np.int16) - 128).astype(np.int8)[:, None]
    t = engine.trunk(images)
    merged = engine.branches(t)
    for name, plan, x, y in (("trunk", model.plans["trunk"], x8, t),
                             ("branch3", model.plans["branch3"], t, engine.branch(t, 3)),
                             ("head", model.plans["head"], merged, engine.head(merged)),
                             ("fallback", model.plans["fallback"], x8,
                              engine.fallback(images))):
        run = _build_tiled(plan, tmp_path / name, 65536)
        for xi, want in zip(x, y, strict=True):
            r, got, dma = _tiled(run, xi, want, 8)
            assert r == 0 and np.array_equal(got, want), name
            assert dma.l1_peak <= 65536 and dma.transfers > 10


def test_kernels_built_for_another_l1_than_the_plan_do_not_compile(tmp_path):
    stage, _, _ = load(GOLDEN, "conv3x3_s1")
    export_stage_c(prepare(stage), str(tmp_path), kernels="pulp", l1_bytes=4096)
    r = subprocess.run(["gcc", *FLAGS, "-DBGP_L1_BYTES=65536", "-o", str(tmp_path / "x.so"),
                        *(str(tmp_path / f) for f in TILED)], capture_output=True, text=True)
    assert r.returncode != 0 and "planned for 4096 bytes of L1" in r.stderr


# the GAP SDK's PULP GCC is not here: its builtin stood in for by a host function, so the
# BG_GAP8 glue (the operands' order and their vector type) is checked on the golden vectors
GAP8_SHIM = """typedef signed char bg_test_v4s __attribute__((vector_size(4)));
static inline int bg_test_sdotsp4(bg_test_v4s a, bg_test_v4s b, int c) {
    for (int i = 0; i < 4; i++) c += (int)a[i] * (int)b[i];
    return c;
}
#define __builtin_pulp_sdotsp4(a, b, c) bg_test_sdotsp4(a, b, c)
"""


def test_the_gap8_build_of_the_intrinsics_reproduces_the_golden_vectors(tmp_path):
    shim = tmp_path / "shim.h"
    shim.write_text(GAP8_SHIM)
    for name in ("conv3x3_s1", "residual_block", "gap_linear_final"):
        stage, x, expected = load(GOLDEN, name)
        d = tmp_path / name
        export_stage_c(prepare(stage), str(d), kernels="pulp")
        lib = d / "libgap8.so"
        subprocess.run(["gcc", *FLAGS, "-DBG_GAP8", "-include", str(shim), "-o", str(lib),
                        *(str(d / f) for f in SOURCES)], check=True)
        run = ctypes.CDLL(str(lib)).bg_stage_run_cores
        for xi, want in zip(x, expected, strict=True):
            xi = np.ascontiguousarray(xi, np.int8)
            got = np.full_like(want, 0x55)
            assert run(xi.ctypes.data_as(ctypes.c_void_p),
                       got.ctypes.data_as(ctypes.c_void_p), 8) == 0
            assert np.array_equal(got, want), name


def test_make_gap8_needs_the_sdk_and_builds_the_library_with_a_compiler(tmp_path):
    from branchguard.engine import load_model
    from branchguard.firmware.export import export_c

    out = tmp_path / "edge"
    export_c(load_model("models/mbv2-8.bgm"), str(out), kernels="pulp")
    r = subprocess.run(["make", "-s", "gap8", "GAP8_CC=no-such-pulp-gcc"], cwd=out,
                       capture_output=True, text=True)
    assert r.returncode != 0 and "needs the GAP SDK's PULP GCC" in r.stdout + r.stderr
    (out / "shim.h").write_text(GAP8_SHIM)
    flags = f"-O1 -std=gnu11 -fno-strict-aliasing -DBG_GAP8 -include {out / 'shim.h'}"
    r = subprocess.run(["make", "-s", "gap8", "GAP8_CC=gcc", "GAP8_AR=ar",
                        f"GAP8_CFLAGS={flags}"], cwd=out, capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    listing = subprocess.run(["ar", "t", str(out / "libbg_gap8.a")], capture_output=True,
                             text=True).stdout.split()
    assert {"bg_pulp.o", "bg_tiled.o", "bg_model_data.o"} <= set(listing)
