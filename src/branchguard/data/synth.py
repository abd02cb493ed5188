"""Synthetic follow-me frames rendered with pybullet: images, pose labels, metadata.

Every sample draws its scene from its own RNG seeded by (seed, index), so a dataset's bytes
depend only on the seed and the count, never on how many worker processes rendered it.
"""

from __future__ import annotations

import math
import multiprocessing as mp
from collections.abc import Iterator
from dataclasses import asdict, dataclass

import numpy as np

from branchguard.data import synth5
from branchguard.data.camera import PROFILE_V1, PROFILE_V2
from branchguard.data.synth5 import draw_bearing_deg
from branchguard.data.textures import N_TEXTURES
from branchguard.data.world import (
    INTRINSICS,
    N_CLUTTER,
    ROOM_HALF_SIZE_M,
    SUBJECT_HEIGHTS_M,
    TEXTURED_SURFACES,
    DroneState,
    SubjectState,
    World,
    wrap_angle,
)

# the default: people in lab-like rooms through the AI-deck camera model (data/synth5.py);
# the older generators still render their old bytes
GENERATOR_VERSION = "synth-7"
GENERATOR_VERSIONS = ("synth-1", "synth-2", "synth-3", "synth-4", "synth-5", "synth-6",
                      "synth-7")
# the lab generators: synth-5 (capsule people), synth-6 (the same scenes, anny's bodies) and
# synth-7 (synth-6's scenes through version 2 of the camera profile: the lens blur refitted)
LAB_PEOPLE = {"synth-5": "capsule", "synth-6": "mesh", "synth-7": "mesh"}
LAB_PROFILE = {"synth-5": PROFILE_V1, "synth-6": PROFILE_V1, "synth-7": PROFILE_V2}
MESH_FRAMES_PER_PROCESS = 320


@dataclass(frozen=True)
class SynthRanges:
    """Sampling distributions, chosen like a follow-me flight (docs/data.md)."""

    distance_m: tuple[float, float] = (1.2, 3.5)      # subject's feet, along the ground
    bearing_deg: tuple[float, float] = (-25.0, 25.0)  # subject direction vs camera axis
    drone_altitude_m: tuple[float, float] = (0.9, 1.7)
    drone_area_m: float = 3.0                          # drone x, y uniform in +-this
    pitch_jitter_deg: float = 4.0                      # normal sd, clipped at 2.5 sd
    roll_jitter_deg: float = 3.0
    standing_fraction: float = 0.25
    exposure_gain: tuple[float, float] = (0.6, 1.5)
    gamma: tuple[float, float] = (0.8, 1.25)
    noise_sd: tuple[float, float] = (0.0, 6.0)
    blur_probability: float = 0.3


@dataclass(frozen=True)
class FlightRanges:
    """synth-2: the states a follow-me flight visits (docs/data.md gives each reason)."""

    distance_m: tuple[float, float] = (0.5, 3.5)      # feet along the ground, hard limits
    distance_mode_m: float = 1.5                       # the controller's operating point
    distance_sd_m: float = 0.35
    distance_mode_fraction: float = 0.65               # the rest uniform over distance_m
    in_view_bearing_deg: float = 38.0                  # half the 85 deg view, less a margin
    edge_bearing_deg: tuple[float, float] = (38.0, 70.0)   # subject cut at the image edge
    edge_fraction: float = 0.14
    behind_fraction: float = 0.08                      # subject behind the camera: absent
    drone_altitude_m: tuple[float, float] = (0.9, 1.8)
    altitude_mode_m: float = 1.4                       # follow-me holds 1.4 m (sim/followme)
    altitude_sd_m: float = 0.1
    altitude_mode_fraction: float = 0.75
    drone_area_m: float = 3.0
    tilt_sd_deg: float = 8.0                           # body-fixed camera: pitch, roll
    tilt_limit_deg: float = 20.0                       # the controller's attitude limit
    phi_facing_sd_rad: float = 0.6                     # subject mostly facing the drone
    phi_facing_fraction: float = 0.65                  # the rest uniform on the circle
    standing_fraction: float = 0.25
    exposure_gain: tuple[float, float] = (0.6, 1.5)
    gamma: tuple[float, float] = (0.8, 1.25)
    noise_sd: tuple[float, float] = (0.0, 6.0)
    blur_probability: float = 0.3
    motion_blur_probability: float = 0.35
    motion_blur_px: tuple[float, float] = (1.0, 5.0)   # yaw rates up to ~2 rad/s
    # synth-3 only (0 in synth-2, whose draws it leaves as they were): a subject far away,
    # as one that walked on while the drone hovered (docs/flight.md, the attack in flight)
    far_fraction: float = 0.0
    far_distance_m: tuple[float, float] = (3.5, 8.0)
    room_half_m: float = ROOM_HALF_SIZE_M - 0.5        # a far subject stays inside the walls
    # synth-4 only ("" before): patterned floor, walls, clutter and clothes from this
    # texture bank (data/world.py), each surface with its probability, drawn last
    texture_bank: str = ""


