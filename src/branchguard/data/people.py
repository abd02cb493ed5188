"""Procedural people: 17 subjects of their own height, build, head, hair, skin and clothes,
built on pybullet_data's humanoid skeleton so the walking mocap clip and gestures move them.

Subjects 0-13 are for training and validation, 14-16 are held out for the test set and for
the flights the control table reports, as the paper's data set splits its 17 people.
"""

from __future__ import annotations

import math
import os
import tempfile
import xml.etree.ElementTree as ET
from dataclasses import dataclass

import numpy as np

N_SUBJECTS = 17
TRAIN_SUBJECTS = tuple(range(14))
TEST_SUBJECTS = (14, 15, 16)
_SEED = 0x5B1EC7
HAIR_STYLES = ("short", "long", "bun", "bald", "curly")
# Motions a subject shows (data/synth.py synth-5 draws them): the walking clip, standing,
# turning in place (a shortened step), and gestures (arms raised).
MOTIONS = ("walk", "stand", "turn", "gesture")
_HALF_PI = math.pi / 2


@dataclass(frozen=True)
class Person:
    """One subject's fixed looks; grey levels in [0, 1] as the monochrome sensor sees them."""

    index: int
    height_m: float
    shoulder: float        # torso width factor
    depth: float           # torso depth factor
    limb: float            # limb thickness factor
    head: float            # head size factor
    hair: str
    hair_gray: float
    skin_gray: float
    shirt_gray: float
    pants_gray: float
    shoes_gray: float
    long_sleeves: bool
    legwear: str           # "trousers", "shorts", "skirt"
    bag: bool
    shirt_texture: int     # -1: plain, else an index into the texture bank
    pants_texture: int


def make_person(index: int) -> Person:
    """Subject ``index``'s looks, drawn from a fixed seed (the same people every run)."""
    rng = np.random.default_rng([_SEED, index])
    female = index % 2 == 1
    height = float(np.clip(rng.normal(1.64 if female else 1.77, 0.07), 1.50, 1.95))
    skin = float(rng.choice([0.28, 0.4, 0.52, 0.62, 0.72, 0.8]) + rng.uniform(-0.04, 0.04))
    hair = str(rng.choice(HAIR_STYLES, p=(0.25, 0.35, 0.15, 0.1, 0.15) if female
                          else (0.55, 0.05, 0.0, 0.2, 0.2)))
    hair_gray = float(rng.choice([0.06, 0.12, 0.25, 0.45, 0.7]) + rng.uniform(-0.03, 0.03))
    legwear = str(rng.choice(("trousers", "shorts", "skirt"),
                             p=(0.55, 0.15, 0.3) if female else (0.8, 0.2, 0.0)))
    return Person(index=index, height_m=round(height, 3),
                  shoulder=float(rng.uniform(0.85, 1.0) if female else rng.uniform(0.95, 1.2)),
                  depth=float(rng.uniform(0.85, 1.25)), limb=float(rng.uniform(0.85, 1.25)),
                  head=float(rng.uniform(0.92, 1.08)), hair=hair, hair_gray=hair_gray,
                  skin_gray=skin, shirt_gray=float(rng.uniform(0.05, 0.95)),
                  pants_gray=float(rng.uniform(0.05, 0.75)),
                  shoes_gray=float(rng.uniform(0.03, 0.6)),
                  long_sleeves=bool(rng.random() < 0.5), legwear=legwear,
                  bag=bool(rng.random() < 0.25),
                  shirt_texture=int(rng.integers(32)) if rng.random() < 0.35 else -1,
                  pants_texture=int(rng.integers(32)) if rng.random() < 0.2 else -1)


def people() -> list[Person]:
    return [make_person(i) for i in range(N_SUBJECTS)]


def _visual(link: ET.Element, geometry: str, attrs: dict, gray: float,
            xyz=(0.0, 0.0, 0.0), rpy=(0.0, 0.0, 0.0)) -> None:
    vis = ET.SubElement(link, "visual")
    ET.SubElement(vis, "origin", rpy=" ".join(f"{v:.6f}" for v in rpy),
                  xyz=" ".join(f"{v:.6f}" for v in xyz))
    geo = ET.SubElement(vis, "geometry")
    ET.SubElement(geo, geometry, {k: (" ".join(f"{x:.6f}" for x in v) if isinstance(v, tuple)
                                      else f"{v:.6f}") for k, v in attrs.items()})
    mat = ET.SubElement(vis, "material", name=f"g{gray:.4f}")
    ET.SubElement(mat, "color", rgba=f"{gray:.4f} {gray:.4f} {gray:.4f} 1")


def _capsule_y(link, radius, length, gray, xyz) -> None:
    """A capsule along the skeleton's y axis (the bundled humanoid's limb convention)."""
    _visual(link, "capsule", {"radius": radius, "length": length}, gray, xyz, (-_HALF_PI, 0, 0))


