"""Optional torch backend (CPU or CUDA) for fog servers; exact like ``fast``.

On the CPU, convolutions whose plan allows float32 (every partial sum below 2^24) are
``torch.nn.functional.conv2d`` in float32 on integer values: oneDNN's direct convolution
accumulates products of integers, so the result is the exact integer in any summation
order. Other layers, and every layer on CUDA (where cuDNN may choose Winograd or FFT
algorithms, which are not exact), run as unfold + matmul in float64 with TF32 off.
Requantization and the residual add run in float64 where the plan's ``exact_float`` says so,
else in int64 as the reference.
"""

from __future__ import annotations

import re

import numpy as np

from branchguard.engine.prepare import (
    ConvPlan,
    LinearPlan,
    Requant,
    ResidualPlan,
    StagePlan,
    visit,
)
from branchguard.errors import BranchguardError


def _torch():
    import torch

    torch.backends.cuda.matmul.allow_tf32 = False
    torch.backends.cudnn.allow_tf32 = False
    return torch


def check_device_name(device: str) -> None:
    if not (device in ("cpu", "cuda") or re.fullmatch(r"cuda:\d+", device)):
        raise BranchguardError(f"device must be cpu, cuda or cuda:N, got {device!r}")


def check_device(device: str) -> None:
    """``cpu``, or a CUDA device this torch build can use (one line, not a traceback)."""
    check_device_name(device)
    if device == "cpu":
        return
    torch = _torch()
    if not torch.cuda.is_available():
        raise BranchguardError(f"device {device}: this torch ({torch.__version__}) sees no CUDA "
                               f"device")
    index = int(device.partition(":")[2] or 0)
    if index >= torch.cuda.device_count():
        raise BranchguardError(f"device {device}: only {torch.cuda.device_count()} CUDA "
                               f"device(s) here")


class TorchStage:
    def __init__(self, plan: StagePlan, device: str = "cpu", threads: int = 1):
        self.torch, self.device, self.plan = _torch(), device, plan
        if device == "cpu":
            self.torch.set_num_threads(threads)
        self.fns = [self._compile(p) for p in plan.ops]

    def _t(self, a: np.ndarray, dtype=None, ndim: int = 0):
        t = self.torch.from_numpy(np.ascontiguousarray(a)).to(self.device)
        if ndim:  # per-channel constants along axis 1 of an ndim-D tensor
            t = t.reshape((1, -1) + (1,) * (ndim - 2))
        return t if dtype is None else t.to(dtype)

    def _requant(self, rq: Requant, ndim: int):
        torch = self.torch
        f64, i64 = torch.float64, torch.int64
        if rq.exact_float:
            bias, m, r, scale = (self._t(a, f64, ndim) for a in (rq.bias, rq.m, rq.r, rq.scale))

            def requant(acc):
                v = acc.to(f64) + bias
                return torch.addcmul(r, v, m).mul_(scale).floor_().clamp_(rq.lo, rq.hi).to(
                    torch.int8)
        else:
            bias, m, rnd, s = (self._t(a, i64, ndim) for a in (rq.bias, rq.mult, rq.rounding,
                                                               rq.shift))

            def requant(acc):
                v = acc.round().to(i64) if acc.is_floating_point() else acc.to(i64)
                return (((v + bias) * m + rnd) >> s).clamp_(rq.lo, rq.hi).to(torch.int8)
        return requant

    def conv(self, p: ConvPlan):
        torch = self.torch
        F = torch.nn.functional
        op = p.op
        cout, cg, kh, kw = op.weight.shape
        g, st, pad = op.groups, op.stride, op.padding
        (_, ho, wo) = p.out_shape
        rq = self._requant(p.requant, 4)
        if self.device == "cpu" and p.gemm_dtype is np.float32:
            w = self._t(op.weight, torch.float32)
            return lambda x: rq(F.conv2d(x.to(torch.float32), w, None, st, pad, 1, g))
        w = self._t(op.weight.reshape(g, cout // g, cg * kh * kw), torch.float64)

        def conv(x):
            b = x.shape[0]
            cols = F.unfold(x.to(torch.float64), (kh, kw), padding=pad, stride=st)
            cols = cols.reshape(b, g, cg * kh * kw, ho * wo).permute(1, 2, 0, 3).reshape(
                g, cg * kh * kw, b * ho * wo)
            return rq(torch.bmm(w, cols).reshape(cout, b, ho, wo).permute(1, 0, 2, 3))
        return conv

    def linear(self, p: LinearPlan):
        torch = self.torch
        dt = torch.float32 if p.gemm_dtype is np.float32 else torch.float64
        wt = self._t(p.op.weight.T, dt)
        if p.requant is None:  # the final layer: the int32 accumulator itself
            bias = self._t(p.bias)
            return lambda x: ((x.to(dt) @ wt).round().to(torch.int64) + bias).to(torch.int32)
        rq = self._requant(p.requant, 2)
        return lambda x: rq(x.to(dt) @ wt)

    def residual(self, p: ResidualPlan):
        torch = self.torch
        body = [self._compile(b) for b in p.body]
        if p.exact_float:
            mx, mb, r, scale = (self._t(a, torch.float64, 4) for a in (p.mx, p.mb, p.r,
                                                                         p.scale))

            def add(x, y):
                v = torch.addcmul(r, x.to(torch.float64), mx)
                return torch.addcmul(v, y.to(torch.float64), mb).mul_(scale).floor_()
        else:
            mx, mb, rnd, s = (self._t(a, torch.int64, 4) for a in (p.mult_x, p.mult_body,
                                                                   p.rounding, p.shift))

            def add(x, y):
                return (x.to(torch.int64) * mx + y.to(torch.int64) * mb + rnd) >> s

        def residual(x):
            y = x
            for f in body:
                y = f(y)
            return add(x, y).clamp_(-128, 127).to(torch.int8)
        return residual

    def maxpool(self, p):
        torch = self.torch
        return lambda x: torch.nn.functional.max_pool2d(x.to(torch.float32), p.op.kernel,
                                                        p.op.stride).to(torch.int8)

    def gap(self, p):
        rq = self._requant(p.requant, 2)
        return lambda x: rq(x.to(self.torch.int64).sum(dim=(2, 3)))

    def flatten(self, p):
        return lambda x: x.reshape(x.shape[0], -1)

    def _compile(self, p):
        """The stage is the visitor of its plans (prepare.visit): conv, linear, residual,
        maxpool, gap, flatten each turn one plan into a function of a torch tensor."""
        return visit(p, self)

    def __call__(self, x: np.ndarray) -> np.ndarray:
        t = self._t(x)
        with self.torch.no_grad():
            for f in self.fns:
                t = f(t)
        return t.cpu().numpy()
