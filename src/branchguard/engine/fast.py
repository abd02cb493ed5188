"""Vectorised exact backend (NumPy only): im2col + BLAS for convolutions, float64
requantization, each where the plan (engine/prepare.py) has shown it exact.

- a GEMM runs in the plan's ``gemm_dtype``: float32 while every partial sum stays below 2^24,
  else float64; products and sums of integers are then exact in any order;
- requantization and the residual add run in float64 where the plan's ``exact_float`` says
  so (section 9 of docs/integer-spec.md), else in int64 exactly as the reference.
"""

from __future__ import annotations

import numpy as np
from numpy.lib.stride_tricks import sliding_window_view

from branchguard.engine.prepare import (
    ConvPlan,
    LinearPlan,
    MaxPoolPlan,
    Requant,
    ResidualPlan,
    StagePlan,
    visit,
)


def requantize(rq: Requant, acc: np.ndarray) -> np.ndarray:
    """int8 ``clamp(((acc + bias) * M + 2^(S-1)) >> S, lo, hi)`` along axis 1 of ``acc`` (the
    bias-free accumulator, integer-valued floats or ints)."""
    shape = (1, -1) + (1,) * (acc.ndim - 2)
    if rq.exact_float:
        v = acc.astype(np.float64)
        v += rq.bias.reshape(shape)
        v *= rq.m.reshape(shape)
        v += rq.r.reshape(shape)
        v *= rq.scale.reshape(shape)
        np.floor(v, out=v)
    else:
        v = np.rint(acc).astype(np.int64) if acc.dtype.kind == "f" else acc.astype(np.int64)
        v += rq.bias.reshape(shape)
        v = (v * rq.mult.reshape(shape) + rq.rounding.reshape(shape)) >> rq.shift.reshape(shape)
    np.clip(v, rq.lo, rq.hi, out=v)
    return v.astype(np.int8)


def _conv(p: ConvPlan):
    op, dtype = p.op, p.gemm_dtype
    cout, cg, kh, kw = op.weight.shape
    (_, ho, wo), st, pad, g = p.out_shape, op.stride, op.padding, op.groups
    if p.kind == "depthwise":
        w = op.weight.reshape(cout, kh * kw).astype(dtype)

        def depthwise(x):
            xf = x.astype(dtype)
            if pad:
                xf = np.pad(xf, ((0, 0), (0, 0), (pad, pad), (pad, pad)))
            acc = np.zeros((x.shape[0], cout, ho, wo), dtype)
            for i in range(kh):
                for j in range(kw):
                    acc += xf[:, :, i:i + st * ho:st, j:j + st * wo:st] * \
                        w[:, i * kw + j][None, :, None, None]
            return requantize(p.requant, acc)
        return depthwise
    # (g, Cout/g, Cin/g*kh*kw), matching the im2col column order (c, i, j)
    w = op.weight.reshape(g, cout // g, cg * kh * kw).astype(dtype)

    def gemm(x):
        b, cin = x.shape[:2]
        xf = x.astype(dtype)
        if pad:
            xf = np.pad(xf, ((0, 0), (0, 0), (pad, pad), (pad, pad)))
        if kh == 1 and kw == 1:
            cols = xf[:, :, ::st, ::st] if st > 1 else xf
            cols = cols.reshape(b, g, cin // g, ho * wo)
        else:
            win = sliding_window_view(xf, (kh, kw), axis=(2, 3))[:, :, ::st, ::st]
            # (b, cin, ho, wo, kh, kw) -> (b, g, cin/g * kh * kw, ho*wo)
            cols = win.transpose(0, 1, 4, 5, 2, 3).reshape(b, g, cg * kh * kw, ho * wo)
        if b == 1:
            cols = cols[0]  # (g, K, P): no copy needed
        else:  # fold the batch into the columns: (g, K, b*P)
            cols = np.ascontiguousarray(cols.transpose(1, 2, 0, 3)).reshape(g, -1, b * ho * wo)
        # one 2-D GEMM per group: faster than a stacked matmul in NumPy's BLAS path
        out = np.empty((g, cout // g, b * ho * wo), dtype)
        for k in range(g):
            np.matmul(w[k], cols[k], out=out[k])
        return requantize(p.requant, out.reshape(cout, b, ho, wo).transpose(1, 0, 2, 3))
    return gemm


def _linear(p: LinearPlan):
    wt = p.op.weight.T.astype(p.gemm_dtype)

    def linear(x):
        acc = x.astype(p.gemm_dtype) @ wt
        if p.requant is None:  # the final layer: the int32 accumulator itself
            return (np.rint(acc).astype(np.int64) + p.bias).astype(np.int32)
        return requantize(p.requant, acc)
    return linear


def _residual(p: ResidualPlan):
    body = [compile_op(b) for b in p.body]
    shape = (1, -1, 1, 1)

    def residual(x):
        y = x
        for f in body:
            y = f(y)
        if p.exact_float:
            v = x.astype(np.float64) * p.mx.reshape(shape)
            v += y.astype(np.float64) * p.mb.reshape(shape)
            v += p.r.reshape(shape)
            v *= p.scale.reshape(shape)
            np.floor(v, out=v)
        else:
            v = (x.astype(np.int64) * p.mult_x.reshape(shape)
                 + y.astype(np.int64) * p.mult_body.reshape(shape)
                 + p.rounding.reshape(shape)) >> p.shift.reshape(shape)
        np.clip(v, -128, 127, out=v)
        return v.astype(np.int8)
    return residual


def _maxpool(p: MaxPoolPlan):
    k, st = p.op.kernel, p.op.stride
    _, ho, wo = p.out_shape
    return lambda x: sliding_window_view(x, (k, k), axis=(2, 3))[:, :, ::st, ::st][
        :, :, :ho, :wo].max(axis=(4, 5))


class _Kernels:
    """The NumPy kernel of each plan kind (prepare.visit)."""

    conv, linear = staticmethod(_conv), staticmethod(_linear)
    residual, maxpool = staticmethod(_residual), staticmethod(_maxpool)

    @staticmethod
    def gap(plan):
        return lambda x: requantize(plan.requant, x.sum(axis=(2, 3), dtype=np.int64))

    @staticmethod
    def flatten(plan):
        return lambda x: x.reshape(x.shape[0], -1)


def compile_op(plan):
    """A callable computing ``plan``'s op on a batch (B, ...) of NCHW int8 activations."""
    return visit(plan, _Kernels)


class FastStage:
    """A prepared stage on the vectorised NumPy kernels."""

    def __init__(self, plan: StagePlan):
        self.plan = plan
        self.fns = [compile_op(p) for p in plan.ops]

    def __call__(self, x: np.ndarray) -> np.ndarray:
        for f in self.fns:
            x = f(x)
        return x
