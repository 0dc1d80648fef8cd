"""Monte Carlo localisation with a likelihood-field lidar model (Thrun, Burgard, Fox, ch. 6, 8).

* **Motion model**: ``sample_motion_model_odometry`` (Probabilistic Robotics, table 5.6): the
  odometry increment is decomposed into rotation-translation-rotation and each part is perturbed
  with noise proportional to the motion (``alphas``), so the cloud spreads as the wheels slip. A
  holonomic base that slides sideways is handled the same way (the first rotation is towards the
  direction of travel).
* **Sensor model**: the likelihood field. The distance from every map cell to the nearest
  occupied cell is one Euclidean distance transform; a beam end point at distance ``d`` from the
  nearest obstacle has likelihood ``z_hit N(d; 0, sigma) + z_rand / range_max``. All particles x
  all (sub-sampled) beams are projected in one numpy expression and looked up in the field.
* **Resampling**: low-variance (systematic) resampling, only when the effective sample size falls
  below half the particles, and updates only after the base has moved a little (AMCL's
  ``update_min_d``/``update_min_a``), so a standing robot does not collapse its cloud.

``estimate()`` reports the weighted mean pose and its spread (standard deviations), which the
navigate skill watches to declare the localisation lost.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy import ndimage

from skills.navigation.grid import OccupancyGrid


def _wrap(a: np.ndarray | float) -> np.ndarray | float:
    return (np.asarray(a) + np.pi) % (2 * np.pi) - np.pi


@dataclass(frozen=True)
class PoseEstimate:
    x: float
    y: float
    yaw: float
    std_xy: float
    std_yaw: float


class MonteCarloLocalizer:
    """A particle filter over (x, y, yaw) in a known occupancy grid."""

    def __init__(self, grid: OccupancyGrid, particles: int = 600, sigma_hit: float = 0.06, z_hit: float = 0.9,
                 z_rand: float = 0.1, range_max: float = 10.0, beams: int = 120,
                 alphas: tuple[float, float, float, float] = (0.05, 0.01, 0.05, 0.01),
                 update_min_d: float = 0.03, update_min_a: float = 0.05, seed: int = 0) -> None:
        self.grid = grid
        self.n = particles
        self.alphas = alphas
        self.beams = beams
        self.update_min_d, self.update_min_a = update_min_d, update_min_a
        self.rng = np.random.default_rng(seed)
        occ = grid.data >= 50
        dist = ndimage.distance_transform_edt(~occ) * grid.resolution
        # log-likelihood of a beam end point per cell; outside the map counts as random noise only
        self._logp = np.log(z_hit * np.exp(-0.5 * (dist / sigma_hit) ** 2) + z_rand / range_max).astype(np.float32)
        self._logp_out = math.log(z_rand / range_max)
        self._free = grid.data == 0
        self.distance = dist
        self.p = np.zeros((particles, 3))
        self.w = np.full(particles, 1.0 / particles)
        self._last_odom: tuple[float, float, float] | None = None
        self._since_update = (0.0, 0.0)
        self._pending_update = True

    # -- set up ------------------------------------------------------------------------------
    def initialise(self, pose: tuple[float, float, float], std_xy: float = 0.1, std_yaw: float = 0.1) -> None:
        """Spread the particles around an initial guess (AMCL's ``initialpose``)."""
        self.p[:, 0] = pose[0] + self.rng.normal(0, std_xy, self.n)
        self.p[:, 1] = pose[1] + self.rng.normal(0, std_xy, self.n)
        self.p[:, 2] = _wrap(pose[2] + self.rng.normal(0, std_yaw, self.n))
        self.w[:] = 1.0 / self.n
        self._pending_update = True

    # -- motion ------------------------------------------------------------------------------
    def predict(self, odom: tuple[float, float, float]) -> None:
        """Move the particles by the odometry increment since the last call."""
        if self._last_odom is None:
            self._last_odom = odom
            return
        x0, y0, t0 = self._last_odom
        x1, y1, t1 = odom
        self._last_odom = odom
        dx, dy = x1 - x0, y1 - y0
        trans = math.hypot(dx, dy)
        rot1 = float(_wrap(math.atan2(dy, dx) - t0)) if trans > 1e-4 else 0.0
        rot2 = float(_wrap(t1 - t0 - rot1))
        if trans < 1e-6 and abs(rot2) < 1e-6:
            return
        # A holonomic base moving backwards or sideways: keep the first rotation small.
        if abs(rot1) > math.pi / 2:
            rot1 = float(_wrap(rot1 - math.pi))
            trans = -trans
            rot2 = float(_wrap(t1 - t0 - rot1))
        a1, a2, a3, a4 = self.alphas
        n = self.n
        r1 = rot1 - self.rng.normal(0, 1, n) * math.sqrt(a1 * rot1**2 + a2 * trans**2)
        tr = trans - self.rng.normal(0, 1, n) * math.sqrt(a3 * trans**2 + a4 * (rot1**2 + rot2**2))
        r2 = rot2 - self.rng.normal(0, 1, n) * math.sqrt(a1 * rot2**2 + a2 * trans**2)
        th = self.p[:, 2]
        self.p[:, 0] += tr * np.cos(th + r1)
        self.p[:, 1] += tr * np.sin(th + r1)
        self.p[:, 2] = _wrap(th + r1 + r2)
        d, a = self._since_update
        self._since_update = (d + abs(trans), a + abs(rot1) + abs(rot2))

    # -- sensing -----------------------------------------------------------------------------
    def update(self, ranges: np.ndarray, angles: np.ndarray, sensor_offset: tuple[float, float, float],
               force: bool = False) -> bool:
        """Weight the particles by a scan (sensor pose in the base frame); returns True if the
        filter updated (enough motion since the last update, or ``force``)."""
        d, a = self._since_update
        if not (force or self._pending_update or d >= self.update_min_d or a >= self.update_min_a):
            return False
        self._since_update = (0.0, 0.0)
        self._pending_update = False
        r = np.asarray(ranges, dtype=float)
        ang = np.asarray(angles, dtype=float)
        ok = np.flatnonzero(np.isfinite(r))
        if ok.size == 0:
            return False
        if ok.size > self.beams:
            ok = ok[np.linspace(0, ok.size - 1, self.beams).round().astype(int)]
        r, ang = r[ok], ang[ok]
        sx, sy, syaw = sensor_offset
        bx = sx + r * np.cos(ang + syaw)  # end points in the base frame
        by = sy + r * np.sin(ang + syaw)
        c, s = np.cos(self.p[:, 2])[:, None], np.sin(self.p[:, 2])[:, None]
        wx = self.p[:, 0:1] + c * bx[None, :] - s * by[None, :]
        wy = self.p[:, 1:2] + s * bx[None, :] + c * by[None, :]
        ox, oy, _ = self.grid.origin
        res = self.grid.resolution
        col = np.floor((wx - ox) / res).astype(np.int64)
        row = np.floor((wy - oy) / res).astype(np.int64)
        h, w = self._logp.shape
        inside = (row >= 0) & (row < h) & (col >= 0) & (col < w)
        lp = np.full(row.shape, self._logp_out, dtype=np.float64)
        lp[inside] = self._logp[row[inside], col[inside]]
        # Particles inside walls are impossible.
        pr, pc = self.grid.world_to_cell(self.p[:, 0], self.p[:, 1])
        pin = (pr >= 0) & (pr < h) & (pc >= 0) & (pc < w)
        possible = np.zeros(self.n, dtype=bool)
        possible[pin] = self._free[pr[pin], pc[pin]]
        # Tempered likelihood (beams are not independent): divide by a share of the beam count.
        loglik = lp.sum(axis=1) / max(1.0, r.size / 15.0)
        loglik[~possible] = -1e9
        logw = np.log(np.maximum(self.w, 1e-300)) + loglik
        logw -= logw.max()
        w = np.exp(logw)
        total = w.sum()
        self.w = w / total if total > 0 else np.full(self.n, 1.0 / self.n)
        if 1.0 / np.sum(self.w**2) < self.n / 2:
            self._resample()
        return True

    def _resample(self) -> None:
        """Low-variance resampling, plus a little roughening so the cloud never collapses."""
        positions = (self.rng.random() + np.arange(self.n)) / self.n
        idx = np.searchsorted(np.cumsum(self.w), positions)
        idx = np.minimum(idx, self.n - 1)
        self.p = self.p[idx]
        self.p[:, :2] += self.rng.normal(0, 0.004, (self.n, 2))
        self.p[:, 2] = _wrap(self.p[:, 2] + self.rng.normal(0, 0.004, self.n))
        self.w = np.full(self.n, 1.0 / self.n)

    # -- output ------------------------------------------------------------------------------
    def estimate(self) -> PoseEstimate:
        w = self.w
        x = float(np.sum(w * self.p[:, 0]))
        y = float(np.sum(w * self.p[:, 1]))
        yaw = math.atan2(float(np.sum(w * np.sin(self.p[:, 2]))), float(np.sum(w * np.cos(self.p[:, 2]))))
        var = float(np.sum(w * ((self.p[:, 0] - x) ** 2 + (self.p[:, 1] - y) ** 2)))
        dyaw = _wrap(self.p[:, 2] - yaw)
        return PoseEstimate(x, y, yaw, math.sqrt(var / 2), math.sqrt(float(np.sum(w * dyaw**2))))
