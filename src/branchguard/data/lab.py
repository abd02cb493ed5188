"""Rooms like the labs real follow-me data comes from, with procedural people in them.

Three layouts, each its own building and materials: "lab-a" (a hall with curtained
windows), "lab-b" (an office lab with desks, monitors and shelves) for training, and
"lab-c" (a 14 m workshop hall, patterns from the held-out texture bank) that no training
frame shows, where the flights fly.
A ceiling with light panels, windows, doors, desks, chairs, shelves, posters, monitors and
clutter at several scales, cast shadows. ``radiance`` renders for data/camera.py.
"""

from __future__ import annotations

import math
import os
import shutil
from dataclasses import dataclass, field

import numpy as np

from branchguard.data import people as ppl
from branchguard.data.textures import texture_bank, write_png
from branchguard.data.world import (
    _BASE_HEIGHT_M,
    _BASE_SCALE,
    _MOCAP_JOINTS,
    _ROOT_HEIGHT_M,
    _Y_UP_TO_Z_UP,
    DroneState,
    WalkClip,
    _nlerp,
    _quat_mul,
    _yaw_quat,
    camera_axes,
    horizontal_label,
    humanoid_head,
    quiet_native_output,
)

FAR_AWAY = (0.0, 0.0, -60.0)


@dataclass(frozen=True)
class Layout:
    """A room: its size, ceiling, where its windows are, its furniture counts and the
    grey ranges and texture bank of its materials."""

    name: str
    size_m: tuple[float, float]          # x, y extent of the floor
    ceiling_m: float
    bank: str
    floor_gray: tuple[float, float]
    wall_gray: tuple[float, float]
    ceiling_gray: tuple[float, float]
    window_walls: tuple[int, ...]        # walls 0: +x, 1: -x, 2: +y, 3: -y
    windows: int
    curtains: bool
    lights: tuple[int, int]              # panel grid on the ceiling
    furniture: dict = field(default_factory=dict)   # kind -> (min, max) count


LAYOUTS = {
    "lab-a": Layout("lab-a", (11.0, 8.0), 3.3, "train", (0.35, 0.7), (0.55, 0.9), (0.6, 0.9),
                    (0,), 4, True, (3, 3),
                    {"desk": (1, 3), "chair": (1, 4), "shelf": (0, 2), "poster": (0, 3),
                     "monitor": (0, 2), "door": (1, 2), "clutter": (3, 10), "box": (1, 4)}),
    "lab-b": Layout("lab-b", (7.5, 6.0), 2.7, "train", (0.2, 0.55), (0.6, 0.95), (0.7, 0.95),
                    (2,), 3, False, (2, 3),
                    {"desk": (3, 6), "chair": (2, 6), "shelf": (1, 4), "poster": (1, 5),
                     "monitor": (2, 6), "door": (1, 3), "clutter": (5, 12), "box": (0, 3)}),
    # the held-out room is also the flights' (docs/flight.md): a 14 m hall, as the first
    # world's walls, so the follow paths and the crash check keep their room
    "lab-c": Layout("lab-c", (14.0, 14.0), 3.5, "flight", (0.25, 0.65), (0.45, 0.85),
                    (0.55, 0.85), (0, 3), 6, True, (3, 3),
                    {"desk": (2, 4), "chair": (1, 5), "shelf": (2, 4), "poster": (0, 4),
                     "monitor": (1, 4), "door": (1, 2), "clutter": (4, 12), "box": (2, 5)}),
    # flights for training data (`dataset flights --world lab:train`): a 14 m hall in the
    # training rooms' materials, so the follow paths fit without showing lab-c
    "lab-d": Layout("lab-d", (14.0, 14.0), 3.2, "train", (0.3, 0.7), (0.55, 0.9), (0.6, 0.9),
                    (2,), 4, True, (3, 3),
                    {"desk": (2, 5), "chair": (2, 5), "shelf": (1, 3), "poster": (1, 4),
                     "monitor": (1, 4), "door": (1, 3), "clutter": (4, 12), "box": (1, 4)}),
}
TRAIN_LAYOUTS = ("lab-a", "lab-b")
TEST_LAYOUT = "lab-c"
POOL = {"window": 6, "light": 9, "door": 3, "desk": 6, "chair": 6, "shelf": 4, "poster": 6,
        "monitor": 6, "clutter": 12, "box": 5}
EMISSIVE = ("window", "light")
N_CURTAINS = 8


