"""The tick-driven navigation loop the skills run: plan, follow, re-plan, recover.

One :class:`Navigator` drives one robot on one map. ``start(goal)`` plans; each ``tick(now)``
reads the robot's pose (``robot.base.pose``: the estimate of the robot's own localisation
service, which runs across tasks; the navigator has no filter of its own and never sees the
truth) and the lidar, runs the path follower and commands the base. It never blocks and reads
time only from the ``now`` it is given.

Lost: when the robot's localiser reports ``localising`` (it found its estimate inconsistent with
the scans and re-initialised globally), the navigator stops and turns on the spot so the lidar
sweeps new views, up to ``relocalise_timeout`` seconds; once the localiser tracks again it plans
afresh from the new estimate. With ``relocalise=False``, or when the time runs out, it ends with
``localisation_lost``.

Outcomes: ``succeeded``, ``no_valid_path``, ``goal_occupied``, ``timeout``, ``localisation_lost``,
``blocked`` (re-planning and recovery exhausted, or the robot stopped outside the goal tolerance
by its own estimate: ``succeeded`` is never reported for an arrival that did not happen).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from skills.navigation.controller import FollowerConfig, PathFollower
from skills.navigation.grid import GoalError, OccupancyGrid
from skills.navigation.limits import BaseLimits
from skills.navigation.planner import NavPath, NavPlanner

RUNNING = "running"


class _Done:
    done = True


_DONE = _Done()
REJOIN_DISTANCE = 0.10
"""Off the goal by more than this after the final servo (by the estimate): plan and follow again."""
DOOR_WATCH_RANGE = 2.5
"""Metres: doors farther than this from the robot are not re-judged while driving (plan time still looks)."""
OUTCOMES = ("succeeded", "no_valid_path", "goal_occupied", "timeout", "localisation_lost", "blocked")


def _pose_tuple(p) -> tuple[float, float, float]:
    return float(p.x), float(p.y), float(p.yaw)


def sensor_offset(robot) -> tuple[float, float, float]:
    """The lidar's mount in the base frame (x, y, yaw), from one scan's frame relative to the base
    (both are posed from the same estimate, so the estimate cancels out)."""
    scan = robot.lidar.scan()
    base = robot.base.pose
    m = np.asarray(scan.pose, dtype=float)
    sx, sy = m[0, 3], m[1, 3]
    syaw = math.atan2(m[1, 0], m[0, 0])
    c, s = math.cos(base.yaw), math.sin(base.yaw)
    dx, dy = sx - base.x, sy - base.y
    return c * dx + s * dy, -s * dx + c * dy, (syaw - base.yaw + math.pi) % (2 * math.pi) - math.pi


@dataclass
class NavStats:
    """What a run did: for tests, traces and the benchmark."""

    replans: int = 0
    recoveries: int = 0
    relocalisations: int = 0
    std_xy: list[float] = field(default_factory=list)
    """The localiser's spread at every tick (what the robot knows of its own error)."""
    longest_stop: float = 0.0
    min_clearance: float = math.inf
    message: str = ""


