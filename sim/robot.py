"""The simulated robot: every HAL part of robots/hal.py on top of the robot's own URDF.

Each part *starts* motions and returns an :class:`ActionHandle`; the backend calls
:meth:`SimRobot.control` once per tick (before the physics steps of that tick), and the parts'
controllers advance, finish or fail their handles there. Limits come from the description:

* base: the three planar joints ``odom_x/odom_y/odom_t`` under velocity control, speed and
  acceleration clipped to the base limits; a goal is reached within 1 cm / 0.6 deg at rest; a
  base that is commanded to move but does not for 1 s has collided (``"collision"``);
* arm and head: minimum-jerk joint trajectories whose peak speed is each joint's velocity limit,
  tracked by position control at the URDF efforts; PyBullet ignores <mimic>, so the followers
  (HSR torso at half the lift, finger joints) are commanded from their leaders here;
* gripper: position control of the finger joints with the effort limited; a **contact-gated hold**
  (a fixed constraint palm-object) engages only while both finger pads touch the same object and
  the hand is closing or closed on it (a finger = its pad and the links up to the palm) and the
  object's centre lies between the pads; it is released as soon as either finger loses contact or
  the hand opens. Friction alone slips for heavier objects at PyBullet's soft contacts; the hold is
  what a real hand's compliance gives;
* suction: holds an object only while suction is on and the nozzle touches it (a constraint made
  at contact, dropped when suction is turned off).
"""

from __future__ import annotations

import math
import shutil
import subprocess
from collections.abc import Callable, Mapping, Sequence
from pathlib import Path

import numpy as np
import pybullet as pb

from robots.hal import ActionHandle, JointState, Pose2D, RobotBase, normalize_angle
from sim.sensors import SimCamera, SimForceTorque, SimLidar, pose_matrix


def _min_jerk(s: float) -> float:
    s = min(max(s, 0.0), 1.0)
    return s * s * s * (10 - 15 * s + 6 * s * s)


class _Trajectory:
    """A joint-space motion from ``start`` to ``goal`` (min-jerk), or through timed waypoints."""

    def __init__(self, names: list[str], start: np.ndarray, points: list[np.ndarray], times: list[float], t0: float) -> None:
        self.names, self.t0 = names, t0
        self.points = [start] + points
        self.times = [0.0] + times

    def at(self, t: float) -> np.ndarray:
        tau = t - self.t0
        for k in range(1, len(self.times)):
            if tau <= self.times[k]:
                span = self.times[k] - self.times[k - 1]
                s = _min_jerk((tau - self.times[k - 1]) / span) if span > 0 else 1.0
                return self.points[k - 1] + s * (self.points[k] - self.points[k - 1])
        return self.points[-1]

    @property
    def end(self) -> float:
        return self.t0 + self.times[-1]


