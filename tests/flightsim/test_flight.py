"""The quadrotor, the timing model and short closed-loop flights on each predictor
(docs/flight.md). The mbv2 flights run the real edge runtime against a real fog process."""

import json
import math
import os

import numpy as np
import pytest
from threadpoolctl import threadpool_limits

from branchguard.flightsim import crazyflie as cf

SHIPPED = "models/mbv2-8.bgm"


@pytest.fixture(autouse=True)
def _one_thread():
    with threadpool_limits(1):
        yield


def test_hover_holds_position_and_the_step_response_stays_in_its_band():
    drone = cf.Quadrotor((0.0, 0.0, 1.4), 0.3)
    ctl = cf.VelocityController(drone.state)
    for _ in range(2 * cf.PHYSICS_HZ):
        drone.step(ctl(drone.state))
    s = drone.state
    drone.close()
    assert np.linalg.norm(s.pos[:2]) < 0.01 and abs(s.pos[2] - 1.4) < 0.05
    assert abs(s.rpy[2] - 0.3) < 0.01
    # the band documented in docs/flight.md (measured: rise 0.33 s, overshoot 22 %)
    r = cf.step_response()
    assert 0.2 <= r["rise_time_s"] <= 0.45
    assert 0.1 <= r["overshoot"] <= 0.35
    assert abs(r["final_speed"] - 1.0) < 0.02
    assert r["max_altitude_error_m"] < 0.05


