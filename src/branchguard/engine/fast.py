"""Vectorised exact backend: im2col + BLAS for convolutions, int32 for depthwise.

A float GEMM is exact here because every partial sum is an integer below the format's
exact range: float32 while K * 16,256 < 2^24, otherwise float64 (< 2^53). The bound is
checked per layer before choosing the type (docs/integer-spec.md section 9).
"""

from __future__ import annotations

import numpy as np
from numpy.lib.stride_tricks import sliding_window_view

from branchguard.engine.ops import (
    PRODUCT_MAX,
    Conv,
    Flatten,
    GlobalAvgPool,
    Linear,
    MaxPool,
    Residual,
    Stage,
)

_F32_EXACT = 2**24
_F64_EXACT = 2**53


def _gemm_dtype(terms: int) -> type:
    bound = terms * PRODUCT_MAX
    if bound < _F32_EXACT:
        return np.float32
    assert bound < _F64_EXACT, "partial sums could exceed float64's exact range"
    return np.float64


def _requant(acc: np.ndarray, mult: np.ndarray, shift: np.ndarray, lo: int, hi: int,
             shape: tuple) -> np.ndarray:
    m = mult.reshape(shape)
    s = shift.reshape(shape)
    out = (acc * m + (np.int64(1) << (s - 1))) >> s
    return np.clip(out, lo, hi).astype(np.int8)


class _PreparedConv:
    """Constants of one Conv laid out for the GEMM, computed once at load time."""

    def __init__(self, op: Conv):
        self.op = op
        cout, cg, kh, kw = op.weight.shape
        self.depthwise = op.groups > 1 and cg == 1 and cout == op.groups
        self.k = (kh, kw)
        if self.depthwise:
            self.w = op.weight.reshape(cout, kh * kw).astype(np.int32)
        else:
            self.dtype = _gemm_dtype(op.terms)
            g = op.groups
            # (g, Cout/g, Cin/g*kh*kw), matching the im2col column order (c, i, j)
            self.w = op.weight.reshape(g, cout // g, cg * kh * kw).astype(self.dtype)
        self.bias = op.bias.astype(np.int64)[None, :, None, None]
        self.mult = op.mult.astype(np.int64)
        self.shift = op.shift.astype(np.int64)

    def __call__(self, x: np.ndarray) -> np.ndarray:
        op = self.op
        b, cin, h, w = x.shape
        kh, kw = self.k
        p, st = op.padding, op.stride
        ho, wo = (h + 2 * p - kh) // st + 1, (w + 2 * p - kw) // st + 1
        cout = op.weight.shape[0]
        if self.depthwise:
            xp = np.pad(x.astype(np.int32), ((0, 0), (0, 0), (p, p), (p, p))) if p else \
                x.astype(np.int32)
            acc = np.zeros((b, cout, ho, wo), np.int32)
            for i in range(kh):
                for j in range(kw):
                    acc += xp[:, :, i:i + st * ho:st, j:j + st * wo:st] * \
                        self.w[:, i * kw + j][None, :, None, None]
            acc64 = acc.astype(np.int64)
        else:
            g = op.groups
            xf = x.astype(self.dtype)
            if kh == 1 and kw == 1 and p == 0:
                cols = xf[:, :, ::st, ::st] if st > 1 else xf
                cols = cols.reshape(b, g, cin // g, ho * wo)
            else:
                xp = np.pad(xf, ((0, 0), (0, 0), (p, p), (p, p))) if p else xf
                win = sliding_window_view(xp, (kh, kw), axis=(2, 3))[:, :, ::st, ::st]
                # (b, cin, ho, wo, kh, kw) -> (b, g, cin/g * kh * kw, ho*wo)
                cols = win.transpose(0, 1, 4, 5, 2, 3).reshape(b, g, (cin // g) * kh * kw,
                                                               ho * wo)
            # fold the batch into the columns: (g, K, b*ho*wo)
            cols = np.ascontiguousarray(cols.transpose(1, 2, 0, 3)).reshape(g, -1, b * ho * wo)
            out = np.matmul(self.w, cols)  # (g, Cout/g, b*P)
            out = out.reshape(cout, b, ho, wo).transpose(1, 0, 2, 3)
            acc64 = out.astype(np.int64)
        return _requant(acc64 + self.bias, self.mult, self.shift, op.lo, op.hi, (1, -1, 1, 1))


class _PreparedLinear:
    def __init__(self, op: Linear):
        self.op = op
        self.dtype = _gemm_dtype(op.terms)
        self.wt = op.weight.T.astype(self.dtype)
        self.bias = op.bias.astype(np.int64)

    def __call__(self, x: np.ndarray) -> np.ndarray:
        acc = (x.astype(self.dtype) @ self.wt).astype(np.int64) + self.bias
        if not self.op.requant:
            return acc.astype(np.int32)
        return _requant(acc, self.op.mult.astype(np.int64), self.op.shift.astype(np.int64),
                        self.op.lo, self.op.hi, (1, -1))


def _prepare(op):
    if isinstance(op, Conv):
        return _PreparedConv(op)
    if isinstance(op, Linear):
        return _PreparedLinear(op)
    if isinstance(op, Residual):
        body = [_prepare(o) for o in op.body]
        shape = (1, -1, 1, 1)
        mx, mb = op.mult_x.astype(np.int64).reshape(shape), op.mult_body.astype(np.int64).reshape(
            shape)
        s = op.shift.astype(np.int64).reshape(shape)
        rnd = np.int64(1) << (s - 1)

        def residual(x):
            y = x
            for f in body:
                y = f(y)
            out = (x.astype(np.int64) * mx + y.astype(np.int64) * mb + rnd) >> s
            return np.clip(out, -128, 127).astype(np.int8)
        return residual
    if isinstance(op, MaxPool):
        def maxpool(x):
            k, st = op.kernel, op.stride
            b, c, h, w = x.shape
            ho, wo = (h - k) // st + 1, (w - k) // st + 1
            return sliding_window_view(x, (k, k), axis=(2, 3))[:, :, ::st, ::st][
                :, :, :ho, :wo].max(axis=(4, 5))
        return maxpool
    if isinstance(op, GlobalAvgPool):
        mult, shift = op.mult.astype(np.int64), op.shift.astype(np.int64)
        return lambda x: _requant(x.astype(np.int64).sum(axis=(2, 3)), mult, shift, -128, 127,
                                  (1, -1))
    if isinstance(op, Flatten):
        return lambda x: x.reshape(x.shape[0], -1)
    raise TypeError(f"unknown op {type(op).__name__}")


class FastStage:
    """A stage with its constants prepared for the vectorised kernels."""

    def __init__(self, stage: Stage):
        self.stage = stage
        self.fns = [_prepare(op) for op in stage.ops]

    def __call__(self, x: np.ndarray) -> np.ndarray:
        for f in self.fns:
            x = f(x)
        return x
