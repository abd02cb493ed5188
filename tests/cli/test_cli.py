"""The command line as a user runs it: a real subprocess, exit codes and output."""

import json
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
    assert "models" in out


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
