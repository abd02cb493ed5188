"""A flight's scene from its seed: the room's and the subject's looks, and the targets
data collection perturbs (docs/flight.md, docs/data.md)."""

from __future__ import annotations

import math

import numpy as np

from branchguard.flightsim.config import world_contrast

FLIGHT_SEED_TAG = 0xF117     # appearance seeds [FLIGHT_SEED_TAG, seed]: never a training seed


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


PERTURB_TAG = 0xDA7A


def target_offset(rng: np.random.Generator) -> tuple[float, float, float, float]:
    """A data-collection target offset: distance -0.9..+1.2 m (the drone 0.6-2.7 m from the
    subject), lateral +-0.8 m, altitude -0.4..+0.3 m, yaw +-35 deg (the subject towards the
    image's edge) (docs/data.md)."""
    return (float(rng.uniform(-0.9, 1.2)), float(rng.uniform(-0.8, 0.8)),
            float(rng.uniform(-0.4, 0.3)), math.radians(float(rng.uniform(-35.0, 35.0))))
