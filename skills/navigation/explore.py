"""Build an occupancy map by driving the robot through its world (frontier exploration).

The robot starts wherever the backend puts it and repeats: integrate the lidar scan into the
log-odds grid at the pose the robot estimates (ICP-based SLAM, :mod:`skills.navigation.slam`:
wheel odometry and the IMU as the prior, scan matching against the map so far as the
correction; the only absolute pose is the initial one), find the
frontiers (reachable free space next to unknown space; Yamauchi 1997), plan to the nearest one
with the navigation planner on the map so far, and drive there with the path follower, scanning
every tick. It stops when no reachable frontier is left, when the last 150 s mapped less than
1 m^2 of new map (what is left is unknown the laser only grazes), or when the time budget is
spent. Nothing is read from the world file's geometry: what is in the map is what the laser saw.
Paths are string-pulled and driven at top speed from 0.25 m beyond the footprint on.

A frontier is unknown space that touches known free space (the inside of a cabinet, walled in by
the cells the laser hit, is not one), and a target counts as explored once no such unknown is
left within the robot's reach of it, checked every second while driving: the robot then turns
to the next frontier without stopping. Only a target it stood on and still could not see, or
could not plan to, is given up (a 0.75 m square around it), and so is a target near one seen
explored half a minute or more before: frontier that came back is unknown the noisy laser only
flickers into, and the nearest-first choice would otherwise return to it for ever. Frontier search and planning run on
the part of the grid the laser has reached (plus a margin), not the whole 30 m square.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from scipy import ndimage

from skills.navigation.controller import FollowerConfig, PathFollower
from skills.navigation.grid import GoalError, OccupancyGrid
from skills.navigation.limits import BaseLimits
from skills.navigation.mapping import LogOddsMapper, close_furniture
from skills.navigation.planner import NavPlanner


@dataclass
class ExploreReport:
    grid: OccupancyGrid
    sim_time: float
    goals: int
    scans: int
    distance: float
    reason: str
    pose: tuple[float, float, float] = (0.0, 0.0, 0.0)
    """The robot's own estimate of where it ended (tests compare it with the simulator's truth)."""
    matched: int = 0
    """Scans whose ICP match was accepted (the rest kept the odometry/IMU prior)."""
    start: tuple[float, float, float] = (0.0, 0.0, 0.0)
    """The initial pose that fixed the map frame."""
    mapper: LogOddsMapper | None = None
    """The log-odds mapper itself (its mean hit points make the fine localisation map)."""


def _pose(p) -> tuple[float, float, float]:
    return float(p.x), float(p.y), float(p.yaw)


def explore(robot, step: Callable[[float], None], limits: BaseLimits, half_extent: float = 15.0,
            resolution: float = 0.05, dt: float = 0.1, budget: float = 600.0, max_range: float = 8.0,
            log: Callable[[str], None] = lambda s: None, initial_pose: tuple[float, float, float] | None = None,
            scan_matching: bool = True) -> ExploreReport:
    """Explore until no frontier is reachable; returns the map cropped to what was seen.

    ``initial_pose`` (x, y, yaw) fixes the map frame (default: the robot's pose estimate when
    exploring starts, i.e. the initial pose it was given); from then on every pose is the SLAM
    estimate. ``scan_matching=False`` maps on dead reckoning alone (to measure what ICP adds).
    """
    from skills.navigation.slam import IcpSlam

    start = initial_pose if initial_pose is not None else _pose(robot.base.pose)
    mapper = LogOddsMapper(start[0] - half_extent, start[1] - half_extent, start[0] + half_extent,
                           start[1] + half_extent, resolution, max_range=max_range)
    slam = IcpSlam(robot, mapper, start, _lidar_mount(robot), scan_matching=scan_matching)
    t, goals, dist = 0.0, 0, 0.0
    last = start

    def sense() -> None:
        # every other beam: at 8 m two beams are still less than a cell apart
        x, y, _ = slam.update(robot.lidar.scan())
        mapper.clear_footprint(x, y, limits.radius)

    def advance() -> None:
        """One tick of the world, and the dead-reckoning step of the pose estimate with it."""
        step(dt)
        slam.predict(dt)

    # stand still for a second: the gyro's bias is the mean of its readings at rest
    for _ in range(round(1.0 / dt)):
        robot.base.command_velocity(0.0, 0.0, 0.0)
        step(dt)
        t += dt
        slam.calibrate_at_rest()
    sense()
    # a slow turn on the spot first: the laser is blind behind the base
    for _ in range(int(round(2 * math.pi / (0.8 * dt)))):
        robot.base.command_velocity(0.0, 0.0, 0.8)
        advance()
        t += dt
        sense()
    robot.base.command_velocity(0.0, 0.0, 0.0)
    failed: list[tuple[float, float]] = []
    cleared: list[tuple[float, float, float]] = []  # (x, y, t) of targets seen explored
    held = 0  # trips in a row the follower stopped short of the target
    boxed = 0  # searches in a row that found nothing from a cell the planner cannot start from

    def step_away(t: float) -> float:
        """1.5 s at 0.15 m/s away from the occupied cells near the pose estimate, scanning."""
        p = slam.pose
        away = _away_from_obstacles(mapper, p)
        c, s_ = math.cos(p[2]), math.sin(p[2])
        for _ in range(round(1.5 / dt)):
            robot.base.command_velocity(0.15 * (c * away[0] + s_ * away[1]), 0.15 * (-s_ * away[0] + c * away[1]), 0.0)
            advance()
            t += dt
            sense()
        robot.base.command_velocity(0.0, 0.0, 0.0)
        return t
    reason = "no reachable frontier left"
    progress: list[tuple[float, int]] = []  # (t, free cells) at each trip's start
    while t < budget:
        here = slam.pose
        # furniture seen only as legs filled in, as in the map it writes: on the bare grid the
        # planner routed the base under the apartment's kitchen table (between its legs) and the
        # follower stood blocked at its edge, every frontier after that given up in 3 s
        grid = close_furniture(_working_grid(mapper, here))
        # the map changes every trip: a flat exact search, no precomputation to amortise; boxed in
        # (see below), the next search and trip plan with a thinner margin to get out
        planner = NavPlanner(grid, limits.radius + (0.03 if boxed == 0 else -0.02), limits.max_linear_speed,
                             limits.max_linear_acceleration, mode="exact", landmarks=0)
        reach_cells = _reach_cells(planner.costmap.radius, grid.resolution)
        target = _nearest_frontier(grid, planner, here, failed, mapper.hit_box)
        if target is None:
            r0, c0 = grid.world_to_cell(here[0], here[1])
            inside = 0 <= r0 < grid.shape[0] and 0 <= c0 < grid.shape[1]
            if inside and not planner.costmap.traversable[r0, c0] and boxed < 1:
                # the robot stands where the planner cannot start (beside the apartment's bed,
                # its legs filled in, the bedside table at its back): nothing is reachable from
                # there, which is not "no frontier left"; step out and search again
                boxed += 1
                log(f"t={t:6.1f}s no frontier reachable from where it stands: stepping away from what is near")
                t = step_away(t)
                continue
            if boxed == 1:
                boxed = 2  # the thin-margin search found nothing either
                continue
            break
        boxed = 0
        if _came_back(target, cleared, t):
            # seen explored before, frontier again now: unknown the laser only flickers into (under
            # a bed, between a wardrobe's legs); without this the robot circled the apartment's
            # bedroom between four such spots for 300 s and the budget ran out before the kitchen
            failed.append(target)
            log(f"t={t:6.1f}s gave up on ({target[0]:.2f}, {target[1]:.2f}): its frontier came back after it was seen")
            continue
        try:
            path = planner.plan(here[:2], target)
        except GoalError:
            failed.append(target)
            continue
        goals += 1
        known_now = int((np.abs(mapper.logodds) > 0.5).sum())
        progress.append((t, known_now))
        if _no_new_floor(progress, t, mapper.resolution):
            reason = (f"nothing new in the last {GAIN_WINDOW:.0f} s (less than {GAIN_MIN_M2:g} m^2 mapped): what is "
                      f"left is unknown the laser only grazes")
            break
        log(f"t={t:6.1f}s frontier {goals} at ({target[0]:.2f}, {target[1]:.2f}), {path.length:.2f} m, "
            f"{known_now * mapper.resolution**2:.1f} m^2 known")
        fol = PathFollower(_explore_profile(path, planner, limits), math.atan2(target[1] - here[1], target[0] - here[0]),
                           limits,
                           config=FollowerConfig(goal_tolerance=0.1, yaw_tolerance=math.pi))
        t_goal = t
        seen = False
        k = 0
        while t < budget and t - t_goal < 60.0:
            if k % SCAN_EVERY == 0:
                sense()
            k += 1
            p = slam.pose
            vx, vy, wz = fol.step(t, p, np.zeros((0, 2)), dt)
            if fol.state.status != "following":
                break
            robot.base.command_velocity(vx, vy, wz)
            advance()
            t += dt
            dist += math.hypot(p[0] - last[0], p[1] - last[1])
            last = p
            # re-target once the frontier has been seen (no frontier unknown within reach of it)
            if round(t / dt) % 10 == 0 and not _frontier_near(mapper, target, reach_cells):
                seen = True
                cleared.append((target[0], target[1], t))
                break
        p = slam.pose
        short = math.hypot(target[0] - p[0], target[1] - p[1]) > 0.3
        if not seen and short and fol.state.status in ("blocked", "stuck") and held < 2:
            # held short of the target by the follower (boxed in between a wall, a bin and a
            # table's legs in the apartment's kitchen): not the target's fault; without this every
            # frontier left was given up from that corner in 3 s each, the office among them
            held += 1
            log(f"t={t:6.1f}s {fol.state.status} {math.hypot(target[0] - p[0], target[1] - p[1]):.2f} m short of "
                f"({target[0]:.2f}, {target[1]:.2f}): stepping away from what is near")
            t = step_away(t)
            continue
        held = 0
        if not seen and _frontier_near(mapper, target, reach_cells):
            # stood there (or gave up after 60 s) and still unknown: space the laser cannot see
            # into from there, such as behind a piece of furniture; not a target again
            failed.append(target)
            log(f"t={t:6.1f}s gave up on ({target[0]:.2f}, {target[1]:.2f}): unknown it cannot see from there")
    else:
        reason = f"time budget of {budget:.0f} s spent"
    robot.base.command_velocity(0.0, 0.0, 0.0)
    return ExploreReport(close_furniture(crop_to_known(mapper.grid())), t, goals, mapper.scans, dist, reason,
                         tuple(slam.pose), slam.stats.matched, tuple(start), mapper)  # type: ignore[arg-type]


MIN_FRONTIER = 12
"""Frontier cells (unknown, touching free) a target must see within reach: about 0.6 m of edge.
Smaller frontiers (a gap between a cabinet and the wall) are not worth a trip."""
SCAN_EVERY = 2
"""While driving, a scan is integrated every this many ticks (5 Hz at dt 0.1: 6 cm apart at top
speed, plenty for ICP, and half the mapping cost)."""


GAIN_WINDOW = 150.0
"""Simulated seconds over which exploring must map new floor to go on (longer than one trip,
which is cut at 60 s, so a drive across the house to a far frontier does not stop it: with 90 s,
generated:0 stopped at 169 s after a 50 s drive to the study's door, two rooms unentered; it
mapped 1.1 m^2 in the 116 s from 79 s to 195 s and then two more rooms)."""
GAIN_MIN_M2 = 1.0
"""Area (m^2, free or occupied) the last :data:`GAIN_WINDOW` s must add to the map: below it, the frontiers left are
unknown the noisy beams only graze (under a bed, behind a chair's legs, a doorway's jamb), each
trip to one clearing a few cells and leaving the next (the 6-room homes spent their last minutes
so until the 600 s budget). explore_lite's progress timeout, judged by mapped area, not motion."""
FULL_SPEED_CLEARANCE = 0.25
"""Exploring, the base reaches top speed this far (m) beyond its footprint from the map's
obstacles (navigation's profile: 0.6 m). The exact planner's paths run along the inflated
obstacles, so with 0.6 m the robot crawled at 0.06-0.08 m/s through most of a home."""


