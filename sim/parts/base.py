"""The simulated holonomic base (HAL ``MobileBase``): the three planar joints ``odom_x/odom_y/odom_t``
under velocity control, speed and acceleration clipped to the base limits; a goal is reached
within 1 cm / 0.6 deg at rest; a base that is commanded to move but does not for 1 s has collided
(``"collision"``). Wheel odometry integrates the true motion with seeded noise.

The controller servos the robot's *estimate* (``pose``, from the robot's localiser) to the goal,
as a real base controller servos amcl's pose: the simulator's truth drives only the odometry
model and the physics (and the oracle)."""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
import pybullet as pb

from robots.hal import ActionHandle, LocalisationStatus, Pose2D, normalize_angle
from sim.parts.body import Body


class SimBase:
    """The holonomic base on its planar joints (HAL ``MobileBase``)."""

    POS_TOL = 0.01
    YAW_TOL = math.radians(0.6)

    def __init__(self, robot: Body, noise_rng: np.random.Generator) -> None:
        self.r = robot
        d = robot.description
        self.jx, self.jy, self.jt = (robot.joint_ids[n] for n in d.planar_joint_names)
        self.vmax, self.wmax = d.max_linear_speed, d.max_angular_speed
        self.amax, self.alpha = d.max_linear_acceleration, d.max_angular_acceleration
        self.goal: Pose2D | None = None
        self.handle: ActionHandle | None = None
        self.deadline = 0.0
        self.twist: tuple[float, float, float] | None = None
        self.cmd = np.zeros(3)  # last world-frame command (vx, vy, wz)
        self.stuck_since: float | None = None
        self.rng = noise_rng
        # Systematic wheel-odometry error, fixed per robot and seed: a wheel radius 1 % off and an
        # effective track 1 % off (the calibration errors Borenstein & Feng's UMBmark measures,
        # typically 0.5-2 % on a wheeled base), plus the white slip noise below.
        self.odom_scale = 1.0 + 0.01 * (1 if noise_rng.random() < 0.5 else -1)
        self.odom_rot_scale = 1.0 + 0.01 * (1 if noise_rng.random() < 0.5 else -1)
        self._odom = Pose2D()
        self._last_true: Pose2D | None = None
        self.path: list[Pose2D] = []
        self.timed: tuple[float, list[Pose2D], list[float]] | None = None

    # -- HAL -------------------------------------------------------------------------------
    @property
    def pose(self) -> Pose2D:
        """The localiser's estimate (HAL: the pose as the robot believes it)."""
        return self.r.localiser.pose

    @property
    def odometry(self) -> Pose2D:
        return self._odom

    @property
    def localisation(self) -> LocalisationStatus:
        return self.r.localiser.status

    def set_initial_pose(self, pose: Pose2D, std_xy: float = 0.05, std_yaw: float = 0.05) -> None:
        self.r.localiser.set_initial_pose(pose, std_xy, std_yaw)

    def global_localisation(self) -> None:
        self.r.localiser.global_localisation()

    def true_pose(self) -> Pose2D:
        """The simulator's truth (the planar joints): for the odometry model, physics and the
        oracle only, never for the HAL."""
        x, y, t = (self.r.pc.getJointState(self.r.body, j)[0] for j in (self.jx, self.jy, self.jt))
        return Pose2D(x, y, normalize_angle(t))

    def teleport(self, pose: Pose2D) -> None:
        """Put the base at ``pose`` without the wheels noticing (the oracle's kidnapping)."""
        for j, q in zip((self.jx, self.jy, self.jt), (pose.x, pose.y, pose.yaw), strict=True):
            self.r.pc.resetJointState(self.r.body, j, q, 0.0)
        self.cmd[:] = 0.0
        self._last_true = pose

    def go_abs(self, x: float = 0.0, y: float = 0.0, yaw: float = 0.0, timeout: float = 0.0) -> ActionHandle:
        if self.handle is not None and not self.handle.done:
            self.handle.fail("preempted")
        self.goal = Pose2D(float(x), float(y), normalize_angle(float(yaw)))
        self.twist, self.timed, self.path = None, None, []
        self.deadline = self.r.clock() + timeout if timeout > 0 else math.inf
        self.stuck_since = None
        self.handle = ActionHandle("base", on_cancel=self.stop)
        return self.handle

    def go_rel(self, x: float = 0.0, y: float = 0.0, yaw: float = 0.0, timeout: float = 0.0) -> ActionHandle:
        g = self.pose.compose(Pose2D(x, y, yaw))
        return self.go_abs(g.x, g.y, g.yaw, timeout)

    def follow_trajectory(self, poses: Sequence[Pose2D], time_from_starts: Sequence[float] = ()) -> ActionHandle:
        """Untimed: drive through the poses in turn (each passed within 15 cm), stop at the last.
        Timed: track the pose interpolated at each instant (feed-forward plus feedback), then
        settle on the last pose."""
        if not poses:
            return ActionHandle.failed("no poses", "base")
        if time_from_starts and (len(time_from_starts) != len(poses) or any(b <= a for a, b in zip([0.0, *time_from_starts], time_from_starts, strict=False))):
            return ActionHandle.failed("time_from_starts must be increasing, one per pose", "base")
        last = poses[-1]
        handle = self.go_abs(last.x, last.y, last.yaw)
        if time_from_starts:
            self.timed = (self.r.clock(), [self.pose, *poses], [0.0, *time_from_starts])
        else:
            self.path = list(poses[:-1])
        return handle

    def _timed_target(self, t: float) -> tuple[Pose2D, np.ndarray] | None:
        """The pose of the timed trajectory at ``t`` and its velocity (world frame), or None after it."""
        t0, poses, times = self.timed  # type: ignore[misc]
        tau = t - t0
        if tau >= times[-1]:
            return None
        k = max(i for i in range(len(times)) if times[i] <= tau)
        a, b = poses[k], poses[k + 1]
        f = (tau - times[k]) / (times[k + 1] - times[k])
        dyaw = normalize_angle(b.yaw - a.yaw)
        span = times[k + 1] - times[k]
        pose = Pose2D(a.x + f * (b.x - a.x), a.y + f * (b.y - a.y), normalize_angle(a.yaw + f * dyaw))
        return pose, np.array([(b.x - a.x) / span, (b.y - a.y) / span, dyaw / span])

    def command_velocity(self, vx: float, vy: float, wz: float) -> None:
        if self.handle is not None and not self.handle.done:
            self.handle.fail("preempted")
        self.goal, self.path, self.timed = None, [], None
        v = math.hypot(vx, vy)
        k = min(1.0, self.vmax / v) if v > 0 else 1.0
        self.twist = (vx * k, vy * k, max(-self.wmax, min(self.wmax, wz)))

    def stop(self) -> None:
        self.goal, self.twist, self.path, self.timed = None, None, [], None

    def is_moving(self) -> bool:
        return self.goal is not None or (self.twist is not None and any(abs(c) > 1e-6 for c in self.twist)) or bool(np.any(np.abs(self.cmd) > 1e-4))

    # -- control ---------------------------------------------------------------------------
    def control(self, t: float, dt: float) -> None:
        p = self.pose
        desired = np.zeros(3)
        if self.goal is not None and self.path:
            nxt = self.path[0]
            if math.hypot(nxt.x - p.x, nxt.y - p.y) < 0.15:
                self.path.pop(0)
        target = self.path[0] if self.path else self.goal
        tracked = self._timed_target(t) if self.timed is not None and self.goal is not None else None
        if self.timed is not None and tracked is None:
            self.timed = None
        if tracked is not None:
            ref, ff = tracked
            desired[:2] = ff[:2] + 2.0 * np.array([ref.x - p.x, ref.y - p.y])
            desired[2] = ff[2] + 2.0 * normalize_angle(ref.yaw - p.yaw)
            v = float(np.linalg.norm(desired[:2]))
            if v > self.vmax:
                desired[:2] *= self.vmax / v
            desired[2] = max(-self.wmax, min(self.wmax, desired[2]))
        elif target is not None:
            ex, ey = target.x - p.x, target.y - p.y
            eyaw = normalize_angle(target.yaw - p.yaw)
            dist = math.hypot(ex, ey)
            v = min(self.vmax, math.sqrt(2 * self.amax * 0.5 * dist), 2.0 * dist)
            w = min(self.wmax, math.sqrt(2 * self.alpha * 0.5 * abs(eyaw)), 2.0 * abs(eyaw))
            if dist > 1e-9:
                desired[:2] = (ex / dist * v, ey / dist * v)
            desired[2] = math.copysign(w, eyaw)
            if self.goal is not None and not self.path and dist < self.POS_TOL and abs(eyaw) < self.YAW_TOL:
                desired[:] = 0.0
                if np.all(np.abs(self.cmd) < 0.02):
                    self.goal = None
                    if self.handle is not None:
                        self.handle.succeed()
            elif t > self.deadline and self.handle is not None:
                self.goal = None
                desired[:] = 0.0
                self.handle.fail("timeout")
        elif self.twist is not None:
            c, s = math.cos(p.yaw), math.sin(p.yaw)
            vx, vy, wz = self.twist
            desired[:] = (c * vx - s * vy, s * vx + c * vy, wz)
        # ``desired`` is in the frame the robot believes it has; the wheels push the body along its
        # true heading: a twist means the same motion in the body frame whatever the localiser
        # thinks (it moved along the believed heading: on a wrong estimate 'forward' drove the base
        # sideways or backwards, e.g. exploring the apartment's bedroom with the shipped map)
        err = normalize_angle(self.true_pose().yaw - p.yaw)
        if abs(err) > 1e-9:
            ce, se = math.cos(err), math.sin(err)
            desired[:2] = (ce * desired[0] - se * desired[1], se * desired[0] + ce * desired[1])
        # acceleration limits relative to the last command
        dv = desired[:2] - self.cmd[:2]
        n = float(np.linalg.norm(dv))
        if n > self.amax * dt:
            dv *= self.amax * dt / n
        self.cmd[:2] += dv
        self.cmd[2] += max(-self.alpha * dt, min(self.alpha * dt, desired[2] - self.cmd[2]))
        for j, v in zip((self.jx, self.jy, self.jt), self.cmd.tolist(), strict=True):
            self.r.pc.setJointMotorControl2(self.r.body, j, pb.VELOCITY_CONTROL, targetVelocity=v, force=400.0)
        # blocked: commanded to move but not moving for a second
        if self.goal is not None and np.linalg.norm(self.cmd[:2]) > 0.05:
            actual = math.hypot(*(self.r.pc.getJointState(self.r.body, j)[1] for j in (self.jx, self.jy)))
            if actual < 0.2 * np.linalg.norm(self.cmd[:2]):
                self.stuck_since = self.stuck_since if self.stuck_since is not None else t
                if t - self.stuck_since > 1.0 and self.handle is not None:
                    self.goal = None
                    self.cmd[:] = 0.0
                    self.handle.fail("collision")
            else:
                self.stuck_since = None

    def update_odometry(self) -> None:
        """Integrate the true motion since the last tick with the systematic scale errors and
        seeded white noise (drift ~1-2 % of the distance)."""
        true = self.true_pose()
        if self._last_true is None:
            self._last_true, self._odom = true, Pose2D()
            return
        c, s = math.cos(-self._last_true.yaw), math.sin(-self._last_true.yaw)
        dxw, dyw = true.x - self._last_true.x, true.y - self._last_true.y
        dx, dy = c * dxw - s * dyw, s * dxw + c * dyw
        dth = normalize_angle(true.yaw - self._last_true.yaw)
        d = math.hypot(dx, dy)
        nx, ny, nt = self.rng.normal(0.0, 1.0, 3)
        k, kr = self.odom_scale, self.odom_rot_scale
        inc = Pose2D(k * dx + 0.01 * d * nx, k * dy + 0.01 * d * ny, kr * dth + 0.01 * abs(dth) * nt + 0.002 * d * nt)
        self._odom = self._odom.compose(inc)
        self._last_true = true
