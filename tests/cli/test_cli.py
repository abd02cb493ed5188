"""The command line as a user runs it: a real subprocess, exit codes and output."""

import json
import re
import subprocess
import sys

import pytest

from branchguard import __version__


def run(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "branchguard", *args], capture_output=True,
                          text=True, timeout=120)


def test_version_and_help():
    assert run("--version").stdout.strip() == f"branchguard {__version__}"
    out = run("--help").stdout
    # every command and group, as a row of the help's command table
    listed = {m.group(1) for m in re.finditer(r"^│ (\S+) ", out, re.M)}
    assert listed >= {"models", "dataset", "train", "evaluate", "demo", "fly", "attack",
                      "experiment", "plan", "fog", "edge", "quantize", "export", "engine"}, listed
    assert "top" in {m.group(1) for m in re.finditer(r"^│ (\S+) ", run("fog", "--help").stdout,
                                                       re.M)}


def test_summary_json_schema():
    r = run("models", "summary", "--arch", "mbv2", "--branches", "8", "--trunk-cut", "3",
            "--head-cut", "8", "--json")
    assert r.returncode == 0, r.stderr
    s = json.loads(r.stdout)
    for key in ("arch", "branches", "trunk_cut", "head_cut", "branch_width"):
        assert key in s
    for group, keys in (("macs", ("trunk", "branch", "backbone", "head", "total")),
                        ("params", ("trunk", "branch", "backbone", "head", "total")),
                        ("bytes", ("input", "trunk_output", "branch_output", "branches_output"))):
        assert all(isinstance(s[group][k], int) for k in keys)
    assert s["bytes"]["trunk_output"] == 7680


def test_summary_table_and_frontnet():
    """PULP-Frontnet 160x32's MACs, counted by hand from its layer table (conv 5x5/2 + 2x2
    pool, three (3x3/2, 3x3/1) blocks of 32, 64, 128 channels, linear to 4), in the table."""
    layers = [  # (out channels, out H, out W, products per output)
        (32, 48, 80, 5 * 5 * 1),
        (32, 12, 20, 9 * 32), (32, 12, 20, 9 * 32),
        (64, 6, 10, 9 * 32), (64, 6, 10, 9 * 64),
        (128, 3, 5, 9 * 64), (128, 3, 5, 9 * 128),
        (4, 1, 1, 128 * 3 * 5)]
    macs = sum(c * h * w * k for c, h, w, k in layers)
    r = run("models", "summary", "--arch", "frontnet", "--config", "160x32")
    assert r.returncode == 0 and f"{macs / 1e6:.3f}" in r.stdout
    r = run("models", "summary", "--arch", "frontnet", "--config", "160x32", "--json")
    assert json.loads(r.stdout)["macs"]["total"] == macs


def test_invalid_configuration_is_one_line_without_traceback():
    r = run("models", "summary", "--trunk-cut", "4", "--head-cut", "2")
    assert r.returncode == 2
    assert "head cut 2 must be after trunk cut 4" in r.stderr
    assert "Traceback" not in r.stderr


@pytest.mark.slow
def test_train_resume_takes_epochs_and_threads_but_keeps_the_recipe(tmp_path, noise_dataset):
    data = noise_dataset(24)
    out = tmp_path / "run"
    first = run("train", "--arch", "frontnet", "--data", str(data), "--epochs", "1",
                "--batch-size", "16", "--threads", "2", "--out", str(out))
    assert first.returncode == 0, first.stderr
    again = run("train", "--arch", "frontnet", "--data", str(data), "--epochs", "2",
                "--batch-size", "64", "--threads", "1", "--out", str(out), "--resume")
    assert again.returncode == 0, again.stderr
    cfg = json.loads((out / "config.json").read_text())
    assert (cfg["epochs"], cfg["threads"], cfg["batch_size"]) == (2, 1, 16)


def test_train_refuses_a_phi_weight_that_is_not_positive(tmp_path, noise_dataset):
    out = tmp_path / "run"
    r = run("train", "--arch", "frontnet", "--data", str(noise_dataset(8)), "--epochs", "1",
            "--phi-weight", "0", "--out", str(out))
    assert r.returncode == 2 and "phi_weight must be a positive number" in r.stderr
    assert "Traceback" not in r.stderr and not out.exists()


def test_dataset_flights_writes_labelled_frames_from_flown_trajectories(tmp_path):
    out = tmp_path / "f.h5"
    r = subprocess.run([sys.executable, "-m", "branchguard", "dataset", "flights",
                        "--predictor", "mocap", "--seeds", "40-41", "--duration", "1.5",
                        "--every", "25", "--out", str(out)], capture_output=True, text=True,
                       timeout=300)
    assert r.returncode == 0, r.stderr
    import numpy as np

    from branchguard.data.loaders import load_dataset

    ds = load_dataset(str(out))
    # mocap captures at 100 Hz: ~150 captures per 1.5 s flight, every 25th kept
    assert len(ds) == sum(f["frames"] for f in ds.meta["flights"]) and 10 <= len(ds) <= 14
    assert ds.meta["generator"] == "flights-1" and ds.meta["seeds"] == [40, 41]
    assert ds.meta["world"] == "lab:train"        # the camera model, training people
    assert 0.8 < float(np.median(ds.poses[:, 0])) < 2.5 and ds.visible.dtype == np.uint8
    info = subprocess.run([sys.executable, "-m", "branchguard", "dataset", "info", str(out)],
                          capture_output=True, text=True, timeout=120)
    assert "subject in view" in info.stdout and "flights-1" in info.stdout
    for bad, why in ((["--seeds", "2"], "seeds 0-9 are the control experiment"),
                     (["--seeds", "40-x"], "write a seed, a list"),
                     (["--seeds", "40", "--every", "0"], "--every must be at least 1"),
                     (["--seeds", "40", "--world", "lab"], "held-out room")):
        r = subprocess.run([sys.executable, "-m", "branchguard", "dataset", "flights", *bad,
                            "--out", str(tmp_path / "x.h5")], capture_output=True, text=True,
                           timeout=120)
        assert r.returncode == 2 and why in r.stderr and "Traceback" not in r.stderr


