"""Prepare once, run many: every op of a stage becomes a frozen plan (docs/integer-spec.md).

A plan holds what every backend needs and would otherwise work out for itself: the op's
per-sample input and output shapes (engine/shapes.py), its layer kind (kinds.py), the
accumulator bound of section 4, and whether section 9 lets it be evaluated in float32 or
float64, with the float constants. Backends only execute plans. Invalid values raise
BranchguardError here, once (not ``assert``, which ``python -O`` strips).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from branchguard.engine.ops import (
    ACC_LIMIT,
    BIAS_LIMIT,
    PRODUCT_MAX,
    Conv,
    Flatten,
    GlobalAvgPool,
    Linear,
    MaxPool,
    Residual,
    Stage,
)
from branchguard.engine.shapes import op_output
from branchguard.errors import BranchguardError
from branchguard.kinds import conv_kind

F32_EXACT = 2**24   # every integer of magnitude below this is a float32
F64_EXACT = 2**53   # ... a float64


def gemm_dtype(terms: int) -> type:
    """float32 when every partial sum of ``terms`` int8 products stays below 2^24, else
    float64 (below 2^53 for any layer that passes the int32 bound): exact in any order."""
    bound = terms * PRODUCT_MAX
    if bound < F32_EXACT:
        return np.float32
    if bound >= F64_EXACT:
        raise BranchguardError(f"a layer of {terms} products per sum has no exact float form")
    return np.float64


@dataclass(frozen=True, eq=False)
class Requant:
    """``clamp((acc + bias) * M + 2^(S-1)) >> S, lo, hi)`` per channel (section 3), with
    ``acc`` the bias-free sum. ``exact_float`` holds when the worst case
    ``bound * M + 2^(S-1)`` is below 2^53: then, every term being an integer multiple of
    2^-S below 2^53 * 2^-S, both ``floor((acc + bias) * m + r) * scale)`` and the fused
    ``floor(acc * mf + cf)`` are exact (section 9)."""

    mult: np.ndarray        # int64 (C,)
    shift: np.ndarray       # int64 (C,)
    bias: np.ndarray        # int64 (C,), zeros for a GAP
    lo: int
    hi: int
    bound: int              # the largest |acc + bias| the layer can produce
    exact_float: bool
    rounding: np.ndarray    # int64 (C,): 2^(S-1)
    m: np.ndarray           # float64 (C,): M
    r: np.ndarray           # float64 (C,): 2^(S-1)
    scale: np.ndarray       # float64 (C,): 2^-S
    mf: np.ndarray          # float64 (C,): M * 2^-S
    cf: np.ndarray          # float64 (C,): (bias * M + 2^(S-1)) * 2^-S

    @classmethod
    def build(cls, mult: np.ndarray, shift: np.ndarray, bias: np.ndarray | None, lo: int,
              hi: int, acc_bound: int, where: str) -> Requant:
        mult, shift = np.asarray(mult, np.int64), np.asarray(shift, np.int64)
        bias = np.zeros_like(mult) if bias is None else np.asarray(bias, np.int64)
        if (mult < 0).any() or (mult >= 2**31).any():
            raise BranchguardError(f"{where}: requantization multiplier outside [0, 2^31)")
        if (shift < 1).any() or (shift > 62).any():
            raise BranchguardError(f"{where}: requantization shift outside [1, 62]")
        if (np.abs(bias) > BIAS_LIMIT).any():
            raise BranchguardError(f"{where}: bias magnitude exceeds 2^30")
        bound = acc_bound + int(np.abs(bias).max(initial=0))
        rounding = np.int64(1) << (shift - 1)
        worst = bound * int(mult.max(initial=0)) + (1 << (int(shift.max(initial=1)) - 1))
        return cls(mult, shift, bias, lo, hi, bound, worst < F64_EXACT, rounding,
                   mult.astype(np.float64), rounding.astype(np.float64),
                   np.ldexp(1.0, -shift), np.ldexp(mult.astype(np.float64), -shift),
                   np.ldexp((bias * mult + rounding).astype(np.float64), -shift))


@dataclass(frozen=True, eq=False)
class ConvPlan:
    visits: ClassVar[str] = "conv"
    op: Conv
    in_shape: tuple
    out_shape: tuple
    kind: str               # conv, pointwise or depthwise (kinds.conv_kind)
    terms: int              # K: products in one accumulator
    gemm_dtype: type        # float32 / float64 in which the products sum exactly
    requant: Requant


@dataclass(frozen=True, eq=False)
class LinearPlan:
    visits: ClassVar[str] = "linear"
    op: Linear
    in_shape: tuple
    out_shape: tuple
    terms: int
    gemm_dtype: type
    requant: Requant | None  # None: the final layer, int32 output
    bias: np.ndarray         # int64 (out,)


@dataclass(frozen=True, eq=False)
class ResidualPlan:
    """``clamp((x * Mx + f(x) * Mb + 2^(S-1)) >> S, -128, 127)`` (section 5). ``exact_float``:
    ``128 * (Mx + Mb) + 2^(S-1) < 2^53``, so float64 holds every term and sum exactly."""

    visits: ClassVar[str] = "residual"
    op: Residual
    in_shape: tuple
    out_shape: tuple
    body: tuple
    exact_float: bool
    mult_x: np.ndarray      # int64 (C,)
    mult_body: np.ndarray   # int64 (C,)
    shift: np.ndarray       # int64 (C,)
    rounding: np.ndarray    # int64 (C,)
    mx: np.ndarray          # float64 (C,)
    mb: np.ndarray
    r: np.ndarray
    scale: np.ndarray


@dataclass(frozen=True, eq=False)
class MaxPoolPlan:
    visits: ClassVar[str] = "maxpool"
    op: MaxPool
    in_shape: tuple
    out_shape: tuple


@dataclass(frozen=True, eq=False)
class GapPlan:
    visits: ClassVar[str] = "gap"
    op: GlobalAvgPool
    in_shape: tuple
    out_shape: tuple
    requant: Requant        # its bound is 128 * H * W of this plan's input


@dataclass(frozen=True, eq=False)
class FlattenPlan:
    visits: ClassVar[str] = "flatten"
    op: Flatten
    in_shape: tuple
    out_shape: tuple


PLAN_KINDS = ("conv", "linear", "residual", "maxpool", "gap", "flatten")


def visit(plan, visitor, *args):
    """Dispatch on the kind of op ``plan`` is: ``visitor.<kind>(plan, *args)`` for ``kind`` in
    PLAN_KINDS (``plan.visits``). Every backend, the C exporter and the planner's work count
    are such visitors, so an op kind added here and missing in one of them fails there with
    its name, instead of falling through a chain of ``isinstance``."""
    kind = getattr(type(plan), "visits", None)
    handler = getattr(visitor, kind, None) if kind in PLAN_KINDS else None
    if handler is None:
        who = visitor.__name__ if isinstance(visitor, type) else type(visitor).__name__
        raise TypeError(f"{who} has no case for {type(plan).__name__}")
    return handler(plan, *args)


@dataclass(frozen=True, eq=False)
class StagePlan:
    stage: Stage
    ops: tuple
    in_shape: tuple
    out_shape: tuple

    @property
    def out_dtype(self) -> str:
        return self.stage.out_dtype


def _accumulator(terms: int, where: str) -> int:
    bound = terms * PRODUCT_MAX
    if bound + BIAS_LIMIT >= ACC_LIMIT:
        raise BranchguardError(f"{where}: K={terms} products per sum can overflow the int32 "
                               f"accumulator (section 4 allows K <= 66,051)")
    return bound


def plan_op(op, in_shape: tuple, where: str):
    """The plan of one op on a per-sample input of ``in_shape``."""
    out = op_output(op, in_shape, where)
    if isinstance(op, Conv):
        cout, cg, kh, kw = op.weight.shape
        terms = cg * kh * kw
        bound = _accumulator(terms, where)
        return ConvPlan(op, in_shape, out, conv_kind(in_shape[0], cout, op.groups, (kh, kw)),
                        terms, gemm_dtype(terms),
                        Requant.build(op.mult, op.shift, op.bias, op.lo, op.hi, bound, where))
    if isinstance(op, Linear):
        terms = op.weight.shape[1]
        bound = _accumulator(terms, where)
        rq = Requant.build(op.mult, op.shift, op.bias, op.lo, op.hi, bound, where) \
            if op.requant else None
        if not op.requant and (np.abs(op.bias.astype(np.int64)) > BIAS_LIMIT).any():
            raise BranchguardError(f"{where}: bias magnitude exceeds 2^30")
        return LinearPlan(op, in_shape, out, terms, gemm_dtype(terms), rq,
                          op.bias.astype(np.int64))
    if isinstance(op, Residual):
        body, shape = [], tuple(in_shape)
        for i, sub in enumerate(op.body):
            p = plan_op(sub, shape, f"{where} body op {i} ({type(sub).__name__})")
            body.append(p)
            shape = p.out_shape
        mx, mb = op.mult_x.astype(np.int64), op.mult_body.astype(np.int64)
        shift = op.shift.astype(np.int64)
        for name, m in (("mult_x", mx), ("mult_body", mb)):
            if (m < 0).any() or (m >= 2**31).any():
                raise BranchguardError(f"{where}: {name} outside [0, 2^31)")
        if (shift < 1).any() or (shift > 62).any():
            raise BranchguardError(f"{where}: residual shift outside [1, 62]")
        rounding = np.int64(1) << (shift - 1)
        worst = 128 * (mx + mb) + rounding
        return ResidualPlan(op, in_shape, out, tuple(body), bool((worst < F64_EXACT).all()),
                            mx, mb, shift, rounding, mx.astype(np.float64), mb.astype(np.float64),
                            rounding.astype(np.float64), np.ldexp(1.0, -shift))
    if isinstance(op, MaxPool):
        return MaxPoolPlan(op, in_shape, out)
    if isinstance(op, GlobalAvgPool):
        hw = in_shape[1] * in_shape[2]
        return GapPlan(op, in_shape, out, Requant.build(op.mult, op.shift, None, -128, 127,
                                                        128 * hw, where))
    if isinstance(op, Flatten):
        return FlattenPlan(op, in_shape, out)
    raise BranchguardError(f"{where}: unknown op {type(op).__name__}")


def prepare(stage: Stage, name: str = "stage") -> StagePlan:
    """Every op of ``stage`` as a plan; raises BranchguardError on any invalid value."""
    plans, shape = [], tuple(stage.in_shape)
    for i, op in enumerate(stage.ops):
        p = plan_op(op, shape, f"{name} op {i} ({type(op).__name__})")
        plans.append(p)
        shape = p.out_shape
    return StagePlan(stage, tuple(plans), tuple(stage.in_shape), shape)
