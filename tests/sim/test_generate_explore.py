"""Exploring a generated home: which unknown is a frontier, and the coverage score that judges a built map.

A full ``homebot map build`` of a generated home takes minutes, so it is measured by hand
(docs/generated-homes.md); here the two pieces it rests on, on grids made from the world file.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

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


def test_a_frontier_that_comes_back_after_it_was_seen_is_given_up_for_the_far_room() -> None:
    """The apartment's bedroom (issue 17): unknown under the bed turns frontier again after the
    robot saw it explored; nearest-first, the robot went back to it for 300 s and never reached
    the kitchen. On a synthetic flat: a corridor with a small unknown pocket near the robot (the
    flickering spot) and the open end of the corridor far away (the unmapped room)."""
    from skills.navigation.explore import _came_back, _nearest_frontier
    from skills.navigation.grid import OccupancyGrid
    from skills.navigation.planner import NavPlanner

    res = 0.05
    data = np.full((40, 200), 100, np.int8)  # 2 m x 10 m, walls all round
    data[5:35, 2:198] = 0  # a 1.5 m wide corridor, free
    data[28:35, 40:52] = -1  # the pocket beside the robot, 1.5 m from it
    data[5:35, 170:198] = -1  # the far end, not yet seen
    grid = OccupancyGrid(data, res, (0.0, 0.0, 0.0))
    planner = NavPlanner(grid, 0.26, mode="exact", landmarks=0)
    here = (0.6, 1.0, 0.0)
    box = [0.0, 0.0, 10.0, 2.0]
    # the first visit: the robot follows the pocket's edge, a target every second or so, each
    # seen explored (the map is static here, so the ones done are masked instead)
    cleared: list[tuple[float, float, float]] = []
    done: list[tuple[float, float]] = []
    while (t := _nearest_frontier(grid, planner, here, done, box)) is not None and t[0] < 4.0:
        assert not _came_back(t, cleared, 10.0 + len(cleared))  # the same edge, seconds later
        cleared.append((t[0], t[1], 10.0 + len(cleared)))
        done.append(t)
    assert 1 <= len(cleared) < 20 and t is not None and t[0] > 7.5
    # a minute later the pocket is frontier again: every target there is given up, and the next
    # one is the far end
    failed: list[tuple[float, float]] = []
    nxt = _nearest_frontier(grid, planner, here, failed, box)
    assert nxt is not None and nxt[0] < 4.0 and _came_back(nxt, cleared, 70.0)
    while nxt is not None and _came_back(nxt, cleared, 70.0):
        failed.append(nxt)
        nxt = _nearest_frontier(grid, planner, here, failed, box)
    assert nxt is not None and nxt[0] > 7.5


def test_held_short_of_a_target_the_robot_steps_away_from_the_corner_it_is_boxed_in() -> None:
    """The apartment's kitchen corner: a wall to the west, a bin to the south; the step away
    points north-east, out of the corner (and backwards when nothing is mapped near)."""
    from skills.navigation.explore import _away_from_obstacles
    from skills.navigation.mapping import LogOddsMapper

    m = LogOddsMapper(0.0, 0.0, 3.0, 3.0, 0.05)
    m.logodds[:, 0:2] = 3.0  # the west wall, x < 0.1
    m.logodds[0:10, 2:12] = 3.0  # the bin, y < 0.5
    ax, ay = _away_from_obstacles(m, (0.4, 0.8, 0.0))
    assert ax > 0.3 and ay > 0.3 and abs(math.hypot(ax, ay) - 1.0) < 1e-9
    assert _away_from_obstacles(m, (2.0, 2.5, math.pi / 2)) == pytest.approx((0.0, -1.0), abs=1e-9)


def test_a_twist_drives_the_body_along_its_true_heading_whatever_the_estimate(make_backend) -> None:
    """``command_velocity`` is a body-frame twist: on a real base the wheels push along the body's
    own heading, whatever the localiser believes. The simulated base moved along the *believed*
    heading, so exploring with a wrong estimate (the apartment's shipped map during a map build)
    drove 'forward' sideways or backwards and boxed the robot in the bedroom (issue 17). Judged
    from the oracle's pose: the localiser is told a heading 90 degrees off, forward still goes
    forward."""
    from robots.hal import Pose2D

    b = make_backend(world="lab", people=False, map="/nonexistent.yaml")
    t0 = b.oracle.robot_pose()
    est = b.robot.base.pose
    b.robot.base.set_initial_pose(Pose2D(est.x, est.y, est.yaw + math.pi / 2), 0.001, 0.001)
    for _ in range(20):
        b.robot.base.command_velocity(0.15, 0.0, 0.0)
        b.step(0.1)
    t1 = b.oracle.robot_pose()
    moved = math.hypot(t1.x - t0.x, t1.y - t0.y)
    heading = math.atan2(t1.y - t0.y, t1.x - t0.x)
    assert moved > 0.2
    assert abs(math.remainder(heading - t0.yaw, 2 * math.pi)) < math.radians(3)


def test_exploring_stops_when_the_last_150_s_mapped_nothing_new() -> None:
    """The stop criterion of the 6-room homes: mapped area per trip start; under 1 m^2 gained in
    150 s ends exploring, a long quiet spell alone (under 150 s) does not."""
    from skills.navigation.explore import _no_new_floor

    cell = 0.05**2
    grow = [(float(t), int(t * 2.0 / cell)) for t in range(0, 300, 10)]  # 2 m^2 a second
    assert not _no_new_floor(grow, 290.0, 0.05)
    flat = grow[:10] + [(float(t), grow[9][1] + 10) for t in range(100, 300, 10)]  # 0.025 m^2 since t = 90
    assert not _no_new_floor(flat[:24], 230.0, 0.05)  # only 140 s quiet
    assert _no_new_floor(flat, 290.0, 0.05)
    assert not _no_new_floor(flat[:3], 20.0, 0.05)  # too early to judge


def test_an_exploration_trip_is_string_pulled_and_faster_but_keeps_its_clearance() -> None:
    """The exact planner's 8-connected path hugs the inflated obstacles and turned at every cell;
    exploring drives it string-pulled with top speed from 0.25 m beyond the footprint: shorter in
    time, never closer to an obstacle than the grid path was."""
    from skills.navigation.explore import _explore_profile
    from skills.navigation.grid import OccupancyGrid
    from skills.navigation.limits import BaseLimits
    from skills.navigation.planner import NavPlanner

    d = np.full((60, 200), 100, np.int8)
    d[5:55, 2:198] = 0
    d[5:30, 90:100] = 100  # a cabinet from the south wall
    g = OccupancyGrid(d, 0.05, (0.0, 0.0, 0.0))
    lim = BaseLimits.for_robot("hsr")
    pl = NavPlanner(g, lim.radius + 0.03, lim.max_linear_speed, lim.max_linear_acceleration, mode="exact", landmarks=0)
    p = pl.plan((0.5, 1.0), (9.0, 1.0))
    prof = _explore_profile(p, pl, lim)
    assert prof.duration() < 0.85 * p.profile.duration()
    assert np.allclose(prof.xy[0], p.profile.xy[0]) and np.allclose(prof.xy[-1], p.profile.xy[-1])
    r, c = g.world_to_cell(prof.xy[:, 0], prof.xy[:, 1])
    assert pl.costmap.traversable[r, c].all()
    assert prof.v.max() <= lim.max_linear_speed + 1e-9