class Navigator:
    def __init__(self, robot, grid: OccupancyGrid, limits: BaseLimits, mode: str = "visibility",
                 planner: NavPlanner | None = None, position_tolerance: float = 0.03,
                 yaw_tolerance: float = math.radians(3.0), timeout: float = 120.0, relocalise: bool = True,
                 relocalise_timeout: float = 30.0) -> None:
        self.robot = robot
        self.grid = grid
        self.lim = limits
        self.relocalise, self.relocalise_timeout = relocalise, relocalise_timeout
        self.planner = planner or NavPlanner(grid, limits.radius + 0.02, limits.max_linear_speed,
                                             limits.max_linear_acceleration, mode=mode)
        self.timeout = timeout
        self.pos_tol, self.yaw_tol = position_tolerance, yaw_tolerance
        self.stats = NavStats()
        self._lost_since: float | None = None
        self._offset: tuple[float, float, float] | None = None
        self.follower: PathFollower | None = None
        self.path: NavPath | None = None
        self._goal: tuple[float, float, float] | None = None
        self._t0 = 0.0
        self._last = None
        self._recover_until: float | None = None
        self._settle = 0
        self._final = None  # the base's go_abs handle for the last centimetres
        self._finals = 0
        self._rejoins = 0  # re-plans after arriving, when the estimate moved far while standing
        self._dist_occ: np.ndarray | None = None
        self._blocked: np.ndarray | None = None

    # -- pose --------------------------------------------------------------------------------
    def localise(self) -> tuple[float, float, float]:
        """The robot's pose estimate now (its localisation service's)."""
        return _pose_tuple(self.robot.base.pose)

    def status(self):  # type: ignore[no-untyped-def]
        """The localiser's status, or None for a base without one (a test double with a perfect pose)."""
        return getattr(self.robot.base, "localisation", None)

    def _points(self, scan, pose) -> np.ndarray:
        pts = scan.points() if hasattr(scan, "points") else np.zeros((0, 2))
        if self._offset is None:
            self._offset = sensor_offset(self.robot)
        ox, oy, oyaw = self._offset
        c0, s0 = math.cos(oyaw), math.sin(oyaw)
        bx = ox + c0 * pts[:, 0] - s0 * pts[:, 1]
        by = oy + s0 * pts[:, 0] + c0 * pts[:, 1]
        x, y, yaw = pose
        c, s = math.cos(yaw), math.sin(yaw)
        return np.column_stack([x + c * bx - s * by, y + s * bx + c * by])

    # -- run ---------------------------------------------------------------------------------
    def start(self, goal: tuple[float, float, float], now: float) -> str:
        """Plan to ``goal`` (x, y, yaw in radians); returns RUNNING or a failure outcome."""
        self._goal = goal
        self._t0 = now
        self._last = now
        pose = self.localise()
        return self._plan(pose, now)

    def _plan(self, pose, now: float, planner: NavPlanner | None = None) -> str:
        planner = planner or self.planner
        try:
            self.path = planner.plan((pose[0], pose[1]), (self._goal[0], self._goal[1]))
        except GoalError as exc:
            self.stats.message = exc.render()
            if exc.reference == "nav-goal-occupied" and "goal" in exc.message:
                return "goal_occupied"
            return "no_valid_path"
        if self._dist_occ is None:
            from scipy import ndimage

            self._dist_occ = ndimage.distance_transform_edt(self.grid.data < 50) * self.grid.resolution
        self.follower = PathFollower(self.path.profile, self._goal[2], self.lim, self._dist_occ,
                                     self.grid, FollowerConfig(goal_tolerance=self.pos_tol * 0.6,
                                                               yaw_tolerance=self.yaw_tol * 0.6))
        return RUNNING

    def tick(self, now: float) -> str:
        """One control cycle; returns RUNNING or an outcome (the base is stopped on an outcome)."""
        assert self._goal is not None, "start() first"
        dt = max(1e-3, now - (self._last if self._last is not None else now))
        self._last = now
        scan = self.robot.lidar.scan()
        pose = self.localise()
        st = self.status()
        if st is not None:
            self.stats.std_xy.append(float(st.std_xy))
            lost = self._lost(st, now)
            if lost is not None:
                return lost
        if now - self._t0 > self.timeout:
            return self._finish("timeout", f"not there after {self.timeout:.0f} s")
        if self._recover_until is not None:
            if now < self._recover_until:
                return RUNNING
            self._recover_until = None
            out = self._plan(pose, now)
            if out != RUNNING:
                return self._finish(out, self.stats.message)
        if self._final is not None:  # the last centimetres: the base controller has them
            return self._settle_at_goal(now)
        door = self._watch_doors(scan, pose, now)
        if door is not None:
            return door
        pts = self._points(scan, pose)
        fl = self.follower
        vx, vy, wz = fl.step(now, pose, pts, dt)
        self.stats.longest_stop = max(self.stats.longest_stop, fl.state.longest_stop)
        self.stats.min_clearance = min(self.stats.min_clearance, fl.state.min_clearance)
        st = fl.state.status
        if st == "arrived":
            return self._settle_at_goal(now)
        if st == "blocked":
            return self._replan_around(pts, pose, now)
        if st == "stuck":
            return self._recover(now)
        self.robot.base.command_velocity(vx, vy, wz)
        return RUNNING

    def _watch_doors(self, scan, pose, now: float) -> str | None:  # type: ignore[no-untyped-def]
        """The door layer on every tick's scan (costmap_2d updates its layers per sensor
        message, not per plan): a door on the current path that the lidar now sees shut stops
        the robot and re-plans at once -- another way round, or ``no_valid_path`` naming the
        door -- instead of driving up to the leaf and finding it blocked."""
        layer = getattr(self.planner, "layer", None)
        if layer is None or self.path is None or not hasattr(layer, "observe"):
            return None
        # only doors within the obstacle range (costmap_2d's obstacle_range, 2.5 m): seen from
        # farther, at a slant, an open leaf can pass for a shut one
        near = [st.door for st in layer.doors.values()
                if math.hypot((st.door.start[0] + st.door.end[0]) / 2 - pose[0],
                              (st.door.start[1] + st.door.end[1]) / 2 - pose[1]) <= DOOR_WATCH_RANGE]
        if not near:
            return None
        before = layer.version
        m = np.asarray(scan.pose, dtype=float)
        layer.observe(scan.ranges, scan.angles, (float(m[0, 3]), float(m[1, 3]), math.atan2(m[1, 0], m[0, 0])),
                      range_max=DOOR_WATCH_RANGE + 1.0, stamp=now)
        if layer.version == before:
            return None
        mask = layer.blocked_mask()
        if mask is None or not self.path.cells:
            return None
        rc = np.asarray(self.path.cells, dtype=int)
        if not mask[rc[:, 0], rc[:, 1]].any():
            return None
        self.robot.base.command_velocity(0.0, 0.0, 0.0)
        self.stats.replans += 1
        planner = self.planner.set_obstacles(self._blocked) if self._blocked is not None else None
        out = self._plan(pose, now, planner)
        return None if out == RUNNING else self._finish(out, self.stats.message)

    def _lost(self, st, now: float) -> str | None:  # type: ignore[no-untyped-def]
        """None while the localiser tracks; otherwise stop and turn to relocalise (RUNNING), or
        end with ``localisation_lost``."""
        if st.ok:
            if self._lost_since is not None:  # found again: plan afresh from the new estimate
                self._lost_since = None
                self._recover_until = now  # re-plans on this tick's recovery branch
            return None
        why = (f"the localiser lost the robot (scans {st.consistency:.0%} consistent with the map, "
               f"spread {st.std_xy:.2f} m)")
        if not self.relocalise:
            return self._finish("localisation_lost", why)
        if self._lost_since is None:
            self._lost_since = now
            self.stats.relocalisations += 1
        if now - self._lost_since > self.relocalise_timeout:
            return self._finish("localisation_lost", why + f"; not found again after {self.relocalise_timeout:.0f} s")
        self.robot.base.command_velocity(0.0, 0.0, 0.6)  # turn on the spot: the lidar sweeps new views
        return RUNNING

    def _settle_at_goal(self, now: float) -> str:
        """On the goal by the follower's tolerance: hand the last centimetres to the base
        controller (``go_abs`` servos the estimate to 1 cm / 0.6 deg), let the localiser take its
        updates at rest (they average the scan noise), then accept, or servo again (three times
        at most) if the refined estimate says the robot is off.

        Success is only ever reported inside the goal tolerance by the robot's own estimate. If
        the estimate moved far while standing (the localiser corrected a drift), ``go_abs`` --
        a straight line with no obstacle check -- is not the way there: plan and follow again
        from the new estimate (twice at most). Still outside the tolerance when the tries are
        used up: ``blocked``, with how far off the robot stopped."""
        base = self.robot.base
        if self.status() is None:
            base.command_velocity(0.0, 0.0, 0.0)
            return self._finish("succeeded", "")
        gx, gy, gyaw = self._goal
        if self._final is None:
            if not hasattr(base, "go_abs"):  # a base without a pose controller: stop where we are
                base.command_velocity(0.0, 0.0, 0.0)
                self._final = _DONE
            else:
                self._final = base.go_abs(gx, gy, gyaw, timeout=8.0)
            self._finals += 1
            self._settle = 0
            return RUNNING
        if not self._final.done:
            return RUNNING
        self._settle += 1
        if self._settle < 6:
            return RUNNING
        e = base.pose
        off = math.hypot(e.x - gx, e.y - gy)
        dyaw = abs((e.yaw - gyaw + math.pi) % (2 * math.pi) - math.pi)
        if off <= 0.012 and dyaw <= math.radians(1.0):
            return self._finish("succeeded", "")
        if off > max(REJOIN_DISTANCE, 3 * self.pos_tol):
            # far off by the (refined) estimate: drive there on a fresh plan, not a blind servo
            self._final, self._finals = None, 0
            self._rejoins += 1
            if self._rejoins > 2:
                return self._finish("blocked", self._off_message(off, dyaw, "after re-planning twice from where "
                                                                            "the robot stood"))
            out = self._plan((e.x, e.y, e.yaw), now)
            return out if out == RUNNING else self._finish(out, self.stats.message)
        if self._finals >= 3 or self._final is _DONE:
            if off <= self.pos_tol and dyaw <= self.yaw_tol:
                return self._finish("succeeded", "")
            why = "the base has no pose controller" if self._final is _DONE else "after 3 tries of the base's pose controller"
            return self._finish("blocked", self._off_message(off, dyaw, why))
        self._final = None  # the estimate moved while standing: servo onto the goal again
        return RUNNING

    def _off_message(self, off: float, dyaw: float, why: str) -> str:
        return (f"stopped {off:.2f} m and {math.degrees(dyaw):.1f} deg from the goal by the robot's estimate "
                f"(tolerance {self.pos_tol:.2f} m, {math.degrees(self.yaw_tol):.1f} deg) {why}")

    def _replan_around(self, pts: np.ndarray, pose, now: float) -> str:
        self.stats.replans += 1
        if self.stats.replans > 4:
            return self._finish("blocked", "the way stayed blocked after 4 re-plans")
        self.robot.base.command_velocity(0.0, 0.0, 0.0)
        near = pts[np.hypot(pts[:, 0] - pose[0], pts[:, 1] - pose[1]) < 2.0] if len(pts) else pts
        r, c = self.grid.world_to_cell(near[:, 0], near[:, 1]) if len(near) else (np.zeros(0, int), np.zeros(0, int))
        h, w = self.grid.shape
        ok = (r >= 0) & (r < h) & (c >= 0) & (c < w)
        # the blockages seen on this trip accumulate, so two blocked ways do not alternate
        if self._blocked is None:
            self._blocked = np.zeros(self.grid.shape, dtype=bool)
        r, c = r[ok], c[ok]
        # points the map explains (within 12 cm of a mapped obstacle) are not a new blockage
        explained = self._dist_occ[r, c] <= 0.12 if self._dist_occ is not None else self.grid.data[r, c] >= 50
        new = ~self._blocked[r, c] & ~explained
        if not new.any():
            # nothing the map lacks is in the way: the base itself is stuck, so recover
            self.stats.replans -= 1
            return self._recover(now)
        self._blocked[r, c] = True
        out = self._plan(pose, now, self.planner.set_obstacles(self._blocked))
        return out if out == RUNNING else self._finish(out, self.stats.message)

    def _recover(self, now: float) -> str:
        """Turn on the spot for two seconds (a round base cannot hit anything turning in place;
        the laser sweeps what was behind it) and plan again from where the robot is."""
        self.stats.recoveries += 1
        if self.stats.recoveries > 3:
            return self._finish("blocked", "stuck after 3 recoveries")
        self.robot.base.command_velocity(0.0, 0.0, 0.8)
        self._recover_until = now + 2.0
        return RUNNING

    def _finish(self, outcome: str, message: str) -> str:
        self.stats.message = message
        self.halt()
        return outcome

    def halt(self) -> None:
        try:
            self.robot.base.command_velocity(0.0, 0.0, 0.0)
        finally:
            try:
                self.robot.base.stop()
            except Exception:  # noqa: BLE001 - a backend without stop(): the zero twist holds it
                pass
