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

from branchguard.data.world import (
    INTRINSICS,
    N_CLUTTER,
    ROOM_HALF_SIZE_M,
    SUBJECT_HEIGHTS_M,
    DroneState,
    SubjectState,
    World,
)

GENERATOR_VERSION = "synth-1"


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
    subject = SubjectState(drone.x + dist * math.cos(bearing), drone.y + dist * math.sin(bearing),
                           drone_yaw + math.pi + phi, float(rng.uniform(0.0, 1.0)),
                           bool(rng.random() < r.standing_fraction),
                           int(rng.integers(len(SUBJECT_HEIGHTS_M))))
    shades = sample_shades(rng)
    clutter = []
    for _ in range(int(rng.integers(0, N_CLUTTER + 1))):
        for _attempt in range(10):
            x, y = rng.uniform(-ROOM_HALF_SIZE_M + 0.5, ROOM_HALF_SIZE_M - 0.5, size=2)
            if math.hypot(x - subject.x, y - subject.y) > 0.9 and \
                    math.hypot(x - drone.x, y - drone.y) > 0.6:
                clutter.append((float(x), float(y), float(rng.uniform(0, math.pi)),
                                float(rng.uniform(0.05, 0.95))))
                break
    az, el = rng.uniform(-math.pi, math.pi), rng.uniform(math.radians(30), math.radians(80))
    light = {"lightDirection": (math.cos(az) * math.cos(el), math.sin(az) * math.cos(el),
                                math.sin(el)),
             "lightAmbientCoeff": float(rng.uniform(0.4, 0.8)),
             "lightDiffuseCoeff": float(rng.uniform(0.2, 0.6)), "lightSpecularCoeff": 0.05}
    camera = {"gain": float(rng.uniform(*r.exposure_gain)), "gamma": float(rng.uniform(*r.gamma)),
              "noise_sd": float(rng.uniform(*r.noise_sd)),
              "blur": bool(rng.random() < r.blur_probability),
              "noise_seed": int(rng.integers(2**31))}
    return {"drone": drone, "subject": subject, "shades": shades, "clutter": clutter,
            "light": light, "camera": camera}


_BLUR = np.array([1.0, 2.0, 1.0]) / 4.0


def camera_effects(rgb: np.ndarray, camera: dict) -> np.ndarray:
    """Grayscale, exposure and gamma, optional 3x3 blur, sensor noise -> uint8 (96, 160)."""
    gray = rgb.astype(np.float64) @ np.array([0.299, 0.587, 0.114])
    gray = 255.0 * np.clip(gray * camera["gain"] / 255.0, 0.0, 1.0) ** camera["gamma"]
    if camera["blur"]:
        padded = np.pad(gray, 1, mode="edge")
        gray = sum(w * padded[:, i:i + gray.shape[1]] for i, w in enumerate(_BLUR))
        gray = sum(w * gray[i:i + rgb.shape[0], :] for i, w in enumerate(_BLUR))
    noise = np.random.default_rng(camera["noise_seed"]).normal(0.0, camera["noise_sd"], gray.shape)
    return np.clip(np.rint(gray + noise), 0, 255).astype(np.uint8)


class SynthRenderer:
    """Renders samples by index in one process (one pybullet client)."""

    def __init__(self, seed: int, ranges: SynthRanges | None = None):
        self.seed, self.ranges = seed, ranges or SynthRanges()
        self.world = World()

    def render(self, index: int) -> tuple[np.ndarray, np.ndarray]:
        scene = sample_scene(self.seed, index, self.ranges)
        w = self.world
        w.set_shades(scene["shades"])
        w.set_clutter(scene["clutter"])
        w.light = scene["light"]
        w.set_subject(scene["subject"])
        rgb = w.render(scene["drone"])
        return camera_effects(rgb, scene["camera"]), w.label(scene["drone"])


_worker: SynthRenderer | None = None


def _init_worker(seed: int, ranges: SynthRanges) -> None:
    global _worker
    _worker = SynthRenderer(seed, ranges)


def _render_chunk(indices: range) -> tuple[np.ndarray, np.ndarray]:
    assert _worker is not None
    out = [_worker.render(i) for i in indices]
    return np.stack([o[0] for o in out]), np.stack([o[1] for o in out])


def generate(n: int, seed: int, workers: int = 1, ranges: SynthRanges | None = None,
             chunk: int = 32) -> Iterator[tuple[np.ndarray, np.ndarray]]:
    """Yield (images, poses) chunks in index order; ``workers`` > 1 renders in processes."""
    ranges = ranges or SynthRanges()
    chunks = [range(s, min(s + chunk, n)) for s in range(0, n, chunk)]
    if workers <= 1:
        _init_worker(seed, ranges)
        for c in chunks:
            yield _render_chunk(c)
        return
    ctx = mp.get_context("spawn")
    with ctx.Pool(workers, initializer=_init_worker, initargs=(seed, ranges)) as pool:
        yield from pool.imap(_render_chunk, chunks)


def metadata(n: int, seed: int, ranges: SynthRanges | None = None) -> dict:
    return {"format": "branchguard-poses", "generator": GENERATOR_VERSION, "seed": seed, "n": n,
            "camera_intrinsics": INTRINSICS, "ranges": asdict(ranges or SynthRanges()),
            "pose_units": "x, y, z in metres (drone horizontal frame, head centre), phi in rad"}
