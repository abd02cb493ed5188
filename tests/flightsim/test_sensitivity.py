"""benchmarks/control_sensitivity.py: its arithmetic on hand-made grids, its report-only mode
and its one-line errors (its flights are the synthetic predictor's, tested in
test_flight.py)."""

import json
import subprocess
import sys

import pytest

from tests.benchmark_tools import load_tool, tool_path

TOOL = tool_path("control_sensitivity")


def _tool():
    return load_tool("control_sensitivity")


def _grid(f, m):
    return {"frontnet": [{"sd_x": sx, "e_xy": e} for sx, e in f],
            "mbv2": [{"sd_x": sx, "e_xy": e} for sx, e in m]}


def test_the_requirement_interpolates_both_curves():
    cs = _tool()
    grid = _grid([(0.0, 0.5), (0.1, 1.0)], [(0.0, 0.6), (0.1, 1.2)])
    q = cs.requirement(grid, 0.1)
    # Frontnet's latency at 0.1 m: 1.0 m; 30 % below: 0.7 m; the split curve reaches 0.7 at
    # a sixth of the way from 0 (0.6) to 0.1 (1.2)
    assert q["frontnet_e_xy"] == pytest.approx(1.0) and q["goal_e_xy"] == pytest.approx(0.7)
    assert q["split_sd_x_needed"] == pytest.approx(0.1 / 6, abs=1e-4)
    # at 0.05 m: 0.75 -> goal 0.525, below the split curve's noise-free 0.6: unreachable
    assert cs.requirement(grid, 0.05)["split_sd_x_needed"] is None
    # a split curve that is below the goal everywhere: the whole grid
    low = _grid([(0.0, 1.0), (0.1, 2.0)], [(0.0, 0.1), (0.1, 0.2)])
    assert cs.requirement(low, 0.1)["split_sd_x_needed"] == pytest.approx(0.1)


def _result(tmp_path):
    stats = {"sd": [0.1, 0.04, 0.04, 0.3], "robust_sd": [0.04, 0.03, 0.04, 0.2],
             "corr_s": 0.2, "latency_ms": 18.3}
    cell = {"e_xy": 0.8, "e_theta": 0.25, "e_xy_60": 0.5}
    grid = {n: [{"sd_x": sx, "e_xy": e, "e_theta": 0.2, "e_xy_60": e / 2, "e_xy_sd": 0.1,
                 "crashes": 0} for sx, e in pts]
            for n, pts in (("frontnet", [(0.0, 0.5), (0.1, 1.0)]),
                           ("mbv2", [(0.0, 0.6), (0.1, 1.2)]))}
    return {"from": ["x"], "seeds": [0], "options": {"lost": "search", "feedforward": "subject"},
            "shape": [1, 0.4, 0.5, 2.5], "corr_s": 0.2,
            "learned": {"frontnet": {"stats": stats, **cell},
                        "mbv2": {"stats": dict(stats, robust_sd=[0.02, 0.02, 0.02, 0.1],
                                               latency_ms=158.2), **cell}},
            "mimic": {f"{n} {k}": cell for n in ("frontnet", "mbv2")
                      for k in ("sd", "robust_sd")},
            "grid": grid}


def test_report_only_rewrites_the_table_and_the_figure(tmp_path):
    path = tmp_path / "sensitivity.json"
    path.write_text(json.dumps(_result(tmp_path)))
    r = subprocess.run([sys.executable, TOOL, "--report", str(path)], capture_output=True,
                       text=True, timeout=120)
    assert r.returncode == 0, r.stderr
    out = json.loads(path.read_text())
    # the split spread is half Frontnet's: at 0.1 m the split curve at 0.05 is 0.9 (0.9x)
    rows = out["ratio_scan"]["rows"]
    assert out["ratio_scan"]["rho"] == pytest.approx(0.5)
    assert rows[-1]["split_e_xy"] == pytest.approx(0.9) and rows[-1]["ratio"] == pytest.approx(0.9)
    md = (tmp_path / "sensitivity.md").read_text()
    # at Frontnet's robust 0.04 m: 0.7 m, goal 0.49, below the split's noise-free 0.6; at its
    # sd of 0.1 m: reachable up to 0.1 / 6
    assert "reaches at no spread" in md and "up to an x spread of 0.017 m" in md
    assert (tmp_path / "sensitivity.png").stat().st_size > 0


def test_bad_input_is_one_line(tmp_path):
    for args, says in ((["--report", str(tmp_path / "none.json")], "not found"),
                       ([], "--from"),
                       (["--from", str(tmp_path)], "control.json: not found"),
                       (["--from", str(tmp_path), "--sd-x", "a,b"], "--sd-x must be numbers")):
        r = subprocess.run([sys.executable, TOOL, *args], capture_output=True, text=True,
                           timeout=120)
        assert r.returncode == 2 and says in r.stderr and "Traceback" not in r.stderr, r.stderr
