"""Mesh people for synth-6: the 17 subjects of data/people.py as skinned human bodies from
`anny` (NAVER's parametric body model on MakeHuman's mesh; Brégier et al., "Human Mesh
Modeling for Anny Body", ECCV 2026), in place of synth-5's capsules and spheres.

Each subject keeps its synth-5 looks (height, build, hair, grey levels of skin, hair and
clothes, sleeves, legwear) and gets a body: anny's phenotypes (gender, age, muscle, weight,
height, proportions) from the same fixed seed, so a face, shoulders, hips, hands and feet
are where a person has them and the front and the back of a person differ as they do. The
clothes are grey levels per body part, chosen by the bone each vertex follows most; hair is
the scalp's vertices above and behind the eyes (down to the nape for long hair).

Poses are procedural, as the capsule people's walking clip is replaced: a walking gait (hip,
knee and arm swing), standing, turning in place (a shortened step) and gestures (arms
raised forwards by ``PersonState.arms``). A pose is skinned with anny's linear blend
skinning, then reduced by vertex clustering (2 cm cells that never span two bones) to keep
pybullet's software renderer fast: a body of ~4,000 vertices instead of 13,718.

Frame: a person stands with the feet at z = 0, faces +x and has its left at +y (anny's
bodies face -y with the left at +x, z up).
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass

import numpy as np

from branchguard.data import people as ppl
from branchguard.errors import BranchguardError

PARTS = ("skin", "hair", "eye", "shirt", "pants", "shoes")
CELL_M = 0.02                       # vertex clustering cell
_EYE_GRAY = 0.08
_ARMS_DOWN_DEG = 38.0               # anny's rest pose holds the arms ~40 deg from the body
_SEED = 0xA11B0D


def require_anny():
    """anny, or a one-line error naming the extra to install."""
    try:
        import anny  # noqa: F401
    except ImportError:
        raise BranchguardError("mesh people (synth-6) need anny: pip install "
                               "'branchguard[people]' (constraints.txt pins it)") from None
    return anny


@dataclass(frozen=True)
class Body:
    """A subject's anny phenotypes (each in [0, 1], anny's parameter ranges)."""

    gender: float       # 0 female, 1 male
    age: float          # 0.5 ~ 25 years in MakeHuman's age scale
    muscle: float
    weight: float
    height: float
    proportions: float


def make_body(person: ppl.Person) -> Body:
    """Phenotypes from the subject's synth-5 looks and a fixed seed per subject."""
    rng = np.random.default_rng([_SEED, person.index])
    male = person.index % 2 == 0          # data/people.py: odd subjects are drawn female
    return Body(gender=float(rng.uniform(0.8, 1.0) if male else rng.uniform(0.0, 0.2)),
                age=float(rng.uniform(0.45, 0.75)),
                muscle=float(np.clip(0.5 + 0.8 * (person.shoulder - 1.0), 0.2, 0.8)),
                weight=float(np.clip(0.5 + 1.2 * (person.depth - 1.05), 0.15, 0.9)),
                height=float(np.clip((person.height_m - 1.5) / 0.45, 0.0, 1.0)),
                proportions=float(rng.uniform(0.35, 0.65)))


def _rot(axis: str, deg: float) -> np.ndarray:
    a = math.radians(deg)
    c, s = math.cos(a), math.sin(a)
    r = {"x": ((1, 0, 0), (0, c, -s), (0, s, c)), "y": ((c, 0, s), (0, 1, 0), (-s, 0, c)),
         "z": ((c, -s, 0), (s, c, 0), (0, 0, 1))}[axis]
    t = np.eye(4)
    t[:3, :3] = r
    return t