class JointGroupController:
    """Tracks a trajectory on a set of joints; preempts the previous one (error ``"preempted"``)."""

    def __init__(self, robot: "SimRobot", label: str) -> None:
        self.robot, self.label = robot, label
        self.traj: _Trajectory | None = None
        self.handle: ActionHandle | None = None
        self.hold: dict[str, float] = {}

    def start(self, goals: Mapping[str, float], duration: float | None = None) -> ActionHandle:
        r = self.robot
        for name, q in goals.items():
            if name not in r.joint_ids:
                return ActionHandle.failed(f"unknown joint {name!r}", self.label)
            lo, hi = r.description.joint_limits.get(name, (-math.inf, math.inf))
            if not (lo - 1e-6 <= q <= hi + 1e-6):
                return ActionHandle.failed(f"{name} goal {q:.3f} is outside its limits [{lo:.3f}, {hi:.3f}]", self.label)
        names = list(goals)
        start = np.array([r.q(n) for n in names])
        goal = np.array([goals[n] for n in names])
        vmax = np.array([r.description.velocity_limits.get(n, 1.0) for n in names])
        # min-jerk peak speed is 1.875 * distance / T; keep it under each joint's limit
        t_need = float(np.max(1.875 * np.abs(goal - start) / vmax)) if names else 0.0
        T = max(duration or 0.0, t_need, 0.1)
        return self._begin(names, start, [goal], [T])

    def follow(self, names: Sequence[str], points: Sequence[Sequence[float]], times: Sequence[float]) -> ActionHandle:
        r = self.robot
        for n in names:
            if n not in r.joint_ids:
                return ActionHandle.failed(f"unknown joint {n!r}", self.label)
        pts = [np.asarray(p, float) for p in points]
        if len(pts) != len(times) or not pts or any(b <= a for a, b in zip([0.0, *times], times, strict=False)):
            return ActionHandle.failed("points and strictly increasing time_from_starts must match", self.label)
        return self._begin(list(names), np.array([r.q(n) for n in names]), pts, list(times))

    def _begin(self, names: list[str], start: np.ndarray, points: list[np.ndarray], times: list[float]) -> ActionHandle:
        if self.handle is not None and not self.handle.done:
            self.handle.fail("preempted")
        self.traj = _Trajectory(names, start, points, times, self.robot.clock())
        self.handle = ActionHandle(self.label, on_cancel=self._cancel)
        return self.handle

    def _cancel(self) -> None:
        if self.traj is not None:
            self.hold.update({n: self.robot.q(n) for n in self.traj.names})
        self.traj = None

    def control(self, t: float) -> None:
        if self.traj is None:
            return
        q = self.traj.at(t)
        targets = dict(zip(self.traj.names, q.tolist()))
        self.hold.update(targets)
        if t >= self.traj.end:
            err = max((abs(self.robot.q(n) - targets[n]) for n in targets), default=0.0)
            if err < 0.004 or t > self.traj.end + 3.0:
                if self.handle is not None:
                    if err < 0.02:
                        self.handle.succeed()
                    else:
                        self.handle.fail("stalled")
                self.traj = None

    @property
    def moving(self) -> bool:
        return self.traj is not None


class SimBase:
    """The holonomic base on its planar joints (HAL ``MobileBase``)."""

    POS_TOL = 0.01
    YAW_TOL = math.radians(0.6)

    def __init__(self, robot: "SimRobot", noise_rng: np.random.Generator) -> None:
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
        self._odom = Pose2D()
        self._last_true: Pose2D | None = None
        self.path: list[Pose2D] = []
        self.timed: tuple[float, list[Pose2D], list[float]] | None = None

    # -- HAL -------------------------------------------------------------------------------
    @property
    def pose(self) -> Pose2D:
        x, y, t = (self.r.pc.getJointState(self.r.body, j)[0] for j in (self.jx, self.jy, self.jt))
        return Pose2D(x, y, normalize_angle(t))

    @property
    def odometry(self) -> Pose2D:
        return self._odom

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
        """Integrate the true motion since the last tick with seeded noise (drift ~1% of distance)."""
        true = self.pose
        if self._last_true is None:
            self._last_true, self._odom = true, Pose2D()
            return
        c, s = math.cos(-self._last_true.yaw), math.sin(-self._last_true.yaw)
        dxw, dyw = true.x - self._last_true.x, true.y - self._last_true.y
        dx, dy = c * dxw - s * dyw, s * dxw + c * dyw
        dth = normalize_angle(true.yaw - self._last_true.yaw)
        d = math.hypot(dx, dy)
        nx, ny, nt = self.rng.normal(0.0, 1.0, 3)
        inc = Pose2D(dx + 0.01 * d * nx, dy + 0.01 * d * ny, dth + 0.01 * abs(dth) * nt + 0.002 * d * nt)
        self._odom = self._odom.compose(inc)
        self._last_true = true


