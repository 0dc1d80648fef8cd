"""Occupancy mapping from lidar scans: log-odds ray casting (Thrun, Burgard, Fox, ch. 9).

Every beam marks the cells it passes through as more likely free and the cell it ends in as more
likely occupied; a beam that returns nothing (``inf``) clears up to ``max_range`` and marks
nothing. All beams of a scan are cast at once: each beam is sampled every half cell along its
length (a beams x samples array), the sampled cells of the scan are made unique so a cell is
updated at most once per scan, and the updates are added with ``np.add.at``. Log-odds are
clamped so a cell can change its mind when a door opens or a chair moves.

The mapper integrates each scan at the pose it is given; ``homebot map build`` gives it the
robot's own estimate (ICP-based SLAM, :mod:`skills.navigation.slam`). It also keeps the mean
of the beam end points that fell in each cell, so scan matching aligns to where the surfaces
were measured, not to cell centres (walls on cell boundaries would bias every match by half a
cell).
"""

from __future__ import annotations

import math

import numpy as np

from skills.navigation.grid import FREE, OCCUPIED, UNKNOWN, OccupancyGrid


class LogOddsMapper:
    """A log-odds grid over a fixed world rectangle."""

    def __init__(self, xmin: float, ymin: float, xmax: float, ymax: float, resolution: float = 0.05,
                 l_occ: float = 0.85, l_free: float = -0.4, clamp: float = 5.0, max_range: float = 8.0) -> None:
        self.resolution = resolution
        self.origin = (xmin, ymin, 0.0)
        w = int(math.ceil((xmax - xmin) / resolution))
        h = int(math.ceil((ymax - ymin) / resolution))
        self.logodds = np.zeros((h, w), dtype=np.float32)
        self.l_occ, self.l_free, self.clamp, self.max_range = l_occ, l_free, clamp, max_range
        self.scans = 0
        self.hit_box = [math.inf, math.inf, -math.inf, -math.inf]  # xmin, ymin, xmax, ymax of hits
        self.hit_sum = np.zeros((h, w, 2), dtype=np.float64)  # sum of end points per cell (x, y)
        self.hit_count = np.zeros((h, w), dtype=np.int32)

    def clear_footprint(self, x: float, y: float, radius: float) -> None:
        """Mark the cells under the robot free: it stands there (costmap_2d's footprint clearing),
        and its own laser cannot see the floor under it."""
        h, w = self.logodds.shape
        ox, oy, _ = self.origin
        n = int(math.ceil(radius / self.resolution))
        r0, c0 = int((y - oy) / self.resolution), int((x - ox) / self.resolution)
        rr, cc = np.mgrid[r0 - n : r0 + n + 1, c0 - n : c0 + n + 1]
        d = np.hypot((cc + 0.5) * self.resolution + ox - x, (rr + 0.5) * self.resolution + oy - y)
        ok = (d <= radius) & (rr >= 0) & (rr < h) & (cc >= 0) & (cc < w)
        self.logodds[rr[ok], cc[ok]] = np.minimum(self.logodds[rr[ok], cc[ok]], -self.clamp)

    def integrate(self, ranges: np.ndarray, angles: np.ndarray, sensor_pose: tuple[float, float, float]) -> None:
        """Add one scan taken from ``sensor_pose`` = (x, y, yaw) of the sensor in the world."""
        r = np.asarray(ranges, dtype=float)
        a = np.asarray(angles, dtype=float) + sensor_pose[2]
        hit = np.isfinite(r) & (r < self.max_range)
        length = np.where(hit, r, self.max_range)
        length = np.where(np.isfinite(length), length, self.max_range)
        step = 0.5 * self.resolution
        n = np.ceil(length / step).astype(int)
        m = int(n.max()) if n.size else 0
        if m == 0:
            return
        t = np.arange(m) * step
        valid = t[None, :] < (length[:, None] - 0.5 * self.resolution)
        xs = sensor_pose[0] + np.cos(a)[:, None] * t[None, :]
        ys = sensor_pose[1] + np.sin(a)[:, None] * t[None, :]
        h, w = self.logodds.shape
        ox, oy, _ = self.origin
        cols = np.floor((xs - ox) / self.resolution).astype(int)
        rows = np.floor((ys - oy) / self.resolution).astype(int)
        inside = valid & (rows >= 0) & (rows < h) & (cols >= 0) & (cols < w)
        free_idx = np.unique(rows[inside] * w + cols[inside])
        ex = sensor_pose[0] + np.cos(a[hit]) * r[hit]
        ey = sensor_pose[1] + np.sin(a[hit]) * r[hit]
        hc = np.floor((ex - ox) / self.resolution).astype(int)
        hr = np.floor((ey - oy) / self.resolution).astype(int)
        ok = (hr >= 0) & (hr < h) & (hc >= 0) & (hc < w)
        flat_hits = hr[ok] * w + hc[ok]
        hit_idx = np.unique(flat_hits)
        np.add.at(self.hit_count.ravel(), flat_hits, 1)
        sums = self.hit_sum.reshape(-1, 2)
        np.add.at(sums[:, 0], flat_hits, ex[ok])
        np.add.at(sums[:, 1], flat_hits, ey[ok])
        if ex.size:
            b = self.hit_box
            self.hit_box = [min(b[0], float(ex.min())), min(b[1], float(ey.min())),
                            max(b[2], float(ex.max())), max(b[3], float(ey.max()))]
        free_idx = np.setdiff1d(free_idx, hit_idx, assume_unique=True)
        flat = self.logodds.ravel()
        flat[free_idx] += self.l_free
        flat[hit_idx] += self.l_occ
        np.clip(flat, -self.clamp, self.clamp, out=flat)
        self.scans += 1

    def surface_points(self, threshold: float = 1.0, free_side: bool = False) -> np.ndarray:
        """The mean measured end point of every occupied cell (N x 2, metres): scan matching's target.

        ``free_side``: also every cell beside an occupied one (8-neighbourhood) that holds hits of
        its own (two or more), whatever its log-odds. A surface's noisy end points fall on both
        sides of it; the cell behind it keeps its long hits and stays occupied (no beam crosses
        it), but the cell on its free side, which the beams that overshoot cross, often ends up
        free, and its short hits are dropped. The occupied cells alone then put the surfaces
        behind where they were measured (up to half the range noise, ~1 cm on cell boundaries),
        and a scan matched to them pulls the pose toward the faces it sees most of: the survey's
        SLAM drifted 0.8 cm in one turn on the spot and 1-2 cm in four legs, and its 1 cm layer
        (``homebot map survey``) carried that offset into every localisation estimate."""
        occ = (self.logodds > threshold) & (self.hit_count > 0)
        sel = occ
        if free_side:
            from scipy import ndimage

            sel = occ | ((self.hit_count >= 2) & ndimage.binary_dilation(occ, structure=np.ones((3, 3), bool)))
        n = self.hit_count[sel][:, None].astype(np.float64)
        return self.hit_sum[sel] / n

    def grid(self, occ_threshold: float = 0.5, free_threshold: float = -0.5) -> OccupancyGrid:
        """The trinary occupancy grid: occupied above, free below the thresholds, else unknown."""
        data = np.full(self.logodds.shape, UNKNOWN, dtype=np.int8)
        data[self.logodds < free_threshold] = FREE
        data[self.logodds > occ_threshold] = OCCUPIED
        return OccupancyGrid(data, self.resolution, self.origin)