def test_a_hard_reversal_stays_within_the_tilt_limit():
    drone = cf.Quadrotor()
    ctl = cf.VelocityController(drone.state)
    tilt = 0.0
    for k in range(3 * cf.PHYSICS_HZ):
        ctl.set_velocity(np.array([4.0 if (k // 250) % 2 == 0 else -4.0, 0.0, 0.0]), 1.5)
        s = drone.step(ctl(drone.state))
        tilt = max(tilt, abs(s.rpy[0]), abs(s.rpy[1]))
    drone.close()
    assert tilt < cf.TILT_LIMIT_RAD * 1.2


def _reversals(cap: str, seconds: float = 3.0) -> float:
    """Velocity (3, 3) m/s and yaw rate 2 rad/s, both reversed every 0.3 s (the setpoints of
    a flight whose estimates jumped between sides): the largest tilt (rad)."""
    drone = cf.Quadrotor((0.0, 0.0, 1.4), 0.0)
    ctl = cf.VelocityController(drone.state, motor_cap=cap)
    for _ in range(cf.PHYSICS_HZ):
        drone.step(ctl(drone.state))
    tilt = 0.0
    for k in range(int(seconds * cf.PHYSICS_HZ)):
        sign = 1 if int(k / cf.PHYSICS_HZ / 0.3) % 2 == 0 else -1
        ctl.set_velocity(np.array([3.0 * sign, 3.0 * sign, 0.0]), 2.0 * sign)
        s = drone.step(ctl(drone.state))
        tilt = max(tilt, math.acos(max(-1.0, min(1.0, s.rot[2, 2]))))
    drone.close()
    return tilt


def test_reversing_setpoints_keep_the_tilt_limit_with_the_firmware_motor_cap():
    # the firmware's powerDistributionCap keeps the torques when a saturated yaw demand
    # pushes a motor to its maximum: the tilt stays at the 20 degree limit (+ overshoot)
    assert _reversals("firmware") < math.radians(20.0) + 0.02
    # drone-controllers' per-motor clip loses roll and pitch there (a flight flipped over)
    assert _reversals("clip") > math.radians(30.0)
    drone = cf.Quadrotor()
    with pytest.raises(ValueError, match="motor_cap"):
        cf.VelocityController(drone.state, motor_cap="none")
    drone.close()


def test_timing_model_costs_the_bgm_like_the_planner():
    from branchguard.engine import load_model
    from branchguard.flightsim.timing import layer_work, split_timing
    from branchguard.planner.costmodel import evaluate, stage_costs
    from branchguard.planner.profiles import load_device, load_link

    m = load_model(SHIPPED)
    c = stage_costs(8, 3, 8, visibility=m.visibility)
    assert layer_work(m.trunk) == list(c.trunk)
    assert layer_work(m.branches[0]) == list(c.branch)
    assert layer_work(m.head) == list(c.head)
    t = split_timing(m, 1)
    row = evaluate(c, 1, load_device("gap8"), load_link("aideck-wifi"))
    # the planner counts the branch bytes without BRANCHES' 4-byte seq; everything else equal
    assert 1000 * t.latency("fog", True, True, 0.25) == pytest.approx(row.e2e_ms, abs=0.01)
    assert t.latency("hover", False, True, 0.25) == pytest.approx(t.trunk + 0.25)
    assert t.latency("fallback", False, False, 0.25) == pytest.approx(t.trunk + t.fallback)


def _fly(tmp_path, name, **kw):
    from branchguard.flightsim.flight import FlightConfig, run_flight
    from branchguard.flightsim.predictors import SplitOptions

    split = kw.pop("split", SplitOptions())
    split.fog_backend = "native"        # not the measured default: no timing of every backend
    cfg = FlightConfig(name, SHIPPED, out=str(tmp_path / name), video=False, progress=False,
                       split=split, **kw)
    return run_flight(cfg), cfg.out


@pytest.mark.slow
@pytest.mark.parametrize("name", ["mocap", "frontnet", "mbv2"])
def test_a_short_flight_per_predictor(tmp_path, name):
    s, out = _fly(tmp_path, name, duration_s=4.0)
    assert s["crashed"] is None
    with open(os.path.join(out, "flight.json")) as f:
        flight = json.load(f)
    rows, frames = flight["rows"], flight["frames"]
    assert len(rows) == 81 and rows[-1]["t"] == pytest.approx(4.0)
    # the subject stands for the first 5 s: the perfect predictor holds the drone at the
    # target (the learned ones are measured in docs/flight.md, whatever they do)
    if name == "mocap":
        assert s["e_xy"] < 0.05 and s["e_theta"] < 0.05
    assert math.isfinite(s["e_xy"]) and math.isfinite(s["e_theta"])
    # the next image is taken when the pipeline is free, on the 2 ms physics step after it
    latency_ms = {"mocap": 10.0, "frontnet": 18.289, "mbv2": 158.169}[name]
    period = math.ceil(latency_ms / 2 - 1e-6) * 2 / 1000
    assert len(frames) == math.floor(4.0 / period + 1e-6) + 1
    src = {"mocap": "mocap", "frontnet": "fallback", "mbv2": "fog"}[name]
    assert s["sources"] == {src: len(frames)}
    # each pose is delivered one period after its capture; only the last may still be in
    # flight when the flight ends
    for fr in frames[:-1]:
        assert fr["t_deliver"] == pytest.approx(fr["t_capture"] + period, abs=1e-6), fr
    assert frames[-1]["t_deliver"] is None or frames[-1]["t_deliver"] == pytest.approx(
        frames[-1]["t_capture"] + period, abs=1e-6)
    for f in ("summary.json", "trajectory.png", "errors.png"):
        assert os.path.getsize(os.path.join(out, f)) > 0
    if name == "mbv2":
        assert s["edge"]["timely"] == len(frames) and all(len(fr["verified"]) == 1
                                                           for fr in frames)


@pytest.mark.slow
def test_same_seed_same_flight_bytes(tmp_path):
    _, a = _fly(tmp_path / "a", "frontnet", duration_s=1.0)
    _, b = _fly(tmp_path / "b", "frontnet", duration_s=1.0)
    with open(os.path.join(a, "flight.json"), "rb") as fa, \
            open(os.path.join(b, "flight.json"), "rb") as fb:
        assert fa.read() == fb.read()
    _, c = _fly(tmp_path / "c", "frontnet", duration_s=1.0, seed=1)
    with open(os.path.join(c, "flight.json"), "rb") as fc, \
            open(os.path.join(a, "flight.json"), "rb") as fa:
        assert fc.read() != fa.read()


@pytest.mark.slow
def test_an_attacked_flight_is_detected_hovers_and_resumes(tmp_path):
    from branchguard.flightsim.predictors import SplitOptions

    split = SplitOptions(verify=1, on_alarm="hover", recovery_frames=5, attack="tamper-all",
                         attack_settings=("magnitude=flip",))
    # the lab world: the shipped models were trained on it (docs/models.md), so a pose
    # missing after trust returns would be the alarm's, not a network's
    s, out = _fly(tmp_path, "mbv2", duration_s=7.0, split=split, attack_from_s=2.0,
                  attack_to_s=3.5, world="lab")
    a = s["attack"]
    period = 0.158169
    # every branch is altered, so the first attacked frame's check fails: detected when that
    # frame's result is due, within two frame periods of the attack's start
    assert a["detected_s"] is not None and 0 < a["detection_delay_s"] <= 2 * period + 0.01
    assert a["hover_s"] > 1.0
    assert a["trust_restored_s"] is not None
    assert 3.5 + 5 * period - 0.01 <= a["trust_restored_s"] <= 3.5 + 8 * period
    with open(os.path.join(out, "flight.json")) as f:
        flight = json.load(f)
    frames = flight["frames"]
    attacked = [fr for fr in frames if 2.0 <= fr["t_capture"] < 3.5]
    assert attacked and all(fr["trust"] == "ALARM" and fr["source"] == "hover"
                            for fr in attacked)
    assert all(fr["trust"] == "TRUSTED" and fr["source"] == "fog" for fr in frames
               if fr["t_capture"] < 2.0 or fr["t_deliver"] and fr["t_deliver"] >
               a["trust_restored_s"])
    rows = flight["rows"]
    assert any(r["hover"] for r in rows if 2.0 <= r["t"] < 3.6)
    assert not any(r["hover"] for r in rows if r["t"] > a["trust_restored_s"] + 0.05)
    assert s["crashed"] is None and math.isfinite(s["e_xy"])


@pytest.mark.slow
def test_watch_on_an_alarm_holds_position_and_faces_frontnets_subject(tmp_path):
    """--on-alarm watch: during the alarm the edge sends the onboard Frontnet's poses as
    "watch"; the drone holds its position (hover rows, no velocity) and turns only towards
    the subject; after trust returns it follows on the fog again."""
    from branchguard.flightsim.predictors import SplitOptions

    split = SplitOptions(verify=1, on_alarm="watch", recovery_frames=5, attack="tamper-all",
                         attack_settings=("magnitude=flip",))
    s, out = _fly(tmp_path, "mbv2", duration_s=7.0, split=split, attack_from_s=2.0,
                  attack_to_s=3.5)
    a = s["attack"]
    assert a["detected_s"] is not None and a["trust_restored_s"] is not None
    with open(os.path.join(out, "flight.json")) as f:
        flight = json.load(f)
    attacked = [fr for fr in flight["frames"] if 2.0 <= fr["t_capture"] < 3.5]
    assert attacked and all(fr["source"] == "watch" for fr in attacked)
    watching = [r for r in flight["rows"] if r["watch"]]
    assert watching and all(r["hover"] and not r["search"] for r in watching)
    assert all(r["setpoint"][:3] == [0.0, 0.0, 0.0] for r in watching)   # position held
    assert any(abs(r["setpoint"][3]) > 0 for r in watching)              # only turning
    assert all(abs(r["setpoint"][3]) <= 2.0 + 1e-9 for r in watching)
    assert not any(r["watch"] for r in flight["rows"] if r["t"] > a["trust_restored_s"] + 0.05)
    assert s["crashed"] is None


@pytest.mark.slow
def test_authenticated_flight_through_a_tampering_proxy_loses_the_link_not_the_drone(tmp_path):
    """In authenticated mode a man in the middle cannot forge replies: every tampered reply
    fails its tag, the edge counts it, hovers, reconnects and flies on."""
    import secrets

    from branchguard.flightsim.predictors import SplitOptions

    key = tmp_path / "key.hex"
    key.write_text(secrets.token_hex(32) + "\n")
    split = SplitOptions(verify=1, on_alarm="hover", key_file=str(key), attack="tamper-all",
                         attack_via="proxy", attack_settings=("magnitude=flip",))
    s, out = _fly(tmp_path, "mbv2", duration_s=4.0, split=split, attack_from_s=1.0,
                  attack_to_s=2.0)
    assert s["authenticated"] and s["edge"]["auth_failures"] >= 1
    assert s["attack"]["detected_s"] is None            # never an alarm: a lost link
    with open(os.path.join(out, "flight.json")) as f:
        frames = json.load(f)["frames"]
    inside = [fr for fr in frames if 1.0 <= fr["t_capture"] < 2.0]
    assert inside and all(fr["source"] == "hover" for fr in inside)
    assert frames[-1]["trust"] == "TRUSTED" and frames[-1]["source"] == "fog"
    assert s["crashed"] is None


@pytest.mark.slow
def test_dropped_replies_cost_the_deadline_in_simulated_time(tmp_path):
    from branchguard.flightsim.predictors import SplitOptions

    split = SplitOptions(verify=1, on_alarm="fallback", deadline_ms=300.0, attack="drop")
    s, out = _fly(tmp_path, "mbv2", duration_s=3.0, split=split, attack_from_s=1.0,
                  attack_to_s=2.0)
    with open(os.path.join(out, "flight.json")) as f:
        frames = json.load(f)["frames"]
    lost = [fr for fr in frames if 1.0 <= fr["t_capture"] < 2.0]
    t = s["timing"]
    assert lost and all(fr["trust"] == "LINK_LOST" and fr["source"] == "fallback"
                        for fr in lost)
    # a late reply costs trunk + the deadline + Frontnet (model milliseconds); the edge then
    # drops the session and, until it has reconnected, a frame costs trunk + Frontnet
    late = [fr for fr in lost if fr["error"].startswith("late")]
    assert late and all(fr["latency_ms"] == pytest.approx(t["trunk"] + 300 + t["fallback"],
                                                          abs=0.01) for fr in late)
    assert all(fr["latency_ms"] == pytest.approx(t["trunk"] + t["fallback"], abs=0.01)
               for fr in lost if fr["error"].startswith("no connection"))
    assert frames[-1]["source"] == "fog"


@pytest.mark.slow
def test_host_timing_uses_the_wall_clock(tmp_path):
    s, out = _fly(tmp_path, "frontnet", duration_s=1.0, timing="host")
    with open(os.path.join(out, "flight.json")) as f:
        frames = json.load(f)["frames"]
    lat = [fr["latency_ms"] for fr in frames]
    assert s["timing"]["mode"] == "host" and len(set(lat)) > 1 and min(lat) > 0
    assert all(x != pytest.approx(18.289, abs=1e-3) for x in lat)


@pytest.mark.slow
def test_split_flights_repeat_except_the_verified_branch_indices(tmp_path):
    def strip(out):
        with open(os.path.join(out, "flight.json")) as f:
            flight = json.load(f)
        for fr in flight["frames"]:
            assert len(fr.pop("verified")) == 1      # drawn by the CSPRNG: allowed to differ
        return flight

    _, a = _fly(tmp_path / "a", "mbv2", duration_s=1.0)
    _, b = _fly(tmp_path / "b", "mbv2", duration_s=1.0)
    assert strip(a) == strip(b)


def test_synthetic_spec_is_parsed_and_checked():
    from branchguard.errors import BranchguardError
    from branchguard.flightsim.predictors import SyntheticSpec, parse_synthetic

    spec = parse_synthetic("latency_ms=18.3 sd=0.1,0.05,0.05,0.2 corr_s=0.3 view=all")
    assert spec == SyntheticSpec(18.3, (0.1, 0.05, 0.05, 0.2), 0.3, "all")
    assert parse_synthetic(spec.text()) == spec
    assert parse_synthetic("") == SyntheticSpec()
    for bad, says in (("latency=3", "not one of"), ("sd=1,2", "four spreads"),
                      ("corr_s=x", "not a number"), ("view=eyes", "view must be"),
                      ("latency_ms=1", "latency_ms must be"), ("sd=1,1,1,-1", "four spreads"),
                      ("corr_s=1 corr_s=2", "given twice")):
        with pytest.raises(BranchguardError, match=says):
            parse_synthetic(bad)


def test_synthetic_noise_has_its_spread_and_correlation_and_respects_the_view():
    from branchguard.flightsim.predictors import Synthetic, SyntheticSpec

    truth = np.array([1.5, 0.0, 0.0, 0.0])
    dt = 0.02
    for corr in (0.0, 0.5):
        p = Synthetic(SyntheticSpec(20.0, (0.1, 0.05, 0.02, 0.2), corr, "camera"), seed=3)
        e = np.array([p.predict(None, truth, k * dt).pose - truth for k in range(20000)])
        # the stationary spread is sd either way (AR(1) started at its stationary spread)
        assert e.std(axis=0) == pytest.approx([0.1, 0.05, 0.02, 0.2], rel=0.1 if corr else 0.03)
        lag1 = np.corrcoef(e[:-1, 0], e[1:, 0])[0, 1]
        assert lag1 == pytest.approx(math.exp(-dt / corr) if corr else 0.0, abs=0.03)
    p = Synthetic(SyntheticSpec(20.0, (0.1, 0.0, 0.0, 0.0), 0.0, "camera"), seed=3)
    q = Synthetic(SyntheticSpec(20.0, (0.1, 0.0, 0.0, 0.0), 0.0, "all"), seed=3)
    a, b = p.predict(None, truth, 0.0, visible=False), q.predict(None, truth, 0.0, False)
    assert a.pose is None and b.pose is not None and a.latency_s == pytest.approx(0.02)
    # seeded: the same seed gives the same noise
    r = Synthetic(SyntheticSpec(20.0, (0.1, 0.0, 0.0, 0.0), 0.0, "all"), seed=3)
    assert r.predict(None, truth, 0.0).pose[0] == b.pose[0]


def test_a_short_synthetic_flight_takes_its_latency_and_its_noise(tmp_path):
    from branchguard.flightsim.flight import FlightConfig, run_flight
    from branchguard.flightsim.predictors import SyntheticSpec

    out = {}
    for sd in (0.0, 0.3):
        cfg = FlightConfig("synthetic", seed=0, duration_s=4.0, out=str(tmp_path / str(sd)),
                           video=False, progress=False,
                           synthetic=SyntheticSpec(40.0, (sd, 0.0, 0.0, 0.0), 0.0, "camera"))
        s = run_flight(cfg)
        with open(os.path.join(cfg.out, "flight.json")) as f:
            frames = json.load(f)["frames"]
        assert s["crashed"] is None and s["sources"] == {"synthetic": len(frames)}
        assert len(frames) == math.floor(4.0 / 0.04 + 1e-6) + 1
        assert s["timing"]["synthetic"] == cfg.synthetic.text()
        out[sd] = s["e_xy"]
    # the subject stands: a noiseless pose holds the drone on the target, a noisy one not
    assert out[0.0] < 0.05 < out[0.3]


def test_synthetic_options_are_checked_before_the_flight(tmp_path):
    from branchguard.errors import BranchguardError
    from branchguard.flightsim.flight import FlightConfig
    from branchguard.flightsim.predictors import SyntheticSpec

    with pytest.raises(BranchguardError, match="use --predictor synthetic"):
        FlightConfig("mocap", synthetic=SyntheticSpec(), out=str(tmp_path)).check()
    with pytest.raises(BranchguardError, match="latency_ms"):
        FlightConfig("synthetic", synthetic=SyntheticSpec(latency_ms=0.5),
                     out=str(tmp_path)).check()


def test_a_textured_world_keeps_the_plain_scene_and_shows_the_held_out_bank(tmp_path):
    """--world textured adds patterns from the "flight" bank (never in a training set) on
    their own stream: shades, clutter, light, camera and subject are the plain world's."""
    from branchguard.errors import BranchguardError
    from branchguard.flightsim.flight import Flight, FlightConfig, appearance

    for seed in range(6):
        plain, textured = appearance(seed), appearance(seed, "textured")
        assert "textures" not in plain
        assert {k: v for k, v in textured.items()
                if k not in ("textures", "texture_contrast")} == plain
        assert all(bank == "flight" for bank, _ in textured["textures"].values())
    assert any(len(appearance(s, "textured")["textures"]) >= 3 for s in range(6))
    for bad in ("sunny", "textured:0", "textured:1.5", "textured:x", "plain:0.5"):
        with pytest.raises(BranchguardError, match="--world must be one of plain, textured"):
            FlightConfig("mocap", world=bad, out=str(tmp_path)).check()
    half = appearance(3, "textured:0.5")   # the same patterns, at half their contrast
    assert half.pop("texture_contrast") == 0.5
    full = appearance(3, "textured")
    assert full.pop("texture_contrast") == 1.0 and half == full
    images = {}
    for world in ("plain", "textured"):   # the first onboard frame of each
        f = Flight(FlightConfig("mocap", seed=0, duration_s=0.3, out=str(tmp_path / world),
                                video=True, progress=False, world=world))
        _first_image(f)
        images[world] = f.last_image
        f.close()
    assert (images["plain"] != images["textured"]).mean() > 0.05


def _first_image(f):
    """Reset a flight and step it until the camera has delivered a frame (at most 50 steps)."""
    f.reset()
    for _ in range(50):
        if f.last_image is not None:
            return f.last_image
        f.step()
    return f.last_image


def test_the_lab_world_flies_a_held_out_person_through_the_camera_model(tmp_path):
    """--world lab: a held-out subject in the held-out room, frames from the camera model,
    blurred by the drone's own rotation; lab:train keeps to training people and rooms."""
    from branchguard.data import people as ppl
    from branchguard.data.imagestats import high_frequency_share
    from branchguard.flightsim.flight import Flight, FlightConfig, appearance

    looks = [appearance(s, "lab") for s in range(6)]
    assert {look["person"] for look in looks} == set(ppl.TEST_SUBJECTS)
    assert {look["room"]["layout"] for look in looks} == {"lab-c"}
    train = [appearance(s, "lab:train") for s in range(6)]
    assert {t["person"] for t in train} <= set(ppl.TRAIN_SUBJECTS)
    assert {t["room"]["layout"] for t in train} == {"lab-d"}
    f = Flight(FlightConfig("mocap", seed=1, duration_s=0.3, out=str(tmp_path), video=True,
                            progress=False, world="lab"))
    _first_image(f)
    image = f.last_image
    assert image.shape == (96, 160) and image.dtype == np.uint8 and image.std() > 5
    from branchguard.data.world import DroneState, SubjectState

    d = DroneState(-1.0, 0.0, 1.4, 0.0)
    f.world.set_subject(SubjectState(0.5, 0.0, math.pi, 0.0, True))
    still = f.world.capture(d, 0, (0, 0, 0), (0, 0, 0), lambda dt: f.world.subject)
    spun = f.world.capture(d, 0, (0, 0, 0), (0, 0, 3.0), lambda dt: f.world.subject)
    assert high_frequency_share(spun) < 0.8 * high_frequency_share(still)
    f.close()


def test_the_lab_mesh_world_flies_the_same_room_and_person_with_a_mesh_body(tmp_path):
    """--world lab-mesh: lab's room, subject and camera for the same seed, synth-6's body;
    --world lab-7: the same through synth-7's camera."""
    pytest.importorskip("anny", reason="the people extra (anny) is not installed")
    from branchguard.flightsim.flight import Flight, FlightConfig, appearance

    for seed in range(3):
        a, b = appearance(seed, "lab"), appearance(seed, "lab-mesh")
        c = appearance(seed, "lab-7")                 # synth-7's camera: only the lens differs
        assert a["person"] == b["person"] == c["person"] and a["room"] == b["room"] == c["room"]
        assert a["exposure"] == b["exposure"] != c["exposure"]
        assert c["exposure"].blur_sigma_px == 0.6 and b["exposure"].blur_sigma_px == 1.2
    f = Flight(FlightConfig("mocap", seed=1, duration_s=0.3, out=str(tmp_path),
                            progress=False, world="lab-mesh"))
    _first_image(f)
    assert f.world.world.people_kind == "mesh"
    assert f.last_image.shape == (96, 160) and f.last_image.std() > 5
    assert f.world.camera.profile.name == "aideck-hm01b0"
    f.close()
    f = Flight(FlightConfig("mocap", seed=1, duration_s=0.3, out=str(tmp_path / "7"),
                            progress=False, world="lab-7"))
    f.reset()
    assert f.world.camera.profile.name == "aideck-hm01b0-v2"
    assert f.world.world.people_kind == "mesh"
    f.close()
