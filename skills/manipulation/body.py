"""Arm, base and hand operations that a manipulation skill awaits, one tick at a time.

Every arm trajectory comes from the robot's analytic IK (``description.kinematics``, paper 4.2):
a joint move goes to the IK solution nearest the current configuration with the base yaw theta1
held at zero (the base is placed by the approach, 4.1), and a Cartesian move (a straight line, an
arc about a hinge) is a sequence of poses solved with ``ik_path`` and tracked as one timed joint
trajectory. A *guard* (a predicate read every tick, usually on the wrist force-torque sensor)
stops a move where it is, which is how the motions of 4.3 and 4.4 feel a surface, a latch or a
stop instead of trusting the perceived geometry.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from typing import Any

import numpy as np
from scipy.spatial.transform import Rotation, Slerp

from robots.hal import Pose2D, normalize_angle
from skills.manipulation.params import params_for

# palm orientations in base_footprint (ee z = approach axis; the fingers close along ee y)
R_HORIZONTAL = np.array([[0.0, 0.0, 1.0], [0.0, -1.0, 0.0], [1.0, 0.0, 0.0]])
"""Palm facing forward, fingers left and right (the HSR's ``neutral`` hand)."""
R_DOWN = np.diag([1.0, -1.0, -1.0])
YAW_TOL = 0.04
"""Largest base yaw theta1 an arm-only solution may drop (rad)."""
"""Palm facing the floor, fingers closing across the robot's x axis."""


def rz(yaw: float) -> np.ndarray:
    c, s = math.cos(yaw), math.sin(yaw)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def pose(R: np.ndarray, p: Sequence[float]) -> np.ndarray:
    T = np.eye(4)
    T[:3, :3] = R
    T[:3, 3] = p
    return T


def to_base(base: Pose2D, p_map: Sequence[float]) -> np.ndarray:
    """A map point in ``base_footprint``."""
    c, s = math.cos(base.yaw), math.sin(base.yaw)
    dx, dy = p_map[0] - base.x, p_map[1] - base.y
    return np.array([c * dx + s * dy, -s * dx + c * dy, p_map[2]])


def to_map(base: Pose2D, p_base: Sequence[float]) -> np.ndarray:
    c, s = math.cos(base.yaw), math.sin(base.yaw)
    return np.array([base.x + c * p_base[0] - s * p_base[1], base.y + s * p_base[0] + c * p_base[1], p_base[2]])


class Body:
    """The robot's parts as awaitable operations for an :class:`engine.async_skill.AsyncSkill`."""

    def __init__(self, skill: Any) -> None:
        self.sk = skill
        self.robot = skill.ctx.robot
        self.desc = self.robot.description
        self.kin = self.desc.kinematics
        self.p = params_for(self.robot)
        self.names = list(self.kin.joint_names[1:])
        self.prefer_high = True
        """Of two IK branches with the lift, take the higher one (the shoulder above the hand)."""

    # -- reading -------------------------------------------------------------------------
    def q(self) -> np.ndarray:
        jp = self.robot.arm.joint_positions
        return np.array([0.0] + [jp[n] for n in self.names])

    def ee(self) -> np.ndarray:
        """The palm in ``base_footprint``, from the joint encoders and the FK (no base yaw)."""
        return self.kin.fk(self.q())

    def tip(self) -> np.ndarray:
        """The finger-tip midpoint in ``base_footprint``."""
        T = self.ee()
        return T[:3, 3] + self.p.tip_depth * T[:3, 2]

    def palm_for_tip(self, R: np.ndarray, tip: Sequence[float]) -> np.ndarray:
        """The palm pose that puts the finger-tip midpoint at ``tip`` with orientation ``R``."""
        return pose(R, np.asarray(tip, float) - self.p.tip_depth * R[:, 2])

    def force(self) -> np.ndarray:
        """The wrist force (N) since the last :meth:`zero_ft`, sensor frame."""
        return np.array(self.robot.wrist_ft.wrench.force, float)

    def force_base(self) -> np.ndarray:
        """The wrist force change in ``base_footprint`` (z up): the sensor frame turned by the FK of
        the joint encoders and the sensor's mount on the palm's link (description)."""
        if not hasattr(self, "_R_palm_ft"):
            _, T_s = self.desc.fixed_transform(self.desc.wrist_ft.frame)
            _, T_p = self.desc.fixed_transform(self.desc.ee_link)
            self._R_palm_ft = T_p[:3, :3].T @ T_s[:3, :3]
        return self.ee()[:3, :3] @ self._R_palm_ft @ self.force()

    def zero_ft(self) -> None:
        self.robot.wrist_ft.reset()

    def gap(self) -> float:
        return float(self.robot.gripper.get_distance())

    def solve(self, T: np.ndarray, seed: Sequence[float] | None = None) -> np.ndarray | None:
        """The IK solution nearest ``seed`` (default: now) whose base yaw theta1 is within
        ``YAW_TOL`` of zero, with theta1 dropped (the base does not turn; the tip then misses by
        theta1 times its reach, a few millimetres: the base stands within 1 cm of its goal and
        :meth:`align` turns it when more is needed), or None."""
        sd = self.q() if seed is None else np.asarray(seed, float)
        ok = [q for q in self.kin.ik(np.asarray(T, float), seed=sd) if abs(q[0]) < YAW_TOL]
        if not ok:
            return None
        q = ok[0].copy()
        lift = [i for i, pr in enumerate(self.kin.prismatic) if pr]
        if lift and self.prefer_high:
            # the torso up and the arm sloping down to the hand: over a table edge, never under it
            q = max(ok, key=lambda c: c[lift[0]]).copy()
        q[0] = 0.0
        return q

    def skeleton(self, q: Sequence[float]) -> np.ndarray:
        """The arm's joint origins (N, 3) in ``base_footprint`` for ``q`` (base yaw first, as the
        IK returns it; the yaw taken as zero), from the description's joint tree: the polyline
        the arm's links follow, for checking them against a table edge."""
        if not hasattr(self, "_chain"):
            by_child = {j.child: j for j in self.desc.data.joints}
            link, chain = self.desc.ee_link, []
            while link in by_child and link != self.desc.base_link:
                j = by_child[link]
                chain.append(j)
                link = j.parent
            self._chain = list(reversed(chain))
        values = dict(zip(self.names, [float(v) for v in q[1:]]))
        T = np.eye(4)
        pts = []
        for j in self._chain:
            T = T @ self.desc.joint_origin(j.name)
            v = values.get(j.name, 0.0)
            if j.type == "prismatic":
                M = np.eye(4)
                M[:3, 3] = np.asarray(j.axis, float) * v
                T = T @ M
            elif j.type in ("revolute", "continuous"):
                M = np.eye(4)
                M[:3, :3] = Rotation.from_rotvec(np.asarray(j.axis, float) * v).as_matrix()
                T = T @ M
            pts.append(T[:3, 3].copy())
        return np.array(pts)

    def yaw_needed(self, T: np.ndarray) -> float | None:
        """theta1 of the nearest IK solution of ``T``: how far the base must turn for the arm."""
        sols = self.kin.ik(np.asarray(T, float), seed=self.q())
        return float(min((q[0] for q in sols), key=abs)) if sols else None

    async def align(self, T: np.ndarray) -> None:
        """Turn the base by theta1 (4.2: the base yaw is the chain's first joint) when the arm
        alone would miss ``T`` by more than a few millimetres."""
        q0 = self.yaw_needed(T)
        if q0 is not None and 0.008 < abs(q0) < 0.3:
            await self.base_rel(0.0, 0.0, q0, timeout=5.0)

    # -- waiting -------------------------------------------------------------------------
    async def wait(self, handle: Any, timeout: float = 15.0, guard: Callable[[], bool] | None = None) -> str:
        """``"done"``, ``"guard"`` (stopped by it), ``"timeout"`` or the handle's error."""
        clock = self.sk.ctx.clock
        end = clock.now() + timeout
        while not handle.done:
            if guard is not None and guard():
                handle.cancel()
                return "guard"
            if clock.now() > end:
                handle.cancel()
                return "timeout"
            await self.sk.next_tick()
        return "done" if handle.succeeded else (handle.error or "failed")

    # -- arm -----------------------------------------------------------------------------
    async def joints(self, goals: dict[str, float], timeout: float = 15.0) -> str:
        return await self.wait(self.robot.arm.move_to_joint_positions(goals), timeout)

    async def to_pose(self, T: np.ndarray, timeout: float = 15.0) -> str:
        """A joint-space move to the palm pose ``T`` (base_footprint), arm only."""
        q = self.solve(T)
        if q is None:
            return "unreachable"
        return await self.joints(dict(zip(self.names, map(float, q[1:]))), timeout)

    def _path(self, Ts: np.ndarray, speed_s: Sequence[float]) -> tuple[np.ndarray, list[float]] | None:
        qs, ok = self.kin.ik_path(Ts, seed=self.q(), max_step=0.35)
        if not ok or any(abs(q[0]) > YAW_TOL for q in qs):
            return None
        vmax = np.array([self.desc.velocity_limits.get(n, 1.0) for n in self.names]) * 0.6
        prev, t, times = self.q(), 0.0, []
        for q, seg in zip(qs, speed_s):
            t += max(seg, float(np.max(np.abs(q[1:] - prev[1:]) / vmax)), 0.02)
            times.append(t)
            prev = q
        return qs[:, 1:], times

    async def move_path(self, Ts: np.ndarray, seg_times: Sequence[float], guard: Callable[[], bool] | None = None,
                        timeout: float = 30.0) -> str:
        """Track the palm poses ``Ts`` (base_footprint), ``seg_times[k]`` seconds at least per step."""
        path = self._path(Ts, seg_times)
        if path is None:
            return "unreachable"
        points, times = path
        h = self.robot.arm.follow_trajectory(self.names, points.tolist(), times)
        return await self.wait(h, timeout=times[-1] + timeout, guard=guard)

    async def move_path_whole_body(self, Ts: np.ndarray, seg_times: Sequence[float], timeout: float = 30.0) -> str:
        """Track the palm poses ``Ts`` (base_footprint now) with the arm *and* the base yaw theta1
        (4.2: the base yaw is the chain's first joint): the arm's joint trajectory and the base's
        timed turn in place start together. For motions with a sideways part the arm alone lacks
        (the arc of a lever about its pivot)."""
        qs, ok = self.kin.ik_path(Ts, seed=self.q(), max_step=0.35)
        if not ok:
            return "unreachable"
        vmax = np.array([self.desc.velocity_limits.get(n, 1.0) for n in self.names]) * 0.6
        prev, t, times = self.q(), 0.0, []
        for q, seg in zip(qs, seg_times):
            t += max(seg, float(np.max(np.abs(q[1:] - prev[1:]) / vmax)), abs(q[0] - prev[0]) / 0.3, 0.05)
            times.append(t)
            prev = q
        b0 = self.robot.base.pose
        arm = self.robot.arm.follow_trajectory(self.names, qs[:, 1:].tolist(), times)
        base = self.robot.base.follow_trajectory([b0.compose(Pose2D(0.0, 0.0, float(q[0]))) for q in qs], times)
        r = await self.wait(arm, timeout=times[-1] + timeout)
        await self.wait(base, timeout=5.0)
        return r

    async def line(self, T_goal: np.ndarray, speed: float = 0.1, guard: Callable[[], bool] | None = None,
                   step: float = 0.01) -> str:
        """A straight Cartesian line of the palm to ``T_goal`` (orientation slerped), ``speed`` m/s."""
        T0 = self.ee()
        d = float(np.linalg.norm(T_goal[:3, 3] - T0[:3, 3]))
        n = max(2, int(math.ceil(d / step)))
        rots = Slerp([0.0, 1.0], Rotation.from_matrix([T0[:3, :3], T_goal[:3, :3]]))(np.linspace(0, 1, n + 1)[1:])
        Ts = np.repeat(np.eye(4)[None], n, axis=0)
        Ts[:, :3, :3] = rots.as_matrix()
        Ts[:, :3, 3] = T0[:3, 3] + np.linspace(0, 1, n + 1)[1:, None] * (T_goal[:3, 3] - T0[:3, 3])
        return await self.move_path(Ts, [d / n / max(speed, 1e-3)] * n, guard)

    async def shift(self, delta: Sequence[float], speed: float = 0.1, guard: Callable[[], bool] | None = None) -> str:
        T = self.ee()
        T[:3, 3] += np.asarray(delta, float)
        return await self.line(T, speed, guard)

    # -- hand ----------------------------------------------------------------------------
    async def open_hand(self, angle: float | None = None) -> str:
        lo, hi = self.desc.gripper.command_range
        return await self.wait(self.robot.gripper.command(hi if angle is None else angle, 0.6), 5.0)

    async def close_hand(self, effort: float | None = None) -> str:
        return await self.wait(self.robot.gripper.apply_force(self.p.effort if effort is None else effort), 5.0)

    # -- base ----------------------------------------------------------------------------
    async def base_to(self, goal: Pose2D, timeout: float = 20.0, guard: Callable[[], bool] | None = None) -> str:
        if self.frozen is not None and guard is None:  # driven by odometry in the frozen frame
            return await self.base_odom_path([goal], timeout, tol=0.008)
        if self.frozen is not None:  # guarded: the goal relative to where the base is
            rel = _inverse(self.base_pose()).compose(goal)
            return await self.wait(self.robot.base.go_rel(rel.x, rel.y, rel.yaw), timeout, guard)
        return await self.wait(self.robot.base.go_abs(goal.x, goal.y, goal.yaw), timeout, guard)

    async def base_rel(self, dx: float, dy: float = 0.0, dyaw: float = 0.0, timeout: float = 20.0,
                       guard: Callable[[], bool] | None = None) -> str:
        g = self.base_pose().compose(Pose2D(dx, dy, dyaw))
        return await self.base_to(g, timeout, guard)

    def map_to_odom(self) -> Pose2D:
        """The map -> odom transform now (the localiser's estimate against the wheel odometry)."""
        return self.robot.base.odometry.compose(_inverse(self.robot.base.pose))

    async def base_odom_path(self, goals: Sequence[Pose2D], timeout: float = 40.0, tol: float = 0.03,
                             frozen: Pose2D | None = None) -> str:
        """Drive through ``map`` poses by wheel odometry alone, from the localiser's estimate at
        the start: a whole-body push (a door leaf swinging through the lidar's view) must not be
        thrown off by the localiser re-converging mid-motion. ``"collision"`` when the base is
        commanded but does not move for 1.5 s."""
        base = self.robot.base
        T = frozen if frozen is not None else (self.frozen if self.frozen is not None else self.map_to_odom())
        clock = self.sk.ctx.clock
        end = clock.now() + timeout
        vmax = min(0.25, float(self.desc.max_linear_speed))
        for k, g in enumerate(goals):
            goal = T.compose(g)
            last = len(goals) - 1 == k
            still_since = None
            prev = base.odometry
            while True:
                o = base.odometry
                dx, dy = goal.x - o.x, goal.y - o.y
                dist = math.hypot(dx, dy)
                dyaw = normalize_angle(goal.yaw - o.yaw)
                if dist < (tol if last else 0.12) and (abs(dyaw) < 0.02 or not last):
                    break
                if clock.now() > end:
                    base.stop()
                    return "timeout"
                c, s = math.cos(o.yaw), math.sin(o.yaw)
                v = min(vmax, 1.5 * dist)
                ux, uy = (dx / dist, dy / dist) if dist > 1e-6 else (0.0, 0.0)
                base.command_velocity(v * (c * ux + s * uy), v * (-s * ux + c * uy), max(-0.8, min(0.8, 2.0 * dyaw)))
                await self.sk.next_tick()
                moved = math.hypot(base.odometry.x - prev.x, base.odometry.y - prev.y) + abs(normalize_angle(base.odometry.yaw - prev.yaw))
                prev = base.odometry
                if moved < 0.002:
                    still_since = clock.now() if still_since is None else still_since
                    if clock.now() - still_since > 1.5:
                        base.stop()
                        return "collision"
                else:
                    still_since = None
        base.stop()
        return "done"

    def freeze(self) -> None:
        """From now on, poses are the localiser's estimate *now* carried on by wheel odometry.

        A whole-body motion next to a door is short and must be self-consistent; a localiser
        that re-converges mid-motion (a door leaf crossing the lidar's view, a map drawn with the
        door open) would move the frame under the arm. Captures are re-expressed in this frame
        (:meth:`local_image`) and base goals are driven by odometry."""
        self._frozen = self.map_to_odom()

    @property
    def frozen(self) -> Pose2D | None:
        return getattr(self, "_frozen", None)

    def local_image(self, image):  # type: ignore[no-untyped-def]
        """``image`` with its camera pose moved from the estimate's frame into the frozen frame."""
        if self.frozen is None:
            return image
        import dataclasses

        est, loc = self.robot.base.pose, self.base_pose()
        C = loc.compose(_inverse(est)).matrix()
        return dataclasses.replace(image, pose=C @ np.asarray(image.pose, float))

    def base_pose(self) -> Pose2D:
        if self.frozen is not None:
            return _inverse(self.frozen).compose(self.robot.base.odometry)
        return self.robot.base.pose

    def stop(self) -> None:
        """Brake the base and hold the arm where it is (a halted skill's first cleanup)."""
        self.robot.base.stop()
        if self.robot.arm.is_moving():
            self.robot.arm.move_to_joint_positions({n: float(v) for n, v in zip(self.names, self.q()[1:])})


def heading_to(base: Pose2D, p_map: Sequence[float]) -> float:
    return normalize_angle(math.atan2(p_map[1] - base.y, p_map[0] - base.x))


def _inverse(p: Pose2D) -> Pose2D:
    c, s = math.cos(p.yaw), math.sin(p.yaw)
    return Pose2D(-(c * p.x + s * p.y), -(-s * p.x + c * p.y), normalize_angle(-p.yaw))
