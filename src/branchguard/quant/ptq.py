"""Post-training quantization of a trained float model into the engine's integer ops.

Steps: fold BatchNorm into convolutions; run the float graph on calibration images to find
each activation's range; quantize weights per output channel; derive every multiplier and
shift as integers (docs/integer-spec.md). This module: the float graph, its calibration
and one activation scale per tensor (all branch outputs share one, so the head reads one
int8 tensor); perchannel.py: one scale per channel; quantize.py: the entry points.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import torch
from torch import nn
from torch.nn import functional as F

from branchguard.engine.ops import (
    BIAS_LIMIT,
    Conv,
    Flatten,
    GlobalAvgPool,
    Linear,
    MaxPool,
    Residual,
    Stage,
)
from branchguard.errors import BranchguardError

INPUT_SCALE = 1.0 / 128.0  # int8 input = uint8 - 128 (spec section 1)
PERCENTILE = 99.99          # activation range for outputs without a ReLU6 cap


# ---- float graph: the engine's op structure with float weights ---------------------------

@dataclass(eq=False)
class FConv:
    weight: torch.Tensor
    bias: torch.Tensor
    stride: int
    padding: int
    groups: int
    act: str | None           # "relu6", "relu" or None
    range: float = 0.0
    ranges: np.ndarray | None = None  # per channel (perchannel.py)


@dataclass(eq=False)
class FResidual:
    body: list
    range: float = 0.0
    ranges: np.ndarray | None = None  # per channel (perchannel.py)


@dataclass(eq=False)
class FMaxPool:
    kernel: int
    stride: int


@dataclass(eq=False)
class FGap:
    range: float = 0.0
    ranges: np.ndarray | None = None  # per channel (perchannel.py)
    hw: int = 0               # pooled positions, seen during calibration


@dataclass(eq=False)
class FLinear:
    weight: torch.Tensor
    bias: torch.Tensor
    final: bool
    range: float = 0.0


def _fold(conv: nn.Conv2d, bn: nn.BatchNorm2d) -> tuple[torch.Tensor, torch.Tensor]:
    std = torch.sqrt(bn.running_var.double() + bn.eps)
    gamma = bn.weight.double() / std
    w = conv.weight.double() * gamma[:, None, None, None]
    b = bn.bias.double() - bn.running_mean.double() * gamma
    if conv.bias is not None:
        b = b + conv.bias.double() * gamma
    return w, b


def _fconv(conv: nn.Conv2d, bn: nn.BatchNorm2d, act: str | None) -> FConv:
    w, b = _fold(conv, bn)
    return FConv(w, b, conv.stride[0], conv.padding[0], conv.groups, act)


def _graph_of_sequence(modules: list[nn.Module]) -> list:
    """Conv/BN/activation runs, MobileNetV2 blocks, pooling, linear -> float graph ops."""
    from branchguard.models.mobilenetv2 import InvertedResidual

    ops, i = [], 0
    while i < len(modules):
        m = modules[i]
        if isinstance(m, nn.Sequential):
            modules = modules[:i] + list(m) + modules[i + 1:]
            continue
        if isinstance(m, nn.Conv2d):
            bn = modules[i + 1]
            act = None
            if i + 2 < len(modules) and isinstance(modules[i + 2], nn.ReLU6):
                act = "relu6"
            elif i + 2 < len(modules) and isinstance(modules[i + 2], nn.ReLU):
                act = "relu"
            ops.append(_fconv(m, bn, act))
            i += 3 if act else 2
            continue
        if isinstance(m, InvertedResidual):
            body = _graph_of_sequence(list(m.conv))
            ops += [FResidual(body)] if m.use_res_connect else body
        elif isinstance(m, nn.MaxPool2d):
            ops.append(FMaxPool(int(m.kernel_size), int(m.stride)))
        elif isinstance(m, nn.AdaptiveAvgPool2d):
            ops.append(FGap())
        elif isinstance(m, nn.Linear):
            ops.append(FLinear(m.weight.double(), m.bias.double(), final=True))
        elif isinstance(m, (nn.Dropout, nn.Flatten)):
            pass
        else:
            raise BranchguardError(f"cannot quantize layer {type(m).__name__}")
        i += 1
    return ops


def _fforward(ops: list, x: torch.Tensor, record: bool, per_channel: bool = False
              ) -> torch.Tensor:
    """The float graph on ``x``; ``record``: widen each op's calibrated range (``range``,
    and with ``per_channel`` also ``ranges``, one per channel) by this batch's."""
    for op in ops:
        if isinstance(op, FConv):
            x = F.conv2d(x, op.weight, op.bias, op.stride, op.padding, 1, op.groups)
            if op.act == "relu6":
                x = x.clamp(0.0, 6.0)
            elif op.act == "relu":
                x = x.clamp_min(0.0)
        elif isinstance(op, FResidual):
            x = x + _fforward(op.body, x, record, per_channel)
        elif isinstance(op, FMaxPool):
            x = F.max_pool2d(x, op.kernel, op.stride)
        elif isinstance(op, FGap):
            op.hw = x.shape[2] * x.shape[3]
            x = x.mean(dim=(2, 3))
        elif isinstance(op, FLinear):
            x = x.flatten(1) @ op.weight.T + op.bias
        if record and hasattr(op, "range"):
            a = x.abs().flatten()
            if getattr(op, "act", None) == "relu6":
                r = float(a.max())
            else:
                sample = a[::max(1, len(a) // 1_000_000)].float()
                k = max(1, int(round(len(sample) * PERCENTILE / 100.0)))
                r = float(sample.kthvalue(k).values)
            op.range = max(op.range, r, 1e-6)
            if per_channel and not isinstance(op, FLinear):
                rc = _channel_ranges(x, getattr(op, "act", None) == "relu6")
                op.ranges = rc if op.ranges is None else np.maximum(op.ranges, rc)
    return x


def _channel_ranges(x: torch.Tensor, relu6: bool) -> np.ndarray:
    """Per channel (axis 1): the largest |value| after a ReLU6, else the PERCENTILE-th."""
    a = x.abs().transpose(0, 1).reshape(x.shape[1], -1)
    if relu6:
        return a.max(dim=1).values.double().numpy()
    a = a[:, ::max(1, a.shape[1] // 100_000)]
    k = max(1, int(round(a.shape[1] * PERCENTILE / 100.0)))
    return a.kthvalue(k, dim=1).values.double().numpy()


# ---- integer constants -------------------------------------------------------------------

def residual_constants(rx: np.ndarray, rb: np.ndarray
                       ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Per channel, a residual add's (mult_x, mult_b, shift): the two real factors (input
    scale / output scale, body scale / output scale) on one shift, the largest that keeps
    both multipliers below 2^31 (docs/integer-spec.md: residual add)."""
    mx, mb, sh = (np.zeros(len(rx), np.int64) for _ in range(3))
    for c, (x, b) in enumerate(zip(rx, rb, strict=True)):
        s = 31 - max(math.frexp(x)[1], math.frexp(b)[1])
        if max(round(x * 2**s), round(b * 2**s)) >= 2**31:
            s -= 1
        if not 1 <= s <= 62:
            raise BranchguardError(f"residual factors {x}, {b} out of range")
        mx[c], mb[c], sh[c] = round(x * 2**s), round(b * 2**s), s
    return mx, mb, sh


def multiplier_shift(real: np.ndarray, bits: int = 15) -> tuple[np.ndarray, np.ndarray]:
    """Integers (2^(bits-1) <= M < 2^bits, 1 <= S <= 62) with M / 2^S closest to ``real``.

    15-bit multipliers (relative error < 2^-15, far below int8 resolution) keep
    |acc| * M < 2^46, so the fast backends can requantize exactly in float64.
    """
    real = np.atleast_1d(np.asarray(real, np.float64))
    mult, shift = np.zeros(real.shape, np.int64), np.zeros(real.shape, np.int64)
    for k, r in enumerate(real):
        if not r > 0 or not math.isfinite(r):
            raise BranchguardError(f"requantization factor {r} must be positive and finite")
        m, e = math.frexp(r)
        q, s = int(round(m * 2**bits)), bits - e
        if q == 2**bits:
            q, s = q // 2, s - 1
        if s > 62:
            q, s = int(round(q / 2 ** (s - 62))), 62
        if s < 1:
            raise BranchguardError(f"requantization factor {r} is too large")
        mult[k], shift[k] = q, s
    return mult, shift


def _weights(w: torch.Tensor, b: torch.Tensor | None = None,
             s_in: float = 1.0) -> tuple[np.ndarray, np.ndarray]:
    """Per-output-channel int8 weights; a channel's scale grows if its bias would not fit."""
    w = w.detach().numpy().astype(np.float64)
    amax = np.abs(w.reshape(len(w), -1)).max(axis=1)
    scale = np.where(amax > 0, amax / 127.0, 1.0)
    if b is not None:
        scale = np.maximum(scale, np.abs(b.detach().numpy()) / (s_in * (BIAS_LIMIT - 1)))
    q = np.clip(np.rint(w / scale.reshape(-1, *([1] * (w.ndim - 1)))), -127, 127).astype(np.int8)
    return q, scale


def _bias(b: torch.Tensor, acc_scale: np.ndarray) -> np.ndarray:
    q = np.rint(b.detach().numpy().astype(np.float64) / acc_scale)
    return np.clip(q, -BIAS_LIMIT, BIAS_LIMIT).astype(np.int32)


def _act_scale(op) -> float:
    r = op.range
    if getattr(op, "act", None) == "relu6":
        r = min(r, 6.0)
    return r / 127.0


def _quantize_ops(ops: list, s_in: float, out_override: float | None = None,
                  in_channels: int = 0) -> tuple[tuple, float, dict]:
    """Integer ops for a float graph reading scale ``s_in``; returns (ops, s_out, extra)."""
    out, extra = [], {}
    for idx, op in enumerate(ops):
        last = idx == len(ops) - 1
        if isinstance(op, FConv):
            s_out = out_override if (last and out_override) else _act_scale(op)
            qw, sw = _weights(op.weight, op.bias, s_in)
            mult, shift = multiplier_shift(s_in * sw / s_out)
            lo = 0 if op.act else -128
            out.append(Conv(qw, _bias(op.bias, s_in * sw), mult, shift, op.stride, op.padding,
                            op.groups, lo, 127))
        elif isinstance(op, FResidual):
            body, s_body, _ = _quantize_ops(op.body, s_in)
            s_out = out_override if (last and out_override) else op.range / 127.0
            c = body[-1].weight.shape[0]      # one factor pair for every channel
            one = residual_constants(np.array([s_in / s_out]), np.array([s_body / s_out]))
            out.append(Residual(body, *(np.repeat(k, c) for k in one)))
        elif isinstance(op, FMaxPool):
            out.append(MaxPool(op.kernel, op.stride))
            s_out = s_in
        elif isinstance(op, FGap):
            s_out = out_override if (last and out_override) else op.range / 127.0
            c = _channels(out) if out else in_channels
            mult, shift = multiplier_shift(np.full(c, s_in / (op.hw * s_out)))
            out.append(GlobalAvgPool(mult, shift))
        elif isinstance(op, FLinear):
            if out and not isinstance(out[-1], (GlobalAvgPool, Flatten)):
                out.append(Flatten())
            qw, sw = _weights(op.weight, op.bias, s_in)
            out.append(Linear(qw, _bias(op.bias, s_in * sw), requant=False))
            extra["out_scale"] = s_in * sw
            s_out = float("nan")
        else:
            raise BranchguardError(f"cannot quantize {type(op).__name__}")
        s_in = s_out
    return tuple(out), s_in, extra


def _channels(ops: tuple | list) -> int:
    for op in reversed(ops):
        if isinstance(op, Conv):
            return op.weight.shape[0]
        if isinstance(op, Residual):
            return op.mult_x.shape[0]
    raise BranchguardError("global pooling without a preceding convolution")


def _shape_of(ops, in_shape):
    x = torch.zeros((1, *in_shape), dtype=torch.float64)
    return tuple(_fforward(ops, x, record=False).shape[1:])


def _stage(ops: tuple, in_shape, out_shape, out_dtype="int8") -> Stage:
    return Stage(ops, tuple(in_shape), tuple(out_shape), out_dtype)


def _calibration_input(images: np.ndarray) -> torch.Tensor:
    return (torch.from_numpy(images).double().unsqueeze(1) - 128.0) / 128.0
