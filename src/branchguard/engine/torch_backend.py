"""Optional torch backend (CPU or CUDA) for fog servers; exact like ``fast``.

On the CPU, convolutions are ``torch.nn.functional.conv2d`` in float32 on integer values:
oneDNN's direct convolution accumulates products of integers, and every partial sum stays
below 2^24 (checked per layer: K * 16,256 < 2^24), so the result is the exact integer in
any summation order. Layers whose bound is larger, and all layers on CUDA (where cuDNN may
choose Winograd or FFT algorithms, which are not exact), run as unfold + matmul in float64
with TF32 off. Requantization runs in float64 where |acc| * M + 2^(S-1) < 2^53 (exact, see
engine/fast.py), else in int64 as the reference.
"""

from __future__ import annotations

import numpy as np

from branchguard.engine.fast import _acc_bound, _gemm_dtype, float_requant_exact
from branchguard.engine.ops import Conv, Flatten, GlobalAvgPool, Linear, MaxPool, Residual, Stage


def _torch():
    import torch

    torch.backends.cuda.matmul.allow_tf32 = False
    torch.backends.cudnn.allow_tf32 = False
    return torch


class _Requant:
    def __init__(self, torch, device, mult, shift, lo, hi, acc_bound, ndim, bias=None):
        shape = (1, -1) + (1,) * (ndim - 2)
        self.torch, self.lo, self.hi = torch, lo, hi
        self.use_float = float_requant_exact(acc_bound, mult, shift)

        def t(a, dtype):
            return torch.from_numpy(np.ascontiguousarray(a)).to(device=device, dtype=dtype) \
                .reshape(shape)
        if self.use_float:
            self.m = t(mult, torch.float64)
            self.r = t(np.ldexp(1.0, shift - 1), torch.float64)
            self.scale = t(np.ldexp(1.0, -shift), torch.float64)
            self.bias = None if bias is None else t(bias, torch.float64)
        else:
            self.m, self.s = t(mult, torch.int64), t(shift, torch.int64)
            self.r = torch.ones_like(self.s) << (self.s - 1)
            self.bias = None if bias is None else t(bias, torch.int64)

    def __call__(self, acc):
        torch = self.torch
        if self.use_float:
            v = acc.to(torch.float64)
            if self.bias is not None:
                v = v + self.bias
            v = torch.addcmul(self.r, v, self.m).mul_(self.scale).floor_()
        else:
            v = acc.round().to(torch.int64) if acc.is_floating_point() else acc.to(torch.int64)
            if self.bias is not None:
                v = v + self.bias
            v = (v * self.m + self.r) >> self.s
        return v.clamp_(self.lo, self.hi).to(torch.int8)


class TorchStage:
    def __init__(self, stage: Stage, device: str = "cpu"):
        self.torch = _torch()
        self.device = device
        self.stage = stage
        self.fns = [self._prepare(op) for op in stage.ops]

    def _t(self, a: np.ndarray, dtype=None):
        t = self.torch.from_numpy(np.ascontiguousarray(a)).to(self.device)
        return t if dtype is None else t.to(dtype)

    def _conv(self, op: Conv):
        torch = self.torch
        F = torch.nn.functional
        cout, cg, kh, kw = op.weight.shape
        g, st, p = op.groups, op.stride, op.padding
        rq = _Requant(torch, self.device, op.mult, op.shift, op.lo, op.hi,
                      _acc_bound(op.terms, op.bias), 4, op.bias)
        if self.device == "cpu" and _gemm_dtype(op.terms) is np.float32:
            w = self._t(op.weight, torch.float32)
            return lambda x: rq(F.conv2d(x.to(torch.float32), w, None, st, p, 1, g))
        w = self._t(op.weight.reshape(g, cout // g, cg * kh * kw), torch.float64)

        def conv(x):
            b, cin, h, wd = x.shape
            ho, wo = (h + 2 * p - kh) // st + 1, (wd + 2 * p - kw) // st + 1
            cols = F.unfold(x.to(torch.float64), (kh, kw), padding=p, stride=st)
            cols = cols.reshape(b, g, cg * kh * kw, ho * wo).permute(1, 2, 0, 3).reshape(
                g, cg * kh * kw, b * ho * wo)
            out = torch.bmm(w, cols).reshape(cout, b, ho, wo).permute(1, 0, 2, 3)
            return rq(out)
        return conv

    def _prepare(self, op):
        torch = self.torch
        if isinstance(op, Conv):
            return self._conv(op)
        if isinstance(op, Linear):
            dt = torch.float32 if _gemm_dtype(op.terms) is np.float32 else torch.float64
            wt = self._t(op.weight.T, dt)
            bias = self._t(op.bias.astype(np.int64))
            if not op.requant:
                return lambda x: ((x.to(dt) @ wt).round().to(torch.int64) + bias).to(
                    torch.int32)
            rq = _Requant(torch, self.device, op.mult, op.shift, op.lo, op.hi,
                          _acc_bound(op.terms, op.bias), 2, op.bias)
            return lambda x: rq(x.to(dt) @ wt)
        if isinstance(op, Residual):
            body = [self._prepare(o) for o in op.body]
            shape = (1, -1, 1, 1)
            mx = self._t(op.mult_x, torch.float64).reshape(shape)
            mb = self._t(op.mult_body, torch.float64).reshape(shape)
            r = self._t(np.ldexp(1.0, op.shift - 1), torch.float64).reshape(shape)
            scale = self._t(np.ldexp(1.0, -op.shift), torch.float64).reshape(shape)

            def residual(x):  # x*Mx + y*Mb < 2^39: exact in float64
                y = x
                for f in body:
                    y = f(y)
                v = torch.addcmul(r, x.to(torch.float64), mx)
                v = torch.addcmul(v, y.to(torch.float64), mb)
                return v.mul_(scale).floor_().clamp_(-128, 127).to(torch.int8)
            return residual
        if isinstance(op, MaxPool):
            return lambda x: torch.nn.functional.max_pool2d(x.to(torch.float32), op.kernel,
                                                            op.stride).to(torch.int8)
        if isinstance(op, GlobalAvgPool):
            cache = {}

            def gap(x):
                hw = x.shape[2] * x.shape[3]
                if hw not in cache:
                    cache[hw] = _Requant(torch, self.device, op.mult, op.shift, -128, 127,
                                         128 * hw, 2)
                return cache[hw](x.to(torch.int64).sum(dim=(2, 3)))
            return gap
        if isinstance(op, Flatten):
            return lambda x: x.reshape(x.shape[0], -1)
        raise TypeError(f"unknown op {type(op).__name__}")

    def __call__(self, x: np.ndarray) -> np.ndarray:
        t = self._t(x)
        with self.torch.no_grad():
            for f in self.fns:
                t = f(t)
        return t.cpu().numpy()
