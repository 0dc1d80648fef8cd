"""A survey for a map that exists: drive a route through the home and map every tick with the
ICP-based SLAM of ``homebot map build``, to write the map's localisation layer
(``<map>.loc.yaml``: the surfaces where the laser measured them, on a 1 cm grid).

Why: a 5 cm occupancy grid holds a surface only as "somewhere in this cell", and the likelihood
field the localiser builds on it puts the surface at the cell's centre. Where surfaces lie on cell
boundaries (the apartment's walls and furniture sit on multiples of 5 cm) that is half a cell, the
same for every beam, and it does not average out: the estimate was 2.5 cm off in x and y at the
sink, and arrival missed 5 cm there on every run. The builder keeps the mean measured point of
every cell, but a map built before that (the shipped one) has no such record, and an exploration
is long; the survey is what a team does with a robot and a map it already trusts: drive it round
once (here on the ``navigate`` skill, along the named locations) and record what the laser saw.

The route is driven on the map (the robot localises in it); the surfaces are mapped at the SLAM's
own estimate, started from the world's ``robot_start`` like ``homebot map build``, never at the
localiser's estimate on the old map (that would copy the old map's offsets into the new layer).
Free space is the map's own, plus what the survey saw free. The simulator's truth is not read.

The layer is closed at the house's edge as the map is (:func:`skills.navigation.doors.close_boundaries`
with the map's boundary doors): the laser never measures a surface across the front doorway, so
the layer would leave it open, and a beam drawn from a wrong pose out of that doorway ends in
unknown space, which the localiser's consistency check counts neither way. That is how a robot
kidnapped from the hallway to the living room went unnoticed on the first survey layer: its
cloud settled just inside the front door, where the living room's scan sends some thirty beams
out of the house, and the share the map could judge still looked consistent (0.6 against 0.35 on
the closed 5 cm map). Closed, those beams cross the boundary and count against the pose.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence

from skills.navigation.doors import DoorEntry, close_boundaries
from skills.navigation.grid import FREE, UNKNOWN, OccupancyGrid
from skills.navigation.mapping import LogOddsMapper, surface_grid

DEFAULT_ROUTE = ("desk", "office chair", "hallway cabinet", "bed", "bedside table", "entrance", "coffee table",
                 "side table", "couch", "kitchen table", "sink", "kitchen counter", "refrigerator", "kitchen table",
                 "coffee table")
"""The apartment's survey: every room, every piece of furniture the tour visits."""


def survey(backend, grid: OccupancyGrid, route: Sequence[str], start: tuple[float, float, float],  # type: ignore[no-untyped-def]
           radius: float, dt: float = 0.05, log: Callable[[str], None] = lambda s: None,
           max_leg: float = 180.0, doors: Sequence[DoorEntry] = ()) -> tuple[OccupancyGrid, LogOddsMapper, dict]:
    """Drive ``route`` (location names, one ``navigate`` each) on ``backend``'s robot and map every
    other tick; returns (the localisation layer on ``grid``'s lattice, closed at ``doors``' boundary
    doorways, the mapper, stats)."""
    from engine.clock import SimClock
    from engine.node import SkillNode
    from engine.runner import Runner
    from skills.navigation.explore import _lidar_mount
    from skills.navigation.slam import IcpSlam

    robot = backend.robot
    # the mapper's lattice is the map's: its cells line up with the map's cells
    res = grid.resolution
    ox, oy, _ = grid.origin
    n = math.ceil(15.0 / res)
    x0 = ox + res * math.floor((start[0] - ox) / res) - n * res
    y0 = oy + res * math.floor((start[1] - oy) / res) - n * res
    mapper = LogOddsMapper(x0, y0, x0 + 2 * n * res, y0 + 2 * n * res, res)
    # the target keeps the hits on each surface's free side: without them the SLAM's surfaces sit
    # behind the measured ones and its pose drifts toward the faces it sees most (1-2 cm in the
    # apartment's office, all of it in the layer; LogOddsMapper.surface_points)
    slam = IcpSlam(robot, mapper, start, _lidar_mount(robot), target_free_side=True)

    def sense() -> None:
        x, y, _ = slam.update(robot.lidar.scan())
        mapper.clear_footprint(x, y, radius)

    for _ in range(round(1.0 / dt)):  # at rest: the gyro's bias
        robot.base.command_velocity(0.0, 0.0, 0.0)
        backend.step(dt)
        slam.calibrate_at_rest()
    sense()
    for _ in range(int(round(2 * math.pi / (0.8 * dt)))):  # the laser is blind behind the base
        robot.base.command_velocity(0.0, 0.0, 0.8)
        backend.step(dt)
        slam.predict(dt)
        sense()
    robot.base.command_velocity(0.0, 0.0, 0.0)
    tick = [0]

    def hook(_info) -> None:  # type: ignore[no-untyped-def]
        slam.predict(dt)
        tick[0] += 1
        if tick[0] % 2 == 0:
            sense()

    outcomes = []
    for name in route:
        r = Runner(SkillNode("navigate", {"to": name}), backend=backend, clock=SimClock(dt), max_time=max_leg,
                   hooks=[hook])
        res_ = r.run()
        outcomes.append((name, res_.outcome))
        log(f"survey: {name}: {res_.outcome} (slam {slam.stats.matched}/{slam.stats.scans} scans matched)")
    h, w = grid.shape
    dr, dc = round((oy - y0) / res), round((ox - x0) / res)
    seen = mapper.grid().data[dr : dr + h, dc : dc + w].copy()
    seen[(seen == UNKNOWN) & (grid.data == FREE)] = FREE
    layer = surface_grid(mapper, OccupancyGrid(seen, res, grid.origin, grid.occupied_thresh, grid.free_thresh))
    layer = close_boundaries(layer, list(doors), inside=start[:2])
    stats = {"legs": outcomes, "scans": slam.stats.scans, "matched": slam.stats.matched}
    return layer, mapper, stats
