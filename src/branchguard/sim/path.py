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
PATHS = {"follow": PATH, "stand": STAND}


def get(name: str):
    from branchguard.errors import BranchguardError

    if name not in PATHS:
        raise BranchguardError(f"--path must be one of {', '.join(PATHS)}, got {name!r}")
    return PATHS[name]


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
