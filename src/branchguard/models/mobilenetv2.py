"""Multi-branch MobileNetV2 on a 1x96x160 grayscale image: trunk -> N branches -> head.

Cut IDs 0..8 name block boundaries (docs/models.md): ID i ends after ``features[k]`` with
k = CUT_FEATURE_INDEX[i]. The trunk is features[0..k_trunk], every branch is a narrowed copy
of features[k_trunk+1..k_head], and the head is the rest at full width plus pooling and the
linear layer. With one branch the network is exactly torchvision's MobileNetV2 (1-channel stem).
"""

from __future__ import annotations

import functools
from collections.abc import Callable

import torch
from torch import nn

from branchguard.errors import BranchguardError
from branchguard.models.config import ModelConfig

INPUT_SHAPE = (1, 96, 160)
OUTPUTS = 4
# (t, c, n, s): expansion, output channels, repeats, stride of the first repeat.
BLOCK_SETTING = ((1, 16, 1, 1), (6, 24, 2, 2), (6, 32, 3, 2), (6, 64, 4, 2),
                 (6, 96, 3, 1), (6, 160, 3, 2), (6, 320, 1, 1))
STEM_CHANNELS = 32
LAST_CHANNELS = 1280
# Cut ID -> index of the last feature before the cut: after the stem, after the first block
# of each group, after the final 1x1 conv. Reproduces the paper's 25.7 MMAC trunk at ID 3.
CUT_FEATURE_INDEX = (0, 1, 2, 4, 7, 11, 14, 17, 18)
# Budget-mode channel counts are multiples of this, so branches keep SIMD-friendly widths.
CHANNEL_DIVISOR = 4


def _feature_table() -> list[tuple[str, int, int, int, int]]:
    """One row per features[k]: (kind, in_channels, out_channels, stride, expansion)."""
    rows = [("stem", INPUT_SHAPE[0], STEM_CHANNELS, 2, 1)]
    in_c = STEM_CHANNELS
    for t, c, n, s in BLOCK_SETTING:
        for i in range(n):
            rows.append(("block", in_c, c, s if i == 0 else 1, t))
            in_c = c
    rows.append(("last", in_c, LAST_CHANNELS, 1, 1))
    return rows


FEATURES = _feature_table()


def valid_cut_pairs() -> list[tuple[int, int]]:
    """Every (trunk_cut, head_cut) with 0 <= trunk_cut < head_cut <= 8."""
    n = len(CUT_FEATURE_INDEX)
    return [(i, j) for i in range(n) for j in range(i + 1, n)]


