"""Per-channel activation scales: the integer ops of ptq.py, each channel on its own scale.

ptq.py gives each activation tensor one scale (its range over all channels). MobileNetV2's
channels differ widely in range, so most of a tensor's channels then use a few of the 255
levels: on the synth-6 MobileNetV2-8 the mean |q| is 6-16 and the branch outputs' 1-2.
Here each channel c of an activation gets its own scale ``s[c] = range[c] / 127``
(``range[c]`` as ptq.py finds a tensor's range, per channel), and each consumer folds its
input's scales into its float weights before they are quantized per output channel:

- convolution: ``w[o, i] * s_in[i]`` (``i`` the input channel that weight reads), so the
  accumulator's scale is the weight's per-output-channel scale alone;
- residual add: per-channel ``mult_x``, ``mult_body`` and ``shift`` (the spec has them
  per channel);
- max pool keeps its input's scales; global average pooling requantizes per channel;
- linear: the scale of each input feature (a channel's, repeated over its positions after
  a flatten) folded into the weights.

This is the scale folding of cross-layer equalization (Nagel et al., "Data-Free
Quantization Through Weight Equalization and Bias Correction", ICCV 2019, section 4.1)
taken to per-channel activation scales. The integer semantics (docs/integer-spec.md) are
untouched: requantization multipliers and shifts were per output channel already.

A channel's range is held to at least 1/256 of its tensor's widest channel's, so no
multiplier grows without bound on a channel calibration saw (nearly) dead.
"""

from __future__ import annotations

import numpy as np
import torch

from branchguard.engine.ops import Conv, Flatten, GlobalAvgPool, Linear, MaxPool, Residual
from branchguard.errors import BranchguardError
from branchguard.quant.ptq import (
    INPUT_SCALE,
    FConv,
    FGap,
    FLinear,
    FMaxPool,
    FResidual,
    _bias,
    _weights,
    multiplier_shift,
    residual_constants,
)

FLOOR = 1.0 / 256.0  # a channel's range at least this share of its tensor's widest channel's


def channel_scales(op) -> np.ndarray:
    """Per-channel output scales of a float op calibrated with record=True."""
    r = np.asarray(op.ranges, np.float64)
    if getattr(op, "act", None) == "relu6":
        r = np.minimum(r, 6.0)
    r = np.maximum(r, max(float(r.max()) * FLOOR, 1e-6))
    return r / 127.0


def _conv(op: FConv, s_in: np.ndarray, s_out: np.ndarray | None):
    w = op.weight.detach().numpy().astype(np.float64)
    cout, cg = w.shape[:2]
    groups_out = cout // op.groups
    cin = (np.arange(cout)[:, None] // groups_out) * cg + np.arange(cg)[None, :]
    w_eff = torch.from_numpy(w * s_in[cin][:, :, None, None])
    qw, sw = _weights(w_eff, op.bias, 1.0)
    s_out = channel_scales(op) if s_out is None else s_out
    mult, shift = multiplier_shift(sw / s_out)
    lo = 0 if op.act else -128
    return Conv(qw, _bias(op.bias, sw), mult, shift, op.stride, op.padding, op.groups, lo,
                127), s_out


def _residual(op: FResidual, s_in: np.ndarray, s_out: np.ndarray | None):
    body, s_body, _ = quantize_ops(op.body, s_in)
    s_out = channel_scales(op) if s_out is None else s_out
    return Residual(body, *residual_constants(s_in / s_out, s_body / s_out)), s_out


def quantize_ops(ops: list, s_in: np.ndarray, out_scales: np.ndarray | None = None
                 ) -> tuple[tuple, np.ndarray, dict]:
    """Integer ops for a float graph whose input channels have scales ``s_in``; returns
    (ops, the output's per-channel scales, extra: the final linear's ``out_scale``).
    ``out_scales`` replaces the last op's own scales."""
    out, extra = [], {}
    s_in = np.atleast_1d(np.asarray(s_in, np.float64))
    for idx, op in enumerate(ops):
        forced = out_scales if idx == len(ops) - 1 else None
        if isinstance(op, FConv):
            q, s_in = _conv(op, s_in, forced)
        elif isinstance(op, FResidual):
            q, s_in = _residual(op, s_in, forced)
        elif isinstance(op, FMaxPool):
            q = MaxPool(op.kernel, op.stride)
        elif isinstance(op, FGap):
            s_out = channel_scales(op) if forced is None else forced
            mult, shift = multiplier_shift(s_in / (op.hw * s_out))
            q, s_in = GlobalAvgPool(mult, shift), s_out
        elif isinstance(op, FLinear):
            if out and not isinstance(out[-1], (GlobalAvgPool, Flatten)):
                out.append(Flatten())
            w = op.weight.detach().numpy().astype(np.float64)
            s_feat = np.repeat(s_in, w.shape[1] // len(s_in))
            qw, sw = _weights(torch.from_numpy(w * s_feat[None, :]), op.bias, 1.0)
            q = Linear(qw, _bias(op.bias, sw), requant=False)
            extra["out_scale"], s_in = sw, np.full(len(sw), np.nan)
        else:
            raise BranchguardError(f"cannot quantize {type(op).__name__}")
        out.append(q)
    return tuple(out), s_in, extra


def input_scales() -> np.ndarray:
    return np.array([INPUT_SCALE])
