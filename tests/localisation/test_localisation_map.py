"""The localisation map of ``homebot map build``: surfaces where the laser measured them.

A 5 cm occupancy grid puts a wall near a cell boundary into the cell(s) its noisy hits fell in,
and a likelihood field on it peaks at cell centres up to 2.5 cm off the wall, the same for
every beam; the fine map of mean hit points keeps the wall where it was measured, and the
filter's likelihood peaks within half a centimetre of the true pose."""

from __future__ import annotations

import math

import numpy as np

from robots.localisation.maps import (
    load_localisation_map,
    localisation_map_path,
    save_localisation_map,
    save_map,
)
from robots.localisation.mcl import MonteCarloLocalizer
from skills.navigation.explore import crop_to_known
from skills.navigation.grid import OCCUPIED
from skills.navigation.mapping import LogOddsMapper, surface_grid

ROOM = (-1.496, -0.996, 1.504, 1.004)
"""Walls 4 mm past 5 cm cell boundaries (the mapper's origin is (-2, -2)), all to the north-east:
the coarse map marks the cells they are in, whose centres lie 2.1 cm further north-east."""


def _scan(x: float, y: float, yaw: float, rng, n: int = 360) -> tuple[np.ndarray, np.ndarray]:
    """Ranges of a lidar at (x, y, yaw) inside the rectangular room, 13 mm range noise."""
    ang = np.linspace(-math.pi, math.pi, n, endpoint=False)
    a = ang + yaw
    c, s = np.cos(a), np.sin(a)
    with np.errstate(divide="ignore"):
        tx = np.where(c > 0, (ROOM[2] - x) / c, (ROOM[0] - x) / c)
        ty = np.where(s > 0, (ROOM[3] - y) / s, (ROOM[1] - y) / s)
    r = np.minimum(np.abs(tx), np.abs(ty))
    return r + rng.normal(0, 0.013, n), ang


def _built(rng):
    m = LogOddsMapper(-2, -2, 2, 2, 0.05)
    for k in range(12):
        px, py = -0.8 + 0.15 * k, -0.3 + 0.05 * k
        r, a = _scan(px, py, 0.3 * k, rng)
        m.integrate(r, a, (px, py, 0.3 * k))
    return m, crop_to_known(m.grid())


def _peak(grid, scan, truth) -> tuple[float, float]:
    mcl = MonteCarloLocalizer(grid)
    d = np.arange(-0.06, 0.0601, 0.0025)
    X, Y = np.meshgrid(d, d, indexing="ij")
    poses = np.column_stack([truth[0] + X.ravel(), truth[1] + Y.ravel(), np.full(X.size, truth[2])])
    bx, by = mcl._beams(scan[0], scan[1], (0.0, 0.0, 0.0), 120)
    i = int(np.argmax(mcl._field(poses, bx, by, True).sum(axis=1)))
    return float(X.ravel()[i]), float(Y.ravel()[i])


def test_walls_on_cell_boundaries_stay_where_they_were_measured(tmp_path):
    rng = np.random.default_rng(0)
    mapper, grid = _built(rng)
    fine = surface_grid(mapper, grid)
    assert fine.resolution == 0.01 and fine.shape == (grid.shape[0] * 5, grid.shape[1] * 5)
    # the north wall (y = 1.004): the 5 cm map's cells are centred 2.1 cm north of it
    xs, ys = grid.cell_to_world(*np.nonzero(grid.data == OCCUPIED))
    north = (np.abs(ys - 1.0) < 0.06) & (np.abs(xs) < 1.3)
    assert abs(float(np.median(ys[north])) - 1.025) < 1e-6
    fx, fy = fine.cell_to_world(*np.nonzero(fine.data == OCCUPIED))
    on = (np.abs(fy - 1.0) < 0.04) & (np.abs(fx) < 1.3)
    assert abs(float(np.mean(fy[on])) - 1.004) < 0.006
    # the filter's likelihood, for scans from poses the map was not built from
    worst_fine, worst_coarse = 0.0, 0.0
    for truth in [(0.31, 0.22, 0.4), (-0.62, -0.41, 2.0), (0.9, 0.5, -1.2)]:
        scan = _scan(*truth, rng)
        worst_fine = max(worst_fine, math.hypot(*_peak(fine, scan, truth)))
        worst_coarse = max(worst_coarse, math.hypot(*_peak(grid, scan, truth)))
    assert worst_fine <= 0.005, worst_fine
    assert worst_coarse > 2 * worst_fine  # what the fine map buys (the 5 cm grid's peak here: up to 1.25 cm off)
    # the file beside the map: what the robot's localiser loads for that map
    path = save_map(grid, tmp_path / "room.yaml")
    save_localisation_map(fine, path)
    assert localisation_map_path(path).name == "room.loc.yaml"
    assert load_localisation_map(path).resolution == 0.01
    assert load_localisation_map(path).shape == fine.shape


