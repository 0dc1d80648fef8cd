"""ICP-based SLAM for map building: the pose a scan is integrated at is the robot's own estimate.

Per scan (Paper section 5.1 plans this: "an iterative closest point (ICP)-based slam algorithm
that uses an incrementally updated ... map"):

1. **Prior** from dead reckoning: the wheel odometry's increment since the last scan
   (``robot.base.odometry``), its heading change fused with the IMU's yaw rate
   (``robot.imu``, gyro bias estimated while standing still at the start) by inverse-variance
   weighting, composed onto the last estimate.
2. **Correction**: point-to-line ICP of the scan against the occupied cells of the map built so
   far (:mod:`skills.navigation.scan_matching`), with the prior as a Gaussian; a match that
   finds too few partners or leaves a large residual is refused and the prior is kept.
3. **Mapping**: the scan is ray-cast into the log-odds grid from the corrected sensor pose.

The simulator's true pose is never read; the only absolute pose is the initial one the robot
is given (amcl's initial pose: the world's ``robot_start``), which fixes the map frame.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from skills.navigation.mapping import LogOddsMapper
from skills.navigation.scan_matching import IcpResult, MapTarget, icp

# Dead-reckoning error figures the fusion assumes (a typical wheeled base: 1 % of the rotation,
# 0.2 degrees per metre driven, 1 % of the distance) and the gyro's (the IMU noise model's white
# noise at the tick rate plus what is left of the bias after the calibration at rest).
ODOM_ROT_FRAC, ODOM_ROT_PER_M, ODOM_TRANS_FRAC = 0.01, math.radians(0.2), 0.01
GYRO_WHITE, GYRO_BIAS_LEFT = 1e-3, 3e-4  # rad/s


def _wrap(a: float) -> float:
    return (a + math.pi) % (2 * math.pi) - math.pi


def relative(a, b) -> tuple[float, float, float]:  # type: ignore[no-untyped-def]
    """``a^-1 * b`` of two poses with x, y, yaw: b seen from a."""
    c, s = math.cos(a.yaw), math.sin(a.yaw)
    dx, dy = b.x - a.x, b.y - a.y
    return c * dx + s * dy, -s * dx + c * dy, _wrap(b.yaw - a.yaw)


def compose(p: tuple[float, float, float], d: tuple[float, float, float]) -> tuple[float, float, float]:
    c, s = math.cos(p[2]), math.sin(p[2])
    return p[0] + c * d[0] - s * d[1], p[1] + s * d[0] + c * d[1], _wrap(p[2] + d[2])


@dataclass
class SlamStats:
    scans: int = 0
    matched: int = 0
    refused: int = 0
    corrections: list[float] = field(default_factory=list)
    """Per accepted match: how far ICP moved the prior (m)."""


class IcpSlam:
    """The pose tracker and mapper of ``homebot map build``."""

    def __init__(self, robot, mapper: LogOddsMapper, initial: tuple[float, float, float],  # type: ignore[no-untyped-def]
                 sensor_offset: tuple[float, float, float], beam_step: int = 2, rebuild_every: int = 5,
                 use_imu: bool = True, scan_matching: bool = True, target_free_side: bool = False) -> None:
        """``target_free_side``: match against the surfaces' free-side hit cells too
        (:meth:`LogOddsMapper.surface_points`), as the survey does."""
        self.robot, self.mapper = robot, mapper
        self.target_free_side = target_free_side
        self.pose = tuple(float(v) for v in initial)
        self.offset = sensor_offset
        self.beam_step, self.rebuild_every = beam_step, rebuild_every
        self.scan_matching = scan_matching
        self.imu = robot.imu if use_imu and _has(robot, "imu") else None
        self.gyro_bias = 0.0
        self._bias_samples: list[float] = []
        self._odom = robot.base.odometry
        self._target: MapTarget | None = None
        self._since_rebuild = 0
        self.stats = SlamStats()
        self.last: IcpResult | None = None

    # -- calibration ------------------------------------------------------------------------
    def calibrate_at_rest(self) -> None:
        """One gyro sample while the base stands still (the bias is their mean)."""
        if self.imu is not None:
            self._bias_samples.append(float(self.imu.yaw_rate))
            self.gyro_bias = float(np.mean(self._bias_samples))
        self._odom = self.robot.base.odometry

    # -- the per-scan step --------------------------------------------------------------------
    def predict(self, dt: float) -> tuple[float, float, float]:
        """The dead-reckoning prior of one tick of ``dt`` seconds: the odometry's increment, its
        heading change fused with the gyro's mean rate over the tick. Call after every tick."""
        odom = self.robot.base.odometry
        dx, dy, dth = relative(self._odom, odom)
        self._odom = odom
        if self.imu is not None and dt > 0:
            w = float(self.imu.yaw_rate) - self.gyro_bias
            d = math.hypot(dx, dy)
            var_o = (ODOM_ROT_FRAC * abs(dth) + ODOM_ROT_PER_M * d + 1e-5) ** 2
            var_g = (GYRO_WHITE**2 + GYRO_BIAS_LEFT**2) * dt * dt
            dth = (var_g * dth + var_o * (w * dt)) / (var_o + var_g)
        self.pose = compose(self.pose, (dx, dy, dth))
        return self.pose

    def sensor_pose(self, base: tuple[float, float, float] | None = None) -> tuple[float, float, float]:
        return compose(base if base is not None else self.pose, self.offset)

    def base_from_sensor(self, sensor: tuple[float, float, float]) -> tuple[float, float, float]:
        ox, oy, oth = self.offset
        th = _wrap(sensor[2] - oth)
        c, s = math.cos(th), math.sin(th)
        return sensor[0] - (c * ox - s * oy), sensor[1] - (s * ox + c * oy), th

    def update(self, scan) -> tuple[float, float, float]:  # type: ignore[no-untyped-def]
        """Correct the pose against the map so far, integrate the scan; returns the base pose.
        (:meth:`predict` runs after every tick, so no IMU sample is missed between scans.)"""
        ranges = np.asarray(scan.ranges, dtype=float)[:: self.beam_step]
        angles = np.asarray(scan.angles, dtype=float)[:: self.beam_step]
        ok = np.isfinite(ranges) & (ranges < self.mapper.max_range) & (ranges > scan.range_min)
        pts = np.column_stack([ranges[ok] * np.cos(angles[ok]), ranges[ok] * np.sin(angles[ok])])
        if not self.scan_matching:
            pass
        elif self._target is None or self._since_rebuild >= self.rebuild_every:
            self._target = MapTarget(self.mapper.surface_points(free_side=self.target_free_side))
            self._since_rebuild = 0
        self._since_rebuild += 1
        self.stats.scans += 1
        if self._target is not None and len(self._target) >= 50:
            prior = self.sensor_pose()
            res = icp(pts, self._target, prior)
            self.last = res
            if res.accepted:
                self.stats.matched += 1
                self.stats.corrections.append(math.hypot(res.pose[0] - prior[0], res.pose[1] - prior[1]))
                self.pose = self.base_from_sensor(res.pose)
            else:
                self.stats.refused += 1
        self.mapper.integrate(ranges, angles, self.sensor_pose())
        return self.pose


def _has(robot, part: str) -> bool:  # type: ignore[no-untyped-def]
    try:
        return bool(robot.has(part))
    except Exception:  # noqa: BLE001 - a test double without has(part) for this part
        return hasattr(robot, part)
