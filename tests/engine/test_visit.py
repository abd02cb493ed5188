"""One dispatch on the plan kinds (engine/prepare.py visit): every backend, the C exporter and
the planner's work count handle every kind, and a kind one of them lacks fails by name."""

import pytest

from branchguard.engine.fast import _Kernels as FastKernels
from branchguard.engine.int8 import _Kernels as Int8Kernels
from branchguard.engine.native import NativeStage
from branchguard.engine.prepare import PLAN_KINDS, prepare, visit
from branchguard.engine.torch_backend import TorchStage
from branchguard.firmware.export import _Steps
from branchguard.planner.work import _Work


@pytest.mark.parametrize("visitor", [FastKernels, Int8Kernels, NativeStage, TorchStage,
                                     _Steps, _Work], ids=lambda v: v.__qualname__)
def test_every_visitor_has_a_case_for_every_plan_kind(visitor):
    assert all(callable(getattr(visitor, k, None)) for k in PLAN_KINDS)


def test_a_kind_without_a_case_fails_by_name(int_model):
    class NoGap:
        conv = linear = residual = maxpool = flatten = staticmethod(lambda p: p.visits)

    plans = prepare(int_model.head).ops + prepare(int_model.trunk).ops
    seen = {p.visits for p in plans}
    assert {"conv", "linear", "gap", "residual"} <= seen
    gap = next(p for p in plans if p.visits == "gap")
    with pytest.raises(TypeError, match="NoGap has no case for GapPlan"):
        visit(gap, NoGap)
    with pytest.raises(TypeError, match="has no case for object"):
        visit(object(), FastKernels)
    conv = next(p for p in plans if p.visits == "conv")
    assert visit(conv, NoGap) == "conv"