def _no_new_floor(progress: list[tuple[float, int]], t: float, resolution: float) -> bool:
    """Has the mapped (known) area grown by less than :data:`GAIN_MIN_M2` over the last
    :data:`GAIN_WINDOW` s? ``progress``: (time, known cells) at the start of each trip, oldest first."""
    if not progress or t - progress[0][0] < GAIN_WINDOW:
        return False
    before = [n for tt, n in progress if tt <= t - GAIN_WINDOW]
    return bool(before) and (progress[-1][1] - before[-1]) * resolution**2 < GAIN_MIN_M2


def _explore_profile(path, planner: NavPlanner, limits: BaseLimits):  # type: ignore[no-untyped-def]
    """The exact path string-pulled into straight segments (its 8-connected zigzag made every
    cell a corner to slow down for) with :data:`FULL_SPEED_CLEARANCE`'s speed profile."""
    from skills.navigation.smoothing import smooth, speed_profile

    cm = planner.costmap
    cells = smooth(list(path.cells), cm, planner.comfort) if len(path.cells) > 2 else list(path.cells)
    rr = np.array([c[0] for c in cells])
    cc = np.array([c[1] for c in cells])
    wx, wy = cm.grid.cell_to_world(rr, cc)
    pts = np.column_stack([np.atleast_1d(wx), np.atleast_1d(wy)])
    pts[0], pts[-1] = path.waypoints[0], path.waypoints[-1]
    return speed_profile(pts, cm, limits.max_linear_speed, limits.max_linear_acceleration,
                         full_speed_clearance=FULL_SPEED_CLEARANCE)


