"""``int8`` backend (CPU): int8 x int8 -> int32 GEMMs plus fused Numba epilogues.

Every convolution that is a matrix product (1x1, and k x k through im2col) runs as
``torch._int_mm``: oneDNN's int8 GEMM (AVX512-VNNI or AMX where the CPU has them). Integer
sums are exact in any order and the int32 accumulator cannot overflow (spec section 4), so
any kernel oneDNN picks gives the spec's bits. Grouped layers (the N merged branches) run
one GEMM per group on a strided view of the NHWC activation; depthwise convolutions, the
requantization and the residual add are one-pass Numba kernels (engine/kernels.py).
Activations stay NHWC int8 between layers; stages take and return NCHW like every backend.

Needs torch and numba; the engine imports without either and picks this backend only when
asked (``Engine(model, "int8")``).
"""

from __future__ import annotations

import numba
import numpy as np
from numpy.lib.stride_tricks import sliding_window_view

from branchguard.engine import kernels
from branchguard.engine.fast import (
    _F32_EXACT,
    _F64_EXACT,
    Requantizer,
    _acc_bound,
    _PreparedLinear,
    float_requant_exact,
)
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


class _Act:
    """An activation: int8 NHWC ``data`` (B, H, W, C), or (B, F) once flattened."""

    __slots__ = ("data",)

    def __init__(self, data: np.ndarray):
        self.data = data


class _Requant:
    """Per-channel constants for kernels._requant, float64 path where it is exact."""

    def __init__(self, op: Conv):
        mult, shift = op.mult.astype(np.int64), op.shift.astype(np.int64)
        bias = op.bias.astype(np.int64)
        self.use_float = float_requant_exact(_acc_bound(op.terms, op.bias), mult, shift)
        self.bias, self.m, self.s = bias, mult, shift
        self.r = np.int64(1) << (shift - 1)
        self.mf = np.ldexp(mult.astype(np.float64), -shift)
        self.cf = np.ldexp((bias * mult + self.r).astype(np.float64), -shift)
        if self.use_float:  # bias*M + 2^(S-1) must itself be exact for cf to be
            assert (np.abs(bias * mult) + self.r < _F64_EXACT).all()
        self.lo, self.hi = op.lo, op.hi

    def args(self) -> tuple:
        return (self.use_float, self.mf, self.cf, self.bias, self.m, self.r, self.s,
                self.lo, self.hi)


class _GemmConv:
    """1x1 (any stride) or k x k convolution as per-group int8 GEMMs."""

    def __init__(self, torch, op: Conv):
        self.torch, self.op = torch, op
        cout, cg, kh, kw = op.weight.shape
        self.k, self.groups, self.cog = (kh, kw), op.groups, cout // op.groups
        # (G, K, Cout/G) with K ordered (i, j, c) to match the NHWC im2col below
        w = op.weight.reshape(self.groups, self.cog, cg, kh, kw).transpose(0, 3, 4, 2, 1)
        self.w = [torch.from_numpy(np.array(w[g].reshape(kh * kw * cg, self.cog), order="C"))
                  for g in range(self.groups)]
        self.cg = cg
        self.rq = _Requant(op)

    def __call__(self, a: _Act) -> _Act:
        op, torch = self.op, self.torch
        x = a.data
        b, h, wd, cin = x.shape
        kh, kw = self.k
        p, st = op.padding, op.stride
        ho, wo = (h + 2 * p - kh) // st + 1, (wd + 2 * p - kw) // st + 1
        if kh == 1 and kw == 1 and p == 0:
            cols = x[:, ::st, ::st] if st > 1 else x
            cols = np.ascontiguousarray(cols).reshape(b * ho * wo, cin)
            per_group = [cols[:, g * self.cg:(g + 1) * self.cg] for g in range(self.groups)]
        else:
            xp = np.pad(x, ((0, 0), (p, p), (p, p), (0, 0))) if p else x
            # (b, ho, wo, cin, kh, kw) -> per group (b*ho*wo, kh*kw*cg) in (i, j, c) order
            win = sliding_window_view(xp, (kh, kw), axis=(1, 2))[:, ::st, ::st][:, :ho, :wo]
            # np.array copies: the window view is read-only, and torch must get writable memory
            per_group = [np.array(
                win[:, :, :, g * self.cg:(g + 1) * self.cg].transpose(0, 1, 2, 4, 5, 3),
                order="C").reshape(b * ho * wo, kh * kw * self.cg) for g in range(self.groups)]
        rows = b * ho * wo
        acc = torch.empty((self.groups, rows, self.cog), dtype=torch.int32)
        for g, xg in enumerate(per_group):
            torch._int_mm(torch.from_numpy(xg), self.w[g], out=acc[g])
        out = np.empty((b, ho, wo, self.groups * self.cog), np.int8)
        kernels.requant_groups(acc.numpy(), *self.rq.args(), out.reshape(rows, -1))
        return _Act(out)