def curtain_textures(size: int = 128) -> list[np.ndarray]:
    """Back-lit curtains: vertical folds of random pitch, brighter where the cloth is thin
    (uint8, multiplied into the window's light; fixed seed)."""
    out = []
    for k in range(N_CURTAINS):
        rng = np.random.default_rng([0xC0A7, k])
        xx = np.arange(size, dtype=np.float64)
        period = float(rng.uniform(6.0, 20.0))
        phase = np.cumsum(rng.normal(1.0, 0.25, size)) / period * 2 * math.pi
        depth = float(rng.uniform(0.15, 0.4))
        row = 1.0 - depth * (0.5 + 0.5 * np.cos(phase + 0.0 * xx))
        out.append(np.rint(255.0 * np.tile(row, (size, 1))).astype(np.uint8))
    return out


@dataclass
class PersonState:
    """A person in the room: feet on the floor at (x, y), facing ``yaw``, a motion of
    people.MOTIONS at ``phase`` (walk cycle) with ``arms`` (gesture angles, rad)."""

    person: int
    x: float
    y: float
    yaw: float
    phase: float = 0.0
    motion: str = "walk"
    arms: tuple[float, float] = (0.0, 0.0)


def _box(p, c, half, pos=(0, 0, 0)):
    return dict(shapeType=p.GEOM_BOX, halfExtents=half, visualFramePosition=pos)


PEOPLE_KINDS = ("capsule", "mesh")
MESH_SHAPE_BUDGET = 600


