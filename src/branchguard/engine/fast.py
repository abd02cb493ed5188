"""Vectorised exact backend: im2col + BLAS for convolutions, float64 requantization.

Floating point is used only where it provably gives the exact integer (docs/integer-spec.md
section 9):
- a GEMM runs in float32 while every partial sum stays below 2^24 (K * 16,256 < 2^24), else
  in float64 (< 2^53); products and sums of integers are then exact in any order;
- requantization runs in float64 when |acc| * M + 2^(S-1) < 2^53 for the layer's worst-case
  accumulator (the quantizer picks 15-bit multipliers so that it does): v = acc * M + 2^(S-1)
  is an exact integer, v * 2^-S is exact, and floor() is the arithmetic shift. Otherwise it
  falls back to int64, exactly as the reference.
Both bounds are computed per layer when the stage is prepared.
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


def float_requant_exact(acc_bound: int, mult: np.ndarray, shift: np.ndarray) -> bool:
    """True when |acc| * M + 2^(S-1) < 2^53 for every channel: float64 requantizes exactly."""
    worst = acc_bound * int(mult.max(initial=0)) + (1 << (int(shift.max(initial=1)) - 1))
    return worst < _F64_EXACT


class Requantizer:
    """clamp((acc * M + 2^(S-1)) >> S, lo, hi) per channel along axis 1, exactly."""

    def __init__(self, mult: np.ndarray, shift: np.ndarray, lo: int, hi: int, acc_bound: int,
                 ndim: int, bias: np.ndarray | None = None):
        shape = (1, -1) + (1,) * (ndim - 2)
        self.lo, self.hi = lo, hi
        self.use_float = float_requant_exact(acc_bound, mult, shift)
        if self.use_float:
            self.m = mult.astype(np.float64).reshape(shape)
            self.r = np.ldexp(1.0, shift - 1).reshape(shape)
            self.scale = np.ldexp(1.0, -shift).reshape(shape)
            self.bias = None if bias is None else bias.astype(np.float64).reshape(shape)
        else:
            self.m = mult.astype(np.int64).reshape(shape)
            self.s = shift.astype(np.int64).reshape(shape)
            self.r = np.int64(1) << (self.s - 1)
            self.bias = None if bias is None else bias.astype(np.int64).reshape(shape)

    def __call__(self, acc: np.ndarray) -> np.ndarray:
        if self.use_float:
            v = acc.astype(np.float64)
            if self.bias is not None:
                v += self.bias
            v *= self.m
            v += self.r
            v *= self.scale
            np.floor(v, out=v)
        else:
            v = np.rint(acc).astype(np.int64) if acc.dtype.kind == "f" else acc.astype(np.int64)
            if self.bias is not None:
                v += self.bias
            v = (v * self.m + self.r) >> self.s
        np.clip(v, self.lo, self.hi, out=v)
        return v.astype(np.int8)


def _acc_bound(terms: int, bias: np.ndarray) -> int:
    return terms * PRODUCT_MAX + int(np.abs(bias.astype(np.int64)).max(initial=0))


class _PreparedConv:
    """Constants of one Conv laid out for the GEMM, computed once at load time."""

    def __init__(self, op: Conv):
        self.op = op
        cout, cg, kh, kw = op.weight.shape
        self.depthwise = op.groups > 1 and cg == 1 and cout == op.groups
        self.k = (kh, kw)
        self.dtype = _gemm_dtype(op.terms)
        if self.depthwise:
            self.w = op.weight.reshape(cout, kh * kw).astype(self.dtype)
        else:
            g = op.groups
            # (g, Cout/g, Cin/g*kh*kw), matching the im2col column order (c, i, j)
            self.w = op.weight.reshape(g, cout // g, cg * kh * kw).astype(self.dtype)
        self.requant = Requantizer(op.mult, op.shift, op.lo, op.hi,
                                   _acc_bound(op.terms, op.bias), 4, op.bias)

    def __call__(self, x: np.ndarray) -> np.ndarray:
        op = self.op
        b, cin, h, w = x.shape
        kh, kw = self.k
        p, st = op.padding, op.stride
        ho, wo = (h + 2 * p - kh) // st + 1, (w + 2 * p - kw) // st + 1
        cout = op.weight.shape[0]
        xf = x.astype(self.dtype)
        if p:
            xf = np.pad(xf, ((0, 0), (0, 0), (p, p), (p, p)))
        if self.depthwise:
            acc = np.zeros((b, cout, ho, wo), self.dtype)
            for i in range(kh):
                for j in range(kw):
                    acc += xf[:, :, i:i + st * ho:st, j:j + st * wo:st] * \
                        self.w[:, i * kw + j][None, :, None, None]
            return self.requant(acc)
        g = op.groups
        if kh == 1 and kw == 1:
            cols = xf[:, :, ::st, ::st] if st > 1 else xf
            cols = cols.reshape(b, g, cin // g, ho * wo)
        else:
            win = sliding_window_view(xf, (kh, kw), axis=(2, 3))[:, :, ::st, ::st]
            # (b, cin, ho, wo, kh, kw) -> (b, g, cin/g * kh * kw, ho*wo)
            cols = win.transpose(0, 1, 4, 5, 2, 3).reshape(b, g, (cin // g) * kh * kw, ho * wo)
        if b == 1:
            cols = cols[0]  # (g, K, P): no copy needed
        else:  # fold the batch into the columns: (g, K, b*P)
            cols = np.ascontiguousarray(cols.transpose(1, 2, 0, 3)).reshape(g, -1, b * ho * wo)
        # one 2-D GEMM per group: faster than a stacked matmul in NumPy's BLAS path
        out = np.empty((g, cout // g, b * ho * wo), self.dtype)
        for k in range(g):
            np.matmul(self.w[k], cols[k], out=out[k])
        out = out.reshape(cout, b, ho, wo).transpose(1, 0, 2, 3)
        return self.requant(out)


class _PreparedLinear:
    def __init__(self, op: Linear):
        self.op = op
        self.dtype = _gemm_dtype(op.terms)
        self.wt = op.weight.T.astype(self.dtype)
        self.bias = op.bias.astype(np.int64)
        if op.requant:
            self.requant = Requantizer(op.mult, op.shift, op.lo, op.hi,
                                       _acc_bound(op.terms, op.bias), 2, op.bias)

    def __call__(self, x: np.ndarray) -> np.ndarray:
        acc = x.astype(self.dtype) @ self.wt
        if not self.op.requant:
            return (np.rint(acc).astype(np.int64) + self.bias).astype(np.int32)
        return self.requant(acc)


class _PreparedResidual:
    """x * Mx + body(x) * Mb < 2^39: exact in float64, so the add runs there."""

    def __init__(self, op: Residual):
        shape = (1, -1, 1, 1)
        self.body = [_prepare(o) for o in op.body]
        self.mx = op.mult_x.astype(np.float64).reshape(shape)
        self.mb = op.mult_body.astype(np.float64).reshape(shape)
        self.r = np.ldexp(1.0, op.shift - 1).reshape(shape)
        self.scale = np.ldexp(1.0, -op.shift).reshape(shape)
        assert 255 * max(op.mult_x.max(), op.mult_body.max()) < _F64_EXACT

    def __call__(self, x: np.ndarray) -> np.ndarray:
        y = x
        for f in self.body:
            y = f(y)
        v = x.astype(np.float64) * self.mx
        v += y.astype(np.float64) * self.mb
        v += self.r
        v *= self.scale
        np.floor(v, out=v)
        np.clip(v, -128, 127, out=v)
        return v.astype(np.int8)


def _prepare(op):
    if isinstance(op, Conv):
        return _PreparedConv(op)
    if isinstance(op, Linear):
        return _PreparedLinear(op)
    if isinstance(op, Residual):
        return _PreparedResidual(op)
    if isinstance(op, MaxPool):
        def maxpool(x):
            k, st = op.kernel, op.stride
            b, c, h, w = x.shape
            ho, wo = (h - k) // st + 1, (w - k) // st + 1
            return sliding_window_view(x, (k, k), axis=(2, 3))[:, :, ::st, ::st][
                :, :, :ho, :wo].max(axis=(4, 5))
        return maxpool
    if isinstance(op, GlobalAvgPool):
        state = {}

        def gap(x):
            hw = x.shape[2] * x.shape[3]
            if hw not in state:  # the bound depends on the pooled size
                state[hw] = Requantizer(op.mult, op.shift, -128, 127, 128 * hw, 2)
            return state[hw](x.sum(axis=(2, 3), dtype=np.int64))
        return gap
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
