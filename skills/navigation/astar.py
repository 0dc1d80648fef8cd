"""Exact 8-connected A* on a grid: octile heuristic, no corner cutting.

This is the benchmark convention of the MovingAI set (a cardinal step costs 1, a diagonal
sqrt(2), and a diagonal step is legal only when both cardinal cells beside it are free), so the
cost it returns is the optimal length printed in the ``.scen`` files.

Why it is faster than a textbook heapq A* while staying pure Python:

* the grid is padded with one blocked ring, so no bounds checks;
* the legal moves of every cell are precomputed once with numpy as an 8-bit mask, and each of
  the 256 masks maps to a ready list of ``(flat offset, step cost, dx, dy)``, so expanding a node is
  one list lookup instead of eight tests of the free grid;
* ties in ``f`` are broken towards the larger ``g`` (the node nearer the goal). With the octile
  heuristic a large open room is one huge plateau of equal ``f``; breaking ties this way walks
  straight through it instead of flooding it (the trick of Rabin/Sturtevant's grid planners).

The heuristic is the larger of the octile distance and the ALT bounds (A*, Landmarks and the
Triangle inequality; Goldberg and Harrelson, SODA 2005): exact distances from a few landmark cells,
computed once with scipy's C Dijkstra, give ``h(v) = max_L |d(L, goal) - d(L, v)|``, which is
consistent, so the search stays exact while a query across a 512x512 room map expands a few
hundred nodes instead of tens of thousands. The per-query heuristic is one vectorised numpy pass
over the active landmarks (the ones with the best bound at the start).

An optional per-cell ``penalty`` (>= 0) multiplies the step length by ``1 + penalty[target]``; the
octile heuristic stays admissible, so the search is still exact for that cost. The visibility
planner uses it for the clearance cost.
"""

from __future__ import annotations

import heapq
import math
from array import array
from dataclasses import dataclass

import numpy as np
from scipy import ndimage

SQRT2 = math.sqrt(2.0)
# (dy, dx) of the eight moves, bit i of the move mask.
MOVES8: tuple[tuple[int, int], ...] = ((-1, 0), (1, 0), (0, -1), (0, 1), (-1, -1), (-1, 1), (1, -1), (1, 1))


def octile(ax: int, ay: int) -> float:
    """Octile distance of a displacement (|dx|, |dy|)."""
    return ax + ay + (SQRT2 - 2.0) * (ax if ax < ay else ay)


def move_masks(free: np.ndarray) -> np.ndarray:
    """Bit mask of the legal moves of every cell of ``free`` padded with one blocked ring.

    Returns a uint8 array of shape ``(H + 2, W + 2)``; bit ``i`` is set when move ``MOVES8[i]`` from
    that cell is legal under the no-corner-cutting rule.
    """
    p = np.pad(np.asarray(free, dtype=bool), 1, constant_values=False)
    h, w = p.shape
    masks = np.zeros((h, w), dtype=np.uint8)
    inner = (slice(1, h - 1), slice(1, w - 1))

    def shifted(dy: int, dx: int) -> np.ndarray:
        return p[1 + dy : h - 1 + dy, 1 + dx : w - 1 + dx]

    for bit, (dy, dx) in enumerate(MOVES8):
        legal = p[inner] & shifted(dy, dx)
        if dy and dx:
            legal &= shifted(dy, 0) & shifted(0, dx)
        masks[inner] |= legal.astype(np.uint8) << bit
    return masks


def grid_csr(masks: np.ndarray, width: int):
    """Directed CSR graph of the legal moves of a flat padded mask array (costs 1 and sqrt 2)."""
    from scipy.sparse import csr_matrix

    masks = masks.ravel()
    n = masks.size
    us, vs, ws = [], [], []
    for bit, (dy, dx) in enumerate(MOVES8):
        u = np.flatnonzero(masks >> bit & 1)
        us.append(u)
        vs.append(u + dy * width + dx)
        ws.append(np.full(u.size, SQRT2 if (dy and dx) else 1.0))
    return csr_matrix((np.concatenate(ws), (np.concatenate(us), np.concatenate(vs))), shape=(n, n))


@dataclass(frozen=True, slots=True)
class PlanResult:
    """A grid path as ``(row, col)`` cells from start to goal, its cost and the nodes expanded."""

    cells: list[tuple[int, int]]
    cost: float
    expanded: int


