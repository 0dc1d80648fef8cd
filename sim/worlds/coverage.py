"""How much of a home a built map covers, judged against the world file's geometry (scoring only).

``homebot map build --world FILE`` explores with the robot's lidar; this says afterwards whether
that exploration was complete: per room, the share of the floor outside every piece's footprint
(``sim.worlds.reach.obstacle_grid``: walls, furniture, people, open door leaves; the map fills
furniture in from its legs on purpose) which the map calls free, and whether the house is closed:
the free space connected to the robot start (4-connected, the way a planner that treats unknown
as an obstacle sees it) stays within the rooms and their walls: no free path leads outside. The
wall behind a bed's head or a couch's back is never seen by a 2-D lidar and stays unknown;
that is not a leak for a planner. Ground truth, so for benchmarks and
tests, never for a skill.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy import ndimage

from sim.worlds.loader import World


@dataclass
class Coverage:
    rooms: dict[str, float]
    """Room -> share of its truly free floor (at the lidar's height) the map calls free."""
    closed: bool
    """No open path (free or unknown cells) from the start to the map's edge."""

    @property
    def worst(self) -> float:
        return min(self.rooms.values()) if self.rooms else 0.0

    @property
    def overall(self) -> float:
        return float(np.mean(list(self.rooms.values()))) if self.rooms else 0.0


def map_coverage(world: World, data: np.ndarray, origin: tuple[float, float], resolution: float,
                 inset: float = 0.15) -> Coverage:
    """Coverage of ``world`` by the map ``data`` (ROS values: 0 free, 100 occupied, -1 unknown;
    row 0 at ``origin``'s y). ``inset`` m along each room's walls is not counted (wall cells)."""
    from sim.worlds.reach import obstacle_grid

    occ, (x0, y0) = obstacle_grid(world, resolution)
    h, w = data.shape
    rooms: dict[str, float] = {}
    for name, r in world.geometry.floorplan.rooms.items():
        xs = np.arange(r.min[0] + inset, r.max[0] - inset, resolution) + resolution / 2
        ys = np.arange(r.min[1] + inset, r.max[1] - inset, resolution) + resolution / 2
        X, Y = np.meshgrid(xs, ys)
        tr, tc = ((Y - y0) / resolution).astype(int), ((X - x0) / resolution).astype(int)
        truly_free = ~occ[np.clip(tr, 0, occ.shape[0] - 1), np.clip(tc, 0, occ.shape[1] - 1)]
        mr, mc = np.floor((Y - origin[1]) / resolution).astype(int), np.floor((X - origin[0]) / resolution).astype(int)
        inside = (mr >= 0) & (mr < h) & (mc >= 0) & (mc < w)
        mapped = np.zeros(X.shape, bool)
        mapped[inside] = data[mr[inside], mc[inside]] == 0
        rooms[name] = float(mapped[truly_free].mean()) if truly_free.any() else 1.0
    sx, sy = world.geometry.robot_start[:2]
    labels, _ = ndimage.label(data == 0)  # 4-connected: a one-cell diagonal line closes
    start = labels[int((sy - origin[1]) / resolution), int((sx - origin[0]) / resolution)]
    if start == 0:
        return Coverage(rooms, False)
    rr, cc = np.nonzero(labels == start)
    X, Y = origin[0] + (cc + 0.5) * resolution, origin[1] + (rr + 0.5) * resolution
    wall = world.geometry.floorplan.wall_thickness / 2 + resolution
    inside = np.zeros(X.shape, bool)
    for r in world.geometry.floorplan.rooms.values():
        inside |= (X >= r.min[0] - wall) & (X <= r.max[0] + wall) & (Y >= r.min[1] - wall) & (Y <= r.max[1] + wall)
    return Coverage(rooms, bool(inside.all()))


def grid_coverage(world: World, grid) -> Coverage:  # type: ignore[no-untyped-def]
    """:func:`map_coverage` of an ``OccupancyGrid`` (``skills.navigation.grid``) or a loaded map file."""
    return map_coverage(world, np.asarray(grid.data), (grid.origin[0], grid.origin[1]), grid.resolution)
