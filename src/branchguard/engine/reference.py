"""The normative integer semantics as plain int64 NumPy (docs/integer-spec.md).

Written to be checked against the spec by eye, not to be fast. Section numbers refer to
the spec. Every other backend must return the same bytes.
"""

from __future__ import annotations

import numpy as np

from branchguard.engine.ops import Conv, Flatten, GlobalAvgPool, Linear, MaxPool, Residual, Stage
from branchguard.errors import BranchguardError


def requant(acc: np.ndarray, mult: np.ndarray, shift: np.ndarray, lo: int, hi: int,
            axis: int = 1) -> np.ndarray:
    """Section 3: clamp((acc * M + (1 << (S - 1))) >> S, lo, hi), per channel on ``axis``."""
    shape = [1] * acc.ndim
    shape[axis] = -1
    m = mult.astype(np.int64).reshape(shape)
    s = shift.astype(np.int64).reshape(shape)
    out = (acc.astype(np.int64) * m + (np.int64(1) << (s - 1))) >> s
    return np.clip(out, lo, hi).astype(np.int8)


def conv_acc(x: np.ndarray, op: Conv) -> np.ndarray:
    """Section 4: the int64 accumulator of a (grouped) convolution with zero padding."""
    b, cin, h, w = x.shape
    cout, cg, kh, kw = op.weight.shape
    p, st, g = op.padding, op.stride, op.groups
    ho, wo = (h + 2 * p - kh) // st + 1, (w + 2 * p - kw) // st + 1
    xp = np.pad(x.astype(np.int64), ((0, 0), (0, 0), (p, p), (p, p)))
    wt = op.weight.astype(np.int64)
    opg = cout // g  # output channels per group
    acc = np.zeros((b, cout, ho, wo), np.int64)
    for grp in range(g):
        xs = xp[:, grp * cg:(grp + 1) * cg]
        ws = wt[grp * opg:(grp + 1) * opg]
        for i in range(kh):
            for j in range(kw):
                window = xs[:, :, i:i + st * ho:st, j:j + st * wo:st]  # (b, cg, ho, wo)
                acc[:, grp * opg:(grp + 1) * opg] += np.einsum("oc,bchw->bohw", ws[:, :, i, j],
                                                               window)
    _check_accumulator(acc)
    return acc + op.bias.astype(np.int64)[None, :, None, None]


def _check_accumulator(acc: np.ndarray) -> None:
    """Section 4's bound, which makes every sum an int32: |sum of products| < 2^31 - 2^30."""
    if np.abs(acc).max(initial=0) >= 2**31 - 2**30:
        raise BranchguardError("accumulator bound of section 4 violated")


def run_op(op, x: np.ndarray) -> np.ndarray:
    if isinstance(op, Conv):
        return requant(conv_acc(x, op), op.mult, op.shift, op.lo, op.hi)
    if isinstance(op, Residual):  # section 5
        y = run_ops(op.body, x)
        shape = (1, -1, 1, 1)
        s = op.shift.astype(np.int64).reshape(shape)
        out = (x.astype(np.int64) * op.mult_x.reshape(shape)
               + y.astype(np.int64) * op.mult_body.reshape(shape) + (np.int64(1) << (s - 1))) >> s
        return np.clip(out, -128, 127).astype(np.int8)
    if isinstance(op, MaxPool):  # section 6
        b, c, h, w = x.shape
        k, st = op.kernel, op.stride
        ho, wo = (h - k) // st + 1, (w - k) // st + 1
        out = np.full((b, c, ho, wo), -128, np.int64)
        for i in range(k):
            for j in range(k):
                out = np.maximum(out, x[:, :, i:i + st * ho:st, j:j + st * wo:st])
        return out.astype(np.int8)
    if isinstance(op, GlobalAvgPool):  # section 6
        acc = x.astype(np.int64).sum(axis=(2, 3))
        return requant(acc, op.mult, op.shift, -128, 127)
    if isinstance(op, Flatten):  # section 7
        return x.reshape(x.shape[0], -1)
    if isinstance(op, Linear):  # section 7
        acc = x.astype(np.int64) @ op.weight.astype(np.int64).T
        _check_accumulator(acc)
        acc = acc + op.bias.astype(np.int64)
        if not op.requant:
            return acc.astype(np.int32)
        return requant(acc, op.mult, op.shift, op.lo, op.hi)
    raise BranchguardError(f"unknown op {type(op).__name__}")


def run_ops(ops, x: np.ndarray) -> np.ndarray:
    for op in ops:
        x = run_op(op, x)
    return x


def image_to_int8(images: np.ndarray) -> np.ndarray:
    """Section 1: uint8 camera images (B, H, W) -> int8 (B, 1, H, W) as v - 128."""
    if images.dtype != np.uint8:
        raise BranchguardError(f"images must be uint8, got {images.dtype}")
    return (images.astype(np.int16) - 128).astype(np.int8)[:, None]


def run_stage(stage: Stage, x: np.ndarray) -> np.ndarray:
    return run_ops(stage.ops, x)