REVISIT_RADIUS = 0.5
"""A new target this close (m) to one seen explored :data:`REVISIT_AGE` s or more ago is frontier
that came back, not new ground."""
REVISIT_AGE = 30.0
"""Seconds after which a frontier seen explored and back again is given up. Following one frontier
edge picks a new target a few centimetres on every second or two, so within this time a nearby
target is the same edge being followed."""


def _away_from_obstacles(mapper: LogOddsMapper, p: tuple[float, float, float], within: float = 0.6) -> tuple[float, float]:
    """Unit direction (map frame) away from the occupied cells within ``within`` m of ``p``,
    each weighted by its inverse squared distance; backwards along the heading if none."""
    res = mapper.resolution
    ox, oy, _ = mapper.origin
    r, c = int((p[1] - oy) / res), int((p[0] - ox) / res)
    k = math.ceil(within / res)
    r0, c0 = max(r - k, 0), max(c - k, 0)
    rr, cc = np.nonzero(mapper.logodds[r0 : r + k + 1, c0 : c + k + 1] > 0.5)
    dx = p[0] - (ox + (cc + c0 + 0.5) * res)
    dy = p[1] - (oy + (rr + r0 + 0.5) * res)
    d2 = dx**2 + dy**2
    sel = (d2 <= within**2) & (d2 > 1e-6)
    vx, vy = float((dx[sel] / d2[sel]).sum()), float((dy[sel] / d2[sel]).sum())
    n = math.hypot(vx, vy)
    if n < 1e-9:
        return -math.cos(p[2]), -math.sin(p[2])
    return vx / n, vy / n