def joint_angles(motion: str, phase: float, arms: tuple[float, float]) -> dict[str, np.ndarray]:
    """anny bone -> local rotation (4x4, the "local-ref" parameterisation: in anny's frame,
    a negative rotation about x swings a leg or an arm forwards)."""
    amount = {"walk": 1.0, "turn": 0.35}.get(motion, 0.0)
    s = math.sin(2 * math.pi * phase)
    hip, arm = 24.0 * amount * s, 18.0 * amount * s
    knee_l = 6.0 + 38.0 * amount * max(0.0, math.sin(2 * math.pi * phase + 1.2))
    knee_r = 6.0 + 38.0 * amount * max(0.0, -math.sin(2 * math.pi * phase + 1.2))
    out = {"upperleg01.L": _rot("x", -hip), "upperleg01.R": _rot("x", hip),
           "lowerleg01.L": _rot("x", knee_l), "lowerleg01.R": _rot("x", knee_r),
           "upperarm01.L": _rot("y", _ARMS_DOWN_DEG) @ _rot("x", arm),
           "upperarm01.R": _rot("y", -_ARMS_DOWN_DEG) @ _rot("x", -arm),
           "lowerarm01.L": _rot("x", -12.0), "lowerarm01.R": _rot("x", -12.0)}
    if motion == "gesture":                # arms raised forwards, elbows bent
        for side, angle, sign in (("L", arms[0], 1.0), ("R", arms[1], -1.0)):
            deg = math.degrees(angle)
            out[f"upperarm01.{side}"] = _rot("y", sign * _ARMS_DOWN_DEG * max(0.0, 1 - deg / 90)) \
                @ _rot("x", -deg)
            out[f"lowerarm01.{side}"] = _rot("x", -0.6 * deg)
    return out


