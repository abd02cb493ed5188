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
