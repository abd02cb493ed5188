"""Whole-model exactness: every backend equals the reference on many random frames."""

import os
import sys

import numpy as np
import pytest

from branchguard.engine import Engine

# The full 1,000-frame check of every backend against the reference, at batch 1 and 8 with
# 1 and 2 threads, is benchmarks/exactness.py (results in docs/benchmarks.md); CI runs these
# sizes (64 frames at batch 8, 12 at batch 1), and more with BRANCHGUARD_EXACT_FRAMES.
FRAMES = int(os.environ.get("BRANCHGUARD_EXACT_FRAMES", "64"))
REFERENCE_FRAMES = int(os.environ.get("BRANCHGUARD_REFERENCE_FRAMES", "16"))


def frames(n, seed):
    """Random camera frames: uniform noise, plus smooth gradients that saturate layers."""
    rng = np.random.default_rng(seed)
    noise = rng.integers(0, 256, (n, 96, 160), dtype=np.uint8)
    ramp = np.linspace(0, 255, 160)[None, None, :] * rng.random((n, 1, 1))
    return np.where(rng.random((n, 1, 1)) < 0.5, noise, ramp.astype(np.uint8)).astype(np.uint8)


def stages(engine, images):
    t = engine.trunk(images)
    per_branch = [engine.branch(t, i) for i in range(engine.model.num_branches)]
    merged = engine.branches(t)
    return [t, *per_branch, merged, engine.head(merged), engine.fallback(images)]


@pytest.mark.slow
@pytest.mark.parametrize("batch", [1, 8])
def test_fast_equals_reference(int_model, batch):
    ref, fast = Engine(int_model, "reference"), Engine(int_model, "fast")
    # the reference costs ~7 s a frame at batch 1 (2 s at batch 8): an eighth as many there
    # (batch 1 checks the batch handling; the frames' variety is the batch-8 run's job)
    images = frames(REFERENCE_FRAMES if batch == 8 else max(1, REFERENCE_FRAMES // 8), batch)
    for s in range(0, len(images), batch):
        x = images[s:s + batch]
        for a, b in zip(stages(ref, x), stages(fast, x), strict=True):
            assert np.array_equal(a, b)


def _native_or_skip():
    from branchguard.engine import native

    if not native.available():
        pytest.skip("no C compiler for the native backend")
    return native


@pytest.mark.slow
@pytest.mark.parametrize("backend", ["torch", "int8", "native"])
@pytest.mark.parametrize("batch", [1, 8])
def test_backend_equals_fast_on_many_frames(int_model, backend, batch):
    if backend == "native":
        _native_or_skip()
    else:
        pytest.importorskip("torch")
    if backend == "int8":
        pytest.importorskip("numba")
    images, expected = _fast_outputs(int_model, batch)
    tor = Engine(int_model, backend)
    mismatches = 0
    for k, s in enumerate(range(0, len(images), batch)):
        x = images[s:s + batch]
        mismatches += sum(not np.array_equal(a, b)
                          for a, b in zip(expected[k], stages(tor, x), strict=True))
    assert mismatches == 0


_FAST = {}


def _fast_outputs(int_model, batch):
    """The frames and the fast backend's stages for them, computed once per batch size and
    shared by every backend compared with them."""
    if batch not in _FAST:
        fast = Engine(int_model, "fast")
        images = frames(FRAMES if batch == 8 else FRAMES // 5, 100 + batch)
        _FAST[batch] = images, [stages(fast, images[s:s + batch])
                                for s in range(0, len(images), batch)]
    return _FAST[batch]


@pytest.mark.slow
@pytest.mark.parametrize("batch", [1, 3, 8])
def test_native_two_threads_and_every_path_equal_fast(int_model, batch):
    """Two threads (batch 1 shares each op, 3 and 8 are split between the threads) on every
    instruction-set path this CPU runs, portable C included, give the fast backend's bytes."""
    native = _native_or_skip()
    fast, two = Engine(int_model, "fast"), Engine(int_model, "native", threads=2)
    images = frames(4 * batch, 300 + batch)
    chunks = [images[s:s + batch] for s in range(0, len(images), batch)]
    want = [stages(fast, x) for x in chunks]  # once: the same bytes for every path
    try:
        for isa in native.supported_isas():
            native.set_isa(isa)
            for x, expected in zip(chunks, want, strict=True):
                for a, b in zip(expected, stages(two, x), strict=True):
                    assert np.array_equal(a, b), f"path {isa}"
    finally:
        native.set_isa(None)


def test_native_without_a_compiler_is_a_clear_error(int_model, monkeypatch, tmp_path):
    from branchguard.engine import fastest_cpu_backend, native
    from branchguard.errors import BranchguardError

    monkeypatch.setattr(native.loader, "_LIB", {})
    monkeypatch.setenv("CC", str(tmp_path / "no-such-cc"))
    with pytest.raises(BranchguardError, match="needs a C compiler"):
        Engine(int_model, "native")
    assert fastest_cpu_backend() != "native"  # the default falls back


def test_branches_concatenate_in_order(int_model):
    e = Engine(int_model, "fast")
    t = e.trunk(frames(3, 7))
    assert np.array_equal(np.concatenate([e.branch(t, i) for i in range(8)], axis=1),
                          e.branches(t))
    with pytest.raises(ValueError, match="branch 8 out of range"):
        e.branch(t, 8)


def test_backend_choice_errors_are_clear(int_model, monkeypatch):
    from branchguard.errors import BranchguardError

    with pytest.raises(BranchguardError, match="unknown backend 'gpu'"):
        Engine(int_model, "gpu")
    with pytest.raises(BranchguardError, match="CPU only"):
        Engine(int_model, "int8", device="cuda")
    with pytest.raises(BranchguardError, match="device must be cpu, cuda or cuda:N"):
        Engine(int_model, "torch", device="gpu")
    torch = pytest.importorskip("torch")
    # one line naming the problem, not torch's AssertionError ("not compiled with CUDA")
    missing = "only \\d+ CUDA device" if torch.cuda.is_available() else "sees no CUDA device"
    with pytest.raises(BranchguardError, match=missing):
        Engine(int_model, "torch", device="cuda:99")
    monkeypatch.delitem(sys.modules, "branchguard.engine.int8", raising=False)
    monkeypatch.setitem(sys.modules, "numba", None)  # as if numba were not installed
    with pytest.raises(BranchguardError, match="needs torch and numba"):
        Engine(int_model, "int8")
