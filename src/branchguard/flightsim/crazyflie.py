"""A Crazyflie 2.1-class quadrotor as a pybullet rigid body, flown by the firmware's cascade.

Dynamics (``Quadrotor``): a rigid body of the Crazyflie's mass and inertia in its own pybullet
DIRECT client at ``PHYSICS_HZ``; each physics step integrates the four rotor speeds (first-order
identified rotor dynamics), turns them into thrusts and drag torques with the identified
quadratic curves, mixes them into a body force and torque, adds linear body drag, and applies
them as external force and torque; pybullet integrates the rigid body. Parameters: the
``cf2x_L250`` set of the ``drone-models`` 0.1.0 package (learnsyslab, physical parameters and
rotor/thrust curves identified on a Crazyflie 2.1 with 250 mAh battery and standard
propellers), copied below so the simulator does not need that package's CasADi dependency.

Control (``VelocityController``): what the firmware runs below a velocity / yaw-rate setpoint
(the commander's velocity mode): the setpoint is integrated into a moving position and yaw
reference, held within ``LEASH_M`` / ``LEASH_RAD`` of the drone (the firmware's position
controller sees a reference it can reach), then the firmware's Mellinger controller as
reimplemented by the ``drone-controllers`` 0.1.0 package: position -> attitude and collective
thrust at 100 Hz (the horizontal demand limited to a 20 degree tilt, the firmware velocity
controller's ``rpLimit``), attitude -> body torques at 500 Hz, power distribution to motor
forces and rotor speeds, with the firmware's gains for this drone model. Where a motor
would exceed its maximum, the power distribution caps as the firmware's
``powerDistributionCap`` (power_distribution_quadrotor.c): every motor gives up the highest
one's excess, so the torques are kept and the collective thrust yields. drone-controllers
clips each motor on its own instead, which takes the roll and pitch torques away whenever a
saturated yaw demand pushes a motor to its limit: fast yawing in fast flight then tipped the
drone over (docs/flight.md, "Motor saturation").
"""

from __future__ import annotations

import math
import os
import tempfile
from dataclasses import dataclass, field

import numpy as np

GRAVITY = 9.81
PHYSICS_HZ = 500            # physics steps per second (the firmware's attitude loop rate)
STATE_HZ = 100              # position loop (and the follow-me setpoints)
LEASH_M = 0.1               # velocity mode: how far the position reference may lead the drone
LEASH_RAD = 0.3
TILT_LIMIT_RAD = math.radians(20.0)  # the firmware's velocity controller: rpLimit = 20 degrees
_KP_XY, _KD_XY, _CTRL_MASS = 0.4, 0.2, 0.029  # drone-controllers' cf2x_L250 state2attitude
MAX_VEL_ERROR = (_CTRL_MASS * GRAVITY * math.tan(TILT_LIMIT_RAD) - _KP_XY * LEASH_M) / _KD_XY
# drone-controllers' attitude stage clips each motor's PWM at pwm_max; called with thrust_max
# and pwm_max both scaled by this power of two it computes the same numbers bit for bit (both
# enter only as their ratio, and scaling by 2^k is exact) but clips nothing, and _distribute
# caps as the firmware does
_UNCAPPED = 1024.0

# drone-models 0.1.0, drone_models/data/params.toml, [cf2x_L250]
MASS_KG = 0.0319
ARM_M = 0.03253
INERTIA = (16.8e-6, 16.8e-6, 29.8e-6)
RPM2THRUST = (0.0, -5.382196214637237e-7, 2.4582929831265485e-10)   # N = a + b rpm + c rpm^2
RPM2TORQUE = (0.0, 1.410454111996297e-9, 1.4592584373980652e-12)    # N m, same form
ROTOR_DYN = (7.355623702172756, 0.0, 0.0, 0.00024443862952110715)   # spin up (lin, quad), down
MIXING = np.array([[-1.0, -1.0, 1.0, 1.0],      # roll, pitch, yaw contribution of each motor
                   [-1.0, 1.0, 1.0, -1.0],
                   [-1.0, 1.0, -1.0, 1.0]])
PROP_INERTIA = 34.52e-9     # kg m^2, one propeller about its axis
DRAG = np.diag([-0.01471782, -0.01471782, -0.01277641])  # body-frame linear drag, N/(m/s)
THRUST_MIN_N, THRUST_MAX_N = 0.012817578393224994, 0.12  # per motor