def frontiers(grid: OccupancyGrid, reachable: np.ndarray) -> np.ndarray:
    """Reachable free cells next to unknown space (Yamauchi 1997), as an N x 2 (row, col) array."""
    from scipy import ndimage

    unknown = grid.data == UNKNOWN
    near_unknown = ndimage.binary_dilation(unknown, structure=np.ones((3, 3), bool))
    return np.argwhere(reachable & near_unknown)


def close_furniture(grid: OccupancyGrid, leg_area: float = 0.04, span: float = 1.6) -> OccupancyGrid:
    """Fill the footprint of furniture the laser sees only as legs.

    A planar lidar at 18 cm sees the legs of a table, not its top, so the bare map has gaps the
    robot's body (and its head at 1 m) would not fit through. Small isolated blobs (legs,
    at most ``leg_area`` m^2) that lie within ``span`` of each other in groups of three or more
    are taken as one piece of furniture and the convex hull of the group is marked occupied.
    """
    import cv2
    from scipy import ndimage
    from scipy.cluster.hierarchy import fcluster, linkage

    occ = grid.data == OCCUPIED
    labels, n = ndimage.label(occ, structure=np.ones((3, 3), bool))
    if n == 0:
        return grid
    sizes = ndimage.sum(occ, labels, index=np.arange(1, n + 1)) * grid.resolution**2
    small = np.flatnonzero(sizes <= leg_area) + 1
    # a leg is compact: a short piece of a line (the side of a bed seen at a grazing angle) is not
    boxes = ndimage.find_objects(labels)
    small = np.array([m for m in small if max(boxes[m - 1][0].stop - boxes[m - 1][0].start,
                                              boxes[m - 1][1].stop - boxes[m - 1][1].start) * grid.resolution <= 0.2],
                     dtype=int)
    if small.size < 3:
        return grid
    # a fragment next to a wall is a piece of wall the laser saw through a gap, not a leg
    big = np.isin(labels, np.flatnonzero(sizes > leg_area) + 1)
    near_wall = ndimage.distance_transform_edt(~big) * grid.resolution < 0.25
    small = np.array([m for m in small if not np.any(near_wall[labels == m])], dtype=int)
    if small.size < 3:
        return grid
    cents = np.array(ndimage.center_of_mass(occ, labels, small)) * grid.resolution
    # complete linkage: every two legs of one piece are within ``span`` of each other
    comp = fcluster(linkage(cents, method="complete"), t=span, criterion="distance") - 1
    k = int(comp.max()) + 1
    data = grid.data.copy()
    for g in range(k):
        members = small[comp == g]
        if members.size < 3:
            continue
        rr, cc = np.nonzero(np.isin(labels, members))
        pts = np.column_stack([cc, rr]).astype(np.int32)
        hull = cv2.convexHull(pts)
        # the legs of one piece stand at the corners of a rectangle: a group whose hull fills
        # little of its smallest enclosing rectangle is legs of different pieces, left alone
        rect = cv2.minAreaRect(pts)
        if cv2.contourArea(hull) < 0.6 * max(rect[1][0] * rect[1][1], 1e-9):
            continue
        filled = np.zeros(data.shape, np.uint8)
        cv2.fillConvexPoly(filled, hull, 1)
        data[filled.astype(bool)] = OCCUPIED
    return OccupancyGrid(data, grid.resolution, grid.origin, grid.occupied_thresh, grid.free_thresh)


