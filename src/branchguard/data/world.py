"""A reusable pybullet scene: a mocap-animated humanoid seen by a drone's AI-deck-like camera.

The world is Z-up, in metres. The data generator and the closed-loop simulator share it:
place the subject (position, yaw, gait phase), place the drone (position, yaw, camera
jitter), render a 160x96 grayscale frame, and read the label in the drone's horizontal frame.
"""

from __future__ import annotations

import contextlib
import json
import math
import os
import shutil
import sys
import tempfile
from dataclasses import dataclass

import numpy as np

from branchguard.data.textures import texture_bank, write_png

# Camera: 160x160 at 85 deg vertical field of view, cropped to the middle 96 rows.
RENDER_SIZE = 160
IMAGE_HEIGHT, IMAGE_WIDTH = 96, 160
VERTICAL_FOV_DEG = 85.0
FOCAL_PX = (RENDER_SIZE / 2) / math.tan(math.radians(VERTICAL_FOV_DEG / 2))
INTRINSICS = {"fx": FOCAL_PX, "fy": FOCAL_PX, "cx": IMAGE_WIDTH / 2, "cy": IMAGE_HEIGHT / 2,
              "width": IMAGE_WIDTH, "height": IMAGE_HEIGHT, "render_size": RENDER_SIZE,
              "vertical_fov_deg_before_crop": VERTICAL_FOV_DEG}
_CROP = (RENDER_SIZE - IMAGE_HEIGHT) // 2

# The bundled humanoid is Y-up, faces +x and is 1.62 m tall at globalScaling 0.25.
_BASE_SCALE = 0.25
_BASE_HEIGHT_M = 1.62
_ROOT_HEIGHT_M = 0.881  # root above the soles at scale 0.25
_HEAD_ABOVE_NECK_M = 0.175
_Y_UP_TO_Z_UP = (math.sqrt(0.5), 0.0, 0.0, math.sqrt(0.5))
# Mocap channels (DeepMimic layout, quaternions w,x,y,z) -> humanoid joint index.
_MOCAP_JOINTS = (("chest", 1, 4), ("neck", 2, 4), ("right_hip", 9, 4), ("right_knee", 10, 1),
                 ("right_ankle", 11, 4), ("right_shoulder", 3, 4), ("right_elbow", 4, 1),
                 ("left_hip", 12, 4), ("left_knee", 13, 1), ("left_ankle", 14, 4),
                 ("left_shoulder", 6, 4), ("left_elbow", 7, 1))
# Link index -> which colour it wears.
_LINK_PART = {0: "pants", 1: "shirt", 2: "skin", 3: "shirt", 4: "skin", 5: "skin", 6: "shirt",
              7: "skin", 8: "skin", 9: "pants", 10: "pants", 11: "shoes", 12: "pants",
              13: "pants", 14: "shoes"}
SUBJECT_HEIGHTS_M = (1.55, 1.70, 1.85)
N_CLUTTER = 6
ROOM_HALF_SIZE_M = 7.0
_FAR_AWAY = (0.0, 0.0, -50.0)

# Surfaces a pattern can cover (synth-4 and `fly --world textured`; the patterns: data/textures.py)
TEXTURED_SURFACES = ("floor", "walls", "shirt", "pants") + tuple(
    f"clutter{i}" for i in range(N_CLUTTER))


def room_boxes() -> list[tuple[tuple, tuple]]:
    """The four walls of the room: (center, half extents) in metres, world frame."""
    h = ROOM_HALF_SIZE_M
    return [((h, 0, 1.5), (0.05, h, 1.5)), ((-h, 0, 1.5), (0.05, h, 1.5)),
            ((0, h, 1.5), (h, 0.05, 1.5)), ((0, -h, 1.5), (h, 0.05, 1.5))]


@contextlib.contextmanager
def quiet_native_output():
    """pybullet's C code prints URDF warnings and a banner on fds 1 and 2: silence them."""
    sys.stdout.flush()
    sys.stderr.flush()
    saved = [os.dup(1), os.dup(2)]
    devnull = os.open(os.devnull, os.O_WRONLY)
    try:
        os.dup2(devnull, 1)
        os.dup2(devnull, 2)
        yield
    finally:
        os.dup2(saved[0], 1)
        os.dup2(saved[1], 2)
        for fd in (*saved, devnull):
            os.close(fd)


