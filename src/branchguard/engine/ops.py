"""The integer layer graph that every backend executes (docs/integer-spec.md).

Ops are plain frozen dataclasses holding NumPy constants; a stage is a tuple of ops.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

ACC_LIMIT = 2**31          # |accumulator| bound every layer must respect (int32)
PRODUCT_MAX = 128 * 127    # largest |int8 activation * int8 weight|
BIAS_LIMIT = 2**30


@dataclass(frozen=True, eq=False)
class Conv:
    """Convolution + requantization; weight (Cout, Cin/groups, kh, kw) int8."""

    weight: np.ndarray
    bias: np.ndarray       # int32 (Cout,)
    mult: np.ndarray       # int64 (Cout,)
    shift: np.ndarray      # int64 (Cout,)
    stride: int = 1
    padding: int = 0
    groups: int = 1
    lo: int = -128
    hi: int = 127

    @property
    def terms(self) -> int:
        """K: products summed into one accumulator."""
        return int(np.prod(self.weight.shape[1:]))


@dataclass(frozen=True, eq=False)
class Residual:
    """out = clamp((x*mult_x + body(x)*mult_body + round) >> shift): the MobileNetV2 shortcut."""

    body: tuple
    mult_x: np.ndarray     # int64 (C,)
    mult_body: np.ndarray  # int64 (C,)
    shift: np.ndarray      # int64 (C,)


@dataclass(frozen=True, eq=False)
class MaxPool:
    kernel: int = 2
    stride: int = 2


@dataclass(frozen=True, eq=False)
class GlobalAvgPool:
    """Sum over H, W then requantize: (B, C, H, W) -> (B, C)."""

    mult: np.ndarray
    shift: np.ndarray


@dataclass(frozen=True, eq=False)
class Flatten:
    pass


@dataclass(frozen=True, eq=False)
class Linear:
    """Fully connected; ``requant`` False makes it a final layer with an int32 output."""

    weight: np.ndarray     # int8 (out, in)
    bias: np.ndarray       # int32 (out,)
    mult: np.ndarray | None = None
    shift: np.ndarray | None = None
    lo: int = -128
    hi: int = 127
    requant: bool = True

    @property
    def terms(self) -> int:
        return int(self.weight.shape[1])


Op = Conv | Residual | MaxPool | GlobalAvgPool | Flatten | Linear


@dataclass(frozen=True, eq=False)
class Stage:
    """A sequence of ops from one tensor to the next (trunk, one branch, head, fallback)."""

    ops: tuple
    in_shape: tuple[int, ...]   # per-sample shape of the input (C, H, W) or (H, W) for images
    out_shape: tuple[int, ...]
    out_dtype: str = "int8"     # "int32" for the head and the fallback


def walk(ops) -> list:
    """Every op, residual bodies included, in execution order."""
    out = []
    for op in ops:
        out.append(op)
        if isinstance(op, Residual):
            out.extend(walk(op.body))
    return out


def merge_branches(branches: list[Stage]) -> Stage:
    """One stage equal to running every branch and concatenating channels (spec section 8)."""
    n = len(branches)
    first = branches[0]
    if n == 1:
        return first
    if any(len(b.ops) != len(first.ops) for b in branches):
        raise ValueError("branches differ in depth; they cannot run as one computation")
    ops = tuple(_merge_ops([b.ops[i] for b in branches], first_layer=(i == 0))
                for i in range(len(first.ops)))
    c, *rest = first.out_shape
    return Stage(ops, first.in_shape, (n * c, *rest), first.out_dtype)


def _cat(arrays) -> np.ndarray:
    return np.concatenate(arrays, axis=0)


def _merge_ops(ops: list, first_layer: bool):
    op, n = ops[0], len(ops)
    if isinstance(op, Conv):
        # The first layer of every branch reads all of T: one convolution, N*Cout outputs.
        # Later layers read their own branch's channels: N times the groups.
        groups = 1 if first_layer and op.groups == 1 else op.groups * n
        return Conv(_cat([o.weight for o in ops]), _cat([o.bias for o in ops]),
                    _cat([o.mult for o in ops]), _cat([o.shift for o in ops]), op.stride,
                    op.padding, groups, op.lo, op.hi)
    if isinstance(op, Residual):
        if first_layer:
            raise ValueError("a branch cannot start with a residual block reading all of T")
        body = tuple(_merge_ops([o.body[i] for o in ops], first_layer=False)
                     for i in range(len(op.body)))
        return Residual(body, _cat([o.mult_x for o in ops]), _cat([o.mult_body for o in ops]),
                        _cat([o.shift for o in ops]))
    if isinstance(op, GlobalAvgPool):
        return GlobalAvgPool(_cat([o.mult for o in ops]), _cat([o.shift for o in ops]))
    raise ValueError(f"cannot merge {type(op).__name__} across branches")
