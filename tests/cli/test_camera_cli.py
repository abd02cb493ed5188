"""`branchguard camera calibrate` and `branchguard evaluate --images --labels` as a user runs
them: real subprocesses, the shipped real frames, exit codes and one-line errors."""

import json
import os
import subprocess
import sys

import pytest

REAL = os.path.join(os.path.dirname(__file__), "..", "..", "src", "branchguard", "data",
                    "realframes")
FRONTNET = os.path.join(os.path.dirname(__file__), "..", "..", "models",
                        "frontnet-160x32-float.pt")


def run(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "branchguard", *args], capture_output=True,
                          text=True, timeout=300)


def test_calibrate_prints_the_real_frames_beside_simulated_ones(tmp_path):
    r = run("camera", "calibrate", "--generator", "synth-5", "--n", "3", "--json",
            str(tmp_path / "cal.json"))
    assert r.returncode in (0, 1), r.stderr      # 1: a statistic outside the span
    rows = [line for line in r.stdout.splitlines() if line.startswith("| mean ")]
    assert rows and "127.41" in rows[0] and "52.80" in rows[0]
    doc = json.loads((tmp_path / "cal.json").read_text())
    assert {row["statistic"] for row in doc["rows"]} >= {"mean", "black", "saturated",
                                                          "vignetting", "edge_width_px"}
    assert doc["all_inside"] == (r.returncode == 0) and doc["blur_sigma_px"] == 1.2
    sharp = run("camera", "calibrate", "--generator", "synth-5", "--n", "3", "--blur-sigma", "0",
                "--json", str(tmp_path / "sharp.json"))
    assert sharp.returncode in (0, 1), sharp.stderr
    assert "lens blur sd 0 px" in sharp.stdout
    widths = {name: {row["statistic"]: row["sim_median"] for row in json.loads(
        (tmp_path / name).read_text())["rows"]}["edge_width_px"]
        for name in ("cal.json", "sharp.json")}
    assert widths["sharp.json"] < widths["cal.json"]      # the same scenes, without lens blur
    bad = run("camera", "calibrate", "--blur-sigma", "-1")
    assert bad.returncode == 2 and "--blur-sigma must be a number >= 0" in bad.stderr
    bad = run("camera", "calibrate", "--real", str(tmp_path / "nowhere"))
    assert bad.returncode == 2 and len(bad.stderr.strip().splitlines()) == 1
    assert "no such folder" in bad.stderr
    bad = run("camera", "calibrate", "--generator", "synth-9")
    assert bad.returncode == 2 and "synth-5, synth-6 or synth-7" in bad.stderr


def test_calibrate_renders_synth7_by_default_through_profile_version_2(tmp_path):
    pytest.importorskip("anny", reason="the people extra (anny) is not installed")
    r = run("camera", "calibrate", "--n", "2", "--json", str(tmp_path / "cal.json"))
    assert r.returncode in (0, 1), r.stderr
    assert "2 synth-7 train frames" in r.stdout and "lens blur sd 0.6 px" in r.stdout
    doc = json.loads((tmp_path / "cal.json").read_text())
    assert doc["generator"] == "synth-7" and doc["blur_sigma_px"] == 0.6


def test_evaluate_on_real_frames_reports_mae_bias_and_seen_share(tmp_path):
    labels = tmp_path / "labels.csv"
    labels.write_text("file,x,y,z\nnanocockpit-frontnet-input,2.5,0.2,-0.1\n"
                      "imrclab-frontnet-input.u8,2.0,-0.6,0.1\n")
    out = tmp_path / "m.json"
    r = run("evaluate", "--model", FRONTNET, "--images", REAL, "--labels", str(labels),
            "--json", str(out), "--plot", str(tmp_path / "s.png"))
    assert r.returncode == 0, r.stderr
    m = json.loads(out.read_text())
    assert set(m["mae"]) == {"x", "y", "z", "mean"} and set(m["bias"]) == {"x", "y", "z"}
    assert m["n"] == 2 and 0.0 <= m["seen_share"] <= 1.0
    assert "subject seen on" in r.stdout and os.path.exists(tmp_path / "s.png")
    for args, message in ((("--images", REAL), "go together"),
                          (("--data", "x.h5", "--images", REAL, "--labels", str(labels)),
                           "not both"),
                          ((), "give --data")):
        bad = run("evaluate", "--model", FRONTNET, *args)
        assert bad.returncode == 2 and message in bad.stderr, bad.stderr
        assert len(bad.stderr.strip().splitlines()) == 1