def wrap_angle(a: float | np.ndarray) -> float | np.ndarray:
    """Wrap to (-pi, pi]."""
    if isinstance(a, np.ndarray):
        return np.pi - np.mod(np.pi - a, 2 * np.pi)
    return math.pi - (math.pi - a) % (2 * math.pi)


def _quat_mul(a, b):
    ax, ay, az, aw = a
    bx, by, bz, bw = b
    return (aw * bx + ax * bw + ay * bz - az * by, aw * by - ax * bz + ay * bw + az * bx,
            aw * bz + ax * by - ay * bx + az * bw, aw * bw - ax * bx - ay * by - az * bz)


def _yaw_quat(yaw: float):
    return (0.0, 0.0, math.sin(yaw / 2), math.cos(yaw / 2))


def _nlerp(a: np.ndarray, b: np.ndarray, t: float) -> np.ndarray:
    if np.dot(a, b) < 0:
        b = -b
    q = (1 - t) * a + t * b
    return q / np.linalg.norm(q)


class WalkClip:
    """pybullet_data's humanoid3d_walk mocap clip, sampled at any phase in [0, 1)."""

    def __init__(self) -> None:
        import pybullet_data

        path = os.path.join(pybullet_data.getDataPath(), "data/motions/humanoid3d_walk.txt")
        with open(path) as f:
            frames = np.array(json.load(f)["Frames"], dtype=np.float64)
        self.frames = frames[:-1]  # the last frame repeats the first ("Loop": "wrap")
        self.duration_s = float(frames[:-1, 0].sum())

    def pose(self, phase: float) -> tuple[np.ndarray, dict[int, tuple[float, ...]]]:
        """(root quaternion xyzw in the clip's Y-up frame, {joint index: target}) at phase."""
        pos = (phase % 1.0) * len(self.frames)
        i = int(pos) % len(self.frames)
        j, t = (i + 1) % len(self.frames), pos - int(pos)
        a, b = self.frames[i], self.frames[j]
        root = _nlerp(a[4:8], b[4:8], t)
        joints: dict[int, tuple[float, ...]] = {}
        k = 8
        for _, joint, width in _MOCAP_JOINTS:
            if width == 4:
                q = _nlerp(a[k:k + 4], b[k:k + 4], t)
                joints[joint] = (q[1], q[2], q[3], q[0])
            else:
                joints[joint] = ((1 - t) * a[k] + t * b[k],)
            k += width
        return np.array([root[1], root[2], root[3], root[0]]), joints


@dataclass
class SubjectState:
    """Where the subject is: feet position on the floor, yaw (facing), gait phase or standing."""

    x: float = 2.0
    y: float = 0.0
    yaw: float = math.pi
    phase: float = 0.0
    standing: bool = False
    height_index: int = 1


@dataclass
class DroneState:
    """Camera pose: position, yaw; pitch and roll are camera jitter around level flight."""

    x: float = 0.0
    y: float = 0.0
    z: float = 1.0
    yaw: float = 0.0
    pitch: float = 0.0
    roll: float = 0.0


