"""Flights on several cores and resumed tables (experiments/flights.py)."""

import json
import os
from dataclasses import replace

import pytest

from branchguard.experiments.flights import DONE, finished, fly_all
from branchguard.flightsim.flight import FlightConfig

pytestmark = pytest.mark.slow


def _cfgs(tmp_path, seeds=(0, 1)):
    base = FlightConfig(predictor="mocap", duration_s=1.0, video=False, progress=False)
    return [replace(base, seed=s, out=str(tmp_path / f"mocap-seed{s}")) for s in seeds]


def test_two_processes_fly_what_one_flies_and_resume_reuses_only_the_same_flight(tmp_path):
    one = fly_all(_cfgs(tmp_path / "a"), jobs=1)
    two = fly_all(_cfgs(tmp_path / "b"), jobs=2)
    for a, b in zip(one, two, strict=True):
        assert (a["seed"], a["e_xy"], a["e_theta"]) == (b["seed"], b["e_xy"], b["e_theta"])
    cfgs = _cfgs(tmp_path / "b")
    assert all(os.path.exists(os.path.join(c.out, DONE)) for c in cfgs)
    stamp = [os.path.getmtime(os.path.join(c.out, "summary.json")) for c in cfgs]
    seen = []
    again = fly_all(cfgs, jobs=2, resume=True, on_done=lambda c, s, r: seen.append(r))
    assert seen == [True, True] and [s["e_xy"] for s in again] == [s["e_xy"] for s in two]
    assert stamp == [os.path.getmtime(os.path.join(c.out, "summary.json")) for c in cfgs]
    # another option, or a marker that says another flight: flown again
    longer = [replace(c, duration_s=2.0) for c in cfgs]
    assert finished(longer[0]) is None
    with open(os.path.join(cfgs[1].out, DONE)) as f:
        done = json.load(f)
    done["config"]["seed"] = 7
    with open(os.path.join(cfgs[1].out, DONE), "w") as f:
        json.dump(done, f)
    seen.clear()
    fly_all(cfgs, resume=True, on_done=lambda c, s, r: seen.append(r))
    assert seen == [True, False]
    # mocap reads no model file: another model file is the same flight; for a network, not
    other = tmp_path / "other.bgm"
    other.write_bytes(b"another model")
    assert finished(replace(cfgs[0], model=str(other))) is not None
    with open(os.path.join(cfgs[0].out, DONE)) as f:
        done = json.load(f)
    done["config"]["predictor"] = "frontnet"
    with open(os.path.join(cfgs[0].out, DONE), "w") as f:
        json.dump(done, f)
    assert finished(replace(cfgs[0], predictor="frontnet", model=str(other))) is None


def test_mesh_world_flights_each_fly_in_a_process_of_their_own(tmp_path):
    """lab-mesh flights go through a pool whose processes retire after one flight (pybullet
    keeps mesh memory), even with jobs=1; they fly what an in-process flight flies."""
    pytest.importorskip("anny", reason="the people extra (anny) is not installed")
    from branchguard.flightsim.flight import run_flight

    cfgs = [replace(c, world="lab-mesh", duration_s=0.3) for c in _cfgs(tmp_path / "a")]
    pooled = fly_all(cfgs, jobs=1)
    alone = run_flight(replace(cfgs[1], out=str(tmp_path / "alone")))
    assert [s["seed"] for s in pooled] == [0, 1]
    assert pooled[1]["e_xy"] == alone["e_xy"] and pooled[1]["e_theta"] == alone["e_theta"]
