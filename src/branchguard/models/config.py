"""One model configuration for every float model (nanoGPT's GPTConfig pattern): built from
CLI options or a training config, saved in each checkpoint as ``as_dict()`` and read back with
``from_dict``; the same dict is the ``config`` of the integer model file."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

from branchguard.errors import BranchguardError

Arch = Literal["mbv2", "frontnet"]
BranchWidth = Literal["budget", "split"]
ARCHS = ("mbv2", "frontnet")
BRANCH_WIDTHS = ("budget", "split")


@dataclass(frozen=True)
class ModelConfig:
    arch: Arch = "mbv2"
    branches: int = 8                   # mbv2: N branches
    trunk_cut: int = 3                  # mbv2: cut IDs (docs/models.md)
    head_cut: int = 8
    branch_width: BranchWidth = "budget"  # mbv2: budget (~1/N of the MACs each) or split (C/N)
    frontnet: str = "160x32"            # frontnet: input and width configuration
    visibility: bool = False            # a fifth output: the "subject in view" logit

    def __post_init__(self) -> None:
        if self.arch not in ARCHS:
            raise BranchguardError(f"unknown arch {self.arch!r}: choose mbv2 or frontnet")
        if self.branch_width not in BRANCH_WIDTHS:
            raise BranchguardError(f"unknown branch_width {self.branch_width!r}: choose one "
                                   f"of {', '.join(BRANCH_WIDTHS)}")

    def as_dict(self) -> dict:
        """What a checkpoint and a model file store: only the fields of this architecture."""
        if self.arch == "mbv2":
            d = {"arch": "mbv2", "branches": self.branches, "trunk_cut": self.trunk_cut,
                 "head_cut": self.head_cut, "branch_width": self.branch_width}
        else:
            d = {"arch": "frontnet", "config": self.frontnet}
        if self.visibility:  # only then: a 4-output model's dict (and fingerprint) is as before
            d["visibility"] = True
        return d

    @property
    def outputs(self) -> int:
        """x, y, z, phi, and the visibility logit where the model has it."""
        return 5 if self.visibility else 4

    @classmethod
    def from_dict(cls, d: dict) -> ModelConfig:
        d = dict(d)
        arch = d.pop("arch", None)
        visibility = d.pop("visibility", False)
        if not isinstance(visibility, bool):
            raise BranchguardError(f"model config visibility must be true or false, got "
                                   f"{visibility!r}")
        if arch == "frontnet":
            unknown = set(d) - {"config"}
            if unknown:
                raise BranchguardError(f"unknown model config keys {sorted(unknown)}")
            return cls("frontnet", frontnet=d.pop("config", "160x32"), visibility=visibility)
        if arch != "mbv2":
            raise BranchguardError(f"unknown arch {arch!r}: choose mbv2 or frontnet")
        unknown = set(d) - {"branches", "trunk_cut", "head_cut", "branch_width"}
        if unknown:
            raise BranchguardError(f"unknown model config keys {sorted(unknown)}")
        return cls("mbv2", **d, visibility=visibility)
