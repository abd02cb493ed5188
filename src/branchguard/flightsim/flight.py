"""The closed-loop follow-me flight (docs/flight.md).

Simulated time is the drone's: physics at 500 Hz, follow-me setpoints at 100 Hz, and a
predictor pipeline that captures an image when it is free, takes its latency (the planner's
model of the target hardware, or this host's wall clock) and delivers the pose at capture time
+ latency, when the next image is captured. Between frames the world waits for the host, so
results do not depend on how fast this machine is (with ``timing="model"``).
"""

from __future__ import annotations

import json
import math
import os
import time
from dataclasses import asdict, dataclass, field

import numpy as np

from branchguard.errors import BranchguardError
from branchguard.flightsim import followme, path
from branchguard.flightsim.crazyflie import PHYSICS_HZ, Quadrotor, VelocityController
from branchguard.flightsim.predictors import (
    PREDICTORS,
    SplitOptions,
    SyntheticSpec,
    make_predictor,
)
from branchguard.flightsim.summary import LOG_HZ, summarize

FLIGHT_SEED_TAG = 0xF117     # appearance seeds [FLIGHT_SEED_TAG, seed]: never a training seed
# flat grey surfaces, patterns from the flight's own bank (textured:C, C in (0, 1]: the
# same patterns at contrast C, texture_bank), or the held-out lab through the camera model
# (lab; lab:train, a training-materials hall for on-policy data: flightsim/labworld.py)
WORLDS = ("plain", "textured", "lab", "lab:train")
CRASH_RADIUS_M = 0.06       # the drone's half span with propellers


def check_control(feedforward: str = "subject", lost: str = "hover",
                  pose_time: str = "arrival", geofence_m: float = 0.0) -> None:
    """The follow-me controller's options (--feedforward, --lost, --pose-time, --geofence):
    one line naming a bad one."""
    from branchguard.data.world import ROOM_HALF_SIZE_M

    if not (math.isfinite(geofence_m) and 0 <= geofence_m <= ROOM_HALF_SIZE_M - 1.0):
        raise BranchguardError(f"--geofence must be 0 (off) or a margin in (0, "
                               f"{ROOM_HALF_SIZE_M - 1.0:g}] m inside the walls, got "
                               f"{geofence_m}")
    for flag, value, allowed in (("--feedforward", feedforward, followme.FEEDFORWARDS),
                                 ("--lost", lost, followme.LOST_MODES),
                                 ("--pose-time", pose_time, followme.POSE_TIMES)):
        if value not in allowed:
            raise BranchguardError(f"{flag} must be one of {', '.join(allowed)}, got "
                                   f"{value!r}")


