"""Attack transforms, and attacks on real processes: every mode is detected, rejected or
handled as link loss, and nothing crashes."""

import random

import numpy as np
import pytest

from branchguard.attacks.transforms import (
    AttackConfig,
    Magnitude,
    Targeted,
    alter_branches,
    attack_config,
)
from branchguard.engine import Engine
from branchguard.errors import BranchguardError
from branchguard.experiments.attacks import attack_matrix, detection_trials


def test_alter_branches_changes_only_the_chosen_branches():
    data = bytes(np.arange(8 * 10, dtype=np.int8))
    before = np.frombuffer(data, np.int8).reshape(8, 10)
    for magnitude in Magnitude:
        out = np.frombuffer(alter_branches(data, 8, [3], magnitude, random.Random(0)),
                            np.int8).reshape(8, 10)
        assert (out != before).any(axis=1).tolist() == [k == 3 for k in range(8)]
        changed = int((out != before).sum())
        assert changed == {"lsb": 1, "flip": 10, "large": 10}[magnitude.value]
    flipped = np.frombuffer(alter_branches(data, 8, [3], Magnitude.FLIP, random.Random(0)),
                            np.int8).reshape(8, 10)
    assert (flipped[3] ^ before[3] == 1).all()


def test_targeted_attack_pulls_x_down(int_model):
    e = Engine(int_model)
    t = e.trunk(np.random.default_rng(0).integers(0, 256, (1, 96, 160), dtype=np.uint8))
    honest = e.branches(t)
    x_honest = int_model.pose(e.head(honest))[0, 0]
    # the most the attacker can do: every branch crafted
    lowest, changed = Targeted(int_model, target_x=-np.inf).craft(honest.tobytes())
    x_min = int_model.pose(e.head(np.frombuffer(lowest, np.int8).reshape(honest.shape)))[0, 0]
    assert changed == 8 and x_min < x_honest
    # a target between the two is reached, with as few branches as needed
    target = (x_honest + x_min) / 2
    crafted, changed = Targeted(int_model, target_x=target).craft(honest.tobytes())
    b = np.frombuffer(crafted, np.int8).reshape(honest.shape)
    assert int_model.pose(e.head(b))[0, 0] <= target
    per_branch = honest.reshape(8, -1) != b.reshape(8, -1)
    assert 1 <= per_branch.any(axis=1).sum() == changed


def test_attack_config_errors():
    with pytest.raises(BranchguardError, match="unknown attack mode 'sneaky'"):
        AttackConfig("sneaky")
    with pytest.raises(BranchguardError, match="expected KEY=VALUE"):
        attack_config("delay", 1, 0, ["latency=3"])
    with pytest.raises(BranchguardError, match="not a valid float"):
        attack_config("delay", 1, 0, ["delay_ms=soon"])
    assert attack_config("delay", 5, 9, ["delay_ms=20", "jitter-ms=5"]).jitter_ms == 5.0
    with pytest.raises(BranchguardError, match="--to-frame after it"):
        attack_config("drop", 5, 5, [])
    with pytest.raises(BranchguardError, match="magnitude: choose one of lsb, flip, large"):
        attack_config("tamper-one", 1, None, ["magnitude=huge"])
    cfg = attack_config("tamper-one", 3, None, [])
    assert cfg.branch is None and cfg.active(10**6) and not cfg.active(2)


@pytest.mark.slow
@pytest.mark.parametrize("where", ["plain proxy", "authenticated proxy", "malicious fog"])
def test_every_mode_is_handled(model_file, tmp_path, where):
    """Plain MITM, authenticated MITM and malicious fog, every mode, on real processes (one
    test each, so that parallel workers share them)."""
    from branchguard.attacks.transforms import MODES
    from branchguard.protocol.crypto import write_key

    key = None
    if where == "authenticated proxy":
        key = tmp_path / "k.key"
        write_key(str(key))
    # K = N: every altered branch is caught on its first frame, so the test cannot be flaky
    # the native backend: its fog starts in half the time of NumPy's, a fifth of int8's
    run = dict(frames=8, verify=8, fog_args=("--backend", "native"))
    modes = [m for m in MODES if m != "reorder"] if where == "malicious fog" else list(MODES)
    rows = attack_matrix(str(model_file), str(tmp_path), key_file=key and str(key),
                         modes=modes, where="fog" if where == "malicious fog" else "proxy",
                         **run)
    for r in rows:
        m = r["mode"]
        if m == "delay":  # 400 ms per reply, past the 250 ms deadline: every frame is late,
            # or falls in the reconnect backoff that lateness starts (no connection)
            assert r["link_lost"] == r["frames"] and r["late"] >= 1, r
            assert r["fog_output"] == 0 and r["detected"] == 0, r
        elif m == "drop":  # frames go unanswered; nothing altered reaches verification
            assert r["link_lost"] >= 1 and r["detected"] == 0, r
        elif m == "reorder":  # the edge waits for each reply: a held one arrives late and
            # out of order (ERROR 8); either way the link is lost for those frames
            assert r["link_lost"] >= 1 and r["fog_output"] < r["frames"], r
        elif m == "garbage":  # broken framing: a protocol error, never a pose
            assert r["rejected"] >= 1 and r["fog_output"] < r["frames"], r
        elif not r["auth"] and m in ("tamper-one", "tamper-all", "targeted"):
            # K = N: each altered reply is caught if it arrives in time (on a loaded machine
            # some are late); none is ever flown. A proxy that altered nothing would fly them.
            assert r["touched"] > 0 and r["fog_output"] <= r["frames"] - r["touched"], r
            assert r["detected"] + r["late"] >= r["touched"], r
        elif not r["auth"]:  # replay, stale: old replies for new frames, caught or late
            assert r["fog_output"] < r["frames"], r
        if r["auth"] and m not in ("delay", "drop", "reorder"):
            # authenticated mode never lets altered bytes through: every frame the attacker
            # touched (the proxy's events) is rejected, or late on a loaded machine, none is
            # flown, and verification never has anything to catch
            # (frames the proxy left alone, before it has a reply to replay, are served)
            assert r["touched"] > 0 and r["detected"] == 0, r
            assert r["fog_output"] <= r["frames"] - r["touched"], r
            assert r["rejected"] + r["late"] >= r["touched"], r


@pytest.mark.slow
def test_detection_matches_theory_roughly(model_file, tmp_path):
    r = detection_trials(str(model_file), 4, 40, str(tmp_path))  # K=4 of N=8: p = 1/2
    assert 1.2 < r["mean_frames"] < 3.0  # mean 2, standard error 0.22: +-3.6 sigma
    assert r["ks_pvalue"] > 1e-4  # a false failure once in 10,000 runs
