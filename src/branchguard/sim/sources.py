"""Frame sources for the edge: a rendered follow-me sequence, or frames from a dataset file."""

from __future__ import annotations

import math
from collections.abc import Iterator

import numpy as np


def synth_sequence(frames: int, seed: int = 0, fps: float = 15.0) -> Iterator[tuple[np.ndarray,
                                                                                    np.ndarray]]:
    """A subject walking a looping path (straight, curves, stops, turns), the drone following
    1.4-2.0 m in front of it, rendered with the same world as the training data.

    Yields (uint8 image (96, 160), ground-truth pose (4,)).
    """
    from branchguard.data.synth import camera_effects
    from branchguard.data.world import DroneState, SubjectState, World

    rng = np.random.default_rng(seed)
    world = World()
    world.set_shades({"floor": float(rng.uniform(0.3, 0.8)), "walls": float(rng.uniform(0.4, 0.9)),
                      "shirt": float(rng.uniform(0.1, 0.5)), "pants": 0.2, "badge": 0.95,
                      "backpack": 0.05})
    world.set_clutter([(float(x), float(y), 0.0, float(g)) for x, y, g in
                       rng.uniform((-5, -5, 0.1), (5, 5, 0.9), (4, 3))])
    camera = {"gain": 1.0, "gamma": 1.0, "noise_sd": 2.0, "blur": False}
    x = y = 0.0
    yaw = 0.0
    walked = 0.0
    try:
        for k in range(frames):
            t = k / fps
            segment = int(t // 4) % 4  # 4 s each: straight, curve left, stand and turn, curve right
            speed = 0.0 if segment == 2 else 0.9
            yaw_rate = {0: 0.0, 1: 0.5, 2: 0.6, 3: -0.5}[segment]
            yaw += yaw_rate / fps
            x += speed * math.cos(yaw) / fps
            y += speed * math.sin(yaw) / fps
            x, y = float(np.clip(x, -4.5, 4.5)), float(np.clip(y, -4.5, 4.5))
            walked += speed / fps
            dist = 1.7 + 0.3 * math.sin(0.4 * t)
            lateral = 0.3 * math.sin(0.25 * t)
            dx = x + dist * math.cos(yaw) - lateral * math.sin(yaw)
            dy = y + dist * math.sin(yaw) + lateral * math.cos(yaw)
            drone = DroneState(dx, dy, 1.3 + 0.1 * math.sin(0.3 * t),
                               math.atan2(y - dy, x - dx) + 0.05 * math.sin(0.7 * t),
                               0.02 * math.sin(1.1 * t), 0.02 * math.cos(0.9 * t))
            world.set_subject(SubjectState(x, y, yaw, (walked / 1.15) % 1.0, speed == 0.0, 1))
            cam = dict(camera, noise_seed=seed * 100_000 + k)
            yield camera_effects(world.render(drone), cam), world.label(drone)
    finally:
        world.close()


def lab_frames(frames: int, seed: int = 0) -> Iterator[tuple[np.ndarray, np.ndarray]]:
    """Held-out synth-5 frames: subjects 14-16 in the held-out lab lab-c through the AI-deck
    camera model, as the shipped models' test set draws them (docs/data.md), sample after
    sample from ``seed`` (independent frames, not a flight). Yields (uint8 image (96, 160),
    ground-truth pose (4,)). Each frame is rendered (~0.1-0.3 s on a PC core)."""
    from branchguard.data.synth5 import LabRanges, LabRenderer

    renderer = LabRenderer(seed, LabRanges(split="test"))
    try:
        for k in range(frames):
            image, label, _ = renderer.render(k)
            yield image, label
    finally:
        renderer.world.close()


def open_dataset(path: str):
    """Load a dataset file for ``dataset_frames`` (errors name the problem before any work)."""
    from branchguard.data.loaders import load_dataset

    ds = load_dataset(path)
    if len(ds) == 0:
        from branchguard.errors import BranchguardError

        raise BranchguardError(f"{path}: the dataset holds no frames")
    return ds


def dataset_frames(ds, frames: int, loop: bool = False) -> Iterator[tuple[np.ndarray,
                                                                           np.ndarray]]:
    """The dataset's frames in order, ``frames`` of them at most; with ``loop`` it starts
    again from the first frame when it runs out."""
    count = frames if loop else min(frames, len(ds))
    for k in range(count):
        yield ds.images[k % len(ds)], ds.poses[k % len(ds)]
