"""The subject's path of increasing difficulty (docs/flight.md).

The paper flies a "predefined path of increasing difficulty" that it does not publish; this
is ours. Each segment holds a walking speed and a turn rate for a duration; the subject starts
at the room's centre facing +x, standing. Speed and turn rate change linearly over the first
``BLEND_S`` of a segment (people do not jump between speeds).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

try:
    import tomllib
except ImportError:  # Python 3.10 (the tomli dependency), as planner/profiles.py
    import tomli as tomllib

STRIDE_M = 1.15     # metres per cycle of the walk clip (two steps)
BLEND_S = 0.5


@dataclass(frozen=True)
class Segment:
    name: str
    seconds: float
    speed: float         # m/s along the facing
    turn: float          # rad/s, positive = left


PATH = (
    Segment("stand", 5.0, 0.0, 0.0),
    Segment("turn in place left", 4.0, 0.0, 0.4),
    Segment("turn in place right", 4.0, 0.0, -0.4),
    Segment("walk straight, slow", 8.0, 0.5, 0.0),
    Segment("curve left", 8.0, 0.6, 0.4),
    Segment("walk straight", 5.0, 0.6, 0.0),
    Segment("stand", 3.0, 0.0, 0.0),
    Segment("curve right", 8.0, 0.7, -0.4),
    Segment("walk straight, fast", 5.0, 1.0, 0.0),
    Segment("wide turn right, fast", 5.2, 1.0, -0.6),
    Segment("walk straight, fast", 3.0, 1.1, 0.0),
    Segment("sharp turn left", 2.6, 0.8, 1.2),
    Segment("zig-zag left", 1.5, 1.0, 1.2),
    Segment("zig-zag right", 1.5, 1.0, -1.2),
    Segment("zig-zag left", 1.5, 1.0, 1.2),
    Segment("walk straight, fast", 2.5, 1.1, 0.0),
    Segment("stand, turn to face away", 3.0, 0.0, 1.05),
    Segment("stand", 3.0, 0.0, 0.0),
)
START = (-3.0, -3.0, 0.0)     # x, y, yaw
# the subject stands facing +x for as long as the flight lasts (the attack-in-flight
# experiment: the attack's effect is not mixed with the subject's motion)
STAND = (Segment("stand", 600.0, 0.0, 0.0),)
# the mirror image of `follow` (left and right swapped), from the mirrored start: a result
# that holds on both is not one path's luck
MIRROR = tuple(Segment(s.name.replace("left", "LEFT").replace("right", "left")
                       .replace("LEFT", "right"), s.seconds, s.speed, -s.turn) for s in PATH)
PATHS = {"follow": PATH, "follow-mirror": MIRROR, "stand": STAND}
STARTS = {"follow-mirror": (START[0], -START[1], -START[2])}
LIMITS = {"seconds": (0.0, 600.0), "speed": (0.0, 2.5), "turn": (-3.0, 3.0)}
PACE = (0.1, 4.0)     # a path file's "pace": every speed and turn rate times it


def get(name: str):
    """The segments of a built-in path or of a path file (TOML or JSON, docs/flight.md)."""
    return route(name)[0]


def route(name: str) -> tuple[tuple[Segment, ...], tuple[float, float, float]]:
    """(segments, start (x, y, yaw)) of a built-in path or a path file; BranchguardError
    naming the problem otherwise."""
    from branchguard.errors import BranchguardError

    if name in PATHS:
        return PATHS[name], STARTS.get(name, START)
    if not name.endswith((".toml", ".json")):
        raise BranchguardError(f"--path must be one of {', '.join(PATHS)} or a .toml / .json "
                               f"path file, got {name!r}")
    return load(name)


def load(file: str) -> tuple[tuple[Segment, ...], tuple[float, float, float]]:
    """A path file: ``segments`` (a list of tables: name, seconds, speed m/s along the
    facing, turn rad/s, positive left) or ``base`` (a built-in path's name), an optional
    ``pace`` (every speed and turn rate times it, every segment's seconds divided by it: the
    same ground walked faster or slower) and an optional ``start`` (x, y, yaw; default the
    base's), checked whole: every value in range and the subject inside the room for the
    whole path."""
    from branchguard.errors import BranchguardError

    doc = _read(file)
    unknown = set(doc) - {"segments", "start", "base", "pace"}
    if unknown:
        raise BranchguardError(f"--path {file}: unknown key {sorted(unknown)[0]!r} (segments, "
                               "start, base, pace)")
    doc, base_start = _with_base(file, doc)
    pace = doc.get("pace", 1.0)
    if isinstance(pace, bool) or not isinstance(pace, (int, float)) or \
            not math.isfinite(pace) or not PACE[0] <= pace <= PACE[1]:
        raise BranchguardError(f"--path {file}: pace must be a number in [{PACE[0]}, {PACE[1]}], "
                               f"got {pace!r}")
    segments = tuple(_segment(file, i, seg, pace) for i, seg in enumerate(doc["segments"]))
    if duration(segments) > LIMITS["seconds"][1]:
        raise BranchguardError(f"--path {file}: {duration(segments):.1f} s in all, over 600 s")
    start = _start(file, doc, base_start)
    _check_inside(file, segments, start)
    return segments, start


def _read(file: str) -> dict:
    """The file's document (TOML or JSON by its extension), a table."""
    import json

    from branchguard.errors import BranchguardError

    try:
        with open(file, "rb") as f:
            raw = f.read()
    except OSError as exc:
        raise BranchguardError(f"--path {file}: {exc.strerror}") from None
    try:
        doc = tomllib.loads(raw.decode()) if file.endswith(".toml") else json.loads(raw)
    except (ValueError, UnicodeDecodeError) as exc:   # TOMLDecodeError is a ValueError
        raise BranchguardError(f"--path {file}: not valid {file.rsplit('.', 1)[1].upper()}: "
                               f"{exc}") from None
    if not isinstance(doc, dict):
        raise BranchguardError(f"--path {file}: needs a non-empty list 'segments'")
    return doc


def _with_base(file: str, doc: dict) -> tuple[dict, tuple[float, float, float]]:
    """``doc`` with a ``base``'s segments filled in, and the default start: a built-in path
    as the segments ({"base": "follow", "pace": 0.5} is follow walked at half its speed and
    turn rate, each segment twice as long: the same ground covered)."""
    from branchguard.errors import BranchguardError

    base_start = START
    if "base" in doc:
        if "segments" in doc:
            raise BranchguardError(f"--path {file}: give either 'segments' or 'base', not both")
        if doc["base"] not in PATHS:
            raise BranchguardError(f"--path {file}: base must be one of {', '.join(PATHS)}, got "
                                   f"{doc['base']!r}")
        doc = dict(doc, segments=[{"name": g.name, "seconds": g.seconds, "speed": g.speed,
                                   "turn": g.turn} for g in PATHS[doc["base"]]])
        base_start = STARTS.get(doc["base"], START)
    if not isinstance(doc.get("segments"), list) or not doc["segments"]:
        raise BranchguardError(f"--path {file}: needs a non-empty list 'segments' (or a 'base')")
    return doc, base_start


def _number(file: str, where: str, table: dict, key: str, lo: float, hi: float,
            default=None) -> float:
    from branchguard.errors import BranchguardError

    v = table.get(key, default)
    if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
        raise BranchguardError(f"--path {file}: {where}: {key} must be a number, got {v!r}")
    if not lo <= v <= hi or (key == "seconds" and v <= 0):
        raise BranchguardError(f"--path {file}: {where}: {key} {v} is outside "
                               f"{'(' if key == 'seconds' else '['}{lo}, {hi}]")
    return float(v)


def _segment(file: str, i: int, seg, pace: float) -> Segment:
    """Segment i of the file, checked, at the file's pace (the limits hold after it too)."""
    from branchguard.errors import BranchguardError

    where = f"segment {i + 1}"
    if not isinstance(seg, dict):
        raise BranchguardError(f"--path {file}: {where} is not a table")
    extra = set(seg) - {"name", "seconds", "speed", "turn"}
    if extra:
        raise BranchguardError(f"--path {file}: {where}: unknown key {sorted(extra)[0]!r} "
                               "(name, seconds, speed, turn)")
    name = seg.get("name", where)
    if not isinstance(name, str):
        raise BranchguardError(f"--path {file}: {where}: name must be text")
    seconds = _number(file, where, seg, "seconds", *LIMITS["seconds"])
    speed = _number(file, where, seg, "speed", *LIMITS["speed"], 0.0)
    turn = _number(file, where, seg, "turn", *LIMITS["turn"], 0.0)
    if pace != 1.0:
        seconds, speed, turn = seconds / pace, speed * pace, turn * pace
        if not (speed <= LIMITS["speed"][1] and abs(turn) <= LIMITS["turn"][1]):
            raise BranchguardError(f"--path {file}: {where}: at pace {pace:g} its speed "
                                   f"{speed:g} m/s or turn {turn:g} rad/s is out of range")
    return Segment(name, seconds, speed, turn)


def _start(file: str, doc: dict, base_start) -> tuple[float, float, float]:
    from branchguard.data.world import ROOM_HALF_SIZE_M
    from branchguard.errors import BranchguardError

    st = doc.get("start", {"x": base_start[0], "y": base_start[1], "yaw": base_start[2]})
    if not isinstance(st, dict) or set(st) - {"x", "y", "yaw"}:
        raise BranchguardError(f"--path {file}: start must be a table of x, y, yaw")
    inside = ROOM_HALF_SIZE_M - 1.0
    return (_number(file, "start", st, "x", -inside, inside, base_start[0]),
            _number(file, "start", st, "y", -inside, inside, base_start[1]),
            _number(file, "start", st, "yaw", -math.pi, math.pi, base_start[2]))


def _check_inside(file: str, segments, start) -> None:
    """The subject stays 1 m inside the room's walls for the whole path."""
    from branchguard.data.world import ROOM_HALF_SIZE_M
    from branchguard.errors import BranchguardError

    inside = ROOM_HALF_SIZE_M - 1.0
    tr = track(path=tuple(segments), start=start, dt=0.05)
    out = np.flatnonzero((np.abs(tr.x) > inside) | (np.abs(tr.y) > inside))
    if out.size:
        k = out[0]
        raise BranchguardError(f"--path {file}: the subject leaves the room at t = "
                               f"{tr.t[k]:.1f} s (x {tr.x[k]:.1f}, y {tr.y[k]:.1f} m; the walls "
                               f"are at +-{ROOM_HALF_SIZE_M:g} m, 1 m of it kept free)")


def duration(path=PATH) -> float:
    return float(sum(s.seconds for s in path))


@dataclass
class SubjectTrack:
    """The path sampled every ``dt``: t, x, y, yaw, speed, walked distance, segment index."""

    dt: float
    t: np.ndarray
    x: np.ndarray
    y: np.ndarray
    yaw: np.ndarray
    speed: np.ndarray
    walked: np.ndarray
    segment: np.ndarray

    def at(self, t: float) -> dict:
        i = min(len(self.t) - 1, max(0, int(round(t / self.dt))))
        return {"x": float(self.x[i]), "y": float(self.y[i]), "yaw": float(self.yaw[i]),
                "speed": float(self.speed[i]), "walked": float(self.walked[i]),
                "vx": float(self.speed[i] * math.cos(self.yaw[i])),
                "vy": float(self.speed[i] * math.sin(self.yaw[i])),
                "segment": int(self.segment[i])}


def track(seconds: float | None = None, dt: float = 0.01, path=PATH,
          start=START) -> SubjectTrack:
    """Integrate the path (for ``seconds``, default its whole length; past its end the subject
    stands)."""
    seconds = duration(path) if seconds is None else seconds
    n = int(round(seconds / dt)) + 1
    ends = np.cumsum([s.seconds for s in path])
    x, y, yaw = start
    walked = 0.0
    speed = turn = 0.0
    out = np.zeros((7, n))
    for i in range(n):
        t = i * dt
        k = int(np.searchsorted(ends, t, side="right"))
        if k < len(path):
            seg, prev = path[k], path[k - 1] if k else Segment("", 0, 0.0, 0.0)
            since = t - (ends[k - 1] if k else 0.0)
            a = min(1.0, since / BLEND_S)
            speed = (1 - a) * prev.speed + a * seg.speed
            turn = (1 - a) * prev.turn + a * seg.turn
        else:
            speed = turn = 0.0
        out[:, i] = (t, x, y, yaw, speed, walked, min(k, len(path) - 1))
        yaw += turn * dt
        x += speed * math.cos(yaw) * dt
        y += speed * math.sin(yaw) * dt
        walked += speed * dt
    return SubjectTrack(dt, *out[:6], out[6].astype(int))