def _came_back(target: tuple[float, float], cleared: list[tuple[float, float, float]], t: float) -> bool:
    """Is ``target`` near a target seen explored (``cleared``: x, y, time) at least
    :data:`REVISIT_AGE` s before ``t``? Unknown that turns frontier again after the laser cleared it
    (the noisy beams graze it: under a bed, between legs, at a doorway's jamb) would draw the robot
    back forever, since the nearest frontier always wins; the first time it comes back it is given up."""
    return any(t - tc >= REVISIT_AGE and math.hypot(target[0] - x, target[1] - y) <= REVISIT_RADIUS
               for x, y, tc in cleared)


TURN_COST = 0.4
"""Metres of path a radian of turning is worth when choosing the next frontier (the base turns at
about 0.8 rad/s and drives at about 0.3 m/s): fewer about-turns between frontiers left and right."""


def _working_grid(mapper: LogOddsMapper, here: tuple[float, float, float], margin: float = 1.5) -> OccupancyGrid:
    """The mapper's grid cut to the box of the laser's hits and the robot, plus ``margin`` m."""
    grid = mapper.grid()
    b = mapper.hit_box
    if not math.isfinite(b[0]):
        return grid
    res = grid.resolution
    ox, oy, yaw = grid.origin
    h, w = grid.shape
    c0 = max(int((min(b[0], here[0]) - margin - ox) / res), 0)
    c1 = min(int((max(b[2], here[0]) + margin - ox) / res) + 1, w)
    r0 = max(int((min(b[1], here[1]) - margin - oy) / res), 0)
    r1 = min(int((max(b[3], here[1]) + margin - oy) / res) + 1, h)
    return OccupancyGrid(grid.data[r0:r1, c0:c1].copy(), res, (ox + c0 * res, oy + r0 * res, yaw))