def person_urdf(person: Person, template_path: str) -> str:
    """The humanoid's URDF with this person's visual shapes (the skeleton unchanged, so the
    link indices the mocap clip drives stay the same)."""
    with open(template_path, "rb") as f:     # the bundled file ends in a NUL byte
        root_el = ET.fromstring(f.read().rstrip(b"\x00\r\n"))
    links = {el.get("name"): el for el in root_el.iter("link")}
    pr, w, d, lb, hs = person, person.shoulder, person.depth, person.limb, person.head
    skin, shirt, pants = pr.skin_gray, pr.shirt_gray, pr.pants_gray
    legs_skin = pr.legwear != "trousers"
    # pelvis and torso: two capsules side by side read as a rounded human trunk
    root, chest, neck = links["root"], links["chest"], links["neck"]
    _visual(root, "capsule", {"radius": 0.36 * d, "length": 0.42 * w}, pants, (0, 0.3, 0))
    if pr.legwear == "skirt":
        _visual(root, "cylinder", {"radius": 0.5 * d + 0.1, "length": 1.1}, pants,
                (0, -0.2, 0), (-_HALF_PI, 0, 0))
    if pr.bag:
        _visual(root, "box", {"size": (0.32, 0.5, 0.14)}, 1.0 - 0.8 * pants,
                (0.0, 0.25, 0.62 * w + 0.1))
    for side in (-1.0, 1.0):
        _capsule_y(chest, 0.4 * d, 0.62, shirt, (0.0, 0.42, side * 0.3 * w))
    _capsule_y(neck, 0.17 * lb, 0.2, skin, (0.0, 0.2, 0.0))
    # head: face, nose, eyes, and hair from behind and above (the face is the front cue)
    _visual(neck, "sphere", {"radius": 0.4 * hs}, skin, (0, 0.7, 0))
    _visual(neck, "sphere", {"radius": 0.07 * hs}, skin * 0.95, (0.4 * hs, 0.66, 0))
    for side in (-1.0, 1.0):
        _visual(neck, "sphere", {"radius": 0.055 * hs}, 0.08, (0.35 * hs, 0.78, side * 0.14 * hs))
    hair = pr.hair_gray
    if pr.hair != "bald":
        r = 0.43 * hs if pr.hair != "curly" else 0.48 * hs
        _visual(neck, "sphere", {"radius": r}, hair, (-0.08 * hs, 0.8, 0))
    if pr.hair == "long":
        _visual(neck, "box", {"size": (0.3, 0.95, 0.78 * hs)}, hair, (-0.26 * hs, 0.36, 0))
    if pr.hair == "bun":
        _visual(neck, "sphere", {"radius": 0.18}, hair, (-0.46 * hs, 0.9, 0))
    for side in ("right", "left"):
        _capsule_y(links[f"{side}_shoulder"], 0.18 * lb, 0.72, shirt, (0, -0.56, 0))
        _capsule_y(links[f"{side}_elbow"], 0.15 * lb, 0.54,
                   shirt if pr.long_sleeves else skin, (0, -0.48, 0))
        _visual(links[f"{side}_wrist"], "sphere", {"radius": 0.16}, skin)
        _capsule_y(links[f"{side}_hip"], 0.23 * lb, 1.2,
                   skin * 0.9 if pr.legwear == "skirt" else pants, (0, -0.84, 0))
        _capsule_y(links[f"{side}_knee"], 0.19 * lb, 1.24, skin * 0.9 if legs_skin else pants,
                   (0, -0.8, 0))
        _visual(links[f"{side}_ankle"], "box", {"size": (0.708, 0.22, 0.36)}, pr.shoes_gray,
                (0.18, -0.09, 0))
    return ET.tostring(root_el, encoding="unicode")


def write_person_urdfs(template_path: str) -> tuple[str, list[str]]:
    """Every subject's URDF in a fresh temporary folder: (folder, paths)."""
    folder = tempfile.mkdtemp(prefix="branchguard-people-")
    paths = []
    for person in people():
        path = os.path.join(folder, f"subject{person.index:02d}.urdf")
        with open(path, "w") as f:
            f.write(person_urdf(person, template_path))
        paths.append(path)
    return folder, paths


def load_capsule_people(p, client: int, at, base_scale: float, base_height_m: float
                        ) -> list[int]:
    """Every subject's capsule body (person_urdf on pybullet_data's humanoid) loaded into a
    pybullet client at ``at``, scaled to its height (the humanoid is ``base_height_m`` tall at
    ``base_scale``); the body ids, subject by subject."""
    import shutil

    import pybullet_data

    template = os.path.join(pybullet_data.getDataPath(), "humanoid/humanoid.urdf")
    folder, paths = write_person_urdfs(template)
    try:
        return [p.loadURDF(path, at, useFixedBase=True,
                           globalScaling=base_scale * pr.height_m / base_height_m,
                           physicsClientId=client)
                for path, pr in zip(paths, people(), strict=True)]
    finally:
        shutil.rmtree(folder, ignore_errors=True)
