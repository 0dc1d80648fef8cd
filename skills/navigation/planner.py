"""The navigation planner: one entry point over the grid planners, the costmap and smoothing.

Modes (Paper 5.1):

``visibility`` (default)
    the clearance cost from the distance transform keeps the path in open space; the search is
    the hierarchical HPA* layer over that cost (a query across the home never touches every cell);
    the grid path is string-pulled into straight segments on the inflated grid and given a speed
    profile that reaches the robot's top speed where the clearance is high.
``exact``
    8-connected A* with the octile heuristic and no corner cutting on the inflated grid: the
    shortest grid path, no clearance cost, no smoothing (what the MovingAI benchmark measures).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from skills.navigation.astar import GridAStar, PlanResult
from skills.navigation.costmap import Costmap
from skills.navigation.grid import GoalError, OccupancyGrid, nearest_free
from skills.navigation.hierarchical import HierarchicalPlanner
from skills.navigation.smoothing import SpeedProfile, smooth, speed_profile

MODES = ("visibility", "exact")


@dataclass(frozen=True)
class NavPath:
    """A planned path: grid cells, straight-segment waypoints (world), and the speed profile."""

    cells: list[tuple[int, int]]
    waypoints: np.ndarray
    profile: SpeedProfile
    grid_cost: float
    mode: str

    @property
    def length(self) -> float:
        return self.profile.length


class NavPlanner:
    """Plans on one occupancy grid for one robot footprint. Build once per map (the planners
    precompute their landmark distances and cluster graphs), query many times."""

    def __init__(self, grid: OccupancyGrid, radius: float, v_max: float = 0.22, a_max: float = 1.0,
                 comfort: float = 0.5, mode: str = "visibility", cluster_m: float = 1.6, landmarks: int = 8) -> None:
        if mode not in MODES:
            raise GoalError(f"unknown planner mode {mode!r}", hint=f"one of {', '.join(MODES)}")
        self.grid = grid
        self.mode = mode
        self.v_max, self.a_max, self.comfort = v_max, a_max, comfort
        self.costmap = Costmap.inflate(grid, radius)
        free = self.costmap.traversable
        if mode == "exact":
            self._search = GridAStar(free, landmarks=landmarks)
        else:
            cluster = max(8, int(round(cluster_m / grid.resolution)))
            self._search = HierarchicalPlanner(free, cluster=cluster, penalty=self.costmap.penalty(comfort))

    def set_obstacles(self, extra: np.ndarray) -> "NavPlanner":
        """A planner for the same map with extra occupied cells (re-planning around a blockage)."""
        data = self.grid.data.copy()
        data[extra] = 100
        g = OccupancyGrid(data, self.grid.resolution, self.grid.origin, self.grid.occupied_thresh, self.grid.free_thresh)
        return NavPlanner(g, self.costmap.radius, self.v_max, self.a_max, self.comfort, self.mode)

    def _start_cell(self, start: tuple[float, float]) -> tuple[int, int]:
        """The start cell; a robot that swerved into the inflation zone (free in the raw map but
        too close to a wall by the footprint margin) starts from the nearest traversable cell."""
        try:
            return self.grid.check_point(*start, what="start", free=self.costmap.traversable)
        except GoalError:
            r, c = self.grid.check_point(*start, what="start")
            near = nearest_free(self.costmap.traversable, r, c)
            if near is None or math.hypot(near[0] - r, near[1] - c) * self.grid.resolution > 0.3:
                raise
            return near

    def plan(self, start: tuple[float, float], goal: tuple[float, float]) -> NavPath:
        """Plan between two world points; :class:`GoalError` when either cannot be used or no
        path exists."""
        s = self._start_cell(start)
        g = self.grid.check_point(*goal, what="goal", free=self.costmap.traversable)
        res: PlanResult | None = self._search.plan(s, g)
        if res is None:
            raise GoalError(f"no path from ({start[0]:.2f}, {start[1]:.2f}) to ({goal[0]:.2f}, {goal[1]:.2f})",
                            hint="the goal is in a part of the map the robot's footprint cannot reach "
                                 "(a closed door or a gap narrower than the robot)", reference="nav-no-path")
        cells = res.cells
        way_cells = smooth(cells, self.costmap, self.comfort) if self.mode != "exact" else cells
        rr = np.array([c[0] for c in way_cells])
        cc = np.array([c[1] for c in way_cells])
        wx, wy = self.grid.cell_to_world(rr, cc)
        pts = np.column_stack([np.atleast_1d(wx), np.atleast_1d(wy)])
        # The exact start and goal points, not their cell centres.
        pts[0] = start
        pts[-1] = goal
        prof = speed_profile(pts, self.costmap, self.v_max, self.a_max)
        return NavPath(cells, pts, prof, res.cost, self.mode)