def _reach_cells(radius: float, resolution: float) -> int:
    """How far (cells) from a target a frontier counts as within the robot's view of it."""
    return math.ceil((radius + 0.25) / resolution)


def _frontier_unknown(data: np.ndarray) -> np.ndarray:
    """Unknown cells worth exploring: in patches bigger than a few cells and touching known free space."""
    unknown = data == -1
    big_unknown = ndimage.binary_opening(unknown, structure=np.ones((3, 3), bool))
    free = data == 0
    return big_unknown & ndimage.binary_dilation(free, structure=np.ones((3, 3), bool), iterations=2)


def _frontier_near(mapper: LogOddsMapper, target: tuple[float, float], reach: int) -> bool:
    """Is there frontier unknown within ``reach`` cells of ``target`` in the mapper's grid now?"""
    res = mapper.resolution
    ox, oy, _ = mapper.origin
    r, c = int((target[1] - oy) / res), int((target[0] - ox) / res)
    k = reach + 4
    h, w = mapper.logodds.shape
    r0, c0 = max(r - k, 0), max(c - k, 0)
    lo = mapper.logodds[r0 : min(r + k + 1, h), c0 : min(c + k + 1, w)]
    data = np.full(lo.shape, -1, np.int8)
    data[lo < -0.5] = 0
    data[lo > 0.5] = 100
    fu = _frontier_unknown(data)
    yy, xx = np.mgrid[0 : lo.shape[0], 0 : lo.shape[1]]
    disc = (yy - (r - r0)) ** 2 + (xx - (c - c0)) ** 2 <= reach**2
    return int((fu & disc).sum()) >= MIN_FRONTIER


def _lidar_mount(robot) -> tuple[float, float, float]:  # type: ignore[no-untyped-def]
    """The laser's mount in the base frame (x, y, yaw) from the robot description's fixed
    transforms; a robot without a description (a test double) calibrates it from one scan."""
    d = getattr(robot, "description", None)
    try:
        parent, T = d.fixed_transform(d.lidar.link)  # type: ignore[union-attr]
        if parent == d.data.base.footprint_link or parent == "base_link":  # type: ignore[union-attr]
            return float(T[0, 3]), float(T[1, 3]), math.atan2(T[1, 0], T[0, 0])
    except Exception:  # noqa: BLE001 - no description, or the laser is not fixed to the base
        pass
    from skills.navigation.navigator import sensor_offset

    return sensor_offset(robot)