@dataclass
class FlightConfig:
    predictor: str = "mbv2"
    model: str = "models/mbv2-8.bgm"
    seed: int = 0
    duration_s: float | None = None          # default: the whole path
    timing: str = "model"                    # model (planner, target hardware) or host
    split: SplitOptions = field(default_factory=SplitOptions)
    attack_from_s: float | None = None
    attack_to_s: float | None = None
    out: str = "runs/flight"
    video: bool = True
    progress: bool = True
    path: str = "follow"                     # flightsim/path.py: follow (the path) or stand
    # data collection (branchguard dataset flights), off in every reported flight:
    perturb_every_s: float = 0.0             # redraw a target offset this often (0: never)
    expert_takeover_m: float = 0.0           # the truth steers while the drone is this far
                                             # off its target (0: never; DAgger's expert)
    record: str | None = None                # an MCAP recording for Foxglove (sim/record.py)
    feedforward: str = "subject"             # followme.FEEDFORWARDS: nanocockpit's, or the
                                             # target's own velocity
    lost: str = "hover"                      # followme.LOST_MODES: nanocockpit's hover, or
                                             # turn to search for the subject
    pose_time: str = "arrival"               # followme.POSE_TIMES: nanocockpit's, or the
                                             # image's capture time (latency compensated)
    geofence_m: float = 0.0                  # > 0: keep the drone this far inside the walls
                                             # (followme's fence; 0: none, as nanocockpit)
    synthetic: SyntheticSpec | None = None   # predictor "synthetic": what it delivers
                                             # (None: SyntheticSpec's defaults)
    world: str = "plain"                     # WORLDS: textured puts patterns from the
                                             # "flight" bank, one no training set shows

    def check(self) -> None:
        """Everything a user can get wrong, before any work."""
        from branchguard.flightsim.timing import TIMINGS

        if self.predictor not in PREDICTORS:
            raise BranchguardError(f"--predictor must be one of {', '.join(PREDICTORS)}, got "
                                   f"{self.predictor!r}")
        path.get(self.path)
        check_world(self.world)
        if self.timing not in TIMINGS:
            raise BranchguardError(f"--timing must be model or host, got {self.timing!r}")
        if self.duration_s is not None and not (math.isfinite(self.duration_s) and
                                                0 < self.duration_s <= 600):
            raise BranchguardError(f"--duration must be in (0, 600] seconds, got "
                                   f"{self.duration_s}")
        check_control(self.feedforward, self.lost, self.pose_time, self.geofence_m)
        if self.synthetic is not None:
            if self.predictor != "synthetic":
                raise BranchguardError("--synthetic describes the synthetic predictor: use "
                                       "--predictor synthetic")
            self.synthetic.check()
        if self.record is not None:
            from branchguard.sim.record import check_path

            check_path(self.record)
        if self.predictor not in ("mocap", "synthetic") and not os.path.exists(self.model):
            raise BranchguardError(f"{self.model}: model file not found (the shipped models "
                                   f"live in models/; see docs/models.md)")
        s = self.split
        if self.split.attack:
            # (the mode and its --set values are checked by the CLI with attacks/, which
            # sim/ does not import; the fog or proxy refuses them too)
            if self.predictor != "mbv2":
                raise BranchguardError("--attack acts on the split system: use --predictor "
                                       "mbv2")
            if s.attack_via not in ("fog", "proxy"):
                raise BranchguardError(f"--attack-via must be fog or proxy, got "
                                       f"{s.attack_via!r}")
            a, b = self.attack_from_s, self.attack_to_s
            if a is None or b is None or not 0 <= a < b:
                raise BranchguardError("--attack needs 0 <= --attack-from < --attack-to "
                                       "(seconds of flight)")
        from branchguard.runtime.edge import OnAlarm

        if s.on_alarm not in {m.value for m in OnAlarm}:   # the edge's reactions, one list
            raise BranchguardError(f"--on-alarm must be fallback, hover or watch, got "
                                   f"{s.on_alarm!r}")
        if not 0 <= s.verify <= 64:
            raise BranchguardError(f"--verify must be 0 (off) or a branch count, got {s.verify}")
        if s.key_file and not os.path.exists(s.key_file):
            raise BranchguardError(f"{s.key_file}: key file not found")
        from branchguard.planner.profiles import load_device, load_link

        load_device(s.device)
        load_link(s.link)
        if self.predictor == "mbv2":
            from branchguard.engine import load_model
            from branchguard.runtime.edge import EdgeConfig

            EdgeConfig(verify=s.verify, on_alarm=s.on_alarm,
                       deadline_ms=s.deadline_ms,
                       recovery_frames=s.recovery_frames).check(load_model(self.model))


def check_world(world: str) -> None:
    if not world.startswith("lab"):
        world_contrast(world)
    elif world not in WORLDS:
        raise BranchguardError(f"--world must be one of {', '.join(WORLDS)} or textured:C, "
                               f"got {world!r}")


def world_contrast(world: str) -> float:
    """The patterns' contrast of a --world value: 0 for plain, 1 for textured, C for
    textured:C (0 < C <= 1); BranchguardError naming a bad value."""
    if world == "plain":
        return 0.0
    if world == "textured":
        return 1.0
    name, _, value = world.partition(":")
    try:
        c = float(value) if name == "textured" else math.nan
    except ValueError:
        c = math.nan
    if not 0.0 < c <= 1.0:  # nan fails too
        raise BranchguardError(f"--world must be one of {', '.join(WORLDS)} or textured:C with "
                               f"a pattern contrast C in (0, 1], got {world!r}")
    return c