@pytest.mark.slow
def test_experiment_control_makes_its_output_folder_and_checks_options_first(tmp_path):
    out = tmp_path / "not" / "yet"
    bad = run("experiment", "control", "--predictors", "mocap", "--feedforward", "nope",
              "--json", str(out / "control.json"))
    assert bad.returncode == 2 and "--feedforward" in bad.stderr and not out.exists()
    for cmd in (["experiment", "control", "--json", str(out / "control.json")],
                ["experiment", "flight-attack", "--out", str(out / "fa")],
                ["fly", "--out", str(out / "fly")]):
        bad = run(*cmd, "--lost", "spin")
        assert bad.returncode == 2 and "--lost must be one of hover, search" in bad.stderr
        assert "Traceback" not in bad.stderr and not out.exists()
        bad = run(*cmd, "--pose-time", "later")
        assert bad.returncode == 2 and "--pose-time must be one of arrival, capture" in \
            bad.stderr
        assert "Traceback" not in bad.stderr and not out.exists()
        bad = run(*cmd, "--geofence", "6.5")
        assert bad.returncode == 2 and "--geofence must be 0 (off)" in bad.stderr
        assert "Traceback" not in bad.stderr and not out.exists()
        bad = run(*cmd, "--world", "sunny")
        assert bad.returncode == 2 and "--world must be one of plain, textured" in bad.stderr
        assert "Traceback" not in bad.stderr and not out.exists()
    for cmd in (["experiment", "control", "--json", str(out / "control.json")],
                ["experiment", "flight-attack", "--out", str(out / "fa")]):
        bad = run(*cmd, "--jobs", "0")
        assert bad.returncode == 2 and "--jobs must be between 1 and" in bad.stderr
        assert "Traceback" not in bad.stderr and not out.exists()
    for spec, why in (("sd=1,2", "--synthetic sd must be four spreads"),
                      ("rate=50", "is not one of latency_ms=")):
        bad = run("fly", "--predictor", "synthetic", "--synthetic", spec, "--out",
                  str(out / "fly"))
        assert bad.returncode == 2 and why in bad.stderr and "Traceback" not in bad.stderr
        assert not out.exists()
    bad = run("fly", "--predictor", "mocap", "--synthetic", "sd=0,0,0,0", "--out",
              str(out / "fly"))
    assert bad.returncode == 2 and "use --predictor synthetic" in bad.stderr
    assert not out.exists()
    r = run("experiment", "control", "--flights", "1", "--duration", "1", "--predictors",
            "mocap", "--json", str(out / "table.json"))
    assert r.returncode == 0, r.stderr
    # the figure's default is beside --json, not a fixed runs/control.png
    assert (out / "table.png").stat().st_size > 0 and not (out / "control.png").exists()
    r = run("experiment", "control", "--flights", "1", "--duration", "1", "--predictors",
            "mocap", "--json", str(out / "control.json"), "--plot", str(out / "control.png"))
    assert r.returncode == 0, r.stderr
    result = json.loads((out / "control.json").read_text())
    [row] = result["results"]
    assert row["predictor"] == "mocap" and len(row["flights"]) == 1 and row["crashes"] == 0
    assert (out / "control.md").stat().st_size > 0 and (out / "control.png").stat().st_size > 0


@pytest.mark.slow
def test_experiment_flight_attack_flies_the_planners_k(tmp_path):
    bad = run("experiment", "flight-attack", "--verify", "0,lots", "--out", str(tmp_path / "x"))
    assert bad.returncode == 2 and "--verify" in bad.stderr and not (tmp_path / "x").exists()
    bad = run("experiment", "flight-attack", "--recovery-frames", "soon", "--out",
              str(tmp_path / "x"))
    assert bad.returncode == 2 and "--recovery-frames must be" in bad.stderr
    bad = run("experiment", "flight-attack", "--on-alarm", "land", "--out", str(tmp_path / "x"))
    assert bad.returncode == 2 and "--on-alarm must be one of fallback, hover, watch" in bad.stderr
    out = tmp_path / "fa"
    r = run("experiment", "flight-attack", "--seeds", "0", "--verify", "plan", "--duration",
            "4", "--attack-from", "1", "--attack-to", "3.5", "--path", "stand", "--out",
            str(out), "--recovery-frames", "plan")
    assert r.returncode == 0, r.stderr
    assert "the planner picks K = 4 of 8" in r.stdout
    result = json.loads((out / "flight-attack.json").read_text())
    [on] = result["arms"]
    assert (on["verify"], result["planner"]["verify"], on["flights"]) == (4, 4, 1)
    # the targeted attacker alters at least one branch of every frame; K = 4 of 8 checks half,
    # drawn by the CSPRNG: within 1 s (6 frames) 98.4 % of the time, so that is the theory's
    # line below; caught within the 2.5 s window (15 frames) fails once in 2^15
    assert on["detected"] == 1 and on["detection_delay_s"]["max"] <= 2.5
    assert on["theory_p_detect_within_1s"] == pytest.approx(1 - 0.5 ** 6, abs=1e-4)
    assert on["recovery_frames"] == 5 and result["recovery"] == "plan"  # (1/2)^5 <= 0.05
    assert (out / "flight-attack.png").stat().st_size > 0
