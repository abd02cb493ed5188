"""synth-5: follow-me frames of procedural people in lab-like rooms, seen through the
AI-deck camera model (data/camera.py), with motion blur from the drone's and the
subject's motion during the exposure and the real-data papers' augmentations on top.

The "train" split shows subjects 0-13 in rooms lab-a and lab-b; the "test" split shows the
held-out subjects 14-16 in the held-out room lab-c. Each sample draws from its own RNG
seeded by (seed, 5, split, index), so bytes never depend on the worker count.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from branchguard.data import people as ppl
from branchguard.data.camera import (
    PROFILE_V1,
    AIDeckCamera,
    Exposure,
    draw_exposure,
    load_profile,
    project,
    subframe_count,
)
from branchguard.data.lab import (
    LAYOUTS,
    N_CURTAINS,
    TEST_LAYOUT,
    TRAIN_LAYOUTS,
    LabWorld,
    PersonState,
)
from branchguard.data.textures import N_TEXTURES
from branchguard.data.world import DroneState, camera_axes, wrap_angle

SPLITS = ("train", "test")


@dataclass(frozen=True)
class LabRanges:
    """synth-5's sampling distributions (docs/data.md gives each reason)."""

    split: str = "train"
    distance_m: tuple[float, float] = (0.5, 3.5)       # feet along the ground
    distance_mode_m: float = 1.5                        # the controller's operating point
    distance_sd_m: float = 0.35
    distance_mode_fraction: float = 0.6
    far_fraction: float = 0.15                          # one that walked on: 3.5-7 m
    far_distance_m: tuple[float, float] = (3.5, 7.0)
    in_view_bearing_deg: float = 38.0
    edge_bearing_deg: tuple[float, float] = (38.0, 70.0)
    edge_fraction: float = 0.14
    behind_fraction: float = 0.08
    altitude_m: tuple[float, float] = (0.9, 1.8)
    altitude_mode_m: float = 1.4
    altitude_sd_m: float = 0.12
    tilt_sd_deg: float = 8.0
    tilt_limit_deg: float = 20.0
    phi_facing_fraction: float = 0.65
    phi_facing_sd_rad: float = 0.6
    motions: tuple[float, float, float, float] = (0.5, 0.2, 0.15, 0.15)  # people.MOTIONS
    walk_speed_mps: tuple[float, float] = (0.6, 1.4)
    yaw_rate_sd: float = 0.8                            # rad/s, follow-me turning
    tilt_rate_sd: float = 0.5
    drone_speed_mps: float = 1.0
    bystander_probability: float = 0.3
    wall_margin_m: float = 1.2                          # drone and subject stay inside it


def _wall_pose(lay, wall: int, along: float, off: float) -> tuple[float, float, float]:
    """(x, y, yaw) at ``along`` (-1..1 of the wall's length) ``off`` metres in from wall
    ``wall``, the body's +x axis pointing into the room."""
    hx, hy = lay.size_m[0] / 2, lay.size_m[1] / 2
    if wall == 0:
        return hx - off, along * hy, math.pi
    if wall == 1:
        return -hx + off, along * hy, 0.0
    if wall == 2:
        return along * hx, hy - off, -math.pi / 2
    return along * hx, -hy + off, math.pi / 2


def _in_front(x: float, y: float, yaw: float, d: float) -> tuple[float, float]:
    return x + d * math.cos(yaw), y + d * math.sin(yaw)