def map_agreement(built: OccupancyGrid, truth: np.ndarray, tolerance: float = 0.1) -> dict[str, float]:
    """How well a built map agrees with the true occupancy ``truth`` (a boolean grid on the same
    cells, e.g. the physics' slice at the scan height): scoring for tests and benchmarks.

    * ``precision``: of the cells the map calls occupied, the share within ``tolerance`` of a
      truly occupied cell (furniture the map completed from its legs counts against it);
    * ``recall``: of the true surfaces the laser could see (truly occupied cells next to cells
      the map calls free), the share the map has occupied within ``tolerance``;
    * ``free``: of the cells the map calls free, the share that are truly free;
    * ``f1``: the harmonic mean of precision and recall.
    """
    from scipy import ndimage

    occ = built.data == OCCUPIED
    free = built.data == FREE
    near_truth = ndimage.distance_transform_edt(~truth) * built.resolution <= tolerance
    near_built = ndimage.distance_transform_edt(~occ) * built.resolution <= tolerance
    seen = truth & ndimage.binary_dilation(free & ~truth, structure=np.ones((3, 3), bool))
    precision = float(near_truth[occ].mean()) if occ.any() else 0.0
    recall = float(near_built[seen].mean()) if seen.any() else 0.0
    free_ok = float((~truth[free]).mean()) if free.any() else 0.0
    f1 = 2 * precision * recall / (precision + recall) if precision + recall > 0 else 0.0
    return {"precision": precision, "recall": recall, "free": free_ok, "f1": f1}


