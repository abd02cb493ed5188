"""Attack transforms, and attacks on real processes: every mode is detected, rejected or
handled as link loss, and nothing crashes."""

import random

import numpy as np
import pytest

from branchguard.attacks.experiments import attack_matrix, detection_trials
from branchguard.attacks.transforms import AttackConfig, Targeted, attack_config, tamper
from branchguard.engine import Engine
from branchguard.errors import BranchguardError


def test_tamper_changes_only_the_chosen_branches():
    data = bytes(np.arange(8 * 10, dtype=np.int8))
    for magnitude in ("lsb", "large"):
        out = np.frombuffer(tamper(data, 8, [3], magnitude, random.Random(0)), np.int8)
        before = np.frombuffer(data, np.int8).reshape(8, 10)
        diff = (out.reshape(8, 10) != before).any(axis=1)
        assert diff.tolist() == [k == 3 for k in range(8)]
        if magnitude == "lsb":
            assert np.abs(out.astype(int) - before.ravel()).sum() == 1


def test_targeted_attack_pulls_x_down(int_model):
    e = Engine(int_model)
    t = e.trunk(np.random.default_rng(0).integers(0, 256, (1, 96, 160), dtype=np.uint8))
    honest = e.branches(t)
    x_honest = int_model.pose(e.head(honest))[0, 0]
    attacker = Targeted(int_model, target_x=x_honest - 0.5)
    crafted, changed = attacker.craft(honest.tobytes())
    b = np.frombuffer(crafted, np.int8).reshape(honest.shape)
    assert int_model.pose(e.head(b))[0, 0] <= x_honest - 0.5 or changed == 8
    per_branch = honest.reshape(8, -1) != b.reshape(8, -1)
    assert per_branch.any(axis=1).sum() == changed


def test_attack_config_errors():
    with pytest.raises(BranchguardError, match="unknown attack mode 'sneaky'"):
        AttackConfig("sneaky")
    with pytest.raises(BranchguardError, match="expected KEY=VALUE"):
        attack_config("delay", 1, 0, ["latency=3"])
    with pytest.raises(BranchguardError, match="not a valid float"):
        attack_config("delay", 1, 0, ["delay_ms=soon"])
    assert attack_config("delay", 5, 9, ["delay_ms=20", "jitter-ms=5"]).jitter_ms == 5.0


@pytest.mark.slow
def test_every_mode_is_handled(model_file, tmp_path):
    """Plain MITM, authenticated MITM and malicious fog, every mode, on real processes."""
    from branchguard.attacks.transforms import MODES
    from branchguard.protocol.crypto import write_key

    key = tmp_path / "k.key"
    write_key(str(key))
    # K = N: every altered branch is caught on its first frame, so the test cannot be flaky
    run = dict(frames=14, verify=8)
    rows = attack_matrix(str(model_file), str(tmp_path), key_file=None, modes=list(MODES),
                         where="proxy", **run)
    rows += attack_matrix(str(model_file), str(tmp_path), key_file=str(key), modes=list(MODES),
                          where="proxy", **run)
    rows += attack_matrix(str(model_file), str(tmp_path), key_file=None,
                          modes=[m for m in MODES if m != "reorder"], where="fog", **run)
    for r in rows:
        reacted = r["detected"] + r["link_lost"]
        assert reacted > 0, r  # detected by verification, rejected, or link loss
        if r["auth"] and r["mode"] not in ("delay", "drop", "reorder"):
            # authenticated mode rejects every frame whose bytes the attacker touched
            assert r["rejected"] == r["touched"] > 0, r
            assert r["detected"] == 0


@pytest.mark.slow
def test_detection_matches_theory_roughly(model_file, tmp_path):
    r = detection_trials(str(model_file), 4, 40, str(tmp_path))  # K=4 of N=8: p = 1/2
    assert 1.2 < r["mean_frames"] < 3.0  # mean 2, standard error 0.22: +-3.6 sigma
    assert r["ks_pvalue"] > 0.001