# How often each surface wears a pattern (synth-4 and textured flights): most rooms have a
# patterned floor or walls, some furniture is plain, most clothes are plain.
TEXTURE_PROBABILITY = {"floor": 0.7, "walls": 0.7, "clutter": 0.5, "shirt": 0.35, "pants": 0.25}


def sample_textures(rng: np.random.Generator, bank: str) -> dict[str, tuple[str, int]]:
    """Which surfaces wear which pattern of ``bank`` (World.set_textures): a fixed number
    of draws whatever comes out, so what follows in the stream does not depend on it."""
    out = {}
    for name in TEXTURED_SURFACES:
        p = TEXTURE_PROBABILITY["clutter" if name.startswith("clutter") else name]
        on, index = rng.random() < p, int(rng.integers(N_TEXTURES))
        if on:
            out[name] = (bank, index)
    return out


def _clipped_normal(rng: np.random.Generator, sd: float) -> float:
    return float(np.clip(rng.normal(0.0, sd), -2.5 * sd, 2.5 * sd))


def _contrast(rng: np.random.Generator, base: float, min_gap: float) -> float:
    """A gray level at least ``min_gap`` away from ``base``, so markers stay visible."""
    while True:
        g = float(rng.uniform(0.0, 1.0))
        if abs(g - base) >= min_gap:
            return g


def sample_shades(rng: np.random.Generator) -> dict:
    """Gray levels of floor, walls and the subject's clothes (markers kept visible)."""
    shirt = float(rng.uniform(0.05, 0.95))
    return {"floor": float(rng.uniform(0.2, 0.9)), "walls": float(rng.uniform(0.3, 0.95)),
            "shirt": shirt, "pants": float(rng.uniform(0.05, 0.7)),
            "skin": float(rng.uniform(0.4, 0.9)), "shoes": float(rng.uniform(0.0, 0.4)),
            "badge": _contrast(rng, shirt, 0.4), "backpack": _contrast(rng, shirt, 0.3)}


def sample_scene(seed: int, index: int, r: SynthRanges) -> dict:
    """All random choices of sample ``index``: subject, drone, shades, clutter, light, camera."""
    rng = np.random.default_rng([seed, index])
    a = r.drone_area_m
    drone_yaw = float(rng.uniform(-math.pi, math.pi))
    drone = DroneState(float(rng.uniform(-a, a)), float(rng.uniform(-a, a)),
                       float(rng.uniform(*r.drone_altitude_m)), drone_yaw,
                       math.radians(_clipped_normal(rng, r.pitch_jitter_deg)),
                       math.radians(_clipped_normal(rng, r.roll_jitter_deg)))
    dist = float(rng.uniform(*r.distance_m))
    bearing = drone_yaw + math.radians(float(rng.uniform(*r.bearing_deg)))
    phi = float(rng.uniform(-math.pi, math.pi))
    subject, shades, clutter, light = _place_subject(rng, r, drone, dist, bearing, phi)
    camera = {"gain": float(rng.uniform(*r.exposure_gain)), "gamma": float(rng.uniform(*r.gamma)),
              "noise_sd": float(rng.uniform(*r.noise_sd)),
              "blur": bool(rng.random() < r.blur_probability),
              "noise_seed": int(rng.integers(2**31))}
    return {"drone": drone, "subject": subject, "shades": shades, "clutter": clutter,
            "light": light, "camera": camera}


