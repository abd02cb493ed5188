"""benchmarks/soak.py at 10^4 frames: a real fog restarted mid-run, reconnecting edges that
verify every branch, and not one false alarm (the 10^6-frame run is in docs/results/runtime.md)."""

import json
import os
import subprocess
import sys

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


@pytest.mark.slow
def test_ten_thousand_verified_frames_through_a_restart_without_a_false_alarm(tmp_path):
    out, tmp = tmp_path / "soak.json", tmp_path / "tmp"
    tmp.mkdir()
    r = subprocess.run([sys.executable, os.path.join(ROOT, "benchmarks", "soak.py"),
                        "--frames", "10000", "--edges", "2", "--reconnect-every", "2000",
                        "--sample-every", "1000", "--json", str(out)],
                       capture_output=True, text=True, timeout=600,
                       env={**os.environ, "TMPDIR": str(tmp)})
    assert r.returncode == 0, r.stdout[-2000:] + r.stderr[-2000:]
    s = json.loads(out.read_text())
    assert s["frames"] == 10000 and s["false_alarms"] == 0 and s["alarm_frames"] == 0
    assert s["fog_restarted_at"] is not None
    assert not list(tmp.iterdir())  # a passing run leaves no fog logs behind
    assert s["reconnects"] >= 2 * 4  # every 2,000 frames per edge, and after the restart
    # a fog restart costs frames on the fallback; an honest fog costs none otherwise
    assert 0 < s["frames_without_fog"] < s["frames"] // 2
    # 10 reconnects and a restart: a socket leaked per reconnect would add 10 descriptors
    # (a few may still be closing when the last sample is taken)
    assert len(s["samples"]) >= 5 and s["fds"]["edge_fds"][1] <= s["fds"]["edge_fds"][0] + 4