class SimArm:
    """The arm with the analytic IK of the description (HAL ``Arm``)."""

    def __init__(self, robot: "SimRobot") -> None:
        self.r = robot
        self.ctl = JointGroupController(robot, "arm")
        self._names = list(robot.description.arm_joint_names)
        self._ee = robot.description.ee_link
        self._base_handle: ActionHandle | None = None

    @property
    def joint_names(self) -> list[str]:
        return list(self._names)

    @property
    def joint_positions(self) -> dict[str, float]:
        return {n: self.r.q(n) for n in self.r.joint_ids}

    @property
    def joint_state(self) -> JointState:
        return self.r.joint_state()

    def move_to_joint_positions(self, goals: Mapping[str, float] | None = None, **kwargs: float) -> ActionHandle:
        merged = {**(goals or {}), **kwargs}
        head = {k: v for k, v in merged.items() if k in self.r.description.head_joint_names}
        arm = {k: v for k, v in merged.items() if k not in head}
        if head and self.r.head_ctl is not None:
            self.r.head_ctl.start(head)
        return self.ctl.start(arm)

    def _named(self, name: str) -> ActionHandle:
        pose = self.r.description.named_poses[name]
        return self.move_to_joint_positions(dict(pose))

    def move_to_neutral(self) -> ActionHandle:
        return self._named("neutral")

    def move_to_go(self) -> ActionHandle:
        return self._named("go")

    def get_end_effector_pose(self, ref_frame_id: str = "base_footprint") -> np.ndarray:
        T = self.r.frame_pose(self._ee)
        if ref_frame_id == "map":
            return T
        return np.linalg.inv(self.r.base.pose.matrix()) @ T

    def move_end_effector_pose(self, pose: np.ndarray, ref_frame_id: str = "base_footprint") -> ActionHandle:
        T = np.asarray(pose, float)
        if ref_frame_id == "map":
            T = np.linalg.inv(self.r.base.pose.matrix()) @ T
        elif ref_frame_id != "base_footprint":
            return ActionHandle.failed(f"unknown frame {ref_frame_id!r} (use base_footprint or map)", "arm")
        kin = self.r.description.kinematics
        seed = [0.0] + [self.r.q(n) for n in kin.joint_names[1:]]
        sols = kin.ik(T, seed=seed)
        if not sols:
            return ActionHandle.failed("unreachable", "arm")
        q = sols[0]
        yaw = float(q[0])
        goals = dict(zip(kin.joint_names[1:], [float(v) for v in q[1:]], strict=True))
        handle = self.ctl.start(goals)
        if abs(yaw) > 1e-4:  # whole-body: the base turns by theta1 in place
            b = self.r.base.pose
            self._base_handle = self.r.base.go_abs(b.x, b.y, b.yaw + yaw)
            return _Both(handle, self._base_handle)
        return handle

    def follow_trajectory(self, joint_names: Sequence[str], points: Sequence[Sequence[float]], time_from_starts: Sequence[float]) -> ActionHandle:
        return self.ctl.follow(joint_names, points, time_from_starts)

    def is_moving(self) -> bool:
        return self.ctl.moving


class _Both(ActionHandle):
    """A handle that succeeds when both parts (arm and base) succeeded."""

    def __init__(self, a: ActionHandle, b: ActionHandle) -> None:
        super().__init__("arm", on_cancel=lambda: (a.cancel(), b.cancel()))
        self._a, self._b = a, b

    def _sync(self) -> None:
        if self.status.value == "active":
            for h in (self._a, self._b):
                if h.done and not h.succeeded:
                    self.fail(h.error or "failed")
                    return
            if self._a.succeeded and self._b.succeeded:
                self.succeed()

    @property
    def done(self) -> bool:
        self._sync()
        return super().done

    @property
    def succeeded(self) -> bool:
        self._sync()
        return super().succeeded