def _nearest_frontier(grid: OccupancyGrid, planner: NavPlanner, here, failed,
                      hit_box: list[float] | None = None) -> tuple[float, float] | None:
    """The traversable cell nearest (by geodesic distance, plus :data:`TURN_COST` per radian of
    turning from the robot's heading) to the robot that sees unknown space.

    Only frontiers inside the box of everything the laser has hit count: beyond an open front
    door the beams return nothing, and exploring that is a walk into the void."""
    from scipy.sparse.csgraph import dijkstra

    trav = planner.costmap.traversable
    reach = _reach_cells(planner.costmap.radius, grid.resolution)
    yy, xx = np.mgrid[-reach : reach + 1, -reach : reach + 1]
    disc = yy**2 + xx**2 <= reach**2
    # a few unknown cells here and there (under furniture) are not worth a trip, nor unknown
    # walled in by what the laser hit (the inside of a cabinet)
    import cv2

    count = cv2.filter2D(_frontier_unknown(grid.data).astype(np.float32), -1, disc.astype(np.float32),
                         borderType=cv2.BORDER_CONSTANT)
    near_unknown = count >= MIN_FRONTIER - 0.5
    cand = trav & near_unknown
    if hit_box is not None and math.isfinite(hit_box[0]):
        rows, cols = np.mgrid[0 : grid.shape[0], 0 : grid.shape[1]]
        x, y = grid.cell_to_world(rows, cols)
        cand &= (x > hit_box[0]) & (x < hit_box[2]) & (y > hit_box[1]) & (y < hit_box[3])
    if not cand.any():
        return None
    r0, c0 = grid.world_to_cell(here[0], here[1])
    if not (0 <= r0 < trav.shape[0] and 0 <= c0 < trav.shape[1]):
        return None
    from skills.navigation.astar import GridAStar

    ga = GridAStar(trav, landmarks=0)
    d = dijkstra(ga.graph(), indices=ga.flat(r0, c0) if trav[r0, c0] else _nearest_flat(ga, trav, r0, c0))
    h, w = trav.shape
    dist = d.reshape(h + 2, w + 2)[1:-1, 1:-1]
    dist = np.where(cand, dist, np.inf)
    for fx, fy in failed:
        fr, fc = grid.world_to_cell(fx, fy)
        dist[max(fr - 7, 0) : max(fr + 8, 0), max(fc - 7, 0) : max(fc + 8, 0)] = np.inf
    rr, cc = np.nonzero(np.isfinite(dist))
    if rr.size == 0:
        return None
    cost = dist[rr, cc] * grid.resolution
    if len(here) > 2:  # turning costs time too: the frontier ahead before the one behind
        x, y = grid.cell_to_world(rr, cc)
        turn = np.abs(np.remainder(np.arctan2(y - here[1], x - here[0]) - here[2] + np.pi, 2 * np.pi) - np.pi)
        cost = cost + TURN_COST * turn
    k = int(np.argmin(cost))
    return grid.cell_to_world(int(rr[k]), int(cc[k]))


def _nearest_flat(ga, trav: np.ndarray, r0: int, c0: int) -> int:
    from skills.navigation.grid import nearest_free

    near = nearest_free(trav, r0, c0)
    return ga.flat(*near) if near is not None else ga.flat(r0, c0)


def crop_to_known(grid: OccupancyGrid, margin: int = 10) -> OccupancyGrid:
    """The grid cut to its known cells plus ``margin`` cells."""
    known = grid.data != -1
    if not known.any():
        return grid
    rows = np.flatnonzero(known.any(axis=1))
    cols = np.flatnonzero(known.any(axis=0))
    r0, r1 = max(rows[0] - margin, 0), min(rows[-1] + margin + 1, grid.shape[0])
    c0, c1 = max(cols[0] - margin, 0), min(cols[-1] + margin + 1, grid.shape[1])
    ox, oy, yaw = grid.origin
    return OccupancyGrid(grid.data[r0:r1, c0:c1].copy(), grid.resolution,
                         (ox + c0 * grid.resolution, oy + r0 * grid.resolution, yaw))