def _clutter(rng: np.random.Generator, subject: SubjectState, drone: DroneState) -> list:
    clutter = []
    for _ in range(int(rng.integers(0, N_CLUTTER + 1))):
        for _attempt in range(10):
            x, y = rng.uniform(-ROOM_HALF_SIZE_M + 0.5, ROOM_HALF_SIZE_M - 0.5, size=2)
            if math.hypot(x - subject.x, y - subject.y) > 0.9 and \
                    math.hypot(x - drone.x, y - drone.y) > 0.6:
                clutter.append((float(x), float(y), float(rng.uniform(0, math.pi)),
                                float(rng.uniform(0.05, 0.95))))
                break
    return clutter


def _light(rng: np.random.Generator) -> dict:
    az, el = rng.uniform(-math.pi, math.pi), rng.uniform(math.radians(30), math.radians(80))
    return {"lightDirection": (math.cos(az) * math.cos(el), math.sin(az) * math.cos(el),
                               math.sin(el)),
            "lightAmbientCoeff": float(rng.uniform(0.4, 0.8)),
            "lightDiffuseCoeff": float(rng.uniform(0.2, 0.6)), "lightSpecularCoeff": 0.05}


def _place_subject(rng: np.random.Generator, r, drone: DroneState, dist: float,
                   bearing: float, phi: float) -> tuple:
    """The subject at ``dist`` along world ``bearing`` from the drone, turned so that the
    label's phi is ``phi``; then shades, clutter and light (in this order of draws)."""
    subject = SubjectState(drone.x + dist * math.cos(bearing), drone.y + dist * math.sin(bearing),
                           drone.yaw + math.pi + phi, float(rng.uniform(0.0, 1.0)),
                           bool(rng.random() < r.standing_fraction),
                           int(rng.integers(len(SUBJECT_HEIGHTS_M))))
    shades = sample_shades(rng)
    return subject, shades, _clutter(rng, subject, drone), _light(rng)


def _inside(drone: DroneState, bearing: float, half: float) -> float:
    """How far along ``bearing`` from the drone the square room of half-width ``half``
    reaches."""
    reach = math.inf
    for pos, d in ((drone.x, math.cos(bearing)), (drone.y, math.sin(bearing))):
        if abs(d) > 1e-9:
            reach = min(reach, ((half if d > 0 else -half) - pos) / d)
    return reach


def sample_flight_scene(seed: int, index: int, r: FlightRanges) -> dict:
    """synth-2: all random choices of sample ``index``, drawn like a follow-me flight."""
    rng = np.random.default_rng([seed, 2, index])
    a = r.drone_area_m
    drone_yaw = float(rng.uniform(-math.pi, math.pi))
    lim = r.tilt_limit_deg

    def tilt() -> float:
        return math.radians(float(np.clip(rng.normal(0.0, r.tilt_sd_deg), -lim, lim)))

    z_lo, z_hi = r.drone_altitude_m
    if rng.random() < r.altitude_mode_fraction:
        z = float(np.clip(rng.normal(r.altitude_mode_m, r.altitude_sd_m), z_lo, z_hi))
    else:
        z = float(rng.uniform(z_lo, z_hi))
    drone = DroneState(float(rng.uniform(-a, a)), float(rng.uniform(-a, a)), z, drone_yaw,
                       tilt(), tilt())
    lo, hi = r.distance_m
    far = bool(r.far_fraction) and rng.random() < r.far_fraction
    if far:
        dist = float(rng.uniform(*r.far_distance_m))
    elif rng.random() < r.distance_mode_fraction:
        dist = float(np.clip(rng.normal(r.distance_mode_m, r.distance_sd_m), lo, hi))
    else:
        dist = float(rng.uniform(lo, hi))
    bearing_deg = draw_bearing_deg(rng, r)
    if rng.random() < r.phi_facing_fraction:
        phi = float(wrap_angle(rng.normal(0.0, r.phi_facing_sd_rad)))
    else:
        phi = float(rng.uniform(-math.pi, math.pi))
    bearing = drone_yaw + math.radians(bearing_deg)
    if far:
        dist = min(dist, _inside(drone, bearing, r.room_half_m))
    subject, shades, clutter, light = _place_subject(rng, r, drone, dist, bearing, phi)
    motion = rng.random() < r.motion_blur_probability
    camera = {"gain": float(rng.uniform(*r.exposure_gain)), "gamma": float(rng.uniform(*r.gamma)),
              "noise_sd": float(rng.uniform(*r.noise_sd)),
              "blur": bool(rng.random() < r.blur_probability),
              "motion_px": float(rng.uniform(*r.motion_blur_px)) if motion else 0.0,
              # mostly horizontal (yaw), sometimes vertical (pitch)
              "motion_angle": float(rng.normal(0.0, 0.35)),
              "noise_seed": int(rng.integers(2**31))}
    scene = {"drone": drone, "subject": subject, "shades": shades, "clutter": clutter,
             "light": light, "camera": camera}
    if r.texture_bank:
        scene["textures"] = sample_textures(rng, r.texture_bank)
    return scene