def camera_axes(d: DroneState) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The camera's forward, left and up unit vectors in the world (pitch up positive, then
    roll about the forward axis), as World.render uses them."""
    cyaw, syaw = math.cos(d.yaw), math.sin(d.yaw)
    cp, sp = math.cos(d.pitch), math.sin(d.pitch)
    fwd = np.array([cyaw * cp, syaw * cp, sp])
    left = np.array([-syaw, cyaw, 0.0])
    up = np.cross(fwd, left)
    up = math.cos(d.roll) * up - math.sin(d.roll) * left
    left = np.cross(up, fwd)
    return fwd, left, up


def project(d: DroneState, point: np.ndarray) -> tuple[float, float, float]:
    """(column, row, depth) of a world point in the 160x96 image (pixel centres at +0.5);
    depth <= 0: behind the camera."""
    fwd, left, up = camera_axes(d)
    v = np.asarray(point, np.float64) - np.array([d.x, d.y, d.z])
    depth = float(fwd @ v)
    if depth <= 1e-9:
        return math.nan, math.nan, depth
    return (INTRINSICS["cx"] - FOCAL_PX * float(left @ v) / depth,
            INTRINSICS["cy"] - FOCAL_PX * float(up @ v) / depth, depth)


def humanoid_head(p, client: int, body: int, height_m: float) -> np.ndarray:
    """World position of the head centre of a posed humanoid ``body`` of ``height_m``."""
    scale = height_m / _BASE_HEIGHT_M
    pos, q = p.getLinkState(body, 2, physicsClientId=client)[4:6]
    head, _ = p.multiplyTransforms(pos, q, (0, _HEAD_ABOVE_NECK_M * scale, 0), (0, 0, 0, 1))
    return np.array(head)


def horizontal_label(head: np.ndarray, subject_yaw: float, d: DroneState) -> np.ndarray:
    """(x, y, z, phi) of a head in the drone's horizontal frame: x forward, y left, z up
    (relative to the camera), phi = subject yaw - drone yaw - pi wrapped to (-pi, pi], so
    phi = 0 when the subject faces the drone."""
    dx, dy = head[0] - d.x, head[1] - d.y
    cy, sy = math.cos(d.yaw), math.sin(d.yaw)
    phi = wrap_angle(subject_yaw - d.yaw - math.pi)
    return np.array([cy * dx + sy * dy, -sy * dx + cy * dy, head[2] - d.z, phi],
                    dtype=np.float32)


def head_in_view(d: DroneState, head: np.ndarray, min_depth_m: float = 0.1) -> bool:
    """The visibility label: the head centre projects inside the image, in front of the
    camera (nearer than 0.1 m counts as not in view)."""
    col, row, depth = project(d, head)
    return depth > min_depth_m and 0.0 <= col < IMAGE_WIDTH and 0.0 <= row < IMAGE_HEIGHT


class World:
    """One pybullet DIRECT client holding the room, clutter and subjects of three heights."""

    def __init__(self) -> None:
        with quiet_native_output():
            self._build()

    def _build(self) -> None:
        import pybullet as p
        import pybullet_data

        self.p = p
        self.client = p.connect(p.DIRECT)
        p.setAdditionalSearchPath(pybullet_data.getDataPath(), physicsClientId=self.client)
        self.clip = WalkClip()
        c = self.client
        self.plane = p.loadURDF("plane.urdf", physicsClientId=c)
        self.walls = []
        for pos, half in room_boxes():
            vis = p.createVisualShape(p.GEOM_BOX, halfExtents=half, physicsClientId=c)
            self.walls.append(p.createMultiBody(0, -1, vis, pos, physicsClientId=c))
        self.clutter = []
        for i in range(N_CLUTTER):
            if i % 2:
                vis = p.createVisualShape(p.GEOM_CYLINDER, radius=0.25, length=1.0,
                                          physicsClientId=c)
            else:
                vis = p.createVisualShape(p.GEOM_BOX, halfExtents=(0.3, 0.3, 0.4),
                                          physicsClientId=c)
            self.clutter.append(p.createMultiBody(0, -1, vis, _FAR_AWAY, physicsClientId=c))
        self.humans = [p.loadURDF("humanoid/humanoid.urdf", _FAR_AWAY, useFixedBase=True,
                                  globalScaling=_BASE_SCALE * hm / _BASE_HEIGHT_M,
                                  physicsClientId=c) for hm in SUBJECT_HEIGHTS_M]
        # A light badge on the chest and a dark backpack tell the subject's front from back.
        badge = p.createVisualShape(p.GEOM_BOX, halfExtents=(0.02, 0.09, 0.08), physicsClientId=c)
        pack = p.createVisualShape(p.GEOM_BOX, halfExtents=(0.07, 0.14, 0.18), physicsClientId=c)
        self.badge = p.createMultiBody(0, -1, badge, _FAR_AWAY, physicsClientId=c)
        self.backpack = p.createMultiBody(0, -1, pack, _FAR_AWAY, physicsClientId=c)
        self.subject = SubjectState()
        self._gray: dict[tuple[int, int], float] = {}
        self._textured: set[tuple[int, int]] = set()
        self._own_texture: dict[tuple[int, int], int] = {}
        self._banks: dict[tuple[str, float], list[int]] = {}
        self.light = {"lightDirection": (1.0, 1.0, 3.0), "lightAmbientCoeff": 0.6,
                      "lightDiffuseCoeff": 0.4, "lightSpecularCoeff": 0.05}
        self.set_shades({})

    def close(self) -> None:
        self.p.disconnect(self.client)

    def _color(self, body: int, link: int, gray: float) -> None:
        kw = {}
        if (body, link) in self._textured:            # a new shade ends the pattern
            kw["textureUniqueId"] = self._own_texture[(body, link)]
            self._textured.discard((body, link))
        self._gray[(body, link)] = gray
        self.p.changeVisualShape(body, link, rgbaColor=(gray, gray, gray, 1.0),
                                 physicsClientId=self.client, **kw)

    def _surface(self, name: str) -> list[tuple[int, int]]:
        if name == "floor":
            return [(self.plane, -1)]
        if name == "walls":
            return [(w, -1) for w in self.walls]
        if name.startswith("clutter"):
            return [(self.clutter[int(name[7:])], -1)]
        return [(body, link) for body in self.humans
                for link, part in _LINK_PART.items() if part == name]

    def _texture(self, bank: str, index: int, contrast: float = 1.0) -> int:
        key = (bank, contrast)
        if key not in self._banks:
            folder = tempfile.mkdtemp(prefix="branchguard-tex-")
            try:
                ids = []
                for k, img in enumerate(texture_bank(bank, contrast)):
                    path = os.path.join(folder, f"{k}.png")
                    write_png(path, img)
                    with quiet_native_output():
                        ids.append(self.p.loadTexture(path, physicsClientId=self.client))
                if min(ids) < 0:
                    raise RuntimeError(f"pybullet could not load the {bank!r} texture bank")
            finally:
                shutil.rmtree(folder, ignore_errors=True)
            self._banks[key] = ids
        return self._banks[key][index]

    def set_textures(self, textures: dict[str, tuple[str, int]] | None,
                     contrast: float = 1.0) -> None:
        """Patterns on surfaces, after set_shades / set_clutter: {surface: (bank, index)}
        for surfaces of TEXTURED_SURFACES; the pattern multiplies the surface's shade (at
        ``contrast``, texture_bank). A surface left out stays flat; the next set_shades /
        set_clutter clears them all."""
        for name, (bank, index) in (textures or {}).items():
            if name not in TEXTURED_SURFACES:
                raise ValueError(f"unknown surface {name!r}")
            tex = self._texture(bank, int(index), contrast)
            for body, link in self._surface(name):
                if (body, link) not in self._own_texture:   # the URDF's (the floor's checker)
                    data = self.p.getVisualShapeData(
                        body, flags=self.p.VISUAL_SHAPE_DATA_TEXTURE_UNIQUE_IDS,
                        physicsClientId=self.client)
                    own = {row[1]: row[-1] for row in data}
                    self._own_texture[(body, link)] = int(own.get(link, -1))
                g = self._gray.get((body, link), 1.0)
                self.p.changeVisualShape(body, link, textureUniqueId=tex,
                                         rgbaColor=(g, g, g, 1.0), physicsClientId=self.client)
                self._textured.add((body, link))

    def set_shades(self, shades: dict[str, float]) -> None:
        """Gray levels in [0, 1] for floor, walls, shirt, pants, skin, shoes, badge, backpack."""
        s = {"floor": 0.7, "walls": 0.8, "shirt": 0.3, "pants": 0.2, "skin": 0.8, "shoes": 0.1,
             "badge": 0.95, "backpack": 0.1, **shades}
        self._color(self.plane, -1, s["floor"])
        for w in self.walls:
            self._color(w, -1, s["walls"])
        for body in self.humans:
            for link, part in _LINK_PART.items():
                self._color(body, link, s[part])
        self._color(self.badge, -1, s["badge"])
        self._color(self.backpack, -1, s["backpack"])

    def set_clutter(self, items: list[tuple[float, float, float, float]]) -> None:
        """(x, y, yaw, gray) per clutter object; objects beyond the list are hidden."""
        for i, body in enumerate(self.clutter):
            if i < len(items):
                x, y, yaw, gray = items[i]
                z = 0.5 if i % 2 else 0.4
                self.p.resetBasePositionAndOrientation(body, (x, y, z), _yaw_quat(yaw),
                                                       physicsClientId=self.client)
                self._color(body, -1, gray)
            else:
                self.p.resetBasePositionAndOrientation(body, _FAR_AWAY, (0, 0, 0, 1),
                                                       physicsClientId=self.client)

    def set_subject(self, s: SubjectState) -> None:
        """Pose the subject kinematically: mocap joints at the gait phase, or a standing pose."""
        p, c = self.p, self.client
        for i, body in enumerate(self.humans):
            if i != s.height_index:
                p.resetBasePositionAndOrientation(body, _FAR_AWAY, (0, 0, 0, 1),
                                                  physicsClientId=c)
        body = self.humans[s.height_index]
        scale = SUBJECT_HEIGHTS_M[s.height_index] / _BASE_HEIGHT_M
        root_q, joints = self.clip.pose(s.phase)
        if s.standing:
            root_q = np.array([0.0, 0.0, 0.0, 1.0])
            joints = {j: ((0.0, 0.0, 0.0, 1.0) if w == 4 else (0.0,)) for _, j, w in _MOCAP_JOINTS}
        q = _quat_mul(_yaw_quat(s.yaw), _quat_mul(_Y_UP_TO_Z_UP, tuple(root_q)))
        p.resetBasePositionAndOrientation(body, (s.x, s.y, _ROOT_HEIGHT_M * scale), q,
                                          physicsClientId=c)
        idx = list(joints)
        p.resetJointStatesMultiDof(body, idx, [list(joints[j]) for j in idx],
                                   physicsClientId=c)
        chest_pos, chest_q = p.getLinkState(body, 1, physicsClientId=c)[4:6]
        for marker, offset in ((self.badge, (0.12, 0.12, 0.0)), (self.backpack, (-0.17, 0.1, 0.0))):
            pos, _ = p.multiplyTransforms(chest_pos, chest_q,
                                          [o * scale for o in offset], (0, 0, 0, 1))
            p.resetBasePositionAndOrientation(marker, pos, chest_q, physicsClientId=c)
        self.subject = s

    def head_position(self) -> np.ndarray:
        """World position of the subject's head centre (the labelled point)."""
        s = self.subject
        return humanoid_head(self.p, self.client, self.humans[s.height_index],
                             SUBJECT_HEIGHTS_M[s.height_index])

    def label(self, d: DroneState) -> np.ndarray:
        """(x, y, z, phi) of the subject's head in the drone's horizontal frame."""
        return horizontal_label(self.head_position(), self.subject.yaw, d)

    def visible(self, d: DroneState) -> bool:
        """Whether the subject's head centre (the labelled point) is in the camera's image."""
        return head_in_view(d, self.head_position())

    def render(self, d: DroneState) -> np.ndarray:
        """RGB frame (96, 160, 3) uint8 from the drone camera (pitch up positive)."""
        p = self.p
        fwd, _left, up = camera_axes(d)
        eye = np.array([d.x, d.y, d.z])
        view = p.computeViewMatrix(eye.tolist(), (eye + fwd).tolist(), up.tolist())
        proj = p.computeProjectionMatrixFOV(VERTICAL_FOV_DEG, 1.0, 0.05, 30.0)
        _, _, rgba, _, _ = p.getCameraImage(
            RENDER_SIZE, RENDER_SIZE, view, proj, renderer=p.ER_TINY_RENDERER, shadow=0,
            flags=p.ER_NO_SEGMENTATION_MASK, physicsClientId=self.client, **self.light)
        rgba = np.asarray(rgba, dtype=np.uint8).reshape(RENDER_SIZE, RENDER_SIZE, 4)
        return rgba[_CROP:_CROP + IMAGE_HEIGHT, :, :3]
