"""The quantizer's entry points: a trained MultiBranchMobileNetV2 (and a Frontnet) -> an
IntegerModel, with one activation scale per tensor (ptq.py) or per channel (perchannel.py)."""

from __future__ import annotations

import numpy as np
import torch
from torch import nn

from branchguard.engine.model import IntegerModel
from branchguard.errors import BranchguardError
from branchguard.quant import perchannel as pc
from branchguard.quant.ptq import (
    INPUT_SCALE,
    FConv,
    _act_scale,
    _calibration_input,
    _fforward,
    _graph_of_sequence,
    _quantize_ops,
    _shape_of,
    _stage,
)

ACTIVATIONS = ("per-tensor", "per-channel")  # activation scales: quantize --activations


def quantize_mbv2(model: nn.Module, images: np.ndarray, batch: int = 32,
                  activations: str = "per-tensor") -> dict:
    """Integer trunk, branches and head of a MultiBranchMobileNetV2 (eval mode); with
    ``activations="per-channel"`` every activation's channels on their own scales
    (perchannel.py)."""
    model = model.eval()
    per_channel = activations == "per-channel"
    trunk = _graph_of_sequence(list(model.trunk))
    branches = [_graph_of_sequence(list(b)) for b in model.branches]
    head = _graph_of_sequence(list(model.head.features) + [model.head.pool, model.head.linear])
    with torch.no_grad():
        for s in range(0, len(images), batch):
            x = _calibration_input(images[s:s + batch])
            t = _fforward(trunk, x, True, per_channel)
            outs = [_fforward(b, t, True, per_channel) for b in branches]
            _fforward(head, torch.cat(outs, 1), True, per_channel)
    in_shape = (1, *images.shape[1:])
    t_shape = _shape_of(trunk, in_shape)
    b_shape = _shape_of(branches[0], t_shape)
    head_in = (len(branches) * b_shape[0], *b_shape[1:])
    if per_channel:
        q_trunk, s_t, _ = pc.quantize_ops(trunk, pc.input_scales())
        qb = [pc.quantize_ops(b, s_t) for b in branches]
        q_head, _, extra = pc.quantize_ops(head, np.concatenate([b[1] for b in qb]))
        q_branches = [b[0] for b in qb]
    else:
        q_trunk, s_t, _ = _quantize_ops(trunk, INPUT_SCALE)
        # one shared scale for every branch output, so the concatenation is one tensor
        s_b = max(_act_scale(b[-1]) if isinstance(b[-1], FConv) else b[-1].range / 127.0
                  for b in branches)
        q_branches = [_quantize_ops(b, s_t, out_override=s_b)[0] for b in branches]
        q_head, _, extra = _quantize_ops(head, s_b, in_channels=head_in[0])
    return {"trunk": _stage(q_trunk, in_shape, t_shape),
            "branches": [_stage(b, t_shape, b_shape) for b in q_branches],
            "head": _stage(q_head, head_in, (model.head.linear.out_features,), "int32"),
            "head_scale": extra["out_scale"]}


def quantize_frontnet(model: nn.Module, images: np.ndarray, batch: int = 64,
                      activations: str = "per-tensor") -> dict:
    model = model.eval()
    ops = _graph_of_sequence(list(model.features) + [model.linear])
    with torch.no_grad():
        for s in range(0, len(images), batch):
            _fforward(ops, _calibration_input(images[s:s + batch]), True,
                      activations == "per-channel")
    if activations == "per-channel":
        q, _, extra = pc.quantize_ops(ops, pc.input_scales())
    else:
        q, _, extra = _quantize_ops(ops, INPUT_SCALE)
    return {"fallback": _stage(q, (1, *images.shape[1:]), (model.linear.out_features,), "int32"),
            "fallback_scale": extra["out_scale"]}


def quantize_models(split_model: nn.Module, fallback: nn.Module | None, calib: np.ndarray,
                    config: dict, extra: dict | None = None,
                    activations: str = "per-tensor") -> IntegerModel:
    """IntegerModel from a float MultiBranchMobileNetV2 and (optionally) a Frontnet;
    ``activations``: one scale per activation tensor ("per-tensor") or per channel."""
    if calib.ndim != 3 or calib.dtype != np.uint8 or len(calib) == 0:
        raise BranchguardError("calibration images must be a non-empty uint8 (n, H, W) array")
    if activations not in ACTIVATIONS:
        raise BranchguardError(f"activations must be one of {', '.join(ACTIVATIONS)}, "
                               f"got {activations!r}")
    parts = quantize_mbv2(split_model, calib, activations=activations)
    fb = quantize_frontnet(fallback, calib, activations=activations) \
        if fallback is not None else {}
    return IntegerModel(config=config, trunk=parts["trunk"], branches=parts["branches"],
                        head=parts["head"], head_scale=np.asarray(parts["head_scale"], np.float64),
                        fallback=fb.get("fallback"),
                        fallback_scale=None if not fb else np.asarray(fb["fallback_scale"],
                                                                      np.float64),
                        extra=extra or {})
