"""Exploring a generated home: which unknown is a frontier, and the coverage score that judges a built map.

A full ``homebot map build`` of a generated home takes minutes, so it is measured by hand
(docs/generated-homes.md); here the two pieces it rests on, on grids made from the world file.
"""

from __future__ import annotations

import numpy as np

from sim.worlds.coverage import map_coverage
from sim.worlds.generate import generate
from sim.worlds.reach import obstacle_grid
from skills.navigation.explore import _frontier_unknown


def test_walled_in_unknown_is_not_a_frontier_but_open_unknown_is() -> None:
    data = np.zeros((40, 40), np.int8)
    data[10:20, 10:20] = 100
    data[12:18, 12:18] = -1  # the inside of a cabinet: only occupied cells around it
    data[:, 30:] = -1  # unexplored space beside free floor
    fu = _frontier_unknown(data)
    assert not fu[12:18, 12:18].any()
    assert fu[:, 30].all() and not fu[:, 35:].any()


def test_coverage_of_the_truth_is_complete_and_a_wall_gap_is_a_leak() -> None:
    _, world = generate(3)
    res = 0.05
    occ, origin = obstacle_grid(world, res)
    data = np.where(occ, 100, 0).astype(np.int8)
    # the outside unknown, as a map from the lidar has it
    xs = [v for r in world.geometry.floorplan.rooms.values() for v in (r.min[0], r.max[0])]
    ys = [v for r in world.geometry.floorplan.rooms.values() for v in (r.min[1], r.max[1])]
    rr, cc = np.mgrid[0 : data.shape[0], 0 : data.shape[1]]
    X, Y = origin[0] + (cc + 0.5) * res, origin[1] + (rr + 0.5) * res
    outside = (X < min(xs) - 0.1) | (X > max(xs) + 0.1) | (Y < min(ys) - 0.1) | (Y > max(ys) + 0.1)
    data[outside] = -1
    cov = map_coverage(world, data, origin, res)
    assert cov.closed and cov.worst == 1.0
    # half a room unknown: that room's coverage drops, the others stay
    name, r = next((n, r) for n, r in world.geometry.floorplan.rooms.items() if n != world.arena.rooms[0])
    half = (X > r.min[0]) & (X < (r.min[0] + r.max[0]) / 2) & (Y > r.min[1]) & (Y < r.max[1]) & (data == 0)
    partial = data.copy()
    partial[half] = -1
    cov = map_coverage(world, partial, origin, res)
    assert 0.3 < cov.rooms[name] < 0.7 and cov.rooms[world.arena.rooms[0]] == 1.0
    # a gap in the west outer wall of the hallway (beside the front door), seen through: a leak
    leak = data.copy()
    hall = world.geometry.floorplan.rooms[world.arena.rooms[0]]
    gap = (X > hall.min[0] - 1.0) & (X < hall.min[0] + 0.12) & (Y > hall.min[1] + 0.1) & (Y < hall.min[1] + 0.6)
    leak[gap] = 0
    assert not map_coverage(world, leak, origin, res).closed
