"""The robot's localisation service: what amcl is on the real HSR, run by the robot itself.

One :class:`Localiser` lives inside the robot for the robot's whole life (across missions and
tasks) and is stepped by the backend once per tick, after the tick's physics: it integrates the
wheel odometry (and the IMU's yaw rate when the robot has one) into the particle filter and
weighs the particles by a lidar scan whenever the base has moved enough (AMCL's
``update_min_d``/``update_min_a``), plus a few updates when the base comes to rest (they average
the scan noise where the robot stops, which is where arrival is judged), each few of them followed
by a scan-to-map refinement of the estimate with the scans taken at rest, and a consistency check
of the estimate against a scan every ``check_period`` seconds at rest. ``robot.base.pose`` is its
estimate; nothing in it reads the simulator's truth.

Lost and found: when the share of beams the map explains (seen from the estimate) stays below
``lost_consistency`` for ``lost_after`` seconds, or the cloud spreads beyond ``lost_std_xy``, the
estimate is declared lost and the service re-initialises globally (particles over the free
space, AMCL's ``global_localization``); it reports ``localising`` until the cloud has converged
again on a pose the scans agree with. A skill that sees the state turns the robot on the spot
(new views disambiguate) or reports ``localisation_lost``.

Without a map the service dead-reckons: the initial pose composed with the odometry since.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from robots.hal import LaserScan, LocalisationStatus, Pose2D, normalize_angle
from robots.localisation.grid import OccupancyGrid
from robots.localisation.mcl import MonteCarloLocalizer

TRACKING, LOCALISING, DEAD_RECKONING = "tracking", "localising", "dead_reckoning"


@dataclass(frozen=True)
class LocaliserConfig:
    """AMCL-style parameters (names after amcl's where it has one)."""

    particles: int = 600
    global_particles: int = 40000
    beams: int = 120  # amcl max_beams
    update_min_d: float = 0.03
    update_min_a: float = 0.05
    rest_updates: int = 10
    """Updates taken at rest after the base stops."""
    refine_at: tuple[int, ...] = (7, 4, 0)
    """After these rest updates (counted down) the estimate is refined against the map with the
    last ``refine_scans`` scans at rest (:meth:`MonteCarloLocalizer.refine`)."""
    refine_scans: int = 5
    check_period: float = 0.5
    """Seconds between consistency checks while standing."""
    lost_consistency: float = 0.55
    lost_after: float = 1.0
    lost_std_xy: float = 0.5
    converged_std_xy: float = 0.08
    converged_std_yaw: float = 0.08
    converged_consistency: float = 0.7
    converged_updates: int = 5


class Localiser:
    """Particle-filter localisation in a known map, fed by odometry, lidar and (optional) gyro."""

    def __init__(self, grid: OccupancyGrid | None, sensor_offset: tuple[float, float, float], seed: int = 0,
                 config: LocaliserConfig | None = None, odometry: Pose2D | None = None) -> None:
        """``odometry``: the odometry reading now, when the service starts on a running robot
        (the first ``step`` then integrates the motion since)."""
        self.cfg = config or LocaliserConfig()
        self.grid = grid
        self.offset = sensor_offset
        self.mcl = (MonteCarloLocalizer(grid, particles=self.cfg.particles, beams=self.cfg.beams, seed=seed,
                                        update_min_d=self.cfg.update_min_d, update_min_a=self.cfg.update_min_a)
                    if grid is not None else None)
        self.state = TRACKING if self.mcl is not None else DEAD_RECKONING
        self.consistency = 1.0
        self.stamp = 0.0
        self._pose = Pose2D()
        self._odom: Pose2D | None = None
        self._odom_at_init: Pose2D | None = None
        self._init_pose = Pose2D()
        self._last_t: float | None = None
        self._last_check = -math.inf
        self._low_since: float | None = None
        self._rest_left = 0
        self._moving = False
        self._converged = 0
        self.updates = 0
        self.relocalisations = 0
        self.refinements = 0
        self._rest_scans: list[tuple[np.ndarray, np.ndarray]] = []
        if odometry is not None:
            self._odom = self._odom_at_init = odometry
            if self.mcl is not None:
                self.mcl.predict((odometry.x, odometry.y, odometry.yaw))

    # -- commands (the HAL's set_initial_pose / global_localisation) --------------------------
    def set_initial_pose(self, pose: Pose2D, std_xy: float = 0.05, std_yaw: float = 0.05) -> None:
        """Start tracking from ``pose`` with the given doubt (amcl's ``/initialpose``)."""
        self._init_pose = pose
        self._odom_at_init = self._odom
        self._pose = pose
        self._low_since = None
        if self.mcl is not None:
            self.mcl.initialise((pose.x, pose.y, pose.yaw), std_xy, std_yaw)
            self.mcl.roughening = (0.004, 0.004)
            self.state = TRACKING
            self._rest_left = self.cfg.rest_updates
            self._rest_scans = []

    def global_localisation(self, keep_estimate: bool = False) -> None:
        """Forget the pose: particles over the whole free space (amcl's ``global_localization``).
        ``keep_estimate`` (the service's own recovery when the scans stop agreeing): a share of
        the cloud stays around the estimate (:meth:`MonteCarloLocalizer.initialise_global`)."""
        if self.mcl is None:
            return
        e = self.mcl.estimate()
        self.mcl.initialise_global(self.cfg.global_particles, keep=(e.x, e.y, e.yaw) if keep_estimate else None)
        self.mcl.roughening = (0.02, 0.02)
        self.state = LOCALISING
        self._converged = 0
        self._low_since = None

    # -- the tick -----------------------------------------------------------------------------
    def step(self, now: float, odometry: Pose2D, scan: Callable[[], LaserScan], yaw_rate: float | None = None) -> None:
        """Fuse this tick's odometry (and gyro), and a scan when one is due (``scan`` is called
        only then: a scan costs a ray cast)."""
        dt = 0.0 if self._last_t is None else max(0.0, now - self._last_t)
        self._last_t = now
        self.stamp = now
        moved = self._odom is not None and (abs(odometry.x - self._odom.x) > 1e-6 or abs(odometry.y - self._odom.y) > 1e-6
                                            or abs(normalize_angle(odometry.yaw - self._odom.yaw)) > 1e-6)
        first = self._odom is None
        self._odom = odometry
        if first and self._odom_at_init is None:
            self._odom_at_init = odometry
        if self._moving and not moved:
            self._rest_left = self.cfg.rest_updates  # just stopped: refine where we stand
            self._rest_scans = []
        self._moving = moved
        if self.mcl is None:
            self._dead_reckon()
            return
        mcl = self.mcl
        mcl.predict((odometry.x, odometry.y, odometry.yaw), None if yaw_rate is None else yaw_rate * dt)
        localising = self.state == LOCALISING
        rest = not moved and self._rest_left > 0
        check = now - self._last_check >= self.cfg.check_period
        if not (localising or mcl.update_due or rest or check):
            self._publish()
            return
        s = scan()
        if localising or mcl.update_due or rest:
            if mcl.update(s.ranges, s.angles, self.offset, force=localising or rest):
                self.updates += 1
            if rest:
                self._rest_left -= 1
                self._rest_scans = [*self._rest_scans[-(self.cfg.refine_scans - 1):], (s.ranges, s.angles)]
                if self.state == TRACKING and self._rest_left in self.cfg.refine_at:
                    if mcl.refine(self._rest_scans, self.offset) is not None:
                        self.refinements += 1
        self._last_check = now
        self.consistency = mcl.consistency(s.ranges, s.angles, self.offset)
        self._judge(now)
        self._publish()

    def _judge(self, now: float) -> None:
        e = self.mcl.estimate()  # type: ignore[union-attr]
        cfg = self.cfg
        if self.state == LOCALISING:
            ok = (self.mcl.n <= self.mcl.n_track and e.std_xy < cfg.converged_std_xy  # type: ignore[union-attr]
                  and e.std_yaw < cfg.converged_std_yaw and self.consistency >= cfg.converged_consistency)
            self._converged = self._converged + 1 if ok else 0
            if self._converged >= cfg.converged_updates:
                self.state = TRACKING
                self.mcl.roughening = (0.004, 0.004)  # type: ignore[union-attr]
                self._low_since = None
            return
        low = self.consistency < cfg.lost_consistency
        self._low_since = (self._low_since if self._low_since is not None else now) if low else None
        if e.std_xy > cfg.lost_std_xy or (self._low_since is not None and now - self._low_since >= cfg.lost_after):
            self.relocalisations += 1
            self.global_localisation(keep_estimate=True)

    def _dead_reckon(self) -> None:
        o0 = self._odom_at_init or Pose2D()
        o = self._odom or o0
        c, s = math.cos(-o0.yaw), math.sin(-o0.yaw)
        dx, dy = o.x - o0.x, o.y - o0.y
        rel = Pose2D(c * dx - s * dy, s * dx + c * dy, normalize_angle(o.yaw - o0.yaw))
        self._pose = self._init_pose.compose(rel)

    def _publish(self) -> None:
        e = self.mcl.estimate()  # type: ignore[union-attr]
        self._pose = Pose2D(e.x, e.y, e.yaw)

    # -- output -------------------------------------------------------------------------------
    @property
    def pose(self) -> Pose2D:
        """The estimate (the weighted mean of the particles)."""
        return self._pose

    @property
    def status(self) -> LocalisationStatus:
        if self.mcl is None:
            return LocalisationStatus(self._pose, math.nan, math.nan, DEAD_RECKONING, math.nan, self.stamp)
        e = self.mcl.estimate()
        return LocalisationStatus(self._pose, e.std_xy, e.std_yaw, self.state, self.consistency, self.stamp)

    def particles(self) -> np.ndarray:
        """The particle cloud (N x 3), for views and traces."""
        return self.mcl.p.copy() if self.mcl is not None else np.zeros((0, 3))


def sensor_offset_from(T: np.ndarray) -> tuple[float, float, float]:
    """(x, y, yaw) of a sensor mount given as a 4x4 transform in the base frame."""
    T = np.asarray(T, float)
    return float(T[0, 3]), float(T[1, 3]), math.atan2(float(T[1, 0]), float(T[0, 0]))
