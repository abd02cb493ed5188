"""Float PyTorch models: the multi-branch MobileNetV2 and PULP-Frontnet, with cost accounting."""

from branchguard.models.accounting import LayerCost, StageSummary, layer_costs, summarize
from branchguard.models.frontnet import FRONTNET_CONFIGS, Frontnet
from branchguard.models.mobilenetv2 import (
    CUT_FEATURE_INDEX,
    INPUT_SHAPE,
    MultiBranchMobileNetV2,
    valid_cut_pairs,
)

__all__ = [
    "CUT_FEATURE_INDEX",
    "FRONTNET_CONFIGS",
    "INPUT_SHAPE",
    "Frontnet",
    "LayerCost",
    "MultiBranchMobileNetV2",
    "StageSummary",
    "layer_costs",
    "summarize",
    "valid_cut_pairs",
]
