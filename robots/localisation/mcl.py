"""Monte Carlo localisation with a likelihood-field lidar model (Thrun, Burgard, Fox, ch. 6, 8).

* **Motion model**: ``sample_motion_model_odometry`` (Probabilistic Robotics, table 5.6): the
  odometry increment is decomposed into rotation-translation-rotation and each part is perturbed
  with noise proportional to the motion (``alphas``), so the cloud spreads as the wheels slip. A
  holonomic base that slides sideways is handled the same way (the first rotation is towards the
  direction of travel). With a gyro, the heading change comes from the integrated yaw rate
  instead of the wheels (wheel slip turns a mecanum base; a gyro does not slip) with a smaller
  rotational noise, as ``robot_localization``'s EKF fuses them before amcl on the real HSR.
* **Sensor model**: the likelihood field. The distance from every map cell to the nearest
  occupied cell is one Euclidean distance transform; a beam end point at distance ``d`` from the
  nearest obstacle has likelihood ``z_hit N(d; 0, sigma) + z_rand / range_max``. All particles x
  all (sub-sampled) beams are projected in one numpy expression and looked up in the field.
* **Resampling**: low-variance (systematic) resampling, only when the effective sample size falls
  below half the particles, and updates only after the base has moved a little (AMCL's
  ``update_min_d``/``update_min_a``), so a standing robot does not collapse its cloud.
* **Global localisation** (AMCL's ``global_localization`` service): particles drawn uniformly
  over the free space with uniform headings; the first scan weighs a large cloud, which is then
  resampled down to a working size.
* **Scan consistency**: of the beams the map can judge, the share whose end points, seen from the
  estimate, fall within ``inlier_dist`` of a mapped obstacle; beams into unknown space count
  neither way, rays through a mapped wall count fully against, beams ending short in free space
  half (:meth:`MonteCarloLocalizer.consistency`). It stays high while tracking, also facing a
  corner the map never saw, and collapses when the robot is somewhere else than it believes
  (kidnapped, or started from a wrong initial pose).

``estimate()`` reports the weighted mean pose and its spread (standard deviations).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy import ndimage

from robots.localisation.grid import OccupancyGrid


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
                 update_min_d: float = 0.03, update_min_a: float = 0.05, seed: int = 0,
                 inlier_dist: float | None = None, clearance: float = 0.15) -> None:
        self.grid = grid
        self.n = particles
        self.n_track = particles
        self.alphas = alphas
        self.beams = beams
        self.update_min_d, self.update_min_a = update_min_d, update_min_a
        # how near a mapped surface a beam must end to be explained (consistency): 15 cm on a 5 cm
        # map (its surfaces are up to half a cell off, more where its SLAM shifted a room), 10 cm
        # on a fine layer of measured surfaces (map survey), whose surfaces are within a
        # centimetre: a tracking robot's scans still read 0.89 or more there (HSR tour, 5608
        # checks), and a wrong pose gets fewer beams explained by a surface that happens to pass
        # nearby (a kidnapped robot's scan at the wrong pose: 0.24-0.36 instead of 0.41-0.45)
        self.inlier_dist = inlier_dist if inlier_dist is not None else (0.10 if grid.resolution <= 0.02 else 0.15)
        self.rng = np.random.default_rng(seed)
        occ = grid.data >= 50
        self._occ = occ
        dist = ndimage.distance_transform_edt(~occ) * grid.resolution
        # log-likelihood of a beam end point per cell; outside the map counts as random noise only
        self._logp = np.log(z_hit * np.exp(-0.5 * (dist / sigma_hit) ** 2) + z_rand / range_max).astype(np.float32)
        self._logp_out = math.log(z_rand / range_max)
        self._free = grid.data == 0
        # where a robot can stand: free and clear of obstacles (global samples are drawn here)
        self._standable = self._free & (dist >= clearance)
        self.distance = dist
        self.p = np.zeros((particles, 3))
        self.w = np.full(particles, 1.0 / particles)
        self._last_odom: tuple[float, float, float] | None = None
        self._since_update = (0.0, 0.0)
        self._pending_update = True
        self.roughening = (0.004, 0.004)

    # -- set up ------------------------------------------------------------------------------
    def initialise(self, pose: tuple[float, float, float], std_xy: float = 0.1, std_yaw: float = 0.1) -> None:
        """Spread the particles around an initial guess (AMCL's ``initialpose``)."""
        self._resize(self.n_track)
        self.p[:, 0] = pose[0] + self.rng.normal(0, std_xy, self.n)
        self.p[:, 1] = pose[1] + self.rng.normal(0, std_xy, self.n)
        self.p[:, 2] = _wrap(pose[2] + self.rng.normal(0, std_yaw, self.n))
        self.w[:] = 1.0 / self.n
        self._pending_update = True

    def initialise_global(self, particles: int = 40000, keep: tuple[float, float, float] | None = None,
                          keep_share: float = 0.1, keep_std: tuple[float, float] = (0.25, 0.25)) -> None:
        """Particles uniformly over the free space the robot fits in, headings uniform (AMCL's
        ``global_localization``); the next update weighs them all.

        ``keep``: the pose believed until now. A share ``keep_share`` of the cloud is drawn
        around it (``keep_std`` metres, radians) instead, as augmented MCL keeps its old particles
        beside the random ones it injects (Thrun, Burgard, Fox, table 8.3): if the robot was not
        really moved (a view the map explains badly, a crowd), the old pose wins the first
        updates; if it was kidnapped, the old pose explains nothing and the uniform part wins."""
        rows, cols = np.nonzero(self._standable if self._standable.any() else self._free)
        if rows.size == 0:
            raise ValueError("the map has no free space to localise in")
        self._resize(particles)
        pick = self.rng.integers(0, rows.size, self.n)
        res = self.grid.resolution
        x, y = self.grid.cell_to_world(rows[pick], cols[pick])
        self.p[:, 0] = x + self.rng.uniform(-0.5, 0.5, self.n) * res
        self.p[:, 1] = y + self.rng.uniform(-0.5, 0.5, self.n) * res
        self.p[:, 2] = self.rng.uniform(-math.pi, math.pi, self.n)
        if keep is not None:
            k = int(round(keep_share * self.n))
            self.p[:k, 0] = keep[0] + self.rng.normal(0, keep_std[0], k)
            self.p[:k, 1] = keep[1] + self.rng.normal(0, keep_std[0], k)
            self.p[:k, 2] = _wrap(keep[2] + self.rng.normal(0, keep_std[1], k))
        self.w[:] = 1.0 / self.n
        self._pending_update = True

    def _resize(self, n: int) -> None:
        if n != self.n:
            self.n = n
            self.p = np.zeros((n, 3))
            self.w = np.full(n, 1.0 / n)

    # -- motion ------------------------------------------------------------------------------
    def predict(self, odom: tuple[float, float, float], yaw_increment: float | None = None) -> None:
        """Move the particles by the odometry increment since the last call; ``yaw_increment``
        (rad, the gyro's integrated yaw rate over the same interval) replaces the wheels' heading
        change when given."""
        if self._last_odom is None:
            self._last_odom = odom
            return
        x0, y0, t0 = self._last_odom
        x1, y1, t1 = odom
        self._last_odom = odom
        dx, dy = x1 - x0, y1 - y0
        trans = math.hypot(dx, dy)
        dth = float(_wrap(t1 - t0)) if yaw_increment is None else float(yaw_increment)
        rot1 = float(_wrap(math.atan2(dy, dx) - t0)) if trans > 1e-4 else 0.0
        rot2 = float(_wrap(dth - rot1))
        if trans < 1e-6 and abs(rot2) < 1e-6:
            return
        # A holonomic base moving backwards or sideways: keep the first rotation small.
        if abs(rot1) > math.pi / 2:
            rot1 = float(_wrap(rot1 - math.pi))
            trans = -trans
            rot2 = float(_wrap(dth - rot1))
        a1, a2, a3, a4 = self.alphas
        if yaw_increment is not None:
            a1 *= 0.2  # the gyro's heading is far better than the wheels'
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

    def reset_odometry(self) -> None:
        """Forget the last odometry reading (the next ``predict`` only records its reference)."""
        self._last_odom = None

    @property
    def update_due(self) -> bool:
        """Has the base moved enough since the last update (or is one pending after a reset)?"""
        d, a = self._since_update
        return self._pending_update or d >= self.update_min_d or a >= self.update_min_a

    # -- sensing -----------------------------------------------------------------------------
    def _beams(self, ranges: np.ndarray, angles: np.ndarray, sensor_offset: tuple[float, float, float],
               beams: int) -> tuple[np.ndarray, np.ndarray]:
        """Up to ``beams`` finite beam end points in the base frame (x, y)."""
        r = np.asarray(ranges, dtype=float)
        ang = np.asarray(angles, dtype=float)
        ok = np.flatnonzero(np.isfinite(r))
        if ok.size > beams:
            ok = ok[np.linspace(0, ok.size - 1, beams).round().astype(int)]
        r, ang = r[ok], ang[ok]
        sx, sy, syaw = sensor_offset
        return sx + r * np.cos(ang + syaw), sy + r * np.sin(ang + syaw)

    def _cells(self, poses: np.ndarray, bx: np.ndarray, by: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        c, s = np.cos(poses[:, 2])[:, None], np.sin(poses[:, 2])[:, None]
        wx = poses[:, 0:1] + c * bx[None, :] - s * by[None, :]
        wy = poses[:, 1:2] + s * bx[None, :] + c * by[None, :]
        ox, oy, _ = self.grid.origin
        res = self.grid.resolution
        col = np.floor((wx - ox) / res).astype(np.int64)
        row = np.floor((wy - oy) / res).astype(np.int64)
        h, w = self._logp.shape
        inside = (row >= 0) & (row < h) & (col >= 0) & (col < w)
        return row, col, inside

    def _field(self, poses: np.ndarray, bx: np.ndarray, by: np.ndarray, fine: bool) -> np.ndarray:
        """Log-likelihood of every beam end point (particles x beams): nearest cell, or bilinear
        between the four cell centres around the point (``fine``)."""
        if not fine:
            row, col, inside = self._cells(poses, bx, by)
            lp = np.full(row.shape, self._logp_out, dtype=np.float64)
            lp[inside] = self._logp[row[inside], col[inside]]
            return lp
        c, s = np.cos(poses[:, 2])[:, None], np.sin(poses[:, 2])[:, None]
        ox, oy, _ = self.grid.origin
        res = self.grid.resolution
        u = (poses[:, 0:1] + c * bx[None, :] - s * by[None, :] - ox) / res - 0.5  # in cell-centre units
        v = (poses[:, 1:2] + s * bx[None, :] + c * by[None, :] - oy) / res - 0.5
        h, w = self._logp.shape
        inside = (u >= 0) & (u < w - 1) & (v >= 0) & (v < h - 1)
        lp = np.full(u.shape, self._logp_out, dtype=np.float64)
        ui, vi = u[inside], v[inside]
        c0, r0 = ui.astype(np.int64), vi.astype(np.int64)
        fu, fv = ui - c0, vi - r0
        f = self._logp
        lp[inside] = ((1 - fv) * ((1 - fu) * f[r0, c0] + fu * f[r0, c0 + 1])
                      + fv * ((1 - fu) * f[r0 + 1, c0] + fu * f[r0 + 1, c0 + 1]))
        return lp

    def update(self, ranges: np.ndarray, angles: np.ndarray, sensor_offset: tuple[float, float, float],
               force: bool = False) -> bool:
        """Weight the particles by a scan (sensor pose in the base frame); returns True if the
        filter updated (enough motion since the last update, or ``force``)."""
        if not (force or self.update_due):
            return False
        self._since_update = (0.0, 0.0)
        self._pending_update = False
        # a large (global) cloud is weighed with fewer beams: the first scan only has to tell
        # the plausible places from the rest
        beams = self.beams if self.n <= 4 * self.n_track else max(24, self.beams // 4)
        bx, by = self._beams(ranges, angles, sensor_offset, beams)
        if bx.size == 0:
            return False
        loglik = np.empty(self.n)
        h, w = self._logp.shape
        chunk = max(1, 400000 // bx.size)
        fine = self.n <= 4 * self.n_track  # tracking: interpolate the field (no half-cell bias)
        for k in range(0, self.n, chunk):
            lp = self._field(self.p[k : k + chunk], bx, by, fine)
            # Tempered likelihood (beams are not independent): divide by a share of the beam count.
            loglik[k : k + chunk] = lp.sum(axis=1) / max(1.0, bx.size / 15.0)
        # Particles inside walls are impossible.
        pr, pc = self.grid.world_to_cell(self.p[:, 0], self.p[:, 1])
        pin = (pr >= 0) & (pr < h) & (pc >= 0) & (pc < w)
        possible = np.zeros(self.n, dtype=bool)
        possible[pin] = self._free[pr[pin], pc[pin]]
        loglik[~possible] = -1e9
        logw = np.log(np.maximum(self.w, 1e-300)) + loglik
        logw -= logw.max()
        w = np.exp(logw)
        total = w.sum()
        self.w = w / total if total > 0 else np.full(self.n, 1.0 / self.n)
        if self.n > self.n_track or 1.0 / np.sum(self.w**2) < self.n / 2:
            # a global cloud shrinks by half per update, not faster: several views (the robot turns)
            # must agree before it is down to a tracking cloud on one place
            self._resample(min(self.n, max(self.n_track, self.n // 2)) if self.n > self.n_track else self.n)
        return True

    def consistency(self, ranges: np.ndarray, angles: np.ndarray, sensor_offset: tuple[float, float, float],
                    pose: tuple[float, float, float] | None = None) -> float:
        """How far the scan, seen from ``pose`` (default: the estimate), agrees with the map (0..1).

        Each beam is one of:

        * **explained**: its end point lies within ``inlier_dist`` of a mapped obstacle;
        * **contradicting**: its ray crosses a mapped obstacle more than ``inlier_dist`` before its
          end (the laser saw through a wall the map has: the robot is not where it believes);
        * **short**: it ends in mapped free space away from any obstacle: something the map does
          not have stands there (a person, a chair moved, an open door leaf) or the pose is wrong,
          so it counts half against the estimate;
        * **unmapped**: it ends in unknown space (or off the map) without crossing a mapped
          obstacle: the map says nothing there (the room's corner the builder never saw, the view
          out of an open door), so it counts neither way.

        The measure is explained / (explained + contradicting + short / 2); 1.0 when fewer than
        ten beams count (nothing to judge by). A tracking robot facing unmapped space keeps a
        high value; a kidnapped one sees its rays cross walls and end in free space."""
        bx, by = self._beams(ranges, angles, sensor_offset, self.beams)
        if bx.size == 0:
            return 1.0
        if pose is None:
            e = self.estimate()
            pose = (e.x, e.y, e.yaw)
        row, col, inside = self._cells(np.array([pose], float), bx, by)
        row, col, inside = row[0], col[0], inside[0]
        d = np.full(row.shape, np.inf)
        d[inside] = self.distance[row[inside], col[inside]]
        explained = d <= self.inlier_dist
        known = np.zeros(row.shape, dtype=bool)
        known[inside] = self.grid.data[row[inside], col[inside]] != -1
        through = self._crosses_obstacle(pose, sensor_offset, bx, by)
        contradicting = ~explained & through
        short = ~explained & ~through & known
        counted = int(explained.sum() + contradicting.sum() + short.sum())
        if counted < 10:
            return 1.0
        return float(explained.sum() / (explained.sum() + contradicting.sum() + 0.5 * short.sum()))

    def _crosses_obstacle(self, pose: tuple[float, float, float], sensor_offset: tuple[float, float, float],
                          bx: np.ndarray, by: np.ndarray) -> np.ndarray:
        """Per beam (end points ``bx, by`` in the base frame): does the ray from the sensor pass
        through a mapped obstacle more than ``inlier_dist`` before its end point?"""
        x, y, th = pose
        c, s = math.cos(th), math.sin(th)
        sx, sy = x + c * sensor_offset[0] - s * sensor_offset[1], y + s * sensor_offset[0] + c * sensor_offset[1]
        ex, ey = x + c * bx - s * by, y + s * bx + c * by
        length = np.hypot(ex - sx, ey - sy)
        reach = length - self.inlier_dist
        step = 0.5 * self.grid.resolution
        m = int(np.ceil(max(float(reach.max(initial=0.0)), 0.0) / step)) + 1
        t = np.arange(m) * step
        frac = t[None, :] / np.maximum(length[:, None], 1e-9)
        px = sx + frac * (ex - sx)[:, None]
        py = sy + frac * (ey - sy)[:, None]
        valid = t[None, :] < reach[:, None]
        ox, oy, _ = self.grid.origin
        res = self.grid.resolution
        col = np.floor((px - ox) / res).astype(np.int64)
        row = np.floor((py - oy) / res).astype(np.int64)
        h, w = self._occ.shape
        ok = valid & (row >= 0) & (row < h) & (col >= 0) & (col < w)
        hit = np.zeros(px.shape, dtype=bool)
        # within 1.2 cm of a surface (at least the occupied cell itself): a fine map's surfaces are
        # one-pixel lines a ray sampled every half pixel can cross diagonally between samples
        hit[ok] = self.distance[row[ok], col[ok]] <= max(0.5 * res, 0.012)
        return hit.any(axis=1)

    def refine(self, scans: list[tuple[np.ndarray, np.ndarray]], sensor_offset: tuple[float, float, float],
               beams: int = 360, max_shift: float = 0.05, max_turn: float = math.radians(2.0)) -> tuple[float, float, float] | None:
        """Scan-to-map refinement at rest: the pose that maximises the likelihood field of every
        beam of ``scans`` (taken standing still), by a pattern search from the estimate (1 cm and
        0.3 degrees, halved down to 1 mm and 0.02 degrees), and the cloud moved onto it.

        The particle mean at rest carries the filter's own noise (a few hundred particles,
        tempered weights, roughening); the maximum of the likelihood of a few full scans does
        not, so a robot standing at a goal knows where it stands to the map's accuracy. A
        refinement farther than ``max_shift`` / ``max_turn`` from the estimate is refused (None):
        a standing robot's cloud does not move that far, the search found another fit."""
        if not scans:
            return None
        pts = [self._beams(r, a, sensor_offset, beams) for r, a in scans]
        bx = np.concatenate([p[0] for p in pts])
        by = np.concatenate([p[1] for p in pts])
        if bx.size < 30:
            return None
        e = self.estimate()
        best = np.array([e.x, e.y, e.yaw])

        def score(poses: np.ndarray) -> np.ndarray:
            return self._field(poses, bx, by, True).sum(axis=1)

        cur = float(score(best[None, :])[0])
        step = np.array([0.01, 0.01, math.radians(0.3)])
        offs = np.array([(i, j, k) for i in (-1, 0, 1) for j in (-1, 0, 1) for k in (-1, 0, 1) if (i, j, k) != (0, 0, 0)],
                        dtype=float)
        for _ in range(60):
            cand = best[None, :] + offs * step[None, :]
            sc = score(cand)
            i = int(np.argmax(sc))
            if sc[i] > cur + 1e-9:
                best, cur = cand[i], float(sc[i])
                continue
            if step[0] <= 0.001:
                break
            step = step / 2
        dx, dy, dth = best[0] - e.x, best[1] - e.y, float(_wrap(best[2] - e.yaw))
        if math.hypot(dx, dy) > max_shift or abs(dth) > max_turn:
            return None
        self.p[:, 0] += dx
        self.p[:, 1] += dy
        self.p[:, 2] = _wrap(self.p[:, 2] + dth)
        return float(best[0]), float(best[1]), float(_wrap(best[2]))

    def _resample(self, n: int | None = None) -> None:
        """Low-variance resampling (to ``n`` particles), plus a little roughening so the cloud
        never collapses."""
        n = self.n if n is None else n
        positions = (self.rng.random() + np.arange(n)) / n
        idx = np.searchsorted(np.cumsum(self.w), positions)
        idx = np.minimum(idx, self.n - 1)
        self.p = self.p[idx]
        self.n = n
        sxy, syaw = self.roughening
        self.p[:, :2] += self.rng.normal(0, sxy, (n, 2))
        self.p[:, 2] = _wrap(self.p[:, 2] + self.rng.normal(0, syaw, n))
        self.w = np.full(n, 1.0 / n)

    # -- output ------------------------------------------------------------------------------
    def estimate(self) -> PoseEstimate:
        w = self.w
        x = float(np.sum(w * self.p[:, 0]))
        y = float(np.sum(w * self.p[:, 1]))
        yaw = math.atan2(float(np.sum(w * np.sin(self.p[:, 2]))), float(np.sum(w * np.cos(self.p[:, 2]))))
        var = float(np.sum(w * ((self.p[:, 0] - x) ** 2 + (self.p[:, 1] - y) ** 2)))
        dyaw = _wrap(self.p[:, 2] - yaw)
        return PoseEstimate(x, y, yaw, math.sqrt(var / 2), math.sqrt(float(np.sum(w * dyaw**2))))