def _rpm_for_thrust(f: np.ndarray) -> np.ndarray:
    a, b, c = RPM2THRUST
    return (-b + np.sqrt(b * b - 4 * c * (a - f))) / (2 * c)


HOVER_RPM = float(_rpm_for_thrust(np.array(MASS_KG * GRAVITY / 4)))


def _urdf() -> str:
    ixx, iyy, izz = INERTIA
    return f"""<?xml version="1.0"?>
<robot name="crazyflie21">
  <link name="base">
    <inertial><origin xyz="0 0 0"/><mass value="{MASS_KG}"/>
      <inertia ixx="{ixx}" ixy="0" ixz="0" iyy="{iyy}" iyz="0" izz="{izz}"/></inertial>
    <collision><origin xyz="0 0 0"/><geometry><cylinder radius="0.06" length="0.03"/></geometry>
    </collision>
  </link>
</robot>
"""


@dataclass
class State:
    """Rigid-body state in the world frame (Z up): position, quaternion xyzw, velocity,
    body angular velocity."""

    pos: np.ndarray
    quat: np.ndarray
    vel: np.ndarray
    ang_vel: np.ndarray          # body frame, rad/s
    rot: np.ndarray = field(repr=False, default=None)  # body -> world

    @property
    def rpy(self) -> tuple[float, float, float]:
        """Roll, pitch, yaw (Z-Y-X: R = Rz(yaw) Ry(pitch) Rx(roll)); pitch > 0 = nose down."""
        r = self.rot
        return (math.atan2(r[2, 1], r[2, 2]), math.asin(max(-1.0, min(1.0, -r[2, 0]))),
                math.atan2(r[1, 0], r[0, 0]))


class Quadrotor:
    """The drone's rigid body in its own pybullet client (no floor: it flies)."""

    def __init__(self, pos=(0.0, 0.0, 1.4), yaw: float = 0.0):
        import pybullet as p

        from branchguard.data.world import quiet_native_output

        self.p = p
        with quiet_native_output():
            self.client = p.connect(p.DIRECT)
        p.setGravity(0, 0, -GRAVITY, physicsClientId=self.client)
        p.setTimeStep(1.0 / PHYSICS_HZ, physicsClientId=self.client)
        fd, path = tempfile.mkstemp(suffix=".urdf")
        try:
            with os.fdopen(fd, "w") as f:
                f.write(_urdf())
            q = p.getQuaternionFromEuler((0.0, 0.0, yaw))
            self.body = p.loadURDF(path, pos, q, flags=p.URDF_USE_INERTIA_FROM_FILE,
                                   physicsClientId=self.client)
        finally:
            os.unlink(path)
        # no damping but the drone's own drag
        p.changeDynamics(self.body, -1, linearDamping=0.0, angularDamping=0.0,
                         physicsClientId=self.client)
        self.rpm = np.full(4, HOVER_RPM)
        self.time = 0.0
        self.state = self._read()

    def close(self) -> None:
        self.p.disconnect(self.client)

    def _read(self) -> State:
        p, c = self.p, self.client
        pos, quat = p.getBasePositionAndOrientation(self.body, physicsClientId=c)
        vel, w_world = p.getBaseVelocity(self.body, physicsClientId=c)
        rot = np.array(p.getMatrixFromQuaternion(quat)).reshape(3, 3)
        return State(np.array(pos), np.array(quat), np.array(vel), rot.T @ np.array(w_world),
                     rot)

    def motor_forces(self) -> np.ndarray:
        a, b, c = RPM2THRUST
        return a + b * self.rpm + c * self.rpm ** 2

    def step(self, rpm_cmd: np.ndarray) -> State:
        """One physics step with these commanded rotor speeds (RPM)."""
        dt = 1.0 / PHYSICS_HZ
        up = rpm_cmd > self.rpm
        k1u, k2u, k1d, k2d = ROTOR_DYN
        dot = np.where(up, k1u * (rpm_cmd - self.rpm) + k2u * (rpm_cmd ** 2 - self.rpm ** 2),
                       k1d * (rpm_cmd - self.rpm) + k2d * (rpm_cmd ** 2 - self.rpm ** 2))
        self.rpm = self.rpm + dt * dot
        forces = self.motor_forces()
        ta, tb, tc = RPM2TORQUE
        drag_torques = ta + tb * self.rpm + tc * self.rpm ** 2
        torque_body = MIXING @ forces * np.array([ARM_M, ARM_M, 0.0])
        s = self.state
        # yaw: rotor drag, plus the reaction to spinning the propellers up or down; roll and
        # pitch: the propellers' gyroscopic torque (as drone-models' first-principles model)
        w_rotor = self.rpm * (2 * math.pi / 60)
        spin = MIXING[2] @ w_rotor
        torque_body[2] = MIXING[2] @ drag_torques + PROP_INERTIA * (MIXING[2] @ dot) * \
            (2 * math.pi / 60)
        torque_body[0] -= PROP_INERTIA * s.ang_vel[1] * spin
        torque_body[1] -= PROP_INERTIA * s.ang_vel[0] * spin
        rot = s.rot
        force_world = rot @ np.array([0.0, 0.0, forces.sum()]) + rot @ (DRAG @ (rot.T @ s.vel))
        p, c = self.p, self.client
        p.applyExternalForce(self.body, -1, force_world.tolist(), s.pos.tolist(), p.WORLD_FRAME,
                             physicsClientId=c)
        p.applyExternalTorque(self.body, -1, (rot @ torque_body).tolist(), p.WORLD_FRAME,
                              physicsClientId=c)
        p.stepSimulation(physicsClientId=c)
        self.time += dt
        self.state = self._read()
        return self.state