class GridAStar:
    """Exact A* over one fixed free grid; build once, query many times."""

    def __init__(self, free: np.ndarray, penalty: np.ndarray | None = None, landmarks: int = 16) -> None:
        self.free = np.asarray(free, dtype=bool)
        self.height, self.width = self.free.shape
        self._w = self.width + 2
        self._masks = move_masks(self.free).ravel().tolist()
        w = self._w
        table = []
        for m in range(256):
            moves = []
            # Cardinals first: on a tie the diagonal-last order keeps paths straight.
            for bit, (dy, dx) in enumerate(MOVES8):
                if m >> bit & 1:
                    moves.append((dy * w + dx, SQRT2 if (dy and dx) else 1.0))
            table.append(tuple(moves))
        self._table = tuple(table)
        self._penalty: list[float] | None = None
        if penalty is not None:
            pen = np.pad(np.asarray(penalty, dtype=float), 1, constant_values=0.0)
            if pen.shape != (self.height + 2, self._w) or np.any(pen < 0):
                raise ValueError("penalty must have the grid's shape and be >= 0")
            self._penalty = (1.0 + pen).ravel().tolist()
        # 4-connected components equal the 8-connected ones under the no-corner-cutting rule.
        labels, _ = ndimage.label(np.pad(self.free, 1, constant_values=False))
        self._labels = labels.ravel()
        self._landmarks, self._dist = self._build_landmarks(landmarks)
        hh, ww = self.height + 2, self._w
        yy, xx = np.divmod(np.arange(hh * ww), ww)
        self._yy, self._xx = yy.astype(np.float64), xx.astype(np.float64)

    def graph(self):
        """The grid as a scipy CSR graph over flat padded indices (see :func:`grid_csr`)."""
        return grid_csr(np.asarray(self._masks, dtype=np.uint8), self._w)

    def flat(self, row: int, col: int) -> int:
        """Flat index of a cell in the padded grid the searches run on."""
        return (row + 1) * self._w + col + 1

    def cell(self, index: int) -> tuple[int, int]:
        """Inverse of :meth:`flat`."""
        r, c = divmod(index, self._w)
        return r - 1, c - 1

    def _build_landmarks(self, k: int) -> tuple[list[int], np.ndarray]:
        """Farthest-point landmarks (each the cell farthest from those chosen) and their distances."""
        if k <= 0 or not self.free.any():
            return [], np.zeros((0, self._labels.size))
        from scipy.sparse.csgraph import dijkstra

        graph = self.graph()
        sizes = np.bincount(self._labels)
        sizes[0] = 0
        big = int(np.argmax(sizes))
        cells = np.flatnonzero(self._labels == big)
        chosen: list[int] = []
        dists: list[np.ndarray] = []
        seed = int(cells[len(cells) // 2])
        far = dijkstra(graph, indices=seed)
        far[~np.isfinite(far)] = -1
        nearest = None
        for _ in range(k):
            cand = int(np.argmax(far if nearest is None else nearest))
            chosen.append(cand)
            d = dijkstra(graph, indices=cand)
            d[~np.isfinite(d)] = np.nan
            dists.append(d)
            dd = np.where(np.isnan(d), -1.0, d)
            nearest = dd if nearest is None else np.minimum(nearest, dd)
        return chosen, np.vstack(dists)

    def _heuristic(self, si: int, gi: int, active: int = 6) -> array:
        """Per-cell heuristic to ``gi``: max(octile, the ALT bounds of the best landmarks)."""
        gy, gx = divmod(gi, self._w)
        ay = np.abs(self._yy - gy)
        ax = np.abs(self._xx - gx)
        h = ax + ay + (SQRT2 - 2.0) * np.minimum(ax, ay)
        if len(self._landmarks):
            dg = self._dist[:, gi]
            ds = self._dist[:, si]
            ok = np.isfinite(dg) & np.isfinite(ds)
            if ok.any():
                rows = np.flatnonzero(ok)
                rows = rows[np.argsort(-np.abs(dg[rows] - ds[rows]))[:active]]
                for r in rows:
                    bound = np.abs(self._dist[r] - dg[r])
                    np.fmax(h, bound, out=h)
        return array("d", h.tobytes())

    def is_free(self, row: int, col: int) -> bool:
        return 0 <= row < self.height and 0 <= col < self.width and bool(self.free[row, col])

    def plan(self, start: tuple[int, int], goal: tuple[int, int]) -> PlanResult | None:
        """Optimal path between two free ``(row, col)`` cells, or ``None`` when none exists."""
        w = self._w
        si = (start[0] + 1) * w + start[1] + 1
        gi = (goal[0] + 1) * w + goal[1] + 1
        if not (self.is_free(*start) and self.is_free(*goal)):
            return None
        if si == gi:
            return PlanResult([tuple(start)], 0.0, 0)
        if self._labels[si] != self._labels[gi]:
            return None  # different components: no path, and no flood of the map to find that out
        masks, table, pen = self._masks, self._table, self._penalty
        hv = self._heuristic(si, gi)
        g = {si: 0.0}
        parent = {si: -1}
        push, pop = heapq.heappush, heapq.heappop
        heap = [(hv[si], -0.0, si)]
        expanded = 0
        while heap:
            _f, ng, u = pop(heap)
            gu = -ng
            if gu > g[u]:
                continue  # stale entry
            if u == gi:
                break
            expanded += 1
            for off, step in table[masks[u]]:
                v = u + off
                nv = gu + (step if pen is None else step * pen[v])
                old = g.get(v)
                if old is None or nv < old:
                    g[v] = nv
                    parent[v] = u
                    push(heap, (nv + hv[v], -nv, v))
        else:
            return None
        cells = []
        u = gi
        while u != -1:
            r, c = divmod(u, w)
            cells.append((r - 1, c - 1))
            u = parent[u]
        cells.reverse()
        return PlanResult(cells, g[gi], expanded)


def path_cost(cells: list[tuple[int, int]], free: np.ndarray) -> tuple[float, bool]:
    """Octile length of a ``(row, col)`` path and whether it is valid (free, adjacent, no corner cut)."""
    h, w = free.shape
    total, ok = 0.0, True
    for i, (r, c) in enumerate(cells):
        if not (0 <= r < h and 0 <= c < w and free[r, c]):
            ok = False
            continue
        if i:
            pr, pc = cells[i - 1]
            dr, dc = r - pr, c - pc
            if max(abs(dr), abs(dc)) != 1:
                ok = False
            elif dr and dc:
                total += SQRT2
                if not (free[pr + dr, pc] and free[pr, pc + dc]):
                    ok = False
            else:
                total += 1.0
    return total, ok