class LabWorld:
    """One pybullet DIRECT client holding the three rooms, their furniture pools and the
    17 people; a scene moves what it uses into place and the rest far away.

    ``people``: "capsule" (synth-5: capsules and spheres on pybullet's humanoid, driven by its
    walking clip) or "mesh" (synth-6: anny bodies, data/meshpeople.py, built for each pose).
    """

    def __init__(self, people: str = "capsule") -> None:
        if people not in PEOPLE_KINDS:
            raise ValueError(f"unknown people {people!r}; one of {', '.join(PEOPLE_KINDS)}")
        self.people_kind = people
        with quiet_native_output():
            self._build()

    def _build(self) -> None:
        self.clip = WalkClip()
        if self.people_kind == "mesh":
            from branchguard.data.meshpeople import MeshPeople

            self.mesh = MeshPeople()
        self._connect()

    def _connect(self) -> None:
        """A fresh pybullet client with the rooms, the furniture pools and the people."""
        import pybullet as p
        import pybullet_data

        self.p, self.client = p, p.connect(p.DIRECT)
        c = self.client
        p.setAdditionalSearchPath(pybullet_data.getDataPath(), physicsClientId=c)
        self.rooms = {name: self._room_bodies(lay) for name, lay in LAYOUTS.items()}
        self.pool = {kind: [self._furniture(kind, i) for i in range(n)]
                     for kind, n in POOL.items()}
        self._mesh: dict[int, tuple] = {}        # mesh people: person -> (key, bodies, head)
        # poses' visual shapes, reused: pybullet frees one (~1.8 MB) only with its client, so a
        # client past MESH_SHAPE_BUDGET of them is replaced at the next scene (set_room)
        self._shapes: dict[tuple, tuple] = {}
        self._shapes_made = 0
        if self.people_kind == "mesh":
            self.people, self.bodies = self.mesh.people, []
        else:
            self.people = ppl.people()
            self.bodies = ppl.load_capsule_people(p, c, FAR_AWAY, _BASE_SCALE, _BASE_HEIGHT_M)
        self._textures: dict[str, list[int]] = {}
        self.emissive: dict[int, float] = {}
        self.light = {"lightDirection": (0.2, 0.1, 1.0), "lightAmbientCoeff": 0.45,
                      "lightDiffuseCoeff": 0.55, "lightSpecularCoeff": 0.02}
        self.room = None
        self.subject: PersonState | None = None
        self.placed: list[int] = []
        self._dressed: set[int] = set()

    def close(self) -> None:
        self.p.disconnect(self.client)

    # building ------------------------------------------------------------------------
    def _body(self, shapes: list[dict]) -> int:
        p, c = self.p, self.client
        vis = p.createVisualShapeArray(
            shapeTypes=[s["shapeType"] for s in shapes],
            halfExtents=[s.get("halfExtents", (0, 0, 0)) for s in shapes],
            radii=[s.get("radius", 0.0) for s in shapes],
            lengths=[s.get("length", 0.0) for s in shapes],
            visualFramePositions=[s.get("visualFramePosition", (0, 0, 0)) for s in shapes],
            physicsClientId=c)
        return p.createMultiBody(0, -1, vis, FAR_AWAY, physicsClientId=c)

    def _room_bodies(self, lay: Layout) -> dict:
        p = self.p
        hx, hy, hz = lay.size_m[0] / 2, lay.size_m[1] / 2, lay.ceiling_m / 2
        walls = [((hx + 0.05, 0, hz), (0.05, hy, hz)), ((-hx - 0.05, 0, hz), (0.05, hy, hz)),
                 ((0, hy + 0.05, hz), (hx, 0.05, hz)), ((0, -hy - 0.05, hz), (hx, 0.05, hz))]
        out = {"walls": [(self._body([_box(p, 0, half)]), pos) for pos, half in walls]}
        out["floor"] = (self._body([_box(p, 0, (hx, hy, 0.05))]), (0, 0, -0.05))
        out["ceiling"] = (self._body([_box(p, 0, (hx, hy, 0.05))]),
                          (0, 0, lay.ceiling_m + 0.05))
        return out

    def _furniture(self, kind: str, i: int) -> int:
        p = self.p
        if kind == "window":      # wall-mounted, facing +x in its own frame
            return self._body([_box(p, 0, (0.02, 0.7, 0.8))])
        if kind == "light":
            return self._body([_box(p, 0, (0.3, 0.3, 0.015))])
        if kind == "door":
            return self._body([_box(p, 0, (0.03, 0.46, 1.03), (0, 0, 1.03)),
                               _box(p, 0, (0.02, 0.04, 0.04), (0.04, 0.36, 1.0))])
        if kind == "desk":
            top = _box(p, 0, (0.4, 0.7, 0.02), (0, 0, 0.74))
            legs = [_box(p, 0, (0.025, 0.025, 0.36), (sx * 0.36, sy * 0.65, 0.36))
                    for sx in (-1, 1) for sy in (-1, 1)]
            return self._body([top, *legs])
        if kind == "chair":
            seat = _box(p, 0, (0.22, 0.22, 0.03), (0, 0, 0.46))
            back = _box(p, 0, (0.02, 0.22, 0.22), (-0.21, 0, 0.72))
            post = dict(shapeType=p.GEOM_CYLINDER, radius=0.025, length=0.44,
                        visualFramePosition=(0, 0, 0.22))
            return self._body([seat, back, post, _box(p, 0, (0.28, 0.28, 0.02), (0, 0, 0.02))])
        if kind == "shelf":
            sides = [_box(p, 0, (0.18, 0.02, 0.95), (0, sy * 0.5, 0.95)) for sy in (-1, 1)]
            planks = [_box(p, 0, (0.18, 0.5, 0.015), (0, 0, 0.02 + k * 0.46)) for k in range(5)]
            return self._body([*sides, *planks, _box(p, 0, (0.16, 0.48, 0.93), (-0.02, 0, 0.95))])
        if kind == "poster":
            return self._body([_box(p, 0, (0.01, 0.3 + 0.05 * (i % 3), 0.42), (0, 0, 0))])
        if kind == "monitor":
            return self._body([_box(p, 0, (0.03, 0.27, 0.17), (0, 0, 0.3)),
                               _box(p, 0, (0.02, 0.03, 0.07), (-0.02, 0, 0.07)),
                               _box(p, 0, (0.1, 0.1, 0.01), (-0.02, 0, 0.01))])
        if kind == "box":         # floor-standing cabinets, bins, crates
            s = (0.25, 0.35, 0.5, 0.3, 0.45)[i % 5]
            return self._body([_box(p, 0, (s, s * 1.3, s * (1.6 if i % 2 else 1.0)),
                                    (0, 0, s * (1.6 if i % 2 else 1.0)))])
        s = (0.05, 0.08, 0.12, 0.18, 0.04, 0.1)[i % 6]      # small things on desks and floor
        if i % 3 == 0:
            return self._body([dict(shapeType=p.GEOM_CYLINDER, radius=s, length=2.5 * s,
                                    visualFramePosition=(0, 0, 1.25 * s))])
        return self._body([_box(p, 0, (s, s * 1.5, s), (0, 0, s))])

    def _texture(self, bank: str, index: int) -> int:
        if bank not in self._textures:
            import tempfile

            folder = tempfile.mkdtemp(prefix="branchguard-tex-")
            try:
                ids = []
                imgs = curtain_textures() if bank == "curtain" else texture_bank(bank)
                for k, img in enumerate(imgs):
                    path = os.path.join(folder, f"{k}.png")
                    write_png(path, img)
                    with quiet_native_output():
                        ids.append(self.p.loadTexture(path, physicsClientId=self.client))
            finally:
                shutil.rmtree(folder, ignore_errors=True)
            if min(ids) < 0:
                raise RuntimeError(f"pybullet could not load the {bank!r} texture bank")
            self._textures[bank] = ids
        return self._textures[bank][index % len(self._textures[bank])]

    # a scene --------------------------------------------------------------------------
    def _paint(self, body: int, gray: float, texture: int | None = None) -> None:
        """A shade, and a pattern or none (-1 clears the last scene's, so a scene's bytes
        never depend on the scenes rendered before it)."""
        self.p.changeVisualShape(body, -1, rgbaColor=(gray, gray, gray, 1.0),
                                 textureUniqueId=-1 if texture is None else texture,
                                 physicsClientId=self.client)

    def _move(self, body: int, pos, yaw: float = 0.0) -> None:
        self.p.resetBasePositionAndOrientation(body, pos, _yaw_quat(yaw),
                                               physicsClientId=self.client)

    def set_room(self, scene: dict) -> None:
        """A room scene from data/synth.py sample_room: layout, materials, furniture
        {kind: [(x, y, z, yaw, gray, texture index or -1), ...]}, emissive levels, light."""
        if self._shapes_made > MESH_SHAPE_BUDGET:      # mesh people: a client's shapes add up
            self.p.disconnect(self.client)
            with quiet_native_output():
                self._connect()
        bank = LAYOUTS[scene["layout"]].bank
        for name, bodies in self.rooms.items():
            on = name == scene["layout"]
            for body, pos in [*bodies["walls"], bodies["floor"], bodies["ceiling"]]:
                self._move(body, pos if on else FAR_AWAY)
        room = self.rooms[scene["layout"]]
        mats = scene["materials"]
        tex = [None if t < 0 else self._texture(bank, t) for t in mats["textures"]]
        self._paint(room["floor"][0], mats["floor"], tex[0])
        for k, (body, _) in enumerate(room["walls"]):
            self._paint(body, mats["walls"][k], tex[1] if k % 2 == 0 else tex[2])
        self._paint(room["ceiling"][0], mats["ceiling"])
        self.emissive = {}
        for kind, bodies in self.pool.items():
            items = scene["furniture"].get(kind, [])
            for i, body in enumerate(bodies):
                if i >= len(items):
                    self._move(body, FAR_AWAY)
                    continue
                x, y, z, yaw, gray, t = items[i]
                self._move(body, (x, y, z), yaw)
                tex_bank = "curtain" if kind == "window" else bank
                self._paint(body, gray, None if t < 0 else self._texture(tex_bank, t))
                if kind in EMISSIVE:
                    self.emissive[body] = scene["emissive"][kind][i]
        self.light = scene["light"]
        self.room = scene

    def _pose_mesh_person(self, st: PersonState) -> None:
        """A mesh person at ``st``: its body for this pose (rebuilt only when the pose
        changes: the gait's phase to 1/64 of a cycle, the arms to 0.05 rad), moved rigidly."""
        from branchguard.data.meshpeople import pose_key

        p, c = self.p, self.client
        key = pose_key(st.motion, st.phase, st.arms)
        held = self._mesh.get(st.person)
        if held is None or held[0] != key:
            self._drop_mesh(st.person)
            shapes, head = self._pose_shapes(st, key)
            bank = "flight" if st.person in ppl.TEST_SUBJECTS else "train"
            bodies = []
            for part, vis in shapes:
                body = p.createMultiBody(0, -1, vis, FAR_AWAY, physicsClientId=c)
                tex = self.mesh.texture(st.person, part)
                self._paint(body, self.mesh.gray(st.person, part),
                            None if tex < 0 else self._texture(bank, tex))
                bodies.append(body)
            held = (key, bodies, head)
            self._mesh[st.person] = held
        for body in held[1]:
            self._move(body, (st.x, st.y, 0.0), st.yaw)

    def _pose_shapes(self, st: PersonState, key: tuple) -> tuple[list, np.ndarray]:
        """([(part, visual shape)], head centre) of a person's pose key, made once per client."""
        from branchguard.data.meshpeople import pose_shapes

        if (st.person, key) not in self._shapes:
            self._shapes[(st.person, key)] = pose_shapes(self.p, self.client, self.mesh,
                                                         st.person, key)
            self._shapes_made += len(self._shapes[(st.person, key)][0])
        return self._shapes[(st.person, key)]

    def _drop_mesh(self, person: int) -> None:
        held = self._mesh.pop(person, None)
        for body in held[1] if held else ():
            self.p.removeBody(body, physicsClientId=self.client)

    def _pose_person(self, st: PersonState) -> None:
        if self.people_kind == "mesh":
            self._pose_mesh_person(st)
            return
        p, c = self.p, self.client
        body, pr = self.bodies[st.person], self.people[st.person]
        scale = pr.height_m / _BASE_HEIGHT_M
        root_q, joints = self.clip.pose(st.phase)
        if st.motion != "walk":
            amount = 0.35 if st.motion == "turn" else 0.0       # a short step in place
            ident = np.array([0.0, 0.0, 0.0, 1.0])
            root_q = _nlerp(ident, np.asarray(root_q), amount)
            joints = {j: (tuple(_nlerp(ident, np.asarray(v), amount)) if len(v) == 4
                          else (amount * v[0],)) for j, v in joints.items()}
        if st.motion == "gesture":      # arms raised sideways-forwards, elbows bent
            for (joint, elbow), angle in zip(((3, 4), (6, 7)), st.arms, strict=False):
                half = angle / 2
                joints[joint] = (math.sin(half), 0.0, 0.0, math.cos(half)) if joint == 3 else \
                    (-math.sin(half), 0.0, 0.0, math.cos(half))
                joints[elbow] = (0.6 * angle,)
        q = _quat_mul(_yaw_quat(st.yaw), _quat_mul(_Y_UP_TO_Z_UP, tuple(root_q)))
        p.resetBasePositionAndOrientation(body, (st.x, st.y, _ROOT_HEIGHT_M * scale), q,
                                          physicsClientId=c)
        idx = [j for _, j, _ in _MOCAP_JOINTS]
        p.resetJointStatesMultiDof(body, idx, [list(joints[j]) for j in idx],
                                   physicsClientId=c)
        if st.person not in self._dressed:      # held-out people wear held-out patterns
            bank = "flight" if st.person in ppl.TEST_SUBJECTS else "train"
            for link, tex in ((1, pr.shirt_texture), (0, pr.pants_texture)):
                if tex >= 0:
                    p.changeVisualShape(body, link, textureUniqueId=self._texture(bank, tex),
                                        physicsClientId=c)
            self._dressed.add(st.person)

    def set_people(self, subject: PersonState, bystanders: list[PersonState] = ()) -> None:
        """The labelled subject and the people behind it; everyone else far away."""
        shown = {subject.person, *(b.person for b in bystanders)}
        if len(shown) != 1 + len(bystanders):
            raise ValueError("a person can stand in one place only")
        for i in set(self.placed) - shown:
            if self.people_kind == "mesh":
                self._drop_mesh(i)
            else:
                self.p.resetBasePositionAndOrientation(self.bodies[i], FAR_AWAY, (0, 0, 0, 1),
                                                       physicsClientId=self.client)
        for st in (subject, *bystanders):
            self._pose_person(st)
        self.placed = sorted(shown)
        self.subject = subject

    def head_position(self) -> np.ndarray:
        """World position of the subject's head centre (the labelled point)."""
        st = self.subject
        if self.people_kind == "mesh":
            h = self._mesh[st.person][2]
            cy, sy = math.cos(st.yaw), math.sin(st.yaw)
            return np.array([st.x + cy * h[0] - sy * h[1], st.y + sy * h[0] + cy * h[1], h[2]])
        return humanoid_head(self.p, self.client, self.bodies[st.person],
                             self.people[st.person].height_m)

    def label(self, d: DroneState) -> np.ndarray:
        """(x, y, z, phi) of the head in the drone's horizontal frame (data/world.py)."""
        return horizontal_label(self.head_position(), self.subject.yaw, d)

    def radiance(self, d: DroneState, x0: float, x1: float, y0: float, y1: float,
                 width: int, height: int) -> np.ndarray:
        """Scene radiance (1 = a fully lit white surface) through a pinhole along the
        drone's camera over pinhole window [x0, x1] x [y0, y1] (x right, y down)."""
        p = self.p
        fwd, _left, up = camera_axes(d)
        eye = np.array([d.x, d.y, d.z])
        view = p.computeViewMatrix(eye.tolist(), (eye + fwd).tolist(), up.tolist())
        near = 0.05
        proj = p.computeProjectionMatrix(x0 * near, x1 * near, -y1 * near, -y0 * near,
                                         near, 40.0)
        _, _, rgba, _, seg = p.getCameraImage(
            width, height, view, proj, renderer=p.ER_TINY_RENDERER, shadow=1,
            physicsClientId=self.client, **self.light)
        rgba = np.asarray(rgba, np.uint8).reshape(height, width, 4)
        gray = rgba[..., 1].astype(np.float64) / 255.0
        seg = np.asarray(seg).reshape(height, width)
        out = gray.copy()
        ambient = self.light["lightAmbientCoeff"]
        for body, level in self.emissive.items():
            mask = seg == body
            if mask.any():
                out[mask] = level * gray[mask] / ambient
        return out