_BLUR = np.array([1.0, 2.0, 1.0]) / 4.0


def motion_blur(gray: np.ndarray, length_px: float, angle: float) -> np.ndarray:
    """Average along a line of ``length_px`` pixels at ``angle`` (0 = horizontal): the smear
    of a rotation during the exposure. Shifts are bilinear, edges repeat."""
    taps = max(2, int(math.ceil(length_px)) + 1)
    h, w = gray.shape
    pad = int(math.ceil(length_px / 2)) + 2
    padded = np.pad(gray, pad, mode="edge")
    out = np.zeros_like(gray)
    for t in np.linspace(-length_px / 2, length_px / 2, taps):
        dx, dy = t * math.cos(angle), t * math.sin(angle)
        x0, y0 = math.floor(dx), math.floor(dy)
        fx, fy = dx - x0, dy - y0
        ys, xs = pad + y0, pad + x0
        a = padded[ys:ys + h, xs:xs + w]
        b = padded[ys:ys + h, xs + 1:xs + 1 + w]
        c = padded[ys + 1:ys + 1 + h, xs:xs + w]
        e = padded[ys + 1:ys + 1 + h, xs + 1:xs + 1 + w]
        out += (1 - fy) * ((1 - fx) * a + fx * b) + fy * ((1 - fx) * c + fx * e)
    return out / taps


def camera_effects(rgb: np.ndarray, camera: dict) -> np.ndarray:
    """Grayscale, exposure and gamma, optional 3x3 blur, sensor noise -> uint8 (96, 160)."""
    gray = rgb.astype(np.float64) @ np.array([0.299, 0.587, 0.114])
    gray = 255.0 * np.clip(gray * camera["gain"] / 255.0, 0.0, 1.0) ** camera["gamma"]
    if camera.get("motion_px", 0.0) > 0.0:
        gray = motion_blur(gray, camera["motion_px"], camera["motion_angle"])
    if camera["blur"]:
        padded = np.pad(gray, 1, mode="edge")
        gray = sum(w * padded[:, i:i + gray.shape[1]] for i, w in enumerate(_BLUR))
        gray = sum(w * gray[i:i + rgb.shape[0], :] for i, w in enumerate(_BLUR))
    noise = np.random.default_rng(camera["noise_seed"]).normal(0.0, camera["noise_sd"], gray.shape)
    return np.clip(np.rint(gray + noise), 0, 255).astype(np.uint8)


def default_ranges(version: str, split: str = "train"):
    """The sampling distributions of a generator (synth-5's of one of its splits)."""
    if version not in GENERATOR_VERSIONS:
        raise ValueError(f"unknown generator {version!r}; one of {', '.join(GENERATOR_VERSIONS)}")
    if version in LAB_PEOPLE:
        return synth5.LabRanges(split=split)
    if version == "synth-1":
        return SynthRanges()
    if version == "synth-4":
        return FlightRanges(far_fraction=0.2, texture_bank="train")
    return FlightRanges(far_fraction=0.2) if version == "synth-3" else FlightRanges()