def surface_grid(mapper: LogOddsMapper, grid: OccupancyGrid, resolution: float = 0.01, pool: int = 1) -> OccupancyGrid:
    """The localisation map: the surfaces where the laser measured them, at ``resolution``.

    A likelihood field built on a 5 cm grid puts every surface at the centre of the cell it
    marked, up to half a cell (2.5 cm) from where it was measured, and the same offset holds for
    every beam on that surface, so it does not average out: a room whose walls all lie near cell
    boundaries biases the pose by that much (the apartment's kitchen: 5 cm at the sink). The
    mapper keeps the mean end point of the beams that fell in each cell; here each occupied cell
    of ``grid`` (on the mapper's cell lattice, e.g. cropped) becomes its mean hit point, joined by
    a segment to its occupied 8-neighbours, rasterised on a grid ``k`` times finer; free cells are
    ``grid``'s free cells (subdivided), the rest unknown. Cells marked occupied without any
    measured hit (furniture completed from its legs, a doorway closed at the house's edge) are
    left out: the laser never saw a surface there.

    Each cell's point is the mean of the hits in the occupied cells within ``pool`` cells of it
    (a 3 x 3 block by default), not in the cell alone: a surface on a cell boundary splits its
    noisy hits between the two cells, and each cell's own mean sits half the noise's spread
    (about 1 cm for the UST-20LX) off the surface, on its side; the block straddles the
    boundary and its mean does not.

    The block's mean is over every cell of the block that holds hits, occupied or not: the cell
    on the surface's free side gets the hits that fell short (noise toward the robot), but the
    beams that overshoot the surface cross it, so it ends up free in the log-odds grid, while
    the cell behind the surface, which no beam crosses, keeps its long hits and stays occupied.
    A mean over the occupied cells only therefore put surfaces behind where they were measured
    (up to ~1 cm where they lie on cell boundaries, as the apartment's walls do). The same
    selection in the survey SLAM's scan-matching target was the larger part of the old layer's
    offset (:meth:`LogOddsMapper.surface_points`).
    """
    import cv2

    k = max(1, round(grid.resolution / resolution))
    fine = grid.resolution / k
    gox, goy, _ = grid.origin
    mox, moy, _ = mapper.origin
    dr, dc = round((goy - moy) / grid.resolution), round((gox - mox) / grid.resolution)
    h, w = grid.shape
    counts = mapper.hit_count[dr : dr + h, dc : dc + w]
    sums = mapper.hit_sum[dr : dr + h, dc : dc + w]
    occ = (grid.data == OCCUPIED) & (counts > 0)
    from scipy import ndimage

    win = 2 * max(0, int(pool)) + 1
    # block sums over every cell with hits (box filter x window area = sum over the window): the
    # free-side cell's short hits belong to the surface as much as the occupied cell's long ones
    cnt = ndimage.uniform_filter(counts.astype(np.float64), win, mode="constant") * win * win
    sx = ndimage.uniform_filter(sums[..., 0].astype(np.float64), win, mode="constant") * win * win
    sy = ndimage.uniform_filter(sums[..., 1].astype(np.float64), win, mode="constant") * win * win
    mean = np.zeros((h, w, 2))
    mean[occ, 0] = sx[occ] / cnt[occ]
    mean[occ, 1] = sy[occ] / cnt[occ]
    # fine pixel coordinates (col, row) of each mean point
    px = np.zeros((h, w, 2), dtype=np.int32)
    px[..., 0] = np.floor((mean[..., 0] - gox) / fine).astype(np.int32)
    px[..., 1] = np.floor((mean[..., 1] - goy) / fine).astype(np.int32)
    canvas = np.zeros((h * k, w * k), dtype=np.uint8)
    rows, cols = np.nonzero(occ)
    for r, c in zip(rows.tolist(), cols.tolist(), strict=True):
        p = (px[r, c, 0].item(), px[r, c, 1].item())
        canvas[min(max(p[1], 0), h * k - 1), min(max(p[0], 0), w * k - 1)] = 1
        for nr, nc in ((r, c + 1), (r + 1, c - 1), (r + 1, c), (r + 1, c + 1)):
            if 0 <= nr < h and 0 <= nc < w and occ[nr, nc]:
                cv2.line(canvas, p, (px[nr, nc, 0].item(), px[nr, nc, 1].item()), 1, 1)
    data = np.full(canvas.shape, UNKNOWN, dtype=np.int8)
    data[np.kron(grid.data == FREE, np.ones((k, k), dtype=bool))] = FREE
    data[canvas > 0] = OCCUPIED
    return OccupancyGrid(data, fine, grid.origin, grid.occupied_thresh, grid.free_thresh)