def _cast(grid, pose, mount: float = 0.1675, n: int = 721) -> tuple[np.ndarray, np.ndarray]:
    """A 270-degree noise-free scan ray-cast in ``grid`` (5 mm steps) from a lidar ``mount`` m ahead
    of the base at ``pose``; ``inf`` where no mapped surface is met within 10 m."""
    x, y, t = pose
    sx, sy = x + mount * math.cos(t), y + mount * math.sin(t)
    ang = np.linspace(-0.75 * math.pi, 0.75 * math.pi, n)
    r = np.arange(0.05, 10.0, 0.005)
    row, col = grid.world_to_cell(sx + np.cos(ang + t)[:, None] * r, sy + np.sin(ang + t)[:, None] * r)
    h, w = grid.shape
    ok = (row >= 0) & (row < h) & (col >= 0) & (col < w)
    occ = np.zeros(row.shape, dtype=bool)
    occ[ok] = grid.data[row[ok], col[ok]] == OCCUPIED
    return np.where(occ.any(axis=1), r[occ.argmax(axis=1)], np.inf), ang


def test_the_shipped_layer_is_closed_at_the_front_door_so_a_kidnapping_reads_inconsistent():
    """The apartment's localisation layer (``homebot map survey``) is closed at the front doorway
    as the map is. Open, the living room's scan drawn from just inside the front door (where the
    cloud of a robot kidnapped from the hallway settled) sent some thirty beams out of the house
    into unknown space, which count neither way, and the pose read up to 0.61 consistent (0.67
    with the 5 cm map's 15 cm gate): above the service's 0.55, the kidnapping went unnoticed."""
    from robots.localisation.maps import SHIPPED_MAPS
    from robots.localisation.service import LocaliserConfig

    layer = load_localisation_map(SHIPPED_MAPS / "apartment.yaml")
    assert layer.resolution == 0.01
    r, c = layer.world_to_cell(4.5, 0.0)  # the front doorway
    assert layer.data[r, c] == OCCUPIED
    rows, cols = np.nonzero(layer.data == 0)
    xs, ys = layer.cell_to_world(rows, cols)
    assert ys.min() > -0.05 and xs.min() > -0.05 and xs.max() < 10.05 and ys.max() < 9.05  # nothing free outside
    mcl = MonteCarloLocalizer(layer)
    truth = (3.97, 5.05, -0.40)  # in the living room, facing the hallway's doorway
    ranges, angles = _cast(layer, truth)
    assert mcl.consistency(ranges, angles, (0.1675, 0.0, 0.0), truth) > 0.95
    lost = LocaliserConfig().lost_consistency
    for wrong in [(3.88, 0.62, -0.27), (3.88, 0.62, -0.40), (3.95, 0.62, -0.45)]:  # 4.4 m south
        assert mcl.consistency(ranges, angles, (0.1675, 0.0, 0.0), wrong) < lost, wrong


def test_scan_matching_target_keeps_the_free_side_hits_of_walls_on_cell_boundaries():
    """Walls exactly on 5 cm cell boundaries, scanned sparsely (60 beams, 40 scans): a wall's
    short noisy hits land in the cell on its free side, which the overshooting beams cross and
    often clear, so the log-odds-occupied cells alone hold mostly its long hits and put it
    behind where it was measured. That is what made the survey's SLAM drift (and its 1 cm layer
    sit 1.5 cm off); the target with the free side's hit cells (``free_side``, the survey's) is
    back on the wall."""
    room = (-1.5, -1.0, 1.5, 1.0)
    rng = np.random.default_rng(0)
    m = LogOddsMapper(-2, -2, 2, 2, 0.05)
    for k in range(40):
        px, py, yaw = -0.8 + 0.04 * k, -0.3 + 0.015 * k, 0.3 * k
        ang = np.linspace(-math.pi, math.pi, 60, endpoint=False)
        c, s = np.cos(ang + yaw), np.sin(ang + yaw)
        with np.errstate(divide="ignore"):
            r = np.minimum(np.abs(np.where(c > 0, (room[2] - px) / c, (room[0] - px) / c)),
                           np.abs(np.where(s > 0, (room[3] - py) / s, (room[1] - py) / s)))
        m.integrate(r + rng.normal(0, 0.013, r.size), ang, (px, py, yaw))

    def behind(p: np.ndarray) -> tuple[float, float]:
        north = (np.abs(p[:, 1] - 1.0) < 0.06) & (np.abs(p[:, 0]) < 1.3)
        east = (np.abs(p[:, 0] - 1.5) < 0.06) & (np.abs(p[:, 1]) < 0.8)
        return float(p[north, 1].mean() - 1.0), float(p[east, 0].mean() - 1.5)

    assert min(behind(m.surface_points())) > 0.0015  # 2.4 / 2.0 mm behind, on average over the wall
    assert max(abs(v) for v in behind(m.surface_points(free_side=True))) < 0.0008