class _Subject:
    """One subject's clustered mesh: which cluster each vertex joins, the faces per part."""

    def __init__(self, person: ppl.Person, rest: np.ndarray, bones: np.ndarray,
                 faces: np.ndarray, labels: list[str]):
        v = self._frame(rest, person.height_m)
        self.scale = person.height_m / float(rest[:, 2].max() - rest[:, 2].min())
        cells = np.floor(v / CELL_M).astype(np.int64)
        keys = np.concatenate([cells, bones[:, None]], 1)
        _, self.cluster, counts = np.unique(keys, axis=0, return_inverse=True,
                                            return_counts=True)
        self.cluster = self.cluster.reshape(-1)
        self.count = counts.astype(np.float64)
        self.uv = _wrap_uv(self._means(v))
        part = _parts(person, v, bones, labels)
        f = self.cluster[faces]
        f = f[(f[:, 0] != f[:, 1]) & (f[:, 1] != f[:, 2]) & (f[:, 0] != f[:, 2])]
        _, first = np.unique(np.sort(f, axis=1), axis=0, return_index=True)
        f = f[np.sort(first)]                     # each triangle once, its first winding
        fpart = _face_parts(f, self.cluster, part)
        self.faces = {k: f[fpart == i] for i, k in enumerate(PARTS) if (fpart == i).any()}
        self.head = bones == labels.index("head")

    def _means(self, v: np.ndarray) -> np.ndarray:
        """Each cluster's mean position."""
        n = len(self.count)
        return np.stack([np.bincount(self.cluster, v[:, k], n) for k in range(3)], 1) \
            / self.count[:, None]

    @staticmethod
    def _frame(v: np.ndarray, height_m: float) -> np.ndarray:
        """anny's frame (front -y, left +x) -> ours (front +x, left +y), feet at 0, scaled."""
        out = np.stack([-v[:, 1], v[:, 0], v[:, 2] - v[:, 2].min()], 1)
        return out * (height_m / float(out[:, 2].max()))

    def reduce(self, posed: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(cluster vertices, head centre) of a posed anny mesh, in the person's frame."""
        v = np.stack([-posed[:, 1], posed[:, 0], posed[:, 2]], 1) * self.scale
        out = self._means(v)
        floor = out[:, 2].min()
        out[:, 2] -= floor
        head = v[self.head]                 # the skull's box centre (the face is meshed densely,
        centre = (head.min(0) + head.max(0)) / 2   # so the vertices' mean lies ~5 cm ahead)
        return out, centre - (0.0, 0.0, floor)


def _wrap_uv(rest: np.ndarray) -> np.ndarray:
    """Texture coordinates for clothes' patterns: wrapped around the body's vertical axis
    (u, one repeat per turn) and up it (v, one repeat per 0.5 m), from the rest pose, so a
    pattern moves with the cloth."""
    u = np.arctan2(rest[:, 1], rest[:, 0] - 0.02) / (2 * math.pi) + 0.5
    return np.stack([u * 2.0, rest[:, 2] / 0.5], 1)


def _face_parts(f: np.ndarray, cluster: np.ndarray, part: np.ndarray) -> np.ndarray:
    """A face's part: that of its first corner's cluster (the part most of its vertices have)."""
    n = int(cluster.max()) + 1
    votes = np.zeros((n, len(PARTS)))
    np.add.at(votes, (cluster, part), 1.0)
    return votes.argmax(1)[f[:, 0]]


def _parts(person: ppl.Person, v: np.ndarray, bones: np.ndarray, labels: list[str]) -> np.ndarray:
    """Each vertex's part index (PARTS) from the bone it follows most and where it lies."""
    name = np.array(labels)[bones]

    def starts(*prefixes) -> np.ndarray:
        return np.any([np.char.startswith(name, p) for p in prefixes], axis=0)

    part = np.full(len(v), PARTS.index("shirt"))
    part[starts("root", "pelvis", "upperleg", "lowerleg")] = PARTS.index("pants")
    if person.legwear != "trousers":
        part[starts("lowerleg")] = PARTS.index("skin")
    part[starts("foot", "toe")] = PARTS.index("shoes")
    part[starts("head", "neck", "wrist", "finger", "metacarpal")] = PARTS.index("skin")
    if not person.long_sleeves:
        part[starts("lowerarm")] = PARTS.index("skin")
    eye = starts("eye")
    head = starts("head")
    if person.hair != "bald" and eye.any():
        ez, ex = float(v[eye, 2].mean()), float(v[eye, 0].mean())
        down = {"long": 0.16, "bun": 0.12, "curly": 0.08}.get(person.hair, 0.07)
        top = v[:, 2] > ez + (0.02 if person.hair == "curly" else 0.035)
        back = (v[:, 0] < ex - 0.06) & (v[:, 2] > ez - down)
        part[head & (top | back)] = PARTS.index("hair")
        if person.hair == "long":
            part[starts("neck") & (v[:, 0] < ex - 0.08)] = PARTS.index("hair")
    part[eye] = PARTS.index("eye")
    return part


class MeshPeople:
    """anny's model, built once per process (its first build caches blend shapes under
    ANNY_CACHE_DIR, a few minutes; later builds take seconds), and the 17 subjects."""

    def __init__(self, subjects: list[ppl.Person] | None = None):
        anny = require_anny()
        import torch

        with torch.no_grad():
            self.model = anny.Anny(skinning_method="lbs").to(dtype=torch.float32)
        self.torch = torch
        self.labels = list(self.model.bone_labels)
        w, idx = self.model.vertex_bone_weights, self.model.vertex_bone_indices
        self.bones = idx[torch.arange(len(idx)), w.argmax(1)].numpy().astype(np.int64)
        self.faces = np.asarray(self.model.faces, np.int64)
        self.people = subjects or ppl.people()
        self.bodies = [make_body(p) for p in self.people]
        self._subjects: dict[int, _Subject] = {}

    def _phenotypes(self, i: int) -> dict[str, float]:
        b = self.bodies[i]
        return {"gender": b.gender, "age": b.age, "muscle": b.muscle, "weight": b.weight,
                "height": b.height, "proportions": b.proportions}

    def _skin(self, i: int, pose: dict[str, np.ndarray]) -> np.ndarray:
        torch = self.torch
        p = torch.eye(4)[None, None].repeat(1, len(self.labels), 1, 1)
        for bone, t in pose.items():
            p[0, self.labels.index(bone)] = torch.from_numpy(t.astype(np.float32))
        threads = torch.get_num_threads()
        torch.set_num_threads(1)           # one thread: the same bits on every machine
        try:
            with torch.no_grad():
                out = self.model(pose_parameters=p, phenotype_kwargs=self._phenotypes(i))
        finally:
            torch.set_num_threads(threads)
        return out["vertices"][0].numpy().astype(np.float64)

    def subject(self, i: int) -> _Subject:
        if i not in self._subjects:
            rest = self._skin(i, joint_angles("stand", 0.0, (0.0, 0.0)))
            self._subjects[i] = _Subject(self.people[i], rest, self.bones, self.faces,
                                         self.labels)
        return self._subjects[i]

    def pose(self, i: int, motion: str, phase: float, arms=(0.0, 0.0)
             ) -> tuple[np.ndarray, dict[str, np.ndarray], np.ndarray, np.ndarray]:
        """(vertices, {part: faces}, head centre, texture coordinates per vertex) of subject
        ``i`` in the person's frame."""
        s = self.subject(i)
        v, head = s.reduce(self._skin(i, joint_angles(motion, phase, tuple(arms))))
        return v, s.faces, head, s.uv

    def texture(self, i: int, part: str) -> int:
        """The pattern index (data/textures.py's banks) a part wears, or -1 (plain)."""
        p = self.people[i]
        return {"shirt": p.shirt_texture, "pants": p.pants_texture}.get(part, -1)

    def gray(self, i: int, part: str) -> float:
        p = self.people[i]
        return {"skin": p.skin_gray, "hair": p.hair_gray, "eye": _EYE_GRAY,
                "shirt": p.shirt_gray, "pants": p.pants_gray, "shoes": p.shoes_gray}[part]


def pose_key(motion: str, phase: float, arms) -> tuple:
    """The pose a mesh person is drawn in: the gait's phase to 1/64 of a cycle (walking and
    turning), the gesture's arm angles to 0.05 rad; the body is a function of this key."""
    moving = motion in ("walk", "turn")
    return (motion, round(phase * 64) % 64 if moving else 0,
            tuple(round(a / 0.05) for a in arms) if motion == "gesture" else ())


def pose_shapes(p, client: int, mesh: MeshPeople, person: int, key: tuple
                ) -> tuple[list[tuple[str, int]], np.ndarray]:
    """pybullet visual shapes of ``person`` in pose ``key``, one per part, and its head
    centre, in the person's frame."""
    motion, step, arms = key
    v, faces, head, uv = mesh.pose(person, motion, step / 64,
                                   tuple(0.05 * a for a in arms) or (0.0, 0.0))
    shapes = []
    for part, f in faces.items():
        used = np.unique(f)
        remap = np.zeros(len(v), np.int64)
        remap[used] = np.arange(len(used))
        shapes.append((part, p.createVisualShape(
            p.GEOM_MESH, vertices=v[used].tolist(), indices=remap[f].reshape(-1).tolist(),
            uvs=uv[used].tolist(), physicsClientId=client)))
    return shapes, head


def cache_dir() -> str:
    """Where anny keeps its built model (ANNY_CACHE_DIR, else ~/.cache/anny)."""
    return os.environ.get("ANNY_CACHE_DIR", os.path.expanduser("~/.cache/anny"))


def main() -> int:
    """Build anny's model (its cache) and every subject's body; print what they are."""
    import time

    t0 = time.time()
    try:
        mp = MeshPeople()
    except BranchguardError as exc:
        print(exc)
        return 2
    for i in range(len(mp.people)):
        v, faces, head, _ = mp.pose(i, "stand", 0.0)
        print(f"subject {i:2d}: {len(v)} vertices, {sum(len(f) for f in faces.values())} "
              f"triangles, {v[:, 2].max():.2f} m tall, head centre at {head[2]:.2f} m")
    print(f"anny's bodies ready in {time.time() - t0:.0f} s (cache: {cache_dir()})")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
