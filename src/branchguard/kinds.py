"""Layer kinds: one definition for the cost accounting (models), the planner's device
profiles and the integer engine. Standard library only, so every package can import it."""

from __future__ import annotations

LAYER_KINDS = ("conv", "pointwise", "depthwise", "linear", "pool", "add")


def conv_kind(in_channels: int, out_channels: int, groups: int, kernel: tuple[int, int]) -> str:
    """``depthwise`` (one filter per channel: groups = in = out channels > 1), ``pointwise``
    (1x1, grouped or not) or ``conv`` (any other kernel, grouped or not)."""
    if groups > 1 and in_channels == groups and out_channels == groups:
        return "depthwise"
    if tuple(kernel) == (1, 1):
        return "pointwise"
    return "conv"


def layer_work(kind: str, macs: int, out_elements: int) -> int:
    """The work the latency model charges a layer (planner/profiles.py's rates are per unit
    of it): multiply-accumulates for convolutions and linear layers, output elements for
    pooling and residual adds. The one definition: the planner (float modules), the
    simulated flight's timing and the host calibration (integer plans) all call it."""
    if kind not in LAYER_KINDS:
        raise ValueError(f"unknown layer kind {kind!r}")
    return int(out_elements) if kind in ("pool", "add") else int(macs)
