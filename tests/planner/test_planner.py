"""The latency formula on hand-made profiles, the detection formula, profile validation."""

import pytest

from branchguard.detection import p_detect
from branchguard.errors import BranchguardError
from branchguard.planner.costmodel import StageCosts, evaluate, goal_search, grid
from branchguard.planner.profiles import (
    DeviceProfile,
    LinkProfile,
    device_from_dict,
    link_from_dict,
    load_device,
    load_link,
)

# 1 MAC per cycle at 1 MHz: 1,000 MACs = 1 ms; no overhead
DEV = DeviceProfile("unit", 1e6, dict.fromkeys(("conv", "pointwise", "depthwise", "linear",
                                                 "pool", "add"), 1.0))
COSTS = StageCosts(4, 3, 8, (("conv", 10_000),), (("pointwise", 5_000),), (("linear", 1_000),),
                   trunk_bytes=1_000, branch_bytes=500)


def test_link_dominates():
    slow = LinkProfile("slow", 8e5, 8e5, 0.010, 10**6)  # 100 kB/s, 10 ms per message
    r = evaluate(COSTS, 1, DEV, slow)
    assert r.trunk_ms == pytest.approx(10.0) and r.branch_ms == pytest.approx(5.0)
    assert r.tx_ms == pytest.approx(10 + 10.0)  # 1,000 B at 100 kB/s + latency
    assert r.rx_ms == pytest.approx(10 + 20.0)  # 4 x 500 B
    assert r.e2e_ms == pytest.approx(10 + (20 + 30) + 1)
    assert r.fps == pytest.approx(1000 / 61)


def test_branch_dominates():
    fast = LinkProfile("fast", 8e9, 8e9, 0.0, 10**6)
    r = evaluate(COSTS, 2, DEV, fast)
    assert r.branch_ms == pytest.approx(10.0)  # K = 2 branches of 5 ms
    assert r.e2e_ms == pytest.approx(10 + 10 + 1)


def test_packet_overhead_and_fog_time():
    link = LinkProfile("mtu", 8e6, 8e6, 0.0, 100, packet_overhead_bytes=10)
    assert link.seconds(1000, up=True) == pytest.approx(8 * (1000 + 10 * 10) / 8e6)
    r = evaluate(COSTS, 1, DEV, LinkProfile("fast", 8e9, 8e9, 0.0, 10**6), fog=DEV)
    assert r.fog_ms == pytest.approx(4 * 5.0)
    assert r.e2e_ms == pytest.approx(10 + 20 + 1, rel=1e-3)


def test_detection_formula():
    assert p_detect(1, 1, fps=10, dt=0.1) == 1.0  # N = 1: the first frame detects
    assert p_detect(1, 8, fps=10, dt=0.05) == 0.0  # no frame within dt
    assert p_detect(1, 8, fps=11.5, dt=2.0) == pytest.approx(1 - (7 / 8) ** 23)
    assert p_detect(2, 8, fps=4, dt=1.0) == pytest.approx(1 - 0.75**4)
    with pytest.raises(BranchguardError, match="must be in 1..N=4"):
        p_detect(5, 4, 10, 1)


def test_recovery_frames_are_the_detection_odds_turned_round():
    from branchguard.detection import recovery_frames

    assert recovery_frames(4, 8, 0.95) == 5      # (1/2)^4 = 0.0625 > 0.05 >= (1/2)^5
    assert recovery_frames(4, 8, 0.99) == 7      # (1/2)^7 = 0.0078
    assert recovery_frames(1, 8, 0.95) == 23     # the paper's 23 frames for 95 %
    assert recovery_frames(8, 8, 0.95) == 1      # every branch checked: one clean frame
    for k in (1, 2, 3, 5):
        n = recovery_frames(k, 8, 0.95)
        assert (1 - k / 8) ** n <= 0.05 < (1 - k / 8) ** (n - 1)
    with pytest.raises(BranchguardError, match="confidence"):
        recovery_frames(1, 8, 1.0)


def test_profile_validation():
    with pytest.raises(BranchguardError, match="'up_bits_per_s' must be a positive number"):
        link_from_dict({"up_bits_per_s": -5, "down_bits_per_s": 1, "latency_s": 0,
                        "mtu_bytes": 10}, "bad.toml")
    with pytest.raises(BranchguardError, match=r"unknown layer kind\(s\) \['winograd'\]"):
        device_from_dict({"frequency_hz": 1, "rate": {**DEV.rate, "winograd": 3}}, "bad.toml")
    with pytest.raises(BranchguardError, match="lacks layer kind"):
        device_from_dict({"frequency_hz": 1, "rate": {"conv": 1}}, "bad.toml")
    with pytest.raises(BranchguardError, match="missing 'frequency_hz'"):
        device_from_dict({"rate": DEV.rate}, "bad.toml")
    with pytest.raises(BranchguardError, match="unknown device 'tpu'"):
        load_device("tpu")


def test_shipped_profiles_load(tmp_path):
    assert load_device("gap8").frequency_hz == 170e6
    assert load_link("aideck-wifi").mtu_bytes == 1022
    bad = tmp_path / "x.toml"
    bad.write_text("frequency_hz = [")
    with pytest.raises(BranchguardError, match="not valid TOML"):
        load_device(path=str(bad))


@pytest.mark.slow
def test_paper_configuration_and_goal_search():
    from branchguard.planner.costmodel import stage_costs

    dev, link = load_device("gap8"), load_link("aideck-wifi")
    c = stage_costs(8, 3, 8)
    assert c.trunk_bytes == 7680
    r = evaluate(c, 1, dev, link)
    assert 100 < r.e2e_ms < 400  # a few frames per second, as the paper reports
    # unreachable goal (30 fps on a GAP8): says so and gives the fastest row instead
    hit, closest, p = goal_search([8], 0.999999, 0.5, 30.0, dev, link)
    rows = [r for k in range(1, 9) for r in grid([8], k, dev, link)]
    assert hit is None and closest.fps == max(r.fps for r in rows) < 30.0
    assert p == p_detect(closest.verify, 8, closest.fps, 0.5)
    # a reachable goal: the lowest-latency row that meets it
    hit, _, p = goal_search([8], 0.5, 2.0, 1.0, dev, link)
    meeting = [r for r in rows if r.fps >= 1.0 and p_detect(r.verify, 8, r.fps, 2.0) >= 0.5]
    assert hit is not None and hit.e2e_ms == min(r.e2e_ms for r in meeting) and p >= 0.5


def test_host_calibration_counts_the_work_the_planner_counts():
    """plan calibrate fits time = overhead + work / rate per kind: its work must be the one
    the planner and the flight's timing charge (kinds.layer_work), max-pools included (it
    used to count their input elements, the planner their output elements)."""
    import numpy as np

    from branchguard.engine import load_model
    from branchguard.planner.calibrate import _layer_samples
    from branchguard.planner.work import plans_work

    m = load_model("models/mbv2-8.bgm")
    kinds = set()
    for stage in ("trunk", "head", "fallback"):   # residual adds, GAP, Frontnet's max-pool
        samples = []
        x = np.zeros((1, *m.plans[stage].in_shape), np.int8)
        _layer_samples(m.plans[stage].ops, x, 1, samples)
        assert [(k, w) for k, w, _ in samples] == plans_work(m.plans[stage].ops)
        kinds |= {k for k, _, _ in samples}
    assert {"pool", "add", "depthwise", "pointwise", "linear"} <= kinds
