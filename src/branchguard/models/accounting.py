"""MAC, parameter and tensor-size accounting measured on the modules by forward hooks.

Nothing here is a hand-kept table: every number comes from running the module on a
tensor of the right shape (on the meta device where the module is there, so no arithmetic
happens; on the CPU a forward pass of zeros, which is faster than the meta one).
"""

from __future__ import annotations

from dataclasses import asdict, dataclass

import torch
from torch import nn

from branchguard.kinds import conv_kind


@dataclass(frozen=True)
class LayerCost:
    """One arithmetic layer: its kind (one of LAYER_KINDS), MACs, parameters, shapes (CHW)."""

    name: str
    kind: str
    macs: int
    params: int
    in_shape: tuple[int, ...]
    out_shape: tuple[int, ...]


def layer_costs(module: nn.Module, in_shape: tuple[int, ...],
                device: str = "meta") -> list[LayerCost]:
    """Per-layer costs of ``module`` on one input of shape ``in_shape`` (C, H, W)."""
    return _measure(module, in_shape, device)[0]


def _measure(module: nn.Module, in_shape: tuple[int, ...],
             device: str) -> tuple[list[LayerCost], tuple[int, ...]]:
    """The layer costs and the output shape (CHW), from one forward pass (on the meta
    device a pass of a MobileNetV2 branch takes ~0.3 s: the planner makes dozens)."""
    costs: list[LayerCost] = []
    hooks = []

    def record(name: str):
        def hook(m: nn.Module, inputs, output):
            x = inputs[0]
            out = tuple(output.shape[1:])
            n_out = int(output[0].numel())
            params = sum(p.numel() for p in m.parameters(recurse=False))
            if isinstance(m, nn.Conv2d):
                k = m.kernel_size[0] * m.kernel_size[1] * (m.in_channels // m.groups)
                kind = conv_kind(m.in_channels, m.out_channels, m.groups, m.kernel_size)
                costs.append(LayerCost(name, kind, n_out * k, params,
                                       tuple(x.shape[1:]), out))
            elif isinstance(m, nn.Linear):
                costs.append(LayerCost(name, "linear", m.in_features * m.out_features, params,
                                       tuple(x.shape[1:]), out))
            elif isinstance(m, (nn.AdaptiveAvgPool2d, nn.MaxPool2d)):
                costs.append(LayerCost(name, "pool", 0, 0, tuple(x.shape[1:]), out))
            elif getattr(m, "use_res_connect", False):
                costs.append(LayerCost(f"{name}.add", "add", 0, 0, tuple(x.shape[1:]), out))
        return hook

    for name, m in module.named_modules():
        if isinstance(m, (nn.Conv2d, nn.Linear, nn.AdaptiveAvgPool2d, nn.MaxPool2d)) or \
                getattr(m, "use_res_connect", False):
            hooks.append(m.register_forward_hook(record(name)))
    try:
        with torch.no_grad():
            module.eval()
            out = module(torch.zeros((1, *in_shape), device=device))
    finally:
        for h in hooks:
            h.remove()
    return costs, tuple(out.shape[1:])


@dataclass(frozen=True)
class StageSummary:
    macs: int
    params: int
    in_shape: tuple[int, ...]
    out_shape: tuple[int, ...]
    layers: tuple[LayerCost, ...]


def _stage(module: nn.Module, in_shape: tuple[int, ...]) -> StageSummary:
    params = sum(p.numel() for p in module.parameters())
    layers, out = _measure_here(module, in_shape)
    return StageSummary(sum(c.macs for c in layers), params, in_shape, out, tuple(layers))


def _measure_here(module: nn.Module, in_shape: tuple[int, ...]):
    """On the module's own device: a module on the meta device costs no arithmetic, one on
    the CPU a forward pass of zeros (a few ms for these networks, faster than a meta pass);
    one on a GPU is measured on a meta copy. The module's train/eval mode is kept."""
    import copy

    device = next((p.device.type for p in module.parameters()), "meta")
    if device not in ("meta", "cpu"):
        module, device = copy.deepcopy(module).to("meta"), "meta"
    training = module.training
    try:
        return _measure(module, in_shape, device)
    finally:
        module.train(training)


def _nbytes(shape: tuple[int, ...]) -> int:
    n = 1
    for s in shape:
        n *= s
    return n


def summarize(model: nn.Module) -> dict:
    """JSON-ready cost summary of a MultiBranchMobileNetV2 or a Frontnet (int8 tensor bytes)."""
    from branchguard.models.frontnet import Frontnet

    if isinstance(model, Frontnet):
        stage = _stage(model, model.input_shape)
        return {**model.config, "macs": {"total": stage.macs}, "params": {"total": stage.params},
                "bytes": {"input": _nbytes(model.input_shape)},
                "layers": [asdict(c) for c in stage.layers]}
    from branchguard.models.mobilenetv2 import INPUT_SHAPE

    trunk = _stage(model.trunk, INPUT_SHAPE)
    branch = _stage(model.branches[0], trunk.out_shape)
    n = model.num_branches
    head_in = (n * branch.out_shape[0], *branch.out_shape[1:])
    head = _stage(model.head, head_in)
    backbone_macs, backbone_params = n * branch.macs, n * branch.params
    return {
        **model.config,
        "macs": {"trunk": trunk.macs, "branch": branch.macs, "backbone": backbone_macs,
                 "head": head.macs, "total": trunk.macs + backbone_macs + head.macs},
        "params": {"trunk": trunk.params, "branch": branch.params, "backbone": backbone_params,
                   "head": head.params, "total": trunk.params + backbone_params + head.params},
        "bytes": {"input": _nbytes(INPUT_SHAPE), "trunk_output": _nbytes(trunk.out_shape),
                  "branch_output": _nbytes(branch.out_shape),
                  "branches_output": n * _nbytes(branch.out_shape)},
        "shapes": {"trunk_output": list(trunk.out_shape), "branch_output": list(branch.out_shape)},
        "layers": {"trunk": [asdict(c) for c in trunk.layers],
                   "branch": [asdict(c) for c in branch.layers],
                   "head": [asdict(c) for c in head.layers]},
    }
