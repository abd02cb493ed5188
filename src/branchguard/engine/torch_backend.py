"""Optional torch backend (CPU or CUDA) for fog servers; exact like ``fast``.

Convolutions run as float GEMMs on integer values (float32 while K * 16,256 < 2^24, else
float64), never cuDNN/oneDNN algorithm choices such as Winograd or FFT: the backend does
its own unfold + matmul, and CUDA's TF32 is switched off for the float32 products.
Requantization runs in int64 exactly as the reference.
"""

from __future__ import annotations

import numpy as np

from branchguard.engine.fast import _gemm_dtype
from branchguard.engine.ops import Conv, Flatten, GlobalAvgPool, Linear, MaxPool, Residual, Stage


def _torch():
    import torch

    torch.backends.cuda.matmul.allow_tf32 = False
    torch.backends.cudnn.allow_tf32 = False
    return torch


class TorchStage:
    def __init__(self, stage: Stage, device: str = "cpu"):
        self.torch = _torch()
        self.device = device
        self.stage = stage
        self.fns = [self._prepare(op) for op in stage.ops]

    def _t(self, a: np.ndarray, dtype=None):
        t = self.torch.from_numpy(np.ascontiguousarray(a)).to(self.device)
        return t if dtype is None else t.to(dtype)

    def _requant(self, acc, mult, shift, lo: int, hi: int, shape):
        m, s = mult.reshape(shape), shift.reshape(shape)
        out = (acc * m + (self.torch.ones_like(s) << (s - 1))) >> s
        return out.clamp(lo, hi).to(self.torch.int8)

    def _prepare(self, op):
        torch = self.torch
        if isinstance(op, Conv):
            cout, cg, kh, kw = op.weight.shape
            dt = torch.float32 if _gemm_dtype(op.terms) is np.float32 else torch.float64
            g = op.groups
            w = self._t(op.weight.reshape(g, cout // g, cg * kh * kw), dt)
            bias = self._t(op.bias.astype(np.int64)).reshape(1, -1, 1, 1)
            mult, shift = self._t(op.mult.astype(np.int64)), self._t(op.shift.astype(np.int64))

            def conv(x):
                b, cin, h, wd = x.shape
                ho = (h + 2 * op.padding - kh) // op.stride + 1
                wo = (wd + 2 * op.padding - kw) // op.stride + 1
                cols = torch.nn.functional.unfold(x.to(dt), (kh, kw), padding=op.padding,
                                                  stride=op.stride)  # (b, cin*kh*kw, P)
                cols = cols.reshape(b, g, cg * kh * kw, ho * wo).permute(1, 2, 0, 3).reshape(
                    g, cg * kh * kw, b * ho * wo)
                out = torch.bmm(w, cols).reshape(cout, b, ho, wo).permute(1, 0, 2, 3)
                acc = out.to(torch.int64) + bias
                return self._requant(acc, mult, shift, op.lo, op.hi, (1, -1, 1, 1))
            return conv
        if isinstance(op, Linear):
            dt = torch.float32 if _gemm_dtype(op.terms) is np.float32 else torch.float64
            wt = self._t(op.weight.T, dt)
            bias = self._t(op.bias.astype(np.int64))
            mult = None if op.mult is None else self._t(op.mult.astype(np.int64))
            shift = None if op.shift is None else self._t(op.shift.astype(np.int64))

            def linear(x):
                acc = (x.to(dt) @ wt).to(torch.int64) + bias
                if not op.requant:
                    return acc.to(torch.int32)
                return self._requant(acc, mult, shift, op.lo, op.hi, (1, -1))
            return linear
        if isinstance(op, Residual):
            body = [self._prepare(o) for o in op.body]
            shape = (1, -1, 1, 1)
            mx = self._t(op.mult_x.astype(np.int64)).reshape(shape)
            mb = self._t(op.mult_body.astype(np.int64)).reshape(shape)
            s = self._t(op.shift.astype(np.int64)).reshape(shape)
            rnd = torch.ones_like(s) << (s - 1)

            def residual(x):
                y = x
                for f in body:
                    y = f(y)
                out = (x.to(torch.int64) * mx + y.to(torch.int64) * mb + rnd) >> s
                return out.clamp(-128, 127).to(torch.int8)
            return residual
        if isinstance(op, MaxPool):
            return lambda x: torch.nn.functional.max_pool2d(x.to(torch.int16).to(torch.float32),
                                                            op.kernel, op.stride).to(torch.int8)
        if isinstance(op, GlobalAvgPool):
            mult, shift = self._t(op.mult.astype(np.int64)), self._t(op.shift.astype(np.int64))
            return lambda x: self._requant(x.to(torch.int64).sum(dim=(2, 3)), mult, shift, -128,
                                           127, (1, -1))
        if isinstance(op, Flatten):
            return lambda x: x.reshape(x.shape[0], -1)
        raise TypeError(f"unknown op {type(op).__name__}")

    def __call__(self, x: np.ndarray) -> np.ndarray:
        t = self._t(x)
        with self.torch.no_grad():
            for f in self.fns:
                t = f(t)
        return t.cpu().numpy()