class SimGripper:
    """Fingers under position control; a contact-gated hold keeps a squeezed object (HAL ``Gripper``)."""

    def __init__(self, robot: "SimRobot") -> None:
        self.r = robot
        self.model = robot.description.gripper
        self.palm = robot.real_link(robot.description.ee_link)  # the link the palm frame rides on
        # each finger: its pad link and the links between it and the palm (an HSR finger closes
        # on a can with its proximal link as often as with its distal pad)
        self.pads = [robot.link_index(n) for n in self.model.pad_links]
        self.fingers = [self._chain(p) for p in self.pads]
        self.motor = self.model.motor_joint
        self.handle: ActionHandle | None = None
        self.effort: float | None = None
        self.target_angle = self.model.command_range[1]
        self.start_angle = self.target_angle
        self.t0, self.T = 0.0, 0.05
        self.closing = False
        self.hold: tuple[int, int] | None = None  # (object body, constraint id)
        self.empty_check = False

    def _angle(self) -> float:
        if self.model.kind == "hsr_hand":
            return self.r.q(self.motor)
        lo, hi = self.model.command_range
        return lo + self.r.q(self.motor) / (self.model.max_opening / 2.0) * (hi - lo)

    def command(self, open_angle: float, motion_time: float = 1.0) -> ActionHandle:
        self._start(self.model.clamp(open_angle), motion_time, None)
        return self.handle  # type: ignore[return-value]

    def apply_force(self, effort: float, delicate: bool = False) -> ActionHandle:
        eff = min(abs(effort), self.model.max_effort)
        self._start(self.model.command_range[0], 1.0, eff)
        self.empty_check = True
        return self.handle  # type: ignore[return-value]

    def _start(self, angle: float, motion_time: float, effort: float | None) -> None:
        if self.handle is not None and not self.handle.done:
            self.handle.fail("preempted")
        self.start_angle, self.target_angle = self._angle(), angle
        self.t0, self.T = self.r.clock(), max(motion_time, 0.05)
        self.effort = effort
        self.closing = angle < self.start_angle - 1e-6
        self.empty_check = False
        if not self.closing:
            self._release()
        self.handle = ActionHandle("gripper")

    def get_distance(self) -> float:
        return self.model.opening_from_motor(self.r.q(self.motor))

    @property
    def opening(self) -> float:
        return self.get_distance()

    @property
    def grasp_detected(self) -> bool:
        return self._squeezed() is not None

    def is_moving(self) -> bool:
        return self.handle is not None and not self.handle.done

    def _chain(self, link: int) -> set[int]:
        out = set()
        while link >= 0 and link != self.palm:
            out.add(link)
            link = self.r.pc.getJointInfo(self.r.body, link)[16]
        return out

    def _touching(self, links: set[int]) -> set[int]:
        return {c[2] for c in self.r.pc.getContactPoints(bodyA=self.r.body) if c[3] in links and c[2] != self.r.body}

    def _squeezed(self) -> int | None:
        """The object both fingers touch *and* that lies between the finger pads (a card under
        the tips, touched by both, is not in the hand)."""
        common = self._touching(self.fingers[0]) & self._touching(self.fingers[1])
        common &= set(self.r.movable_bodies())
        if not common:
            return None
        pl = np.array(self.r.pc.getLinkState(self.r.body, self.pads[0])[0])
        pr = np.array(self.r.pc.getLinkState(self.r.body, self.pads[1])[0])
        axis = pr - pl
        for bid in sorted(common):
            c = np.array(self.r.pc.getBasePositionAndOrientation(bid)[0])
            t = float((c - pl) @ axis / max(axis @ axis, 1e-9))
            if 0.1 < t < 0.9:
                return bid
        return None

    def _release(self) -> None:
        if self.hold is not None:
            self.r.pc.removeConstraint(self.hold[1])
            self.hold = None

    def control(self, t: float) -> None:
        s = _min_jerk((t - self.t0) / self.T)
        angle = self.start_angle + s * (self.target_angle - self.start_angle)
        targets = self.model.joint_targets(angle)
        force = 100.0 if self.effort is None else max(self.effort * 0.1, 0.3)
        if self.model.kind != "hsr_hand":
            force = self.model.max_effort if self.effort is None else max(self.effort, 1.0)
        for name, q in targets.items():
            self.r.pc.setJointMotorControl2(self.r.body, self.r.joint_ids[name], pb.POSITION_CONTROL, targetPosition=q,
                                            force=force, maxVelocity=2.0)
        obj = self._squeezed() if (self.closing or self.hold is not None) else None
        if self.hold is not None and obj != self.hold[0]:
            self._release()  # contact lost: the hold ends with it
        if obj is not None and self.hold is None and self.closing:
            self.hold = (obj, self.r.attach(self.palm, obj))
        if self.handle is not None and not self.handle.done and t >= self.t0 + self.T:
            if self.closing and obj is not None:
                self.handle.succeed()
            elif abs(self._angle() - self.target_angle) < 0.05:
                if self.empty_check:
                    self.handle.fail("empty")
                else:
                    self.handle.succeed()
            elif t > self.t0 + self.T + 1.0:
                self.handle.succeed() if not self.empty_check else self.handle.fail("stalled")