class SynthRenderer:
    """Renders samples by index in one process (one pybullet client)."""

    def __init__(self, seed: int, ranges: SynthRanges | FlightRanges | None = None,
                 version: str = GENERATOR_VERSION):
        self.seed, self.version = seed, version
        self.ranges = ranges or default_ranges(version)
        self.world = World()

    def render(self, index: int) -> tuple[np.ndarray, np.ndarray, bool]:
        """(image, pose label, head in view) of sample ``index``."""
        if self.version == "synth-1":
            scene = sample_scene(self.seed, index, self.ranges)
        else:
            scene = sample_flight_scene(self.seed, index, self.ranges)
        w = self.world
        w.set_shades(scene["shades"])
        w.set_clutter(scene["clutter"])
        w.light = scene["light"]
        w.set_textures(scene.get("textures"))
        w.set_subject(scene["subject"])
        rgb = w.render(scene["drone"])
        return (camera_effects(rgb, scene["camera"]), w.label(scene["drone"]),
                w.visible(scene["drone"]))


_worker = None


def _init_worker(seed: int, ranges, version: str) -> None:
    global _worker
    if version in LAB_PEOPLE:
        _worker = synth5.LabRenderer(seed, ranges, LAB_PEOPLE[version], LAB_PROFILE[version])
    else:
        _worker = SynthRenderer(seed, ranges, version)


def _render_chunk(indices: range) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    assert _worker is not None
    out = [_worker.render(i) for i in indices]
    return (np.stack([o[0] for o in out]), np.stack([o[1] for o in out]),
            np.array([o[2] for o in out], np.uint8))


def generate(n: int, seed: int, workers: int = 1, ranges: SynthRanges | FlightRanges | None = None,
             chunk: int = 32, version: str = GENERATOR_VERSION
             ) -> Iterator[tuple[np.ndarray, np.ndarray, np.ndarray]]:
    """Yield (images, poses, visible) chunks in index order; ``workers`` > 1 renders in
    processes. ``version`` picks the generator (docs/data.md): synth-7 (synth-6's scenes with
    the lens blur refitted), synth-6 (synth-5's scenes with anny's mesh people), synth-5
    (people in lab-like rooms through the camera model),
    synth-2 to synth-4 (the flight distribution in the first world) or synth-1 (the first,
    uniform one)."""
    ranges = ranges or default_ranges(version)
    chunks = [range(s, min(s + chunk, n)) for s in range(0, n, chunk)]
    # pybullet keeps a mesh shape's memory after its client is gone (~3 MB a mesh frame):
    # mesh people render in processes that each retire after MESH_FRAMES_PER_PROCESS frames
    mesh = LAB_PEOPLE.get(version) == "mesh"
    if workers <= 1 and not (mesh and n > MESH_FRAMES_PER_PROCESS):
        _init_worker(seed, ranges, version)
        for c in chunks:
            yield _render_chunk(c)
        return
    ctx = mp.get_context("spawn")
    retire = max(1, MESH_FRAMES_PER_PROCESS // chunk) if mesh else None
    with ctx.Pool(max(1, workers), initializer=_init_worker, initargs=(seed, ranges, version),
                  maxtasksperchild=retire) as pool:
        yield from pool.imap(_render_chunk, chunks)


def metadata(n: int, seed: int, ranges=None, version: str = GENERATOR_VERSION) -> dict:
    ranges = ranges or default_ranges(version)
    if version in LAB_PEOPLE:
        from branchguard.data.camera import load_profile

        prof = load_profile(LAB_PROFILE[version])
        camera = {"profile": prof.name, "projection": "equidistant", "focal_px": prof.focal_px,
                  "width": prof.crop_px, "height": prof.rows, "row_offset": prof.row_offset}
    else:
        camera = INTRINSICS
    return {"format": "branchguard-poses", "generator": version, "seed": seed, "n": n,
            "camera_intrinsics": camera, "ranges": asdict(ranges),
            "pose_units": "x, y, z in metres (drone horizontal frame, head centre), phi in rad",
            "visible": "1 where the head centre projects inside the image "
                       "(data.world.head_in_view)"}
