"""Float PyTorch models: the multi-branch MobileNetV2 and PULP-Frontnet, with cost accounting."""

from branchguard.models.accounting import LayerCost, StageSummary, layer_costs, summarize
from branchguard.models.config import ModelConfig
from branchguard.models.frontnet import FRONTNET_CONFIGS, Frontnet
from branchguard.models.mobilenetv2 import (
    CUT_FEATURE_INDEX,
    INPUT_SHAPE,
    MultiBranchMobileNetV2,
    valid_cut_pairs,
)

__all__ = [
    "CUT_FEATURE_INDEX",
    "ModelConfig",
    "build_model",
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


def build_model(cfg: ModelConfig):
    """The float model a config describes (the config module knows no model class: the
    models import it, not the other way)."""
    if cfg.arch == "mbv2":
        return MultiBranchMobileNetV2(cfg.branches, cfg.trunk_cut, cfg.head_cut,
                                      cfg.branch_width, visibility=cfg.visibility)
    return Frontnet(cfg.frontnet, visibility=cfg.visibility)
