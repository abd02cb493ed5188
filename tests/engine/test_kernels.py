"""Every backend equals the reference bit for bit, layer by layer, on random layers."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from branchguard.engine import reference
from branchguard.engine.backends import stage_runner
from branchguard.engine.ops import (
    Conv,
    Flatten,
    GlobalAvgPool,
    Linear,
    MaxPool,
    Residual,
    Stage,
    merge_branches,
)
from branchguard.engine.prepare import prepare
from branchguard.errors import BranchguardError

BACKENDS = ["fast"]
try:
    import torch  # noqa: F401

    BACKENDS.append("torch")
    import numba  # noqa: F401

    BACKENDS.append("int8")
except ImportError:  # torch and numba are optional
    pass
try:
    from branchguard.engine import native

    if native.available():  # needs a C compiler
        # every instruction-set path this CPU runs (the others are checked where they run:
        # tests/engine/test_isa.py says which are skipped), and two threads (a batch split
        # between them, or one op shared by both)
        BACKENDS += [f"native-{isa}" for isa in native.supported_isas()] + ["native-2threads"]
except ImportError:
    pass


def run_backend(backend: str, ops, x):
    plan = prepare(Stage(tuple(ops), x.shape[1:], ()))
    if not backend.startswith("native-"):
        return stage_runner(plan, backend)(x)
    from branchguard.engine.native import set_isa

    two = backend == "native-2threads"
    set_isa(None if two else backend[len("native-"):])
    try:
        return stage_runner(plan, "native", threads=2 if two else 1)(x)
    finally:
        set_isa(None)


def rand_requant(rng, c, lo=None, hi=2**31):
    """Multipliers of 15 bits (the quantizer's, float64 path) or up to 31 (int64 path)."""
    if lo is None:
        lo, hi = (2**14, 2**15) if rng.random() < 0.5 else (2**20, 2**31)
    shift = rng.integers(12, 26, c) if hi <= 2**15 else rng.integers(20, 40, c)
    return rng.integers(lo, hi, c, dtype=np.int64), shift.astype(np.int64)


@st.composite
def conv_layers(draw):
    kind = draw(st.sampled_from(["standard", "pointwise", "depthwise", "grouped"]))
    seed = draw(st.integers(0, 2**32 - 1))
    rng = np.random.default_rng(seed)
    k = {"pointwise": 1, "grouped": 1}.get(kind, draw(st.sampled_from([1, 3, 5])))
    stride = draw(st.sampled_from([1, 2]))
    pad = draw(st.integers(0, k // 2)) if k > 1 else 0
    g = draw(st.sampled_from([2, 3, 4])) if kind == "grouped" else 1
    cin = draw(st.integers(1, 12)) * g
    cout = draw(st.integers(1, 12)) * g
    if kind == "depthwise":
        cout = g = cin
    h, w = draw(st.integers(k, 13)), draw(st.integers(k, 13))
    b = draw(st.sampled_from([1, 2, 8]))
    weight = rng.integers(-127, 128, (cout, cin // g, k, k), dtype=np.int64).astype(np.int8)
    bias = rng.integers(-2**20, 2**20, cout).astype(np.int32)
    mult, shift = rand_requant(rng, cout)
    lo = draw(st.sampled_from([-128, 0]))
    op = Conv(weight, bias, mult, shift, stride, pad, g, lo, 127)
    x = rng.integers(-128, 128, (b, cin, h, w)).astype(np.int8)
    return op, x


@pytest.mark.parametrize("backend", BACKENDS)
@settings(max_examples=150, deadline=None)
@given(layer=conv_layers())
def test_conv_equals_reference(backend, layer):
    op, x = layer
    expected = reference.run_ops([op], x)
    assert np.array_equal(run_backend(backend, [op], x), expected)


@pytest.mark.parametrize("backend", BACKENDS)
@settings(max_examples=60, deadline=None)
@given(seed=st.integers(0, 2**32 - 1), c=st.integers(1, 16), b=st.sampled_from([1, 8]))
def test_residual_pool_linear_equal_reference(backend, seed, c, b):
    rng = np.random.default_rng(seed)
    w = rng.integers(-127, 128, (c, c, 1, 1)).astype(np.int8)
    body = (Conv(w, rng.integers(-999, 999, c).astype(np.int32), *rand_requant(rng, c)),)
    mx, s = rand_requant(rng, c, 2**10, 2**31)
    res = Residual(body, mx, rng.integers(2**10, 2**31, c, dtype=np.int64), s)
    gap = GlobalAvgPool(*rand_requant(rng, c))
    lin = Linear(rng.integers(-127, 128, (4, c)).astype(np.int8),
                 rng.integers(-2**20, 2**20, 4).astype(np.int32), requant=False)
    x = rng.integers(-128, 128, (b, c, 6, 10)).astype(np.int8)
    for ops in ([res], [res, MaxPool(2, 2)], [res, gap, lin], [MaxPool(2, 2), Flatten(),
                                                                Linear(lin.weight[:, :1].repeat(
                                                                    c * 15, 1),
                                                                    lin.bias, requant=False)]):
        assert np.array_equal(run_backend(backend, ops, x), reference.run_ops(ops, x))


def test_requant_rounds_half_up_and_saturates():
    m, s = np.array([2**30]), np.array([31])  # multiply by 0.5
    acc = np.array([[3, -3, 1, -1, 5, 1000]]).T.reshape(1, 6)
    out = reference.requant(acc, np.repeat(m, 6), np.repeat(s, 6), -128, 127)
    # 1.5 -> 2, -1.5 -> -1, 0.5 -> 1, -0.5 -> 0, 2.5 -> 3, 500 -> 127 (saturated)
    assert out.tolist() == [[2, -1, 1, 0, 3, 127]]


def test_bounds_are_checked_when_a_stage_is_prepared():
    """Invalid values fail in prepare() with BranchguardError, not in an assert that
    ``python -O`` would strip."""
    w = np.ones((1, 70000), np.int8)
    stage = Stage((Linear(w, np.zeros(1, np.int32), requant=False),), (70000,), (1,), "int32")
    with pytest.raises(BranchguardError, match="can overflow the int32 accumulator"):
        prepare(stage)
    conv = Conv(np.ones((2, 2, 1, 1), np.int8), np.zeros(2, np.int32), np.full(2, 2**31),
                np.full(2, 20))
    with pytest.raises(BranchguardError, match="multiplier outside"):
        prepare(Stage((conv,), (2, 4, 4), ()))


def test_large_shifts_leave_the_float_path_and_stay_exact():
    """Shifts up to 62 (the spec's range): where float64 can no longer hold the sums
    exactly the plan says so, and every backend still equals the reference."""
    rng = np.random.default_rng(5)
    c = 6
    for shift in (40, 53, 58, 62):
        w = rng.integers(-127, 128, (c, c, 1, 1)).astype(np.int8)
        mult = rng.integers(2**30, 2**31, c, dtype=np.int64)
        conv = Conv(w, rng.integers(-2**20, 2**20, c).astype(np.int32), mult,
                    np.full(c, shift, np.int64))
        res = Residual((conv,), mult, mult[::-1].copy(), np.full(c, shift, np.int64))
        plan = prepare(Stage((res,), (c, 5, 7), ()))
        worst_add = 128 * (int(mult.max()) * 2) + 2**(shift - 1)
        worst_requant = (c * 16_256 + int(np.abs(conv.bias).max())) * int(mult.max()) + \
            2**(shift - 1)
        assert plan.ops[0].exact_float == (worst_add < 2**53)
        assert plan.ops[0].body[0].requant.exact_float == (worst_requant < 2**53)
        x = rng.integers(-128, 128, (2, c, 5, 7)).astype(np.int8)
        for backend in BACKENDS:
            assert np.array_equal(run_backend(backend, [res], x), reference.run_ops([res], x))


def test_merged_branches_equal_concatenation():
    rng = np.random.default_rng(0)

    def branch():
        pw = Conv(rng.integers(-127, 128, (12, 8, 1, 1)).astype(np.int8),
                  rng.integers(-99, 99, 12).astype(np.int32), *rand_requant(rng, 12), lo=0)
        dw = Conv(rng.integers(-127, 128, (12, 1, 3, 3)).astype(np.int8),
                  rng.integers(-99, 99, 12).astype(np.int32), *rand_requant(rng, 12), 1, 1, 12,
                  0)
        body = (Conv(rng.integers(-127, 128, (12, 12, 1, 1)).astype(np.int8),
                     rng.integers(-99, 99, 12).astype(np.int32), *rand_requant(rng, 12)),)
        res = Residual(body, *rand_requant(rng, 12, 2**10)[:1], rng.integers(2**10, 2**31, 12),
                       rng.integers(20, 40, 12))
        return Stage((pw, dw, res), (8, 6, 10), (12, 6, 10))

    branches = [branch() for _ in range(4)]
    merged = merge_branches(branches)
    x = rng.integers(-128, 128, (3, 8, 6, 10)).astype(np.int8)
    expected = np.concatenate([reference.run_stage(b, x) for b in branches], axis=1)
    assert np.array_equal(reference.run_stage(merged, x), expected)
    assert np.array_equal(run_backend("fast", merged.ops, x), expected)
