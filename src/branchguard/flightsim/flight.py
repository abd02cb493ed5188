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
from dataclasses import asdict

import numpy as np

from branchguard.flightsim import followme, path
from branchguard.flightsim.config import (  # noqa: F401 - the flight's names, one import
    CRASH_RADIUS_M,
    WORLDS,
    FlightConfig,
    check_control,
    check_world,
    world_contrast,
)
from branchguard.flightsim.crazyflie import PHYSICS_HZ, Quadrotor, VelocityController
from branchguard.flightsim.predictors import PREDICTORS, make_predictor  # noqa: F401
from branchguard.flightsim.scene import (  # noqa: F401
    FLIGHT_SEED_TAG,
    PERTURB_TAG,
    appearance,
    target_offset,
)
from branchguard.flightsim.summary import LOG_HZ, summarize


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
            json.dump({"config": config_dict(cfg), "timing": summary["timing"], "rows": rows,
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


def config_dict(cfg: FlightConfig) -> dict:
    d = asdict(cfg)
    d.pop("progress")
    d.pop("out")
    return d
