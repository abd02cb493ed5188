"""The follow-me controller of the authors' nanocockpit (idsia-robotics/nanocockpit).

A predicted pose (x, y, z, phi) of the subject's head, in the drone's horizontal frame at the
time the image was captured, becomes a world-frame measurement with the drone's state *at
that time*; a constant-velocity Kalman filter per axis (x, y, z, subject yaw) smooths it, run
as nanocockpit's `frontnet_kf.c` runs it (`kfD1Update`): once per new inference, with dt the
time since the previous one, and process noise q * dt^2 added to the velocity variance only;
between inferences the estimate is extrapolated at its velocity (the covariance is not
touched); the target is 1.5 m in front of the subject along its facing, at a fixed altitude,
looking at the subject; a velocity and yaw-rate setpoint goes to the drone's controller at
100 Hz; with no estimate for 750 ms the drone hovers. Pure NumPy, no simulator: tested
against hand-worked cases (tests/flightsim/test_followme.py).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

# nanocockpit's values (x, y, z, phi): measurement noise r, process noise q
MEASUREMENT_NOISE = (0.012, 0.012, 0.024, 0.080)
PROCESS_NOISE = (16.0, 16.0, 6.0, 16.0)
TARGET_DISTANCE_M = 1.5
TARGET_ALTITUDE_M = 1.4
TAU_S = 1.0                    # position error -> velocity
K_FEEDFORWARD = 1.0            # subject velocity feed-forward
MAX_SPEED_XY = 4.8
MAX_SPEED_Z = 0.8
YAW_TAU_S = 0.5
MAX_YAW_RATE = 2.0
HOVER_AFTER_S = 0.75
CONTROL_HZ = 100
# What the velocity feed-forward follows: "subject" (nanocockpit: the subject's translation)
# or "target" (the target's own velocity: the subject's plus the turn of the 1.5 m arm,
# omega x arm, which a subject turning at omega otherwise leaves as a lag of
# tau * omega * 1.5 m; docs/flight.md, "Why the perfect predictor trails")
FEEDFORWARDS = ("subject", "target")
# What the drone does once no pose has come for HOVER_AFTER_S: "hover" (nanocockpit: hold
# position and heading) or "search" (not nanocockpit's: hold position and turn at SEARCH_RATE
# towards the side where the subject was last estimated, until a pose arrives; an edge that
# says hover, an alarm, still hovers). SEARCH_RATE: a full turn in ~6 s, so a subject anywhere
# around the drone comes into the camera's ~85 degree view within one, for ~1.5 s (~9 frames
# at the split system's 6.3 a second)
LOST_MODES = ("hover", "search")
SEARCH_RATE = 1.0              # rad/s
# When the filters take a pose: "arrival" (nanocockpit: when the inference arrives, so the
# estimate lags the subject by the pipeline's latency) or "capture" (not nanocockpit's: at
# its image's capture time, the filters then extrapolated at their velocity to now, as a
# time-stamped measurement is fused; the split system's 158 ms is ~0.17 m of a subject
# walking at 1.1 m/s). The hover timeout counts from the arrival either way.
POSE_TIMES = ("arrival", "capture")
# A geofence (not nanocockpit's, which flies where the estimate says): with ``fence`` set,
# the square |x|, |y| <= fence (m) the drone must stay in. The target is clamped into it
# and each horizontal velocity component is capped at what reaches the fence in one tau,
# so the drone brakes as it nears it. Without it a subject facing a wall less than 1.5 m
# away puts the target beyond the wall, and an estimate extrapolated after a lost subject
# can too (docs/flight.md: the crashes of the path's last segment).


def wrap(a: float) -> float:
    """Wrap an angle to [-pi, pi)."""
    return (a + math.pi) % (2 * math.pi) - math.pi


def to_world(pose, drone_pos, drone_yaw: float) -> np.ndarray:
    """Pose (x, y, z, phi) in the drone's horizontal frame -> world (x, y, z, subject yaw):
    rotate (x, y) by the drone's yaw, add the drone's position; subject yaw = drone yaw + phi
    + pi (phi = 0: the subject faces the drone)."""
    x, y, z, phi = (float(v) for v in pose)
    c, s = math.cos(drone_yaw), math.sin(drone_yaw)
    return np.array([drone_pos[0] + c * x - s * y, drone_pos[1] + s * x + c * y,
                     drone_pos[2] + z, wrap(drone_yaw + phi + math.pi)])


class AxisKalman:
    """Constant-velocity Kalman filter of one axis: state (p, v), measurement p.

    nanocockpit's form (frontnet_kf.c, kfD1Update): predict p_ = p + v dt, P_ = F P F^T
    with q * dt^2 added to the velocity variance only (no dt^3/3 or dt^2/2 terms: the
    white-acceleration Q of a textbook filter passes ~4x more measurement noise into the
    velocity at 50 Hz); measurement variance r; ``angular``: innovations and the state wrap
    to [-pi, pi)."""

    def __init__(self, r: float, q: float, angular: bool = False):
        self.r, self.q, self.angular = r, q, angular
        self.x: np.ndarray | None = None       # (p, v)
        self.P = np.zeros((2, 2))

    def reset(self, p: float) -> None:
        self.x = np.array([p, 0.0])
        self.P = np.diag([self.r, 1.0])

    def predict(self, dt: float) -> None:
        if self.x is None or dt <= 0:
            return
        F = np.array([[1.0, dt], [0.0, 1.0]])
        Q = np.array([[0.0, 0.0], [0.0, self.q * dt * dt]])
        self.x = F @ self.x
        self.P = F @ self.P @ F.T + Q
        if self.angular:
            self.x[0] = wrap(self.x[0])

    def update(self, z: float) -> None:
        if self.x is None:
            self.reset(z)
            return
        innovation = z - self.x[0]
        if self.angular:
            innovation = wrap(innovation)
        S = self.P[0, 0] + self.r
        K = self.P[:, 0] / S
        self.x = self.x + K * innovation
        self.P = self.P - np.outer(K, self.P[0, :])
        if self.angular:
            self.x[0] = wrap(self.x[0])


@dataclass
class Setpoint:
    velocity: np.ndarray            # world frame, m/s
    yaw_rate: float                 # rad/s
    hover: bool
    target: np.ndarray | None       # (x, y, z, yaw) the drone is sent to, None when hovering
    search: bool = False            # turning in place to find a lost subject (lost="search")
    watch: bool = False             # holding position, turned towards the subject (an alarm
                                    # with the onboard network's poses, --on-alarm watch)


class FollowMe:
    """Estimates -> setpoints. Call ``measure`` when a pose arrives and ``control`` at 100 Hz."""

    def __init__(self, feedforward: str = "subject", lost: str = "hover",
                 pose_time: str = "arrival", fence: float | None = None):
        if feedforward not in FEEDFORWARDS:
            raise ValueError(f"feedforward must be one of {FEEDFORWARDS}, got {feedforward!r}")
        if lost not in LOST_MODES:
            raise ValueError(f"lost must be one of {LOST_MODES}, got {lost!r}")
        if pose_time not in POSE_TIMES:
            raise ValueError(f"pose_time must be one of {POSE_TIMES}, got {pose_time!r}")
        if fence is not None and not fence > 0:
            raise ValueError(f"fence must be a positive half-width, got {fence!r}")
        self.feedforward, self.lost, self.pose_time = feedforward, lost, pose_time
        self.fence = fence
        self.edge_hover = False       # the predictor's last frame said hover (an alarm)
        self.watch = False            # ... or watch: hold position, only turn to the subject
        self.search_dir: float | None = None  # +1 left, -1 right while searching
        self.filters = [AxisKalman(r, q, angular=(i == 3)) for i, (r, q) in
                        enumerate(zip(MEASUREMENT_NOISE, PROCESS_NOISE, strict=True))]
        self.last_measurement: float | None = None  # None: hover now (no estimate to follow)
        self.t_filters: float | None = None         # the time the filters are at
        # data collection only (dataset flights): (distance, lateral, altitude [m], yaw
        # [rad]) added to the target; None in every reported flight
        self.offset: tuple[float, float, float, float] | None = None

    def measure(self, t: float, pose, drone_pos, drone_yaw: float,
                t_capture: float | None = None) -> np.ndarray:
        """A pose that arrived at time ``t``, predicted from an image taken at ``t_capture``
        (default ``t``) when the drone was at ``drone_pos`` with ``drone_yaw``. The filters
        take it at ``t`` (pose_time "arrival") or at ``t_capture`` ("capture"). After a hover
        timeout the filters restart from it. Returns the world-frame measurement."""
        z = to_world(pose, drone_pos, drone_yaw)
        stale = self.last_measurement is None or t - self.last_measurement > HOVER_AFTER_S
        at = t if self.pose_time == "arrival" or t_capture is None else t_capture
        if not stale and at < self.t_filters:
            at = self.t_filters  # never backwards (frames arrive in capture order)
        for f, v in zip(self.filters, z, strict=True):
            if stale:
                f.reset(float(v))
            else:
                f.predict(at - self.t_filters)
                f.update(float(v))
        self.t_filters = at
        self.last_measurement = t
        self.edge_hover, self.search_dir = False, None
        return z

    def edge_says_hover(self) -> None:
        """The predictor's frame is "hover" (the edge's alarm reaction): hover now, and do not
        search until a frame that is not."""
        self.last_measurement = None
        self.edge_hover = True

    def frame_without_pose(self) -> None:
        """A frame came with no pose (the subject not in view) and not "hover"."""
        self.edge_hover = False

    def estimate(self, t: float | None = None) -> np.ndarray | None:
        """(x, y, z, yaw, vx, vy, yaw rate) of the subject, extrapolated at its velocity to
        time ``t`` (default: the last measurement's), or None before the first one."""
        if self.filters[0].x is None:
            return None
        dt = 0.0 if t is None else max(0.0, t - self.t_filters)
        p = [f.x[0] + f.x[1] * dt for f in self.filters]
        v = self.filters
        return np.array([p[0], p[1], p[2], wrap(p[3]), v[0].x[1], v[1].x[1], v[3].x[1]])

    def control(self, t: float, drone_pos, drone_yaw: float) -> Setpoint:
        est = self.estimate(t)
        if est is None or self.last_measurement is None or \
                t - self.last_measurement > HOVER_AFTER_S:
            if self.lost == "search" and est is not None and not self.edge_hover:
                return self._search(drone_pos, drone_yaw)
            return Setpoint(np.zeros(3), 0.0, True, None)
        if self.watch:
            return watch_setpoint(est, drone_pos, drone_yaw)
        return setpoint(est, drone_pos, drone_yaw, self.offset, self.feedforward, self.fence)

    def _search(self, drone_pos, drone_yaw: float) -> Setpoint:
        """Hold position and turn towards where the subject was last estimated (its filters'
        position at the last pose, not extrapolated), on in that direction until a pose."""
        if self.search_dir is None:
            last = self.estimate()
            bearing = math.atan2(last[1] - drone_pos[1], last[0] - drone_pos[0])
            self.search_dir = 1.0 if wrap(bearing - drone_yaw) >= 0 else -1.0
        return Setpoint(np.zeros(3), self.search_dir * SEARCH_RATE, False, None, search=True)


def target_of(subject_xy, subject_yaw: float, drone_xy, offset=None) -> np.ndarray:
    """(x, y, z, yaw): 1.5 m in front of the subject along its facing, at the fixed altitude,
    yaw pointing from the drone at the subject. ``offset`` (distance, lateral, altitude,
    yaw), for collecting data off the nominal states: moves the target and turns the drone
    away from the subject."""
    dist, side, up, turn = offset if offset is not None else (0.0, 0.0, 0.0, 0.0)
    c, s = math.cos(subject_yaw), math.sin(subject_yaw)
    tx = subject_xy[0] + (TARGET_DISTANCE_M + dist) * c - side * s
    ty = subject_xy[1] + (TARGET_DISTANCE_M + dist) * s + side * c
    yaw = math.atan2(subject_xy[1] - drone_xy[1], subject_xy[0] - drone_xy[0]) + turn
    return np.array([tx, ty, TARGET_ALTITUDE_M + up, yaw])


def watch_setpoint(est: np.ndarray, drone_pos, drone_yaw: float) -> Setpoint:
    """Hold position and turn towards the estimated subject (yaw rate as in ``setpoint``):
    the drone keeps the subject in view, without following, while the edge distrusts the
    fog and outputs the onboard network's poses (--on-alarm watch; not nanocockpit's)."""
    bearing = math.atan2(est[1] - drone_pos[1], est[0] - drone_pos[0])
    rate = max(-MAX_YAW_RATE, min(MAX_YAW_RATE, wrap(bearing - drone_yaw) / YAW_TAU_S))
    return Setpoint(np.zeros(3), rate, True, None, watch=True)


def setpoint(est: np.ndarray, drone_pos, drone_yaw: float, offset=None,
             feedforward: str = "subject", fence: float | None = None) -> Setpoint:
    """Velocity = (target - position) / tau + k * feed-forward, capped (4.8 m/s horizontal,
    0.8 m/s vertical, by norm); yaw rate = wrap(yaw error) / 0.5 s, capped 2 rad/s. The
    feed-forward is the subject's velocity, or with "target" the target's: the subject's
    plus omega x (the arm from the subject to the target). ``fence``: the geofence above."""
    target = target_of(est[:2], est[3], drone_pos[:2], offset)
    if fence is not None:
        target[:2] = np.clip(target[:2], -fence, fence)
    v = (target[:3] - np.asarray(drone_pos, dtype=np.float64)) / TAU_S
    ff = np.array(est[4:6], dtype=np.float64)
    if feedforward == "target" and len(est) > 6:
        arm = target[:2] - np.asarray(est[:2], dtype=np.float64)
        ff += est[6] * np.array([-arm[1], arm[0]])  # omega x arm, in the plane
    v[:2] += K_FEEDFORWARD * ff
    speed = math.hypot(v[0], v[1])
    if speed > MAX_SPEED_XY:
        v[:2] *= MAX_SPEED_XY / speed
    v[2] = max(-MAX_SPEED_Z, min(MAX_SPEED_Z, v[2]))
    if fence is not None:  # at most what reaches the fence in one tau
        for i in range(2):
            v[i] = min(v[i], max(0.0, (fence - drone_pos[i]) / TAU_S))
            v[i] = max(v[i], min(0.0, (-fence - drone_pos[i]) / TAU_S))
    rate = wrap(target[3] - drone_yaw) / YAW_TAU_S
    rate = max(-MAX_YAW_RATE, min(MAX_YAW_RATE, rate))
    return Setpoint(v, rate, False, target)
