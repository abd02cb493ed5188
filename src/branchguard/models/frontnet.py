"""PULP-Frontnet (idsia-robotics/pulp-frontnet): the onboard fallback and the paper's baseline."""

from __future__ import annotations

import torch
from torch import nn

from branchguard.errors import BranchguardError
from branchguard.models.config import ModelConfig

# config -> (input height, input width, channels c, flattened features)
FRONTNET_CONFIGS = {
    "160x32": (96, 160, 32, 1920),
    "160x16": (96, 160, 16, 960),
    "80x32": (48, 80, 32, 768),
}


def _conv_bn_relu(in_c: int, out_c: int, stride: int) -> list[nn.Module]:
    return [nn.Conv2d(in_c, out_c, 3, stride, 1, bias=False), nn.BatchNorm2d(out_c),
            nn.ReLU(inplace=True)]


class Frontnet(nn.Module):
    """Conv5x5/2 + pool, then three (conv3x3/2, conv3x3/1) blocks, dropout, linear -> 4
    (x, y, z, phi), or 5 with ``visibility`` (the "subject in view" logit last)."""

    def __init__(self, config: str = "160x32", dropout: float = 0.5, visibility: bool = False):
        super().__init__()
        if config not in FRONTNET_CONFIGS:
            raise BranchguardError(
                f"unknown Frontnet config {config!r}: choose one of {', '.join(FRONTNET_CONFIGS)}")
        h, w, c, fc = FRONTNET_CONFIGS[config]
        mc = ModelConfig("frontnet", frontnet=config, visibility=visibility)
        self.config = mc.as_dict()
        self.input_shape = (1, h, w)
        self.features = nn.Sequential(
            nn.Conv2d(1, c, 5, 2, 2, bias=False), nn.BatchNorm2d(c), nn.ReLU(inplace=True),
            nn.MaxPool2d(2, 2),
            *_conv_bn_relu(c, c, 2), *_conv_bn_relu(c, c, 1),
            *_conv_bn_relu(c, 2 * c, 2), *_conv_bn_relu(2 * c, 2 * c, 1),
            *_conv_bn_relu(2 * c, 4 * c, 2), *_conv_bn_relu(4 * c, 4 * c, 1),
        )
        self.dropout = nn.Dropout(dropout)
        self.linear = nn.Linear(fc, mc.outputs)

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        return self.linear(self.dropout(self.features(x).flatten(1)))
