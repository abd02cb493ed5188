"""``int8`` backend (CPU): int8 x int8 -> int32 GEMMs plus fused Numba epilogues.

Every convolution that is a matrix product (1x1, and k x k through im2col) runs as
``torch._int_mm``: oneDNN's int8 GEMM (AVX512-VNNI or AMX where the CPU has them). Integer
sums are exact in any order and the int32 accumulator cannot overflow (spec section 4), so
any kernel oneDNN picks gives the spec's bits. Grouped layers (the N merged branches) run
one GEMM per group on a strided view of the NHWC activation; depthwise convolutions, the
requantization and the residual add are one-pass Numba kernels (engine/kernels.py), on the
float64 path where the plan (engine/prepare.py) has shown it exact, else on int64.
Activations stay NHWC int8 between layers; stages take and return NCHW like every backend.

Needs torch and numba; the engine imports without either and picks this backend only when
asked (``Engine(model, "int8")``).
"""

from __future__ import annotations

import numba
import numpy as np
from numpy.lib.stride_tricks import sliding_window_view

from branchguard.engine import kernels
from branchguard.engine.fast import requantize
from branchguard.engine.prepare import (
    F32_EXACT,
    ConvPlan,
    LinearPlan,
    MaxPoolPlan,
    Requant,
    ResidualPlan,
    StagePlan,
    visit,
)
from branchguard.errors import BranchguardError


def _rq_args(rq: Requant) -> tuple:
    return (rq.exact_float, rq.mf, rq.cf, rq.bias, rq.mult, rq.rounding, rq.shift, rq.lo,
            rq.hi)


def _gemm_conv(torch, p: ConvPlan):
    """1x1 (any stride) or k x k convolution as per-group int8 GEMMs."""
    op = p.op
    cout, cg, kh, kw = op.weight.shape
    groups, cog = op.groups, cout // op.groups
    (_, ho, wo), st, pad = p.out_shape, op.stride, op.padding
    # (G, K, Cout/G) with K ordered (i, j, c) to match the NHWC im2col below
    w = op.weight.reshape(groups, cog, cg, kh, kw).transpose(0, 3, 4, 2, 1)
    weights = [torch.from_numpy(np.array(w[g].reshape(kh * kw * cg, cog), order="C"))
               for g in range(groups)]
    args = _rq_args(p.requant)

    def conv(x):
        b, cin = x.shape[0], x.shape[3]
        if kh == 1 and kw == 1 and pad == 0:
            cols = x[:, ::st, ::st] if st > 1 else x
            cols = np.ascontiguousarray(cols).reshape(b * ho * wo, cin)
            per_group = [cols[:, g * cg:(g + 1) * cg] for g in range(groups)]
        else:
            xp = np.pad(x, ((0, 0), (pad, pad), (pad, pad), (0, 0))) if pad else x
            # (b, ho, wo, cin, kh, kw) -> per group (b*ho*wo, kh*kw*cg) in (i, j, c) order
            win = sliding_window_view(xp, (kh, kw), axis=(1, 2))[:, ::st, ::st][:, :ho, :wo]
            # np.array copies: the window view is read-only, and torch must get writable memory
            per_group = [np.array(
                win[:, :, :, g * cg:(g + 1) * cg].transpose(0, 1, 2, 4, 5, 3),
                order="C").reshape(b * ho * wo, kh * kw * cg) for g in range(groups)]
        rows = b * ho * wo
        acc = torch.empty((groups, rows, cog), dtype=torch.int32)
        for g, xg in enumerate(per_group):
            torch._int_mm(torch.from_numpy(xg), weights[g], out=acc[g])
        out = np.empty((b, ho, wo, groups * cog), np.int8)
        kernels.requant_groups(acc.numpy(), *args, out.reshape(rows, -1))
        return out
    return conv