def appearance(seed: int, world: str = "plain") -> dict:
    """The flight's scene from its seed (SeedSequence [FLIGHT_SEED_TAG, seed]: the training
    sets use [seed, index] with seeds 0..2, so a flight never shows a training subject):
    shades, subject height, clutter near the walls, light, camera effects within the
    training ranges; with ``world`` "textured" also patterns on the floor, walls, clutter
    and clothes as synth-4 draws them, from the "flight" texture bank (its own stream
    [FLIGHT_SEED_TAG, seed, 4], so the rest of the scene is the plain world's)."""
    from branchguard.data.synth import SynthRanges, sample_shades
    from branchguard.data.world import ROOM_HALF_SIZE_M, SUBJECT_HEIGHTS_M

    if world.startswith("lab"):
        from branchguard.flightsim.labworld import lab_look

        return lab_look(seed, world)
    rng = np.random.default_rng([FLIGHT_SEED_TAG, seed])
    r = SynthRanges()
    shades = sample_shades(rng)
    clutter = []
    h = ROOM_HALF_SIZE_M - 0.6
    for _ in range(int(rng.integers(2, 7))):           # along the walls, off the path
        side, along = int(rng.integers(4)), float(rng.uniform(-h, h))
        x, y = [(h, along), (-h, along), (along, h), (along, -h)][side]
        clutter.append((x, y, float(rng.uniform(0, math.pi)), float(rng.uniform(0.05, 0.95))))
    az, el = rng.uniform(-math.pi, math.pi), rng.uniform(math.radians(30), math.radians(80))
    light = {"lightDirection": (math.cos(az) * math.cos(el), math.sin(az) * math.cos(el),
                                math.sin(el)),
             "lightAmbientCoeff": float(rng.uniform(0.4, 0.8)),
             "lightDiffuseCoeff": float(rng.uniform(0.2, 0.6)), "lightSpecularCoeff": 0.05}
    camera = {"gain": float(rng.uniform(0.8, 1.25)), "gamma": float(rng.uniform(0.9, 1.1)),
              "noise_sd": float(rng.uniform(*r.noise_sd)), "blur": False,
              "noise_seed": int(rng.integers(2**31))}
    look = {"shades": shades, "height_index": int(rng.integers(len(SUBJECT_HEIGHTS_M))),
            "clutter": clutter, "light": light, "camera": camera}
    contrast = world_contrast(world)
    if contrast > 0:
        from branchguard.data.synth import sample_textures

        look["textures"] = sample_textures(np.random.default_rng([FLIGHT_SEED_TAG, seed, 4]),
                                           "flight")
        look["texture_contrast"] = contrast
    return look


def _crash(s, roll: float, pitch: float) -> str:
    """Why the drone has crashed, or "": it touched a wall or the floor, or flipped over."""
    from branchguard.data.world import ROOM_HALF_SIZE_M

    limit = ROOM_HALF_SIZE_M - 0.05 - CRASH_RADIUS_M
    if abs(s.pos[0]) > limit or abs(s.pos[1]) > limit:
        return "hit a wall"
    if s.pos[2] < CRASH_RADIUS_M:
        return "hit the floor"
    if abs(roll) > math.pi / 2 or abs(pitch) > 1.4:
        return "flipped over"
    return ""


def _r(v, nd=4):
    return None if v is None else [round(float(x), nd) for x in v]


PERTURB_TAG = 0xDA7A


def target_offset(rng: np.random.Generator) -> tuple[float, float, float, float]:
    """A data-collection target offset: distance -0.9..+1.2 m (the drone 0.6-2.7 m from the
    subject), lateral +-0.8 m, altitude -0.4..+0.3 m, yaw +-35 deg (the subject towards the
    image's edge) (docs/data.md)."""
    return (float(rng.uniform(-0.9, 1.2)), float(rng.uniform(-0.8, 0.8)),
            float(rng.uniform(-0.4, 0.3)), math.radians(float(rng.uniform(-35.0, 35.0))))


def run_flight(cfg: FlightConfig, on_frame=None, frame_every: int = 1) -> dict:
    """Fly; write flight.json, summary.json, the plots and the video into cfg.out.
    ``on_frame(image, truth, visible)`` (data collection) is called with every
    ``frame_every``-th captured frame, rendered for every predictor."""
    cfg.check()
    os.makedirs(cfg.out, exist_ok=True)
    flight = Flight(cfg, on_frame, frame_every)
    try:
        flight.reset()
        while not flight.done:
            flight.step()
    finally:
        flight.close()
    return flight.write()


