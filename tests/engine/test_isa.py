"""Every instruction-set path of the native backend gives the reference's bits: the paths
this CPU runs here, the ARM64 ones under qemu-aarch64 (where the cross tools are installed);
the rest skip and say why. Also: forcing a path, and the measured default backend."""

import json
import os
import subprocess
import sys

import numpy as np
import pytest

from branchguard.engine import Engine
from branchguard.engine.golden import cases, load
from branchguard.engine.ops import merge_branches
from branchguard.engine.prepare import prepare

GOLDEN = os.path.join(os.path.dirname(__file__), "golden")
X86 = ("vnni", "avx512bw", "avxvnni", "avx2", "portable")


def _native():
    from branchguard.engine import native

    if not native.available():
        pytest.skip("no C compiler for the native backend")
    return native


def _use(native, isa):
    if isa not in native.ISA_IDS:
        pytest.skip(f"{isa}: not a path")
    if isa not in native.supported_isas():
        pytest.skip(f"{isa}: this CPU lacks {native.ISA_NEEDS[isa]} (checked where it runs; "
                    "ARM64 under qemu below)")
    native.set_isa(isa)


def _frames(n, seed):
    return np.random.default_rng(seed).integers(0, 256, (n, 96, 160), dtype=np.uint8)


@pytest.mark.parametrize("isa", X86)
def test_path_reproduces_the_golden_vectors(isa):
    native = _native()
    try:
        _use(native, isa)
        for name in sorted(cases()):
            stage, x, expected = load(GOLDEN, name)
            out = native.NativeStage(prepare(stage))(x)
            assert np.array_equal(out, expected), f"{isa} differs on {name}"
    finally:
        native.set_isa(None)


@pytest.mark.parametrize("isa", X86)
@pytest.mark.parametrize("threads", [1, 2])
def test_path_equals_fast_on_the_whole_model(int_model, isa, threads):
    """Trunk, every branch, all branches, head and fallback at batch 1 and 3 (3 > 2 threads:
    split; 1 < 2: shared ops)."""
    native = _native()
    fast = Engine(int_model, "fast")
    try:
        _use(native, isa)
        e = Engine(int_model, "native", threads=threads)
        for b, seed in ((1, 1), (3, 2)):
            x = _frames(b, seed)
            t = fast.trunk(x)
            assert np.array_equal(e.trunk(x), t)
            br = fast.branches(t)
            assert np.array_equal(e.branches(t), br)
            assert np.array_equal(e.branch(t, 5), fast.branch(t, 5))
            assert np.array_equal(e.head(br), fast.head(br))
            assert np.array_equal(e.fallback(x), fast.fallback(x))
    finally:
        native.set_isa(None)


def test_the_best_path_is_the_default_and_named():
    native = _native()
    have = native.supported_isas()
    assert native.set_isa(None) == have[0] == native.isa()
    assert have[-1] == "portable"


def _info(env_isa, *args):
    env = dict(os.environ, BRANCHGUARD_NATIVE_ISA=env_isa)
    return subprocess.run([sys.executable, "-m", "branchguard.cli.main", "engine", "info",
                           *args], capture_output=True, text=True, env=env, timeout=120)


def test_forcing_a_path_and_refusing_one_this_cpu_lacks():
    native = _native()
    r = _info("portable", "--json")
    assert r.returncode == 0, r.stderr
    info = json.loads(r.stdout)
    assert info["native"] == "portable" and info["forced"] == "portable"
    assert info["native_paths"] == native.supported_isas()
    lacking = [n for n in native.ISA_IDS if n not in native.supported_isas()]
    if lacking:
        r = _info(lacking[0])
        assert r.returncode == 2 and r.stderr.count("\n") == 1, r.stderr
        assert "lacks" in r.stderr and "it runs:" in r.stderr
    r = _info("sse9")
    assert r.returncode == 2 and "not a native path" in r.stderr, r.stderr


# ---- ARM64 under emulation ----------------------------------------------------------------

def _cross():
    from branchguard.engine.native.crossrun import CrossRunner

    _native()
    run = CrossRunner.find("aarch64")
    if run is None:
        pytest.skip("no aarch64-linux-gnu-gcc or qemu-aarch64 (apt: crossbuild-essential-arm64 "
                    "qemu-user)")
    return run


# -cpu max has the dot-product extension, cortex-a53 has not (the best path there is plain
# NEON); neon-nodot is also forced on max
ARM = [("neon", "max"), ("neon-nodot", "max"), (None, "cortex-a53")]


@pytest.mark.parametrize("isa,cpu", ARM)
def test_arm64_path_reproduces_the_golden_vectors(isa, cpu):
    from branchguard.engine.native import NativeStage

    run = _cross()
    for name in sorted(cases()):
        stage, x, expected = load(GOLDEN, name)
        out = run(NativeStage(prepare(stage)), x, isa=isa, cpu=cpu)
        assert np.array_equal(out, expected), f"{isa} on {cpu} differs on {name}"
    assert run.last_isa == (isa or "neon-nodot")


@pytest.mark.parametrize("isa,cpu", ARM)
def test_arm64_path_equals_fast_on_the_whole_model(int_model, isa, cpu):
    """4 frames through trunk, all branches, head and fallback (benchmarks/exactness.py
    --arm64 runs 200)."""
    from branchguard.engine.native import NativeStage

    run = _cross()
    fast = Engine(int_model, "fast")
    x = _frames(4, 9)
    t = fast.trunk(x)
    assert np.array_equal(run(NativeStage(int_model.plans["trunk"]), x, isa, cpu, True), t)
    br = fast.branches(t)
    merged = NativeStage(prepare(merge_branches(int_model.branches)))
    assert np.array_equal(run(merged, t, isa, cpu), br)
    assert np.array_equal(run(NativeStage(int_model.plans["head"]), br, isa, cpu),
                          fast.head(br))
    assert np.array_equal(run(NativeStage(int_model.plans["fallback"]), x, isa, cpu, True),
                          fast.fallback(x))


# ---- the measured default backend --------------------------------------------------------

def test_default_backend_is_measured_cached_and_explained(tiny_model_file, tmp_path,
                                                          monkeypatch):
    from branchguard.engine import choose, fastest_cpu_backend, load_model

    tiny_model = load_model(str(tiny_model_file()))
    monkeypatch.setenv("BRANCHGUARD_CACHE", str(tmp_path))
    c = choose.choose(tiny_model, 1, ["fast", "reference"])
    assert not c.cached and set(c.times_ms) == {"fast", "reference"}
    assert c.backend == min(c.times_ms, key=c.times_ms.get)
    assert "fastest exact backend" in c.why and "measured now" in c.why
    again = choose.choose(tiny_model, 1, ["fast", "reference"])
    assert again.cached and again.backend == c.backend and "cached" in again.why
    assert json.loads((tmp_path / choose.CACHE_FILE).read_text())[c.key]["backend"] == c.backend
    # another thread count is another key, measured anew
    assert not choose.choose(tiny_model, 2, ["fast", "reference"]).cached
    assert fastest_cpu_backend(tiny_model) in choose.installed()