class VelocityController:
    """Velocity (world frame) and yaw-rate setpoints -> rotor speeds, as the firmware does."""

    def __init__(self, state: State, motor_cap: str = "firmware"):
        """``motor_cap``: "firmware" (powerDistributionCap, above) or "clip" (drone-controllers'
        per-motor clip, kept to show what it does: tests/flightsim)."""
        if motor_cap not in ("firmware", "clip"):
            raise ValueError(f"motor_cap must be firmware or clip, got {motor_cap!r}")
        self.motor_cap = motor_cap
        from drone_controllers import parametrize
        from drone_controllers.mellinger import (
            attitude2force_torque,
            force_torque2rotor_vel,
            state2attitude,
        )

        model = "cf2x_L250"
        self._state2att = parametrize(state2attitude, model)
        self._att2ft = parametrize(attitude2force_torque, model)
        self._ft2rpm = parametrize(force_torque2rotor_vel, model)
        # the firmware cap's constants, once (the loop below runs at PHYSICS_HZ)
        a, f = self._att2ft.keywords, self._ft2rpm.keywords
        self._uncapped = {} if motor_cap == "clip" else {
            "thrust_max": a["thrust_max"] * _UNCAPPED, "pwm_max": a["pwm_max"] * _UNCAPPED,
            "pwm_min": -math.inf}
        self._mix_scale = np.asarray([1 / f["L"], 1 / f["L"], 1 / f["thrust2torque"]])
        self.ref_pos = state.pos.copy()
        self.ref_yaw = state.rpy[2]
        self.setpoint = (np.zeros(3), 0.0)
        self._pos_int: np.ndarray | None = None
        self._att_int: np.ndarray | None = None
        self._prev_w: np.ndarray | None = None
        self._rpyt = np.array([0.0, 0.0, self.ref_yaw, MASS_KG * GRAVITY])
        self._steps = 0

    def set_velocity(self, vel: np.ndarray, yaw_rate: float) -> None:
        self.setpoint = (np.asarray(vel, dtype=np.float64), float(yaw_rate))

    def hold(self, state: State) -> None:
        """Hover where the drone is: zero velocity, the reference at the drone."""
        self.setpoint = (np.zeros(3), 0.0)
        self.ref_pos = state.pos.copy()
        self.ref_yaw = state.rpy[2]

    def __call__(self, s: State) -> np.ndarray:
        """Rotor speed commands (RPM) for this physics step."""
        vel, yaw_rate = self.setpoint
        if self._steps % (PHYSICS_HZ // STATE_HZ) == 0:
            dt = 1.0 / STATE_HZ
            ref = self.ref_pos + vel * dt
            lead = ref - s.pos
            dist = float(np.linalg.norm(lead))
            if dist > LEASH_M:
                ref = s.pos + lead * (LEASH_M / dist)
            self.ref_pos = ref
            yaw = s.rpy[2]
            lead_yaw = math.remainder(self.ref_yaw + yaw_rate * dt - yaw, 2 * math.pi)
            self.ref_yaw = yaw + max(-LEASH_RAD, min(LEASH_RAD, lead_yaw))
            # tilt limit: the horizontal force the position controller asks for stays below
            # m g tan(20 deg), so the velocity error it sees is capped (the leash caps the
            # position error); a larger demand would tilt the thrust axis past the limit
            err = vel - s.vel
            n = math.hypot(err[0], err[1])
            if n > MAX_VEL_ERROR:
                err[:2] *= MAX_VEL_ERROR / n
            cmd = np.zeros(13)
            cmd[0:3], cmd[3:6], cmd[9], cmd[12] = ref, s.vel + err, self.ref_yaw, yaw_rate
            self._rpyt, self._pos_int = self._state2att(
                s.pos, s.quat, s.vel, s.ang_vel, cmd,
                ctrl_errors=None if self._pos_int is None else (self._pos_int,),
                ctrl_freq=STATE_HZ)
        force, torque, self._att_int = self._att2ft(
            s.pos, s.quat, s.vel, s.ang_vel, self._rpyt, prev_ang_vel=self._prev_w,
            ctrl_errors=None if self._att_int is None else (self._att_int,),
            ctrl_freq=PHYSICS_HZ, **self._uncapped)
        self._prev_w = s.ang_vel
        self._steps += 1
        if self.motor_cap == "clip":
            return np.asarray(self._ft2rpm(np.asarray(force), np.asarray(torque)),
                              dtype=np.float64)
        return self._distribute(np.asarray(force), np.asarray(torque))

    def _distribute(self, force: np.ndarray, torque: np.ndarray) -> np.ndarray:
        """Collective thrust and body torques -> rotor speeds (RPM): drone-controllers'
        force_torque2rotor_vel with the firmware's cap (module docstring): the motor forces
        (the mixing's inverse), less the highest one's excess over the maximum from every
        motor, then each held within [min, max] (the minimum: the firmware's PWM floor, 7000
        of 65535). With no motor at a limit, drone-controllers' numbers bit for bit."""
        from drone_controllers.transform import motor_force2rotor_vel

        k = self._ft2rpm.keywords
        forces = ((torque * self._mix_scale) @ k["mixing_matrix"] + force) / 4
        if np.all(force == 0):
            forces = np.zeros_like(forces)
        else:
            excess = max(0.0, float(forces.max()) - float(k["thrust_max"]))
            forces = np.clip(forces - excess, k["thrust_min"], k["thrust_max"])
        return np.asarray(motor_force2rotor_vel(forces, k["rpm2thrust"]), dtype=np.float64)


def step_response(seconds: float = 3.0, speed: float = 1.0) -> dict:
    """Velocity setpoint 0 -> ``speed`` m/s along x at t = 0 from hover: rise time (10-90 %),
    overshoot, settling velocity, altitude excursion (docs/flight.md)."""
    drone = Quadrotor()
    ctl = VelocityController(drone.state)
    for _ in range(PHYSICS_HZ):                      # settle one second in hover
        drone.step(ctl(drone.state))
    ctl.set_velocity(np.array([speed, 0.0, 0.0]), 0.0)
    z0 = drone.state.pos[2]
    t, v, z = [], [], []
    for k in range(int(seconds * PHYSICS_HZ)):
        s = drone.step(ctl(drone.state))
        t.append((k + 1) / PHYSICS_HZ)
        v.append(float(s.vel[0]))
        z.append(float(s.pos[2]))
    drone.close()
    v_arr = np.array(v)
    t10 = next(ti for ti, vi in zip(t, v, strict=True) if vi >= 0.1 * speed)
    t90 = next(ti for ti, vi in zip(t, v, strict=True) if vi >= 0.9 * speed)
    return {"rise_time_s": t90 - t10, "t90_s": t90,
            "overshoot": max(0.0, float(v_arr.max()) / speed - 1.0),
            "final_speed": float(v_arr[-PHYSICS_HZ // 2:].mean()),
            "max_altitude_error_m": float(np.max(np.abs(np.array(z) - z0))),
            "t": t, "v": v}