def _depthwise(p: ConvPlan):
    op = p.op
    kh, kw = op.weight.shape[2:]
    if kh * kw * 16_256 >= F32_EXACT:  # the kernel sums in float32
        raise BranchguardError(f"a {kh}x{kw} depthwise kernel has no exact float32 sum")
    w = np.ascontiguousarray(op.weight[:, 0].transpose(1, 2, 0).astype(np.float32))
    args = _rq_args(p.requant)
    _, ho, wo = p.out_shape

    def depthwise(x):
        out = np.empty((x.shape[0], ho, wo, x.shape[3]), np.int8)
        kernels.depthwise(x, w, op.stride, op.padding, *args, out)
        return out
    return depthwise


def _residual(torch, p: ResidualPlan):
    body = [_compile(torch, b) for b in p.body]

    def residual(x):
        y = x
        for f in body:
            y = f(y)
        c = x.shape[-1]
        out = np.empty_like(x)
        if p.exact_float:
            kernels.residual(x.reshape(-1, c), y.reshape(-1, c), p.mx, p.mb, p.r, p.scale,
                             out.reshape(-1, c))
        else:
            v = (x.astype(np.int64) * p.mult_x + y.astype(np.int64) * p.mult_body
                 + p.rounding) >> p.shift
            out[...] = np.clip(v, -128, 127)
        return out
    return residual


def _maxpool(p: MaxPoolPlan):
    k, st = p.op.kernel, p.op.stride
    _, ho, wo = p.out_shape

    def maxpool(x):
        out = None
        for i in range(k):
            for j in range(k):
                v = x[:, i:i + st * (ho - 1) + 1:st, j:j + st * (wo - 1) + 1:st]
                out = v.copy() if out is None else np.maximum(out, v, out=out)
        return out
    return maxpool


def _flatten(x):
    if x.ndim == 4:  # the spec flattens in NCHW order
        x = x.transpose(0, 3, 1, 2)
    return np.ascontiguousarray(x).reshape(x.shape[0], -1)


def _linear(p: LinearPlan):
    from branchguard.engine.fast import compile_op

    return compile_op(p)  # (B, F) activations are the same in NHWC and NCHW


class _Kernels:
    """The NHWC kernel of each plan kind (prepare.visit); torch for the GEMMs."""

    def __init__(self, torch):
        self.torch = torch

    def conv(self, p):
        return _depthwise(p) if p.kind == "depthwise" else _gemm_conv(self.torch, p)

    def residual(self, p):
        return _residual(self.torch, p)

    def maxpool(self, p):
        return _maxpool(p)

    def gap(self, p):
        return lambda x: requantize(p.requant, x.reshape(x.shape[0], -1, x.shape[3]).sum(
            axis=1, dtype=np.int64))

    def flatten(self, p):
        return _flatten

    def linear(self, p):
        return _linear(p)


def _compile(torch, p):
    return visit(p, _Kernels(torch))


class Int8Stage:
    """A prepared stage on the int8 backend: NCHW in, NCHW (or (B, F)) out, with exactly
    ``threads`` threads for torch's GEMMs and Numba's kernels alike."""

    def __init__(self, plan: StagePlan, threads: int = 1):
        import torch

        self.torch, self.plan, self.threads = torch, plan, threads
        self.fns = [_compile(torch, p) for p in plan.ops]

    def __call__(self, x: np.ndarray) -> np.ndarray:
        # set both each call: starting Numba's thread pool can change torch's count
        numba.set_num_threads(min(self.threads, numba.config.NUMBA_NUM_THREADS))
        self.torch.set_num_threads(self.threads)
        x = x.transpose(0, 2, 3, 1) if x.ndim == 4 else x
        # a private, writable NHWC copy: torch must not wrap the caller's (maybe read-only) memory
        a = np.array(x, order="C", copy=True)
        with self.torch.no_grad():
            for f in self.fns:
                a = f(a)
        if a.ndim == 4:
            a = np.ascontiguousarray(a.transpose(0, 3, 1, 2))
        return a
