"""MCAP recordings for Foxglove (`fly --record flight.mcap`, `edge run --record run.mcap`).

MCAP is the log format of ROS 2 bags and Foxglove; the Foxglove SDK (`foxglove-sdk`, the
`record` extra) writes it with Foxglove's own message schemas, so the viewer's 3D, Image,
Plot and Log panels read it as it is. Timestamps are simulated time (nanoseconds from 0).

Channels (docs/flight.md lists them with their counts in flight.json):

| topic | schema | one message per |
|---|---|---|
| /camera | foxglove.RawImage (mono8, 160x96) | captured frame |
| /tf/drone, /tf/subject | foxglove.FrameTransform (world -> drone, world -> subject) | log row |
| /pose/predicted | foxglove.PoseInFrame (frame drone) | captured frame with a pose |
| /pose/truth | foxglove.PoseInFrame (frame drone) | captured frame |
| /trust | JSON: trusted, alarm, fog, hover (0/1), source, state | captured frame |
| /log | foxglove.Log | change of trust state or source, and frame with an error |
| /setpoint | JSON: vx, vy, vz, yaw_rate, hover | log row |
| /scene | foxglove.SceneUpdate (floor, walls, clutter) | once |

The drone frame is the body frame (x forward, y left, z up), as the predicted pose is.
`edge run --record` has no simulator behind it: its recording holds the per-frame channels
(/camera, /pose/*, /trust, /log) only, at the run's wall-clock seconds.
"""

from __future__ import annotations

import json
import math
import os

from branchguard.errors import BranchguardError

TRUST_SCHEMA = {"type": "object", "title": "branchguard.Trust", "properties": {
    "trusted": {"type": "integer"}, "alarm": {"type": "integer"}, "fog": {"type": "integer"},
    "hover": {"type": "integer"}, "source": {"type": "string"}, "state": {"type": "string"}}}
SETPOINT_SCHEMA = {"type": "object", "title": "branchguard.Setpoint", "properties": {
    "vx": {"type": "number"}, "vy": {"type": "number"}, "vz": {"type": "number"},
    "yaw_rate": {"type": "number"}, "hover": {"type": "integer"}}}


def check_path(path: str) -> None:
    """Before the flight: the extra is installed and the file can be created."""
    try:
        import foxglove  # noqa: F401
    except ImportError:
        raise BranchguardError("--record needs the foxglove SDK: pip install "
                               "'branchguard[record]'") from None
    if not path.endswith(".mcap"):
        raise BranchguardError(f"--record {path}: the file name must end in .mcap")
    folder = os.path.dirname(os.path.abspath(path))
    if not os.path.isdir(folder):
        raise BranchguardError(f"--record {path}: no folder {folder}")
    if not os.access(folder, os.W_OK) or (os.path.exists(path) and not os.access(path, os.W_OK)):
        raise BranchguardError(f"--record {path}: not writable")


def _events(last_key, f: dict) -> list[tuple[str, str]]:
    """(level, text) that frame ``f`` puts on /log after a frame of (trust, source)
    ``last_key``: a change of trust state or source, and an error."""
    out = []
    if (f["trust"], f["source"]) != last_key:
        level = "Warning" if f["trust"] in ("ALARM", "LINK_LOST") else "Info"
        out.append((level, f"{f['source']} {f['trust']}".strip()))
    if f.get("error"):
        out.append(("Error", str(f["error"])))
    return out


def log_messages(frames: list[dict]) -> list[tuple[float, str, str]]:
    """(time, level, text) of the whole /log channel for flight.json's frames."""
    out, last = [], None
    for f in frames:
        out += [(f["t_capture"], lv, text) for lv, text in _events(last, f)]
        last = (f["trust"], f["source"])
    return out


def _ns(t: float) -> int:
    return int(round(t * 1e9))