class _Depthwise:
    def __init__(self, op: Conv):
        self.op = op
        cout, _, kh, kw = op.weight.shape
        assert kh * kw * PRODUCT_MAX < _F32_EXACT, "depthwise sums must stay exact in float32"
        self.w = np.ascontiguousarray(op.weight[:, 0].transpose(1, 2, 0).astype(np.float32))
        self.rq = _Requant(op)

    def __call__(self, a: _Act) -> _Act:
        op = self.op
        x = a.data
        b, h, wd, c = x.shape
        kh, kw = self.w.shape[:2]
        ho = (h + 2 * op.padding - kh) // op.stride + 1
        wo = (wd + 2 * op.padding - kw) // op.stride + 1
        out = np.empty((b, ho, wo, c), np.int8)
        kernels.depthwise(x, self.w, op.stride, op.padding, *self.rq.args(), out)
        return _Act(out)


class _Residual:
    def __init__(self, torch, op: Residual):
        self.body = [_prepare(torch, o) for o in op.body]
        assert 255 * max(op.mult_x.max(), op.mult_body.max()) < _F64_EXACT
        self.mx = op.mult_x.astype(np.float64)
        self.mb = op.mult_body.astype(np.float64)
        self.r = np.ldexp(1.0, op.shift - 1)
        self.scale = np.ldexp(1.0, -op.shift)

    def __call__(self, a: _Act) -> _Act:
        y = a
        for f in self.body:
            y = f(y)
        x = a.data
        c = x.shape[-1]
        out = np.empty_like(x)
        kernels.residual(x.reshape(-1, c), y.data.reshape(-1, c), self.mx, self.mb, self.r,
                         self.scale, out.reshape(-1, c))
        return _Act(out)


def _maxpool(op: MaxPool):
    def run(a: _Act) -> _Act:
        x = a.data
        k, st = op.kernel, op.stride
        b, h, w, c = x.shape
        ho, wo = (h - k) // st + 1, (w - k) // st + 1
        out = None
        for i in range(k):
            for j in range(k):
                v = x[:, i:i + st * (ho - 1) + 1:st, j:j + st * (wo - 1) + 1:st]
                out = v.copy() if out is None else np.maximum(out, v, out=out)
        return _Act(out)
    return run


def _gap(op: GlobalAvgPool):
    cache: dict[int, Requantizer] = {}

    def run(a: _Act) -> _Act:
        x = a.data
        b, h, w, c = x.shape
        if h * w not in cache:
            cache[h * w] = Requantizer(op.mult, op.shift, -128, 127, 128 * h * w, 2)
        return _Act(cache[h * w](x.reshape(b, h * w, c).sum(axis=1, dtype=np.int64)))
    return run


def _flatten(a: _Act) -> _Act:
    x = a.data
    if x.ndim == 4:  # the spec flattens in NCHW order
        x = x.transpose(0, 3, 1, 2)
    return _Act(np.ascontiguousarray(x).reshape(x.shape[0], -1))


def _linear(op: Linear):
    f = _PreparedLinear(op)
    return lambda a: _Act(f(a.data))


def _prepare(torch, op):
    if isinstance(op, Conv):
        cout, cg, _, _ = op.weight.shape
        if op.groups > 1 and cg == 1 and cout == op.groups:
            return _Depthwise(op)
        return _GemmConv(torch, op)
    if isinstance(op, Residual):
        return _Residual(torch, op)
    if isinstance(op, MaxPool):
        return _maxpool(op)
    if isinstance(op, GlobalAvgPool):
        return _gap(op)
    if isinstance(op, Flatten):
        return _flatten
    if isinstance(op, Linear):
        return _linear(op)
    raise TypeError(f"unknown op {type(op).__name__}")


class Int8Stage:
    """A stage prepared for the int8 backend: NCHW in, NCHW (or (B, F)) out."""

    def __init__(self, stage: Stage):
        import torch

        self.torch = torch
        self.stage = stage
        self.fns = [_prepare(torch, op) for op in stage.ops]

    def __call__(self, x: np.ndarray) -> np.ndarray:
        # Numba's kernels use as many threads as torch's GEMMs (the caller's setting)
        numba.set_num_threads(max(1, min(self.torch.get_num_threads(),
                                         numba.config.NUMBA_NUM_THREADS)))
        x = x.transpose(0, 2, 3, 1) if x.ndim == 4 else x
        # a private, writable NHWC copy: torch must not wrap the caller's (maybe read-only) memory
        a = _Act(np.array(x, order="C", copy=True))
        with self.torch.no_grad():
            for f in self.fns:
                a = f(a)
        out = a.data
        if out.ndim == 4:
            out = np.ascontiguousarray(out.transpose(0, 3, 1, 2))
        return out