class SimSuction:
    """The suction nozzle: holds what it touches while the vacuum is on (HAL ``Suction``)."""

    def __init__(self, robot: "SimRobot", spec) -> None:  # type: ignore[no-untyped-def]
        self.r = robot
        self.link = robot.real_link(spec.link)
        self.frame = spec.frame
        self.on = False
        self.hold: tuple[int, int] | None = None

    def command(self, command: bool) -> ActionHandle:
        self.on = bool(command)
        if not self.on and self.hold is not None:
            self.r.pc.removeConstraint(self.hold[1])
            self.hold = None
        return ActionHandle.completed("suction")

    @property
    def pressure_sensor(self) -> bool:
        return self.hold is not None

    @property
    def holding(self) -> bool:
        return self.hold is not None

    def control(self, t: float) -> None:
        if not self.on or self.hold is not None:
            return
        nozzle = self.r.frame_pose(self.frame)[:3, 3]
        best = None
        for bid in self.r.movable_bodies():
            # touching: within 3 mm of the nozzle's finger, near the nozzle (4 cm around its frame:
            # the finger is a primitive box, the real nozzle a cup on its tip)
            pts = self.r.pc.getClosestPoints(self.r.body, bid, 0.003, linkIndexA=self.link)
            for c in pts:
                d = math.dist(c[6], nozzle)
                if d < 0.04 and (best is None or d < best[0]):
                    best = (d, bid)
        if best is not None:
            self.hold = (best[1], self.r.attach(self.link, best[1]))


class SimHead:
    """Pan/tilt head (HAL ``Head``)."""

    def __init__(self, robot: "SimRobot", spec) -> None:  # type: ignore[no-untyped-def]
        self.r = robot
        self.pan_joint, self.tilt_joint = spec.pan_joint, spec.tilt_joint
        self.ctl = robot.head_ctl

    @property
    def pan(self) -> float:
        return self.r.q(self.pan_joint)

    @property
    def tilt(self) -> float:
        return self.r.q(self.tilt_joint)

    def move_to(self, pan: float, tilt: float) -> ActionHandle:
        lim = self.r.description.joint_limits
        pan = min(max(pan, lim[self.pan_joint][0]), lim[self.pan_joint][1])
        tilt = min(max(tilt, lim[self.tilt_joint][0]), lim[self.tilt_joint][1])
        return self.ctl.start({self.pan_joint: pan, self.tilt_joint: tilt})

    def look_at(self, point: Sequence[float], ref_frame_id: str = "map") -> ActionHandle:
        p = np.array([*point[:3], 1.0], float)
        if ref_frame_id == "map":
            p = np.linalg.inv(self.r.base.pose.matrix()) @ p
        # Pan about the pan axis, tilt so the camera's optical axis passes through the point.
        pan_origin = self.r.link_pose(self.r.link_index_of_joint(self.pan_joint))
        base_T = self.r.base.pose.matrix()
        axis = (np.linalg.inv(base_T) @ pan_origin)[:3, 3]
        d = p[:3] - axis
        pan = math.atan2(d[1], d[0])
        cam = self.r.camera_pose_base()
        horiz = math.hypot(p[0] - cam[0], p[1] - cam[1])
        tilt = math.atan2(p[2] - cam[2], max(horiz, 1e-6))
        return self.move_to(pan, tilt)


