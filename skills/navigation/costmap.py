"""The inflated costmap and the clearance field of an occupancy grid.

Both come from one Euclidean distance transform (``scipy.ndimage.distance_transform_edt``) of the
non-free cells: a cell is *lethal* when the robot's centre there would put its footprint within
``radius`` of an obstacle (Nav2's inflation layer), and its *clearance* is the distance to the
nearest obstacle in metres. The clearance drives both the visibility cost (paths keep to open
space) and the speed profile (full speed only where the way is wide).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy import ndimage

from skills.navigation.grid import OccupancyGrid


@dataclass
class Costmap:
    """Traversable mask and clearance (metres) of a grid for a robot of a given radius."""

    grid: OccupancyGrid
    radius: float
    clearance: np.ndarray
    traversable: np.ndarray

    @classmethod
    def inflate(cls, grid: OccupancyGrid, radius: float) -> "Costmap":
        # Unknown space counts as an obstacle for inflation: never plan along the unexplored edge.
        blocked = grid.data != 0
        clearance = ndimage.distance_transform_edt(~blocked) * grid.resolution
        # A cell is traversable when the footprint disc around its centre touches no obstacle cell:
        # the nearest obstacle cell's centre is >= radius + half a cell away.
        traversable = (clearance > radius + 0.5 * grid.resolution) & ~blocked
        return cls(grid, radius, clearance, traversable)

    def penalty(self, comfort: float = 1.0, weight: float = 4.0) -> np.ndarray:
        """Visibility cost per cell: 0 beyond ``comfort`` metres of free space around the body,
        rising quadratically to ``weight`` at the inflation boundary."""
        margin = np.clip(self.clearance - self.radius, 0.0, None)
        frac = np.clip(1.0 - margin / max(comfort, 1e-9), 0.0, 1.0)
        return weight * frac**2

    def clearance_at(self, rows: np.ndarray, cols: np.ndarray) -> np.ndarray:
        h, w = self.clearance.shape
        rr = np.clip(rows, 0, h - 1)
        cc = np.clip(cols, 0, w - 1)
        out = self.clearance[rr, cc]
        out[(rows < 0) | (rows >= h) | (cols < 0) | (cols >= w)] = 0.0
        return out
