"""Line-of-sight smoothing of grid paths and the clearance-aware speed profile.

Smoothing is string pulling: from each anchor, the path jumps to the farthest later cell it can
see. "See" means the straight segment's supercover (every cell whose interior it crosses, found
from its crossings of the grid lines, vectorised) is traversable on the *inflated* grid, and its
smallest clearance is no less than the grid path's own along that stretch (or the comfort
distance), so a shortcut never trades the open space the visibility cost bought for length.

The speed profile (Paper 5.1: full speed where the home is open, slow in tight spaces) caps the
speed by clearance, slows into corners by the turn angle, and then enforces the acceleration
limit with a forward and a backward pass over the arc length (v^2 <= v0^2 + 2 a ds).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from skills.navigation.costmap import Costmap


def supercover(r0: float, c0: float, r1: float, c1: float) -> tuple[np.ndarray, np.ndarray]:
    """Cells (rows, cols) whose interior the segment between two points (in cell units) crosses."""
    dr, dc = r1 - r0, c1 - c0
    ts = [np.array([0.0, 1.0])]
    if dr:
        lo, hi = sorted((r0, r1))
        ks = np.arange(math.floor(lo) + 1, math.ceil(hi))
        ts.append((ks - r0) / dr)
    if dc:
        lo, hi = sorted((c0, c1))
        ks = np.arange(math.floor(lo) + 1, math.ceil(hi))
        ts.append((ks - c0) / dc)
    t = np.unique(np.concatenate(ts))
    mid = 0.5 * (t[:-1] + t[1:]) if t.size > 1 else np.array([0.0])
    return np.floor(r0 + dr * mid).astype(int), np.floor(c0 + dc * mid).astype(int)


def segment_clear(costmap: Costmap, a: tuple[int, int], b: tuple[int, int]) -> float:
    """Smallest clearance along the segment between cell centres ``a`` and ``b``; -1 if blocked."""
    rr, cc = supercover(a[0] + 0.5, a[1] + 0.5, b[0] + 0.5, b[1] + 0.5)
    h, w = costmap.traversable.shape
    if rr.min() < 0 or cc.min() < 0 or rr.max() >= h or cc.max() >= w:
        return -1.0
    if not costmap.traversable[rr, cc].all():
        return -1.0
    return float(costmap.clearance[rr, cc].min())


def smooth(cells: list[tuple[int, int]], costmap: Costmap, comfort: float = 1.0) -> list[tuple[int, int]]:
    """String-pull a grid path into straight segments (cell waypoints, first and last kept)."""
    if len(cells) <= 2:
        return list(cells)
    arr = np.asarray(cells)
    clear = costmap.clearance[arr[:, 0], arr[:, 1]]
    out = [cells[0]]
    i = 0
    n = len(cells)
    while i < n - 1:
        # Farthest visible j, scanning forwards with a doubling step and then backing off
        # (visibility along a path is not monotone, so accept only checked segments).
        best = i + 1
        step = 1
        j = i + 1
        while j < n:
            need = min(comfort + costmap.radius, float(clear[i : j + 1].min())) - 1e-9
            c = segment_clear(costmap, cells[i], cells[j])
            if c >= need:
                best = j
                j += step
                step *= 2
            else:
                break
        # refine between best and the failed j linearly
        hi = min(j, n - 1)
        for k in range(hi, best, -1):
            need = min(comfort + costmap.radius, float(clear[i : k + 1].min())) - 1e-9
            if segment_clear(costmap, cells[i], cells[k]) >= need:
                best = k
                break
        out.append(cells[best])
        i = best
    return out


@dataclass(frozen=True)
class SpeedProfile:
    """A path sampled every ``ds`` metres: positions (N x 2, world), arc length, speed (m/s)."""

    xy: np.ndarray
    s: np.ndarray
    v: np.ndarray

    @property
    def length(self) -> float:
        return float(self.s[-1]) if self.s.size else 0.0

    def duration(self) -> float:
        """Time to drive the profile (trapezoid rule on 1/v)."""
        if self.s.size < 2:
            return 0.0
        vm = np.maximum(0.5 * (self.v[1:] + self.v[:-1]), 1e-3)
        return float(np.sum(np.diff(self.s) / vm))


def speed_profile(waypoints_xy: np.ndarray, costmap: Costmap, v_max: float, a_max: float,
                  v_min: float = 0.05, full_speed_clearance: float = 0.6, ds: float = 0.05,
                  corner_speed: float | None = None) -> SpeedProfile:
    """Sample a polyline and give each sample the highest speed its clearance, corners and the
    acceleration limit allow; the profile starts and ends at rest."""
    pts = np.asarray(waypoints_xy, dtype=float)
    if len(pts) < 2:
        return SpeedProfile(pts.reshape(-1, 2), np.zeros(len(pts)), np.zeros(len(pts)))
    seg = np.diff(pts, axis=0)
    seglen = np.hypot(seg[:, 0], seg[:, 1])
    cum = np.concatenate([[0.0], np.cumsum(seglen)])
    n = max(2, int(math.ceil(cum[-1] / ds)) + 1)
    s = np.linspace(0.0, cum[-1], n)
    x = np.interp(s, cum, pts[:, 0])
    y = np.interp(s, cum, pts[:, 1])
    g = costmap.grid
    rows, cols = g.world_to_cell(x, y)
    margin = np.clip(costmap.clearance_at(rows, cols) - costmap.radius, 0.0, None)
    v = v_min + (v_max - v_min) * np.clip(margin / full_speed_clearance, 0.0, 1.0)
    # Corners: the speed at a waypoint falls with the heading change (cos law), spread by accel.
    if len(pts) > 2:
        h = np.arctan2(seg[:, 1], seg[:, 0])
        turn = np.abs((np.diff(h) + np.pi) % (2 * np.pi) - np.pi)
        cap = corner_speed if corner_speed is not None else v_max
        vc = np.maximum(v_min, cap * np.cos(np.minimum(turn, np.pi / 2)))
        idx = np.searchsorted(s, cum[1:-1])
        idx = np.clip(idx, 0, n - 1)
        v[idx] = np.minimum(v[idx], vc)
    v[0] = v[-1] = 0.0
    dss = np.diff(s)
    for i in range(1, n):
        v[i] = min(v[i], math.sqrt(v[i - 1] ** 2 + 2 * a_max * dss[i - 1]))
    for i in range(n - 2, -1, -1):
        v[i] = min(v[i], math.sqrt(v[i + 1] ** 2 + 2 * a_max * dss[i]))
    return SpeedProfile(np.column_stack([x, y]), s, v)