class ConvBNReLU6(nn.Sequential):
    def __init__(self, in_c: int, out_c: int, kernel: int = 3, stride: int = 1, groups: int = 1):
        super().__init__(
            nn.Conv2d(in_c, out_c, kernel, stride, (kernel - 1) // 2, groups=groups, bias=False),
            nn.BatchNorm2d(out_c),
            nn.ReLU6(inplace=True),
        )


class InvertedResidual(nn.Module):
    """MobileNetV2 block; the shortcut exists only where input and output shapes agree."""

    def __init__(self, in_c: int, hidden: int, out_c: int, stride: int, expand: bool):
        super().__init__()
        self.use_res_connect = stride == 1 and in_c == out_c
        layers: list[nn.Module] = []
        if expand:
            layers.append(ConvBNReLU6(in_c, hidden, kernel=1))  # pw
        layers += [
            ConvBNReLU6(hidden, hidden, stride=stride, groups=hidden),  # dw
            nn.Conv2d(hidden, out_c, 1, 1, 0, bias=False),  # pw-linear
            nn.BatchNorm2d(out_c),
        ]
        self.conv = nn.Sequential(*layers)

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        y = self.conv(x)
        return x + y if self.use_res_connect else y


def _build_features(first: int, last: int, in_c: int, scale: Callable[[int], int]) -> nn.Sequential:
    """features[first..last] reading ``in_c`` channels, every width passed through ``scale``."""
    layers: list[nn.Module] = []
    for kind, orig_in, orig_out, stride, t in FEATURES[first:last + 1]:
        out_c = scale(orig_out)
        if kind == "stem":
            layers.append(ConvBNReLU6(in_c, out_c, stride=stride))
        elif kind == "last":
            layers.append(ConvBNReLU6(in_c, out_c, kernel=1))
        else:
            hidden = scale(orig_in * t)
            layers.append(InvertedResidual(in_c, hidden, out_c, stride,
                                           expand=t != 1 or in_c != hidden))
        in_c = out_c
    return nn.Sequential(*layers)


class Head(nn.Module):
    """Full-width features after the head cut, global average pooling, dropout, linear."""

    def __init__(self, first: int, in_c: int, dropout: float = 0.2, outputs: int = OUTPUTS):
        super().__init__()
        self.features = _build_features(first, len(FEATURES) - 1, in_c, lambda c: c)
        out_c = LAST_CHANNELS if first < len(FEATURES) else in_c
        self.pool = nn.AdaptiveAvgPool2d(1)
        self.dropout = nn.Dropout(dropout)
        self.linear = nn.Linear(out_c, outputs)

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        x = self.pool(self.features(x)).flatten(1)
        return self.linear(self.dropout(x))


def _check_config(branches: int, trunk_cut: int, head_cut: int, branch_width: str) -> None:
    last = len(CUT_FEATURE_INDEX) - 1
    if not isinstance(branches, int) or branches < 1:
        raise BranchguardError(f"branches must be a positive integer, got {branches!r}")
    if not 0 <= trunk_cut < last:
        raise BranchguardError(
            f"trunk cut {trunk_cut} is out of range: valid IDs are 0..{last - 1}")
    if not 0 < head_cut <= last:
        raise BranchguardError(f"head cut {head_cut} is out of range: valid IDs are 1..{last}")
    if head_cut <= trunk_cut:
        raise BranchguardError(
            f"head cut {head_cut} must be after trunk cut {trunk_cut} (head_cut > trunk_cut)")
    ModelConfig(branch_width=branch_width)  # one place checks the choice


def _split_scale(branches: int, first: int, last: int) -> Callable[[int], int]:
    for _, orig_in, orig_out, _, t in FEATURES[first:last + 1]:
        for c in (orig_out, orig_in * t):
            if c % branches:
                raise BranchguardError(
                    f"branch_width 'split' needs {branches} branches to divide every channel "
                    f"count of the backbone, but {c} channels do not divide by {branches}; "
                    "use branch_width='budget' or another N")
    return lambda c: c // branches


def _width_scale(width: float) -> Callable[[int], int]:
    def scale(c: int) -> int:
        return max(CHANNEL_DIVISOR, int(round(c * width / CHANNEL_DIVISOR)) * CHANNEL_DIVISOR)
    return scale


def feature_macs(first: int, last: int, in_c: int, in_hw: tuple[int, int],
                 scale: Callable[[int], int]) -> int:
    """MACs of what ``_build_features`` builds, from the table alone.

    Used only to choose budget widths quickly; reported costs always come from hooks on the
    real modules (models.accounting), and a test holds the two equal.
    """
    h, w = in_hw
    macs = 0
    for kind, orig_in, orig_out, stride, t in FEATURES[first:last + 1]:
        out_c = scale(orig_out)
        oh, ow = (h + stride - 1) // stride, (w + stride - 1) // stride
        if kind == "stem":
            macs += oh * ow * out_c * in_c * 9
        elif kind == "last":
            macs += h * w * out_c * in_c
        else:
            hidden = scale(orig_in * t)
            if t != 1 or in_c != hidden:
                macs += h * w * hidden * in_c  # pw
            macs += oh * ow * hidden * 9  # dw
            macs += oh * ow * out_c * hidden  # pw-linear
        in_c, h, w = out_c, oh, ow
    return macs


@functools.cache
def budget_width(branches: int, trunk_cut: int, head_cut: int) -> float:
    """Width multiplier giving each branch about 1/N of the single-branch backbone's MACs."""
    first, last = CUT_FEATURE_INDEX[trunk_cut] + 1, CUT_FEATURE_INDEX[head_cut]
    in_c = FEATURES[first - 1][2]
    in_hw = _trunk_output_hw(trunk_cut)
    target = feature_macs(first, last, in_c, in_hw, lambda c: c) / branches
    if branches == 1:
        return 1.0
    lo, hi = 0.0, 1.0
    for _ in range(24):
        mid = (lo + hi) / 2
        if feature_macs(first, last, in_c, in_hw, _width_scale(mid)) < target:
            lo = mid
        else:
            hi = mid
    candidates = (lo, hi)
    return min(candidates, key=lambda w: abs(
        feature_macs(first, last, in_c, in_hw, _width_scale(w)) - target))


def _trunk_output_hw(trunk_cut: int) -> tuple[int, int]:
    h, w = INPUT_SHAPE[1:]
    for _, _, _, stride, _ in FEATURES[:CUT_FEATURE_INDEX[trunk_cut] + 1]:
        h, w = (h + stride - 1) // stride, (w + stride - 1) // stride
    return h, w


class MultiBranchMobileNetV2(nn.Module):
    """MobileNetV2 whose backbone between two cut points is N independent branches.

    Shapes: x (B, 1, 96, 160) -> trunk T (B, C_T, H_T, W_T) -> each branch (B, C_B, H_B, W_B)
    -> head reads (B, N*C_B, H_B, W_B) -> (B, 4) as (x, y, z, phi); with ``visibility``
    (B, 5), the "subject in view" logit last.
    branch_width "budget" (default) narrows each branch to ~1/N of the backbone's MACs;
    "split" divides every channel count by N (the paper's example).
    """

    def __init__(self, branches: int = 8, trunk_cut: int = 3, head_cut: int = 8,
                 branch_width: str = "budget", dropout: float = 0.2, visibility: bool = False):
        super().__init__()
        _check_config(branches, trunk_cut, head_cut, branch_width)
        mc = ModelConfig("mbv2", branches, trunk_cut, head_cut, branch_width,
                         visibility=visibility)
        self.config = mc.as_dict()
        self.num_branches, self.trunk_cut, self.head_cut = branches, trunk_cut, head_cut
        self.branch_width = branch_width
        k_trunk, k_head = CUT_FEATURE_INDEX[trunk_cut], CUT_FEATURE_INDEX[head_cut]
        self.trunk = _build_features(0, k_trunk, INPUT_SHAPE[0], lambda c: c)
        trunk_c = FEATURES[k_trunk][2]
        if branch_width == "split":
            scale = _split_scale(branches, k_trunk + 1, k_head)
        else:
            scale = _width_scale(budget_width(branches, trunk_cut, head_cut))
        self.branches = nn.ModuleList(
            _build_features(k_trunk + 1, k_head, trunk_c, scale) for _ in range(branches))
        self.branch_channels = scale(FEATURES[k_head][2])
        self.head = Head(k_head + 1, branches * self.branch_channels, dropout, mc.outputs)

    def run_branches(self, t: torch.Tensor) -> torch.Tensor:
        """Channel concatenation of every branch's output on the same trunk tensor."""
        return torch.cat([branch(t) for branch in self.branches], dim=1)

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        return self.head(self.run_branches(self.trunk(x)))