class Flight:
    """One follow-me flight as an environment (the shape of gym-pybullet-drones' BaseAviary):
    ``reset()`` builds the world, the drone and the predictor; each ``step()`` is one physics
    tick at PHYSICS_HZ: deliver a pose that is due, flip the attack, capture a frame when the
    predictor is free, run the controller at followme.CONTROL_HZ, log at LOG_HZ, integrate;
    ``done`` after the last tick; ``write()`` the files and the summary. Crash = termination:
    the drone stays where it hit, the log goes on."""

    def __init__(self, cfg: FlightConfig, on_frame=None, frame_every: int = 1):
        self.cfg, self.on_frame, self.frame_every = cfg, on_frame, frame_every
        self.rows: list[dict] = []
        self.frames: list[dict] = []
        self.video: list = []           # (t, image, row, frame) every 0.2 s, for the GIF
        self.clip: list = []            # every captured frame, for the MP4
        self.pending = None             # (deliver at, Prediction, pos, yaw, truth, t) at capture t
        self.crashed = None             # (time, why): hit a wall or the floor, or flipped
        self.k = 0
        self.done = False
        self.world = self.drone = self.pred = self.rec = self.bar = None

    # ---- reset ----------------------------------------------------------------------------
    def reset(self) -> None:
        from branchguard.data.world import World, room_boxes

        cfg = self.cfg
        route, start = path.route(cfg.path)
        seconds = cfg.duration_s or (60.0 if cfg.path == "stand" else path.duration(route))
        self.track = path.track(seconds, path=route, start=start)
        self.look = look = appearance(cfg.seed, cfg.world)
        if cfg.world.startswith("lab"):
            from branchguard.flightsim.labworld import FlightLab

            self.world = FlightLab(look)
        else:
            self.world = World()
            self.world.set_shades(look["shades"])
            self.world.set_clutter(look["clutter"])
            self.world.set_textures(look.get("textures"), look.get("texture_contrast", 1.0))
            self.world.light = look["light"]
        s0 = self.track.at(0.0)
        start = followme.target_of((s0["x"], s0["y"]), s0["yaw"], (s0["x"] + 2.0, s0["y"]))
        self.drone = Quadrotor((start[0], start[1], followme.TARGET_ALTITUDE_M),
                               s0["yaw"] + math.pi)
        self.ctl = VelocityController(self.drone.state)
        from branchguard.data.world import ROOM_HALF_SIZE_M

        self.fm = followme.FollowMe(cfg.feedforward, cfg.lost, cfg.pose_time,
                                    ROOM_HALF_SIZE_M - cfg.geofence_m if cfg.geofence_m
                                    else None)
        self.perturb = np.random.default_rng([PERTURB_TAG, cfg.seed]) \
            if cfg.perturb_every_s else None
        self.next_perturb = 0.0
        self.takeovers = 0
        self.pred = make_predictor(cfg.predictor, cfg.model, cfg.seed, cfg.timing, cfg.split,
                                   cfg.synthetic)
        if cfg.record:
            from branchguard.sim.record import Recorder

            self.rec = Recorder(cfg.record)
            self.rec.scene(room_boxes(), look["clutter"])
        self.attack = cfg.split.attack is not None
        self.attack_on = False
        self.next_capture = 0.0
        self.state_source, self.state_trust = "none", ""
        self.n_steps = int(round(seconds * PHYSICS_HZ))
        self.video_every = 0.2 if cfg.video else None
        self.next_video = 0.0
        self.last_image = None
        self.sp = followme.Setpoint(np.zeros(3), 0.0, True, None)
        self.wall0 = time.perf_counter()
        if cfg.progress:
            from tqdm import tqdm

            self.bar = tqdm(total=int(seconds), unit="sim s", desc=f"fly {cfg.predictor}",
                            leave=False)
        self.pred.start(cfg.out)

    # ---- one physics tick -----------------------------------------------------------------
    def step(self) -> None:
        k = self.k
        t = k / PHYSICS_HZ
        s = self.drone.state
        roll, pitch, yaw = s.rpy
        subj = self.track.at(t)
        if self.crashed is None:
            why = _crash(s, roll, pitch)
            if why:
                self.crashed = (t, why)
                self.pending = None
        if self.pending is not None and t >= self.pending[0] - 1e-9:
            self._deliver(t)
        self._attack_switch(t)
        if self.crashed is None and self.pending is None and t >= self.next_capture - 1e-9:
            self._capture(k, t, s, roll, pitch, yaw, subj)
        if self.perturb is not None and t >= self.next_perturb:
            self.fm.offset = target_offset(self.perturb)
            self.next_perturb += self.cfg.perturb_every_s
        if k % (PHYSICS_HZ // followme.CONTROL_HZ) == 0:
            self._control(t, s, yaw)
        if k % (PHYSICS_HZ // LOG_HZ) == 0:
            self._log(t, s, roll, pitch, yaw, subj)
        if self.bar is not None and k % PHYSICS_HZ == 0 and k:
            self.bar.update(1)
        if k < self.n_steps and self.crashed is None:
            self.drone.step(self.ctl(self.drone.state))
        self.k += 1
        self.done = self.k > self.n_steps

    def _deliver(self, t: float) -> None:
        """The pose of the last captured frame arrives (its latency is over)."""
        _, p, cap_pos, cap_yaw, cap_truth, t_cap = self.pending
        fm, rows = self.fm, self.rows
        far = self.cfg.expert_takeover_m and rows and \
            rows[-1]["e_xy"] > self.cfg.expert_takeover_m
        if far:  # the expert steers; the frame was still recorded as flown
            self.takeovers += 1
            fm.measure(t, cap_truth, cap_pos, cap_yaw, t_cap)
        elif p.pose is not None:
            fm.measure(t, p.pose, cap_pos, cap_yaw, t_cap)
        elif p.source == "hover":
            fm.edge_says_hover()         # the edge says hover: hover now
        else:
            fm.frame_without_pose()
        # the edge's alarm with Frontnet's pose (--on-alarm watch): hold position, face it
        fm.watch = p.source == "watch" and not far
        self.state_source, self.state_trust = p.source, p.trust
        self.frames[-1]["t_deliver"] = round(t, 4)
        self.pending = None

    def _attack_switch(self, t: float) -> None:
        """The attacker's switch flips between frames, so the window is exact in sim time."""
        cfg = self.cfg
        free = self.crashed is None and self.attack and self.pending is None
        if free and not self.attack_on and cfg.attack_from_s <= t < cfg.attack_to_s:
            self.pred.set_attack(True)
            self.attack_on = True
        if free and self.attack_on and t >= cfg.attack_to_s:
            self.pred.set_attack(False)
            self.attack_on = False

    def _capture(self, k: int, t: float, s, roll: float, pitch: float, yaw: float,
                 subj: dict) -> None:
        """The predictor is free: render the onboard camera, start its prediction."""
        from branchguard.data.synth import camera_effects
        from branchguard.data.world import DroneState, SubjectState

        cfg, look, world, frames = self.cfg, self.look, self.world, self.frames

        def subject(at: dict) -> SubjectState:
            return SubjectState(at["x"], at["y"], at["yaw"], (at["walked"] / path.STRIDE_M) % 1.0,
                                at["speed"] < 0.05, look.get("height_index", 1))

        world.set_subject(subject(subj))
        cam = DroneState(float(s.pos[0]), float(s.pos[1]), float(s.pos[2]), yaw, -pitch, roll)
        truth = world.label(cam)
        image = None
        record = self.on_frame is not None and len(frames) % self.frame_every == 0
        if self.pred.needs_image or record or self.rec or cfg.video:
            if cfg.world.startswith("lab"):   # the camera model, blurred by the motion
                rates = (s.ang_vel[0], -s.ang_vel[1], s.ang_vel[2])
                image = world.capture(cam, k, s.vel, rates,
                                      lambda dt: subject(self.track.at(t + dt)))
            else:
                camera = dict(look["camera"], noise_seed=look["camera"]["noise_seed"] + k)
                image = camera_effects(world.render(cam), camera)
            self.last_image = image
        visible = world.visible(cam)
        if record:
            self.on_frame(image, truth, visible)
        p = self.pred.predict(image, truth, t, visible=visible)
        self.pending = (t + p.latency_s, p, s.pos.copy(), yaw, truth, t)
        self.next_capture = t + p.latency_s
        frames.append({"t_capture": round(t, 4), "t_deliver": None, "source": p.source,
                       "trust": p.trust, "pose": _r(p.pose), "truth": _r(truth),
                       "visible": visible,
                       "verified": p.verified, "latency_ms": round(1000 * p.latency_s, 3),
                       "error": p.error})
        if self.rec:
            self.rec.frame(image, frames[-1])
        if cfg.video:  # every captured frame, for the MP4
            self.clip.append((t, image, self.rows[-1] if self.rows else None, frames[-1]))

    def _control(self, t: float, s, yaw: float) -> None:
        self.sp = sp = self.fm.control(t, s.pos, yaw)
        if sp.hover:  # hold position (turning only to watch the subject, --on-alarm watch)
            self.ctl.set_velocity(np.zeros(3), sp.yaw_rate)
        else:
            self.ctl.set_velocity(sp.velocity, sp.yaw_rate)

    def _log(self, t: float, s, roll: float, pitch: float, yaw: float, subj: dict) -> None:
        desired = followme.target_of((subj["x"], subj["y"]), subj["yaw"], s.pos[:2])
        e_xy = math.hypot(desired[0] - s.pos[0], desired[1] - s.pos[1])
        e_th = abs(followme.wrap(desired[3] - yaw))
        est = self.fm.estimate(t)
        sp = self.sp
        self.rows.append({"t": round(t, 3),
                          "drone": _r([*s.pos, yaw, pitch, roll]),
                          "subject": _r([subj["x"], subj["y"], subj["yaw"]]),
                          "target": _r(desired), "setpoint": _r([*sp.velocity, sp.yaw_rate]),
                          "estimate": _r(None if est is None else est[:4]),
                          "source": self.state_source, "trust": self.state_trust,
                          "hover": sp.hover, "search": sp.search, "watch": sp.watch,
                          "attack": self.attack_on,
                          "crashed": self.crashed is not None,
                          "e_xy": round(e_xy, 4),
                          "e_theta": round(e_th, 4)})
        if self.rec:
            self.rec.row(self.rows[-1])
        if self.video_every and t >= self.next_video and self.last_image is not None:
            self.video.append((t, self.last_image, self.rows[-1], self.frames[-1]))
            self.next_video += self.video_every

    # ---- the end --------------------------------------------------------------------------
    def close(self) -> None:
        """Release the simulator, the predictor's processes and the recording."""
        if self.bar is not None:
            self.bar.close()
        for part in (self.pred, self.world, self.drone, self.rec):
            if part is not None:
                part.close()
        self.wall = time.perf_counter() - getattr(self, "wall0", time.perf_counter())

    def write(self) -> dict:
        """flight.json, summary.json, the plots and the videos; the summary."""
        cfg, rows, frames, crashed = self.cfg, self.rows, self.frames, self.crashed
        summary = summarize(cfg, rows, frames, self.wall, self.pred,
                            None if crashed is None else crashed[0])
        summary["crashed"] = None if crashed is None else {"t": round(crashed[0], 3),
                                                           "why": crashed[1]}
        if cfg.expert_takeover_m:
            summary["expert_frames"] = self.takeovers
        with open(os.path.join(cfg.out, "flight.json"), "w") as f:
            json.dump({"config": _config_dict(cfg), "timing": summary["timing"], "rows": rows,
                       "frames": frames}, f, separators=(",", ":"))
        with open(os.path.join(cfg.out, "summary.json"), "w") as f:
            json.dump(summary, f, indent=2)
        from branchguard.flightsim.plots import error_plot, flight_mp4, flight_video, topview_plot

        topview_plot(rows, os.path.join(cfg.out, "trajectory.png"), summary)
        error_plot(rows, os.path.join(cfg.out, "errors.png"), summary)
        if cfg.video and self.video:
            summary["video"] = flight_video(self.video, rows,
                                            os.path.join(cfg.out, "flight"))["gif"]
            # frame 0 precedes row 0
            clip = [(t, im, r or rows[0], f) for t, im, r, f in self.clip]
            mp4 = flight_mp4(clip, rows, os.path.join(cfg.out, "flight.mp4"),
                             len(clip) / max(rows[-1]["t"], 1e-9))
            if mp4:
                summary["mp4"] = mp4
            with open(os.path.join(cfg.out, "summary.json"), "w") as f:
                json.dump(summary, f, indent=2)
        return summary


def _config_dict(cfg: FlightConfig) -> dict:
    d = asdict(cfg)
    d.pop("progress")
    d.pop("out")
    return d