class SimSpeech:
    """Speech out: printed, logged, and written as WAV when espeak-ng exists and recording is on."""

    def __init__(self, robot: "SimRobot", out_dir: Path | None, echo: Callable[[str], None] | None = print) -> None:
        self.r = robot
        self.out_dir = out_dir
        self.log: list[tuple[float, str]] = []
        self.echo = echo
        self.busy_until = 0.0
        self._pending: list[ActionHandle] = []
        self._espeak = shutil.which("espeak-ng")

    def say(self, text: str) -> ActionHandle:
        t = self.r.clock()
        self.log.append((t, text))
        if self.echo is not None:
            self.echo(f"[{self.r.name} says] {text}")
        if self._espeak and self.out_dir is not None:
            wav = self.out_dir / f"speech_{len(self.log):03d}.wav"
            subprocess.run([self._espeak, "-w", str(wav), text], check=False, capture_output=True)
        self.busy_until = max(self.busy_until, t) + 0.3 + 0.065 * len(text)  # ~15 characters a second
        h = ActionHandle("speech")
        self._pending.append(h)
        return h

    def control(self, t: float) -> None:
        if t >= self.busy_until:
            for h in self._pending:
                h.succeed()
            self._pending.clear()


class SimRobot(RobotBase):
    """A robot description loaded into PyBullet, with its HAL parts."""

    def __init__(self, pc, description, clock: Callable[[], float], start: Pose2D, renderer: int,  # type: ignore[no-untyped-def]
                 seed: int, world_bodies: Callable[[], list[int]], out_dir: Path | None = None, echo=print) -> None:
        self.pc, self.description, self.clock, self.renderer = pc, description, clock, renderer
        self.name = description.name
        self.missing_reasons = {p: description.missing_reason(p) for p in ("suction", "head", "head_camera")}
        # Fixed frames (sensor mounts, palm, finger tips) are merged into their moving parent: half
        # the links, twice the physics speed. Their poses come from the description's transforms.
        self.body = pc.loadURDF(str(description.urdf()), (0, 0, 0), useFixedBase=True,
                                flags=pb.URDF_USE_INERTIA_FROM_FILE | pb.URDF_MERGE_FIXED_LINKS)
        self.joint_ids: dict[str, int] = {}
        self.link_ids: dict[str, int] = {}
        for j in range(pc.getNumJoints(self.body)):
            info = pc.getJointInfo(self.body, j)
            self.joint_ids[info[1].decode()] = j
            self.link_ids[info[12].decode()] = j
        self._movable = world_bodies
        self._revolute = [j for j in range(pc.getNumJoints(self.body)) if pc.getJointInfo(self.body, j)[2] != pb.JOINT_FIXED]
        d = description
        for n, q in zip(d.planar_joint_names, (start.x, start.y, start.yaw), strict=True):
            pc.resetJointState(self.body, self.joint_ids[n], q)
        go = dict(d.named_poses.get("go", {}))
        for n, q in {**go, **d.mimic_targets(go), **d.gripper.joint_targets(d.gripper.command_range[1])}.items():
            if n in self.joint_ids:
                pc.resetJointState(self.body, self.joint_ids[n], q)
        for j in self._revolute:  # friction-less joints held by position motors
            pc.changeDynamics(self.body, j, linearDamping=0.0, angularDamping=0.0, jointDamping=0.0)
        for pad in d.gripper.pad_links:
            pc.changeDynamics(self.body, self.link_ids[pad], lateralFriction=1.5, spinningFriction=0.01)
        self.head_ctl = JointGroupController(self, "head") if d.head is not None else None
        self.base = SimBase(self, np.random.default_rng(seed + 7919))
        self.arm = SimArm(self)
        self.gripper = SimGripper(self)
        if d.suction is not None:
            self.suction = SimSuction(self, d.suction)
        if d.head is not None:
            self.head = SimHead(self, d.head)
        self.cameras = {name: SimCamera(self, name, mount) for name, mount in d.cameras.items()}
        self.camera = self.cameras[d.main_camera.link] if d.main_camera.link in self.cameras else next(
            c for c in self.cameras.values() if c.frame_id == d.main_camera.link)
        if d.head_camera is not None:
            self.head_camera = next(c for c in self.cameras.values() if c.frame_id == d.head_camera.link)
        self.lidar = SimLidar(self, d.lidar)
        self.wrist_ft = SimForceTorque(self, d.wrist_ft)
        self.speech = SimSpeech(self, out_dir, echo)
        self._hold_all()

    # -- helpers ---------------------------------------------------------------------------
    def say(self, text: str) -> ActionHandle:
        return self.speech.say(text)

    def joint_index(self, name: str) -> int:
        return self.joint_ids[name]

    def link_index(self, name: str) -> int:
        """PyBullet index of a moving link (a merged fixed frame raises KeyError: use frame_pose)."""
        return self.link_ids[name]

    def real_link(self, name: str) -> int:
        """Index of the link that carries frame ``name`` (itself, or the moving ancestor it is fixed to)."""
        if name in self.link_ids:
            return self.link_ids[name]
        return self.link_ids[self.description.fixed_transform(name)[0]]

    def frame_pose(self, name: str) -> np.ndarray:
        """The 4x4 pose in ``map`` of any URDF frame, merged or not."""
        if name in self.link_ids:
            return self.link_pose(self.link_ids[name])
        parent, T = self.description.fixed_transform(name)
        return self.link_pose(self.link_ids[parent]) @ T

    def link_index_of_joint(self, joint: str) -> int:
        return self.joint_ids[joint]

    def q(self, joint: str) -> float:
        return self.pc.getJointState(self.body, self.joint_ids[joint])[0]

    def link_pose(self, link: int) -> np.ndarray:
        s = self.pc.getLinkState(self.body, link, computeForwardKinematics=True)
        return pose_matrix(s[4], s[5])

    def camera_pose_base(self) -> np.ndarray:
        T = np.linalg.inv(self.base.pose.matrix()) @ self.camera.pose()
        return T[:3, 3]

    def movable_bodies(self) -> list[int]:
        return self._movable()

    def attach(self, link: int, body: int) -> int:
        """A fixed constraint holding ``body`` where it is relative to robot ``link``."""
        # constraint frames are relative to the link's centre of mass (getLinkState [0], [1]),
        # not to its URDF frame, and to the child's base centre of mass
        ls = self.pc.getLinkState(self.body, link, computeForwardKinematics=True)
        bp, bo = self.pc.getBasePositionAndOrientation(body)
        inv_p, inv_o = self.pc.invertTransform(ls[0], ls[1])
        rel_p, rel_o = self.pc.multiplyTransforms(inv_p, inv_o, bp, bo)
        cid = self.pc.createConstraint(self.body, link, body, -1, pb.JOINT_FIXED, (0, 0, 0), rel_p, (0, 0, 0), rel_o)
        self.pc.changeConstraint(cid, maxForce=60.0)
        return cid

    def joint_state(self) -> JointState:
        names = [n for n, j in self.joint_ids.items() if j in self._revolute]
        states = self.pc.getJointStates(self.body, [self.joint_ids[n] for n in names])
        return JointState(tuple(names), tuple(s[0] for s in states), tuple(s[1] for s in states), tuple(s[3] for s in states), self.clock())

    def _hold_all(self) -> None:
        d = self.description
        planar = set(d.planar_joint_names)
        for n, j in self.joint_ids.items():
            if j in self._revolute and n not in planar:
                self.arm.ctl.hold.setdefault(n, self.q(n))

    # -- the tick --------------------------------------------------------------------------
    def control(self, t: float, dt: float) -> None:
        """Advance every controller once (before this tick's physics steps)."""
        d = self.description
        self.base.control(t, dt)
        self.arm.ctl.control(t)
        targets = dict(self.arm.ctl.hold)
        if self.head_ctl is not None:
            self.head_ctl.control(t)
            targets.update(self.head_ctl.hold)
        finger_joints = set(d.gripper.joint_targets(0.0))
        targets = {n: q for n, q in targets.items() if n not in finger_joints}
        targets.update({n: q for n, q in d.mimic_targets(targets).items() if n not in finger_joints})
        names = list(targets)
        ids = [self.joint_ids[n] for n in names]
        forces = [d.effort_limits.get(n, 100.0) for n in names]
        self.pc.setJointMotorControlArray(self.body, ids, pb.POSITION_CONTROL, targetPositions=[targets[n] for n in names],
                                          forces=forces, positionGains=[0.3] * len(ids), velocityGains=[1.0] * len(ids))
        self.gripper.control(t)
        if isinstance(getattr(self, "suction", None), SimSuction):
            self.suction.control(t)
        self.speech.control(t)

    def after_tick(self) -> None:
        self.base.update_odometry()