def sample_room(rng: np.random.Generator, layout: str, profile) -> dict:
    """A room scene for LabWorld.set_room: materials, furniture, emissive levels, light."""
    lay = LAYOUTS[layout]

    def tex(p: float) -> int:
        on, k = rng.random() < p, int(rng.integers(N_TEXTURES))
        return k if on else -1

    mats = {"floor": float(rng.uniform(*lay.floor_gray)),
            "walls": [float(rng.uniform(*lay.wall_gray)) for _ in range(4)],
            "ceiling": float(rng.uniform(*lay.ceiling_gray)),
            "textures": [tex(0.6), tex(0.35), tex(0.35)]}
    free_walls = [w for w in range(4) if w not in lay.window_walls]
    furn: dict[str, list] = {k: [] for k in lay.furniture}
    furn["window"], furn["light"] = [], []
    per_wall = max(1, lay.windows // len(lay.window_walls))
    for w in lay.window_walls:
        for j in range(per_wall):
            along = -0.75 + 1.5 * (j + 0.5) / per_wall + float(rng.uniform(-0.08, 0.08))
            x, y, yaw = _wall_pose(lay, w, along, 0.02)
            t = int(rng.integers(N_CURTAINS)) if lay.curtains else -1
            furn["window"].append((x, y, 1.45, yaw, float(rng.uniform(0.8, 1.0)), t))
    nx, ny = lay.lights
    for i in range(nx):
        for j in range(ny):
            x = (i + 0.5) / nx * lay.size_m[0] - lay.size_m[0] / 2
            y = (j + 0.5) / ny * lay.size_m[1] - lay.size_m[1] / 2
            furn["light"].append((x, y, lay.ceiling_m - 0.02, 0.0, 1.0, -1))
    for kind, (lo, hi) in lay.furniture.items():
        for _ in range(int(rng.integers(lo, hi + 1))):
            wall = int(rng.choice(free_walls if kind in ("door", "shelf", "poster") and
                                  free_walls else range(4)))
            along = float(rng.uniform(-0.85, 0.85))
            gray = float(rng.uniform(0.05, 0.95))
            t = tex(0.3)
            if kind == "door":
                x, y, yaw = _wall_pose(lay, wall, along, 0.03)
                furn[kind].append((x, y, 0.0, yaw, float(rng.uniform(0.1, 0.7)), -1))
            elif kind in ("desk", "shelf", "box"):
                off = {"desk": 0.45, "shelf": 0.2, "box": 0.6}[kind]
                x, y, yaw = _wall_pose(lay, wall, along, off)
                furn[kind].append((x, y, 0.0, yaw, gray, t))
            elif kind == "poster":
                x, y, yaw = _wall_pose(lay, wall, along, 0.02)
                furn[kind].append((x, y, float(rng.uniform(1.2, 1.8)), yaw, gray,
                                   int(rng.integers(N_TEXTURES))))
            elif kind in ("monitor", "chair", "clutter"):
                desks = furn.get("desk", [])
                if kind != "clutter" and desks:
                    dx, dy, _, dyaw, _, _ = desks[int(rng.integers(len(desks)))]
                    if kind == "monitor":
                        mx, my = _in_front(dx, dy, dyaw + math.pi, 0.15)
                        furn[kind].append((mx, my, 0.76, dyaw, float(rng.uniform(0.02, 0.2)), -1))
                    else:
                        cx, cy = _in_front(dx, dy, dyaw, float(rng.uniform(0.55, 0.8)))
                        furn[kind].append((cx, cy, 0.0, dyaw + math.pi +
                                           float(rng.uniform(-0.6, 0.6)), gray, -1))
                else:
                    x, y, yaw = _wall_pose(lay, wall, along, float(rng.uniform(0.2, 0.6)))
                    on_desk = kind == "clutter" and desks and rng.random() < 0.5
                    if on_desk:
                        dx, dy, _, dyaw, _, _ = desks[int(rng.integers(len(desks)))]
                        x = dx + float(rng.uniform(-0.3, 0.3))
                        y = dy + float(rng.uniform(-0.6, 0.6))
                    furn[kind].append((x, y, 0.76 if on_desk else 0.0,
                                       float(rng.uniform(0, math.pi)), gray, t))
    emissive = {"light": [math.exp(rng.uniform(*np.log(profile.light_panel)))
                          for _ in furn["light"]],
                "window": [math.exp(rng.uniform(*np.log(profile.window)))
                           for _ in furn["window"]]}
    az = float(rng.uniform(-math.pi, math.pi))
    tilt = float(rng.uniform(0.0, 0.45))
    ambient = float(rng.uniform(0.5, 0.8))
    light = {"lightDirection": (math.sin(tilt) * math.cos(az), math.sin(tilt) * math.sin(az),
                                math.cos(tilt)),
             "lightAmbientCoeff": ambient, "lightDiffuseCoeff": 1.0 - ambient,
             "lightSpecularCoeff": 0.02}
    return {"layout": layout, "materials": mats, "furniture": furn, "emissive": emissive,
            "light": light}


def _inside(lay, r: LabRanges, x: float, y: float) -> bool:
    m = r.wall_margin_m
    return abs(x) <= lay.size_m[0] / 2 - m and abs(y) <= lay.size_m[1] / 2 - m


def draw_bearing_deg(rng: np.random.Generator, r) -> float:
    """The subject's bearing off the camera axis: in view, cut at the image's edge, or
    behind (``r``'s in_view_bearing_deg, edge_bearing_deg and their fractions)."""
    u = rng.random()
    side = 1.0 if rng.random() < 0.5 else -1.0
    if u < r.behind_fraction:
        return float(rng.uniform(100.0, 260.0))
    if u < r.behind_fraction + r.edge_fraction:
        return side * float(rng.uniform(*r.edge_bearing_deg))
    return float(rng.uniform(-r.in_view_bearing_deg, r.in_view_bearing_deg))


def _geometry(rng: np.random.Generator, r: LabRanges, lay) -> tuple:
    """Drone state and the subject's (x, y, yaw) drawn like a follow-me flight, both
    inside the room's margin (the distance shortened where the room ends)."""
    lim = r.tilt_limit_deg

    def tilt() -> float:
        return math.radians(float(np.clip(rng.normal(0.0, r.tilt_sd_deg), -lim, lim)))

    z = float(np.clip(rng.normal(r.altitude_mode_m, r.altitude_sd_m), *r.altitude_m)) \
        if rng.random() < 0.75 else float(rng.uniform(*r.altitude_m))
    yaw = float(rng.uniform(-math.pi, math.pi))
    pitch, roll = tilt(), tilt()
    u = rng.random()
    if u < r.far_fraction:
        dist = float(rng.uniform(*r.far_distance_m))
    elif u < r.far_fraction + r.distance_mode_fraction:
        dist = float(np.clip(rng.normal(r.distance_mode_m, r.distance_sd_m), *r.distance_m))
    else:
        dist = float(rng.uniform(*r.distance_m))
    bearing_deg = draw_bearing_deg(rng, r)
    phi = float(wrap_angle(rng.normal(0.0, r.phi_facing_sd_rad))) \
        if rng.random() < r.phi_facing_fraction else float(rng.uniform(-math.pi, math.pi))
    bearing = yaw + math.radians(bearing_deg)
    hx, hy = lay.size_m[0] / 2 - r.wall_margin_m, lay.size_m[1] / 2 - r.wall_margin_m
    positions = rng.uniform(-1.0, 1.0, size=(16, 2)) * (hx, hy)
    best = None
    for scale in (1.0, 0.8, 0.6, 0.45, 0.3, 0.2):
        for dx, dy in positions:
            d = max(0.5, dist * scale)
            sx, sy = dx + d * math.cos(bearing), dy + d * math.sin(bearing)
            if _inside(lay, r, sx, sy):
                best = (float(dx), float(dy), d, sx, sy)
                break
        if best:
            break
    if best is None:                                      # a room too small: the centre
        best = (0.0, 0.0, 0.5, 0.5 * math.cos(bearing), 0.5 * math.sin(bearing))
    dx, dy, _, sx, sy = best
    drone = DroneState(dx, dy, z, yaw, pitch, roll)
    return drone, (sx, sy, drone.yaw + math.pi + phi)


def sample_lab_scene(seed: int, index: int, r: LabRanges, profile) -> dict:
    """All random choices of sample ``index`` of ``r.split``."""
    if r.split not in SPLITS:
        raise ValueError(f"unknown split {r.split!r}; one of {', '.join(SPLITS)}")
    rng = np.random.default_rng([seed, 5, SPLITS.index(r.split), index])
    test = r.split == "test"
    layout = TEST_LAYOUT if test else TRAIN_LAYOUTS[int(rng.integers(len(TRAIN_LAYOUTS)))]
    pool = ppl.TEST_SUBJECTS if test else ppl.TRAIN_SUBJECTS
    room = sample_room(rng, layout, profile)
    lay = LAYOUTS[layout]
    drone, (sx, sy, syaw) = _geometry(rng, r, lay)
    motion = ppl.MOTIONS[int(rng.choice(len(ppl.MOTIONS), p=r.motions))]
    arms = (float(rng.uniform(0.3, 2.6)) * (rng.random() < 0.7),
            float(rng.uniform(0.3, 2.6)) * (rng.random() < 0.5))
    person = int(rng.choice(pool))
    subject = PersonState(person, sx, sy, syaw, float(rng.uniform(0, 1)), motion, arms)
    speed = float(rng.uniform(*r.walk_speed_mps)) if motion == "walk" else 0.0
    turn = float(rng.normal(0.0, 1.0)) if motion == "turn" else 0.0
    rates = (float(rng.normal(0.0, r.tilt_rate_sd)), float(rng.normal(0.0, r.tilt_rate_sd)),
             float(np.clip(rng.normal(0.0, r.yaw_rate_sd), -2.5, 2.5)))
    velocity = tuple(float(v) for v in rng.normal(0.0, r.drone_speed_mps / 2, size=3) * (1, 1, 0.3))
    bystanders = []
    if rng.random() < r.bystander_probability:
        others = [q for q in pool if q != person]
        for q in rng.choice(others, size=int(rng.integers(1, 3)), replace=False):
            d = float(rng.uniform(1.0, 4.0))      # beyond the subject, seen past it
            b = math.atan2(sy - drone.y, sx - drone.x) + float(rng.uniform(-0.6, 0.6))
            bx, by = sx + d * math.cos(b), sy + d * math.sin(b)
            bx = float(np.clip(bx, -lay.size_m[0] / 2 + 0.5, lay.size_m[0] / 2 - 0.5))
            by = float(np.clip(by, -lay.size_m[1] / 2 + 0.5, lay.size_m[1] / 2 - 0.5))
            bystanders.append(PersonState(int(q), bx, by, float(rng.uniform(-math.pi, math.pi)),
                                          float(rng.uniform(0, 1)),
                                          ("walk", "stand")[int(rng.random() < 0.5)]))
    exposure = draw_exposure(rng, profile)
    return {"room": room, "drone": drone, "subject": subject, "bystanders": bystanders,
            "speed": speed, "turn_rate": turn, "rates": rates, "velocity": velocity,
            "exposure": exposure}


def _drone_at(d: DroneState, rates, velocity, t: float) -> DroneState:
    return DroneState(d.x + velocity[0] * t, d.y + velocity[1] * t, d.z + velocity[2] * t,
                      d.yaw + rates[2] * t, d.pitch + rates[1] * t, d.roll + rates[0] * t)


def head_in_image(camera: AIDeckCamera, exposure: Exposure, d: DroneState,
                  head: np.ndarray) -> bool:
    """The visibility label through the lens: the head centre lands inside the frame."""
    fwd, left, up = camera_axes(d)
    v = np.asarray(head, np.float64) - np.array([d.x, d.y, d.z])
    if float(fwd @ v) < 0.1:
        return False
    col, row = project(camera.profile, exposure.row_offset, -float(left @ v), -float(up @ v),
                       float(fwd @ v))
    return 0.0 <= col < camera.profile.crop_px and 0.0 <= row < camera.profile.rows


class LabRenderer:
    """Renders synth-5 samples by index in one process (one pybullet client); with
    ``people="mesh"`` the same scenes with anny's bodies in place of the capsule people
    (synth-6, data/meshpeople.py); ``profile`` names the camera profile (synth-7: version 2,
    data/profiles/)."""

    def __init__(self, seed: int, ranges: LabRanges | None = None, people: str = "capsule",
                 profile: str = PROFILE_V1):
        self.seed, self.ranges = seed, ranges or LabRanges()
        self.world = LabWorld(people)
        self.camera = AIDeckCamera(load_profile(profile))

    def scene(self, index: int) -> dict:
        return sample_lab_scene(self.seed, index, self.ranges, self.camera.profile)

    def render(self, index: int, scene: dict | None = None
               ) -> tuple[np.ndarray, np.ndarray, bool]:
        """(image, pose label, head in view) of sample ``index`` (or of ``scene``, one of
        ``self.scene``'s changed, e.g. a subject turned: benchmarks/phi_visibility.py)."""
        sc = self.scene(index) if scene is None else scene
        w, cam = self.world, self.camera
        w.set_room(sc["room"])
        subj, drone = sc["subject"], sc["drone"]
        span = cam.readout_span_s()
        dist = max(0.5, math.hypot(subj.x - drone.x, subj.y - drone.y))
        rot = math.hypot(*sc["rates"]) * span * cam.profile.focal_px
        moving = (sc["speed"] + math.hypot(*sc["velocity"][:2])) * span / dist
        k = subframe_count(rot + moving * cam.profile.focal_px)
        clip_s = w.clip.duration_s

        def render(t: float, x0, x1, y0, y1, width, height) -> np.ndarray:
            dt = t - span / 2                       # the label's instant: mid-readout
            s = PersonState(subj.person, subj.x + sc["speed"] * math.cos(subj.yaw) * dt,
                            subj.y + sc["speed"] * math.sin(subj.yaw) * dt,
                            subj.yaw + sc["turn_rate"] * dt,
                            (subj.phase + (dt / clip_s if subj.motion == "walk" else 0)) % 1.0,
                            subj.motion, subj.arms)
            w.set_people(s, sc["bystanders"])
            return w.radiance(_drone_at(drone, sc["rates"], sc["velocity"], dt),
                              x0, x1, y0, y1, width, height)

        image = cam.capture(render, sc["exposure"], k)
        w.set_people(subj, sc["bystanders"])
        return image, w.label(drone), head_in_image(cam, sc["exposure"], drone,
                                                    w.head_position())
