"""Float model shapes, stage composition, branch independence and cost accounting."""

import pytest
import torch

from branchguard.errors import BranchguardError
from branchguard.models import (
    FRONTNET_CONFIGS,
    Frontnet,
    MultiBranchMobileNetV2,
    summarize,
    valid_cut_pairs,
)
from branchguard.models.mobilenetv2 import (
    CUT_FEATURE_INDEX,
    FEATURES,
    _trunk_output_hw,
    _width_scale,
    budget_width,
    feature_macs,
)


def test_single_branch_is_mobilenetv2_at_any_cut():
    for trunk_cut, head_cut in [(0, 8), (3, 8), (2, 5), (6, 7)]:
        s = summarize(MultiBranchMobileNetV2(1, trunk_cut, head_cut))
        assert s["macs"]["total"] == pytest.approx(89.47e6, rel=1e-3)
        assert s["params"]["total"] == 2_228_420


def test_paper_trunk_at_cut_3():
    s = summarize(MultiBranchMobileNetV2(8, 3, 8))
    assert s["macs"]["trunk"] == pytest.approx(25.73e6, rel=1e-3)
    assert s["bytes"]["trunk_output"] == 7680
    assert s["bytes"]["input"] == 96 * 160


def test_budget_branches_keep_backbone_workload():
    for n in (2, 4, 8, 16):
        s = summarize(MultiBranchMobileNetV2(n, 3, 8))
        assert s["macs"]["backbone"] == pytest.approx(63.74e6, rel=0.02)
        assert s["macs"]["branch"] * n == s["macs"]["backbone"]


def test_split_branches_divide_channels():
    s = summarize(MultiBranchMobileNetV2(8, 3, 8, branch_width="split"))
    assert s["macs"]["backbone"] == pytest.approx(11.75e6, rel=1e-2)
    assert s["bytes"]["branches_output"] == 1280 * 15


def test_frontnet_costs():
    s = summarize(Frontnet("160x32"))
    assert 14.1e6 <= s["macs"]["total"] <= 14.7e6
    assert 300_000 <= s["params"]["total"] <= 310_000


@pytest.mark.parametrize("config", sorted(FRONTNET_CONFIGS))
def test_frontnet_shapes(config):
    net = Frontnet(config).eval()
    assert net(torch.zeros(2, *net.input_shape)).shape == (2, 4)


@pytest.mark.slow
@pytest.mark.parametrize("n", [1, 2, 8, 16])
def test_shapes_every_cut_pair(n):
    # every cut pair at N = 2; the branch count only widens the concatenation, so the other
    # N check the shallowest and the deepest split. Real CPU tensors at batch 1: the meta
    # device's Python decompositions made this test take minutes.
    pairs = valid_cut_pairs()
    for trunk_cut, head_cut in (pairs if n == 2 else [pairs[0], pairs[-1]]):
        model = MultiBranchMobileNetV2(n, trunk_cut, head_cut).eval()
        with torch.no_grad():
            t = model.trunk(torch.zeros(1, 1, 96, 160))
            assert t.shape[2:] == _trunk_output_hw(trunk_cut)
            b = model.run_branches(t)
            assert b.shape[1] == n * model.branch_channels
            assert model.head(b).shape == (1, 4)


def test_forward_is_head_of_concatenated_branches():
    torch.manual_seed(0)
    model = MultiBranchMobileNetV2(4, 2, 6).eval()
    x = torch.randn(3, 1, 96, 160)
    with torch.no_grad():
        t = model.trunk(x)
        expected = model.head(torch.cat([b(t) for b in model.branches], dim=1))
        assert torch.equal(model(x), expected)


def test_perturbing_one_branch_changes_only_that_branch():
    torch.manual_seed(1)
    model = MultiBranchMobileNetV2(4, 3, 8).eval()
    x = torch.randn(2, 1, 96, 160)
    with torch.no_grad():
        t = model.trunk(x)
        before = [b(t) for b in model.branches]
        for p in model.branches[2].parameters():
            p.add_(0.1)
        after = [b(t) for b in model.branches]
    for j in range(4):
        assert torch.equal(before[j], after[j]) == (j != 2)


def test_budget_width_search_matches_module_accounting():
    for n, trunk_cut, head_cut in [(8, 3, 8), (2, 0, 4), (16, 5, 7)]:
        k_t, k_h = CUT_FEATURE_INDEX[trunk_cut], CUT_FEATURE_INDEX[head_cut]
        scale = _width_scale(budget_width(n, trunk_cut, head_cut))
        table = feature_macs(k_t + 1, k_h, FEATURES[k_t][2], _trunk_output_hw(trunk_cut), scale)
        assert table == summarize(MultiBranchMobileNetV2(n, trunk_cut, head_cut))["macs"]["branch"]


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"branches": 8, "trunk_cut": 3, "head_cut": 3}, "must be after trunk cut"),
        ({"branches": 8, "trunk_cut": 5, "head_cut": 2}, "must be after trunk cut"),
        ({"branches": 8, "trunk_cut": 3, "head_cut": 9}, "head cut 9 is out of range"),
        ({"branches": 8, "trunk_cut": -1, "head_cut": 4}, "trunk cut -1 is out of range"),
        ({"branches": 0}, "positive integer"),
        ({"branches": 16, "trunk_cut": 0, "head_cut": 8, "branch_width": "split"},
         "do not divide by 16"),
        ({"branch_width": "wide"}, "unknown branch_width"),
    ],
)
def test_invalid_configurations_name_the_problem(kwargs, message):
    with pytest.raises(ValueError, match=message):
        MultiBranchMobileNetV2(**kwargs)


def test_unknown_frontnet_config():
    with pytest.raises(BranchguardError, match="unknown Frontnet config '96x96'"):
        Frontnet("96x96")