def _stamp(m, t: float):
    ns = _ns(t)
    return m.Timestamp(ns // 1_000_000_000, ns % 1_000_000_000)


def _yaw_quat(m, yaw: float):
    return m.Quaternion(x=0.0, y=0.0, z=math.sin(yaw / 2), w=math.cos(yaw / 2))


def _rpy_quat(m, roll: float, pitch: float, yaw: float):
    cr, sr = math.cos(roll / 2), math.sin(roll / 2)
    cp, sp = math.cos(pitch / 2), math.sin(pitch / 2)
    cy, sy = math.cos(yaw / 2), math.sin(yaw / 2)
    return m.Quaternion(x=sr * cp * cy - cr * sp * sy, y=cr * sp * cy + sr * cp * sy,
                        z=cr * cp * sy - sr * sp * cy, w=cr * cp * cy + sr * sp * sy)


class Recorder:
    """Writes one flight's MCAP; call frame() per captured frame, row() per log row, close()."""

    def __init__(self, path: str):
        import foxglove
        import foxglove.channels as ch

        self.ctx = foxglove.Context()  # its own: recordings in one process never mix
        self.writer = foxglove.open_mcap(path, allow_overwrite=True, context=self.ctx)
        c = {"context": self.ctx}
        self.camera = ch.RawImageChannel("/camera", **c)
        self.tf_drone = ch.FrameTransformChannel("/tf/drone", **c)
        self.tf_subject = ch.FrameTransformChannel("/tf/subject", **c)
        self.predicted = ch.PoseInFrameChannel("/pose/predicted", **c)
        self.truth = ch.PoseInFrameChannel("/pose/truth", **c)
        self.log = ch.LogChannel("/log", **c)
        self.scene_ch = ch.SceneUpdateChannel("/scene", **c)
        self.trust = self._json("/trust", TRUST_SCHEMA)
        self.setpoint = self._json("/setpoint", SETPOINT_SCHEMA)
        self._last = None

    def _json(self, topic: str, schema: dict):
        import foxglove

        s = foxglove.Schema(name=schema["title"], encoding="jsonschema",
                            data=json.dumps(schema).encode())
        return foxglove.Channel(topic, schema=s, message_encoding="json", context=self.ctx)

    def scene(self, walls: list, clutter: list) -> None:
        """walls: (center, half extents); clutter: (x, y, yaw, gray) as World.set_clutter."""
        import foxglove.messages as m

        def cube(center, size, gray, yaw=0.0):
            return m.CubePrimitive(
                pose=m.Pose(position=m.Vector3(x=center[0], y=center[1], z=center[2]),
                            orientation=_yaw_quat(m, yaw)),
                size=m.Vector3(x=size[0], y=size[1], z=size[2]),
                color=m.Color(r=gray, g=gray, b=gray, a=0.6))

        cubes = [cube((0, 0, -0.01), (14, 14, 0.02), 0.7)]
        cubes += [cube(c, [2 * h for h in half], 0.8) for c, half in walls]
        cubes += [cube((x, y, 0.4), (0.6, 0.6, 0.8), g, yaw) for x, y, yaw, g in clutter]
        entity = m.SceneEntity(timestamp=m.Timestamp(0, 0), frame_id="world", id="room",
                               cubes=cubes)
        self.scene_ch.log(m.SceneUpdate(entities=[entity]), log_time=0)

    def frame(self, image, f: dict) -> None:
        import foxglove.messages as m

        t = f["t_capture"]
        ts = _stamp(m, t)
        if image is not None:
            self.camera.log(m.RawImage(timestamp=ts, frame_id="camera", width=image.shape[1],
                                       height=image.shape[0], encoding="mono8",
                                       step=image.shape[1], data=image.tobytes()),
                            log_time=_ns(t))
        for channel, pose in ((self.predicted, f["pose"]), (self.truth, f["truth"])):
            if pose is not None:
                channel.log(m.PoseInFrame(timestamp=ts, frame_id="drone", pose=m.Pose(
                    position=m.Vector3(x=pose[0], y=pose[1], z=pose[2]),
                    orientation=_yaw_quat(m, pose[3]))), log_time=_ns(t))
        self.trust.log({"trusted": int(f["trust"] in ("TRUSTED", "")),
                        "alarm": int(f["trust"] == "ALARM"), "fog": int(f["source"] == "fog"),
                        "hover": int(f["source"] == "hover"), "source": f["source"],
                        "state": f["trust"]}, log_time=_ns(t))
        for level, text in _events(self._last, f):
            self.log.log(m.Log(timestamp=ts, level=getattr(m.LogLevel, level), message=text,
                               name="branchguard"), log_time=_ns(t))
        self._last = (f["trust"], f["source"])

    def row(self, r: dict) -> None:
        import foxglove.messages as m

        t = r["t"]
        ts = _stamp(m, t)
        x, y, z, yaw, pitch, roll = r["drone"]
        self.tf_drone.log(m.FrameTransform(
            timestamp=ts, parent_frame_id="world", child_frame_id="drone",
            translation=m.Vector3(x=x, y=y, z=z), rotation=_rpy_quat(m, roll, pitch, yaw)),
            log_time=_ns(t))
        sx, sy, syaw = r["subject"]
        self.tf_subject.log(m.FrameTransform(
            timestamp=ts, parent_frame_id="world", child_frame_id="subject",
            translation=m.Vector3(x=sx, y=sy, z=0.0), rotation=_yaw_quat(m, syaw)),
            log_time=_ns(t))
        vx, vy, vz, wz = r["setpoint"]
        self.setpoint.log({"vx": vx, "vy": vy, "vz": vz, "yaw_rate": wz,
                           "hover": int(r["hover"])}, log_time=_ns(t))

    def close(self) -> None:
        self.writer.close()
