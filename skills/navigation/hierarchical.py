"""Hierarchical path planning: HPA* (Botea, Mueller and Schaeffer, J. Game Dev. 2004).

The grid is cut into square clusters. Where two neighbouring clusters share a run of free border
cells there is an *entrance*; each entrance gets one transition (a pair of cells, one each side,
one cardinal step apart) at its middle, or several along a long run. The abstract graph has a
node per transition cell, an edge across every transition, and inside each cluster the exact
distances between all of its nodes, precomputed once with scipy's C Dijkstra (which also keeps
the predecessor trees that later turn an abstract edge back into cells).

A query connects start and goal to the nodes of their clusters (two Dijkstras on a cluster of
about a thousand cells), searches the abstract graph of a few thousand nodes (C Dijkstra again),
and refines the abstract path by concatenating the stored intra-cluster paths. So a query across
a 512x512 map never touches the cells of the clusters it crosses. The price is optimality: a path
must pass through transition cells; with transitions every few cells of a long entrance the
length stays within about 1 % of optimal on the MovingAI room maps (see benchmarks/nav_speed.py).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.sparse import csr_matrix
from scipy.sparse.csgraph import dijkstra

from skills.navigation.astar import SQRT2, GridAStar, PlanResult


@dataclass(slots=True)
class _Cluster:
    cells: np.ndarray  # flat padded indices of the cluster's free cells
    graph: csr_matrix  # the cluster's own sub-graph (local indices)
    nodes: list[int]  # abstract node ids of the transition cells inside it
    local: np.ndarray  # local index of each node
    pred: np.ndarray  # predecessor rows (local indices), one per node


class HierarchicalPlanner:
    """HPA* over a fixed free grid. ``cluster`` is the cluster side in cells; ``spacing`` the
    distance between transitions along a long entrance."""

    def __init__(self, free: np.ndarray, cluster: int = 32, spacing: int = 3, exact: GridAStar | None = None,
                 penalty: np.ndarray | None = None) -> None:
        self.free = np.asarray(free, dtype=bool)
        self.exact = exact if exact is not None else GridAStar(self.free, landmarks=0)
        self.cluster = cluster
        h, w = self.free.shape
        self._w = w + 2
        graph = self.exact.graph()
        self._pen: np.ndarray | None = None
        if penalty is not None:
            # Symmetric clearance cost: step * (1 + mean penalty of its two cells), so the start
            # and goal searches (which run outwards from each end) see the same costs.
            pen = np.pad(np.asarray(penalty, dtype=float), 1).ravel()
            graph = graph.tocoo()
            rows, cols = graph.row, graph.col
            graph = csr_matrix((graph.data * (1.0 + 0.5 * (pen[rows] + pen[cols])), (rows, cols)), shape=graph.shape)
            self._pen = pen
        self._cluster_of = np.full((h + 2) * self._w, -1, dtype=np.int32)
        self._local_of = np.full((h + 2) * self._w, -1, dtype=np.int32)
        self._node_cell: list[int] = []
        node_of_cell: dict[int, int] = {}
        inter_u: list[int] = []
        inter_v: list[int] = []

        def node(cell: int) -> int:
            if cell not in node_of_cell:
                node_of_cell[cell] = len(self._node_cell)
                self._node_cell.append(cell)
            return node_of_cell[cell]

        rows, cols = -(-h // cluster), -(-w // cluster)
        self._grid_shape = (rows, cols)
        fp = np.pad(self.free, 1, constant_values=False)
        # Entrances on vertical borders (between cluster columns) and horizontal ones.
        for axis in (0, 1):
            limit = w if axis == 0 else h
            for b in range(cluster, limit, cluster):
                if axis == 0:  # border between columns b-1 and b
                    a_side, b_side = fp[1 : h + 1, b], fp[1 : h + 1, b + 1]
                else:  # border between rows b-1 and b
                    a_side, b_side = fp[b, 1 : w + 1], fp[b + 1, 1 : w + 1]
                both = a_side & b_side
                for seg_start, seg_end in _runs(both, cluster):
                    for k in _transitions(seg_start, seg_end, spacing):
                        if axis == 0:
                            ca, cb = (k + 1) * self._w + b, (k + 1) * self._w + b + 1
                        else:
                            ca, cb = b * self._w + k + 1, (b + 1) * self._w + k + 1
                        inter_u.append(node(ca))
                        inter_v.append(node(cb))
        self._clusters: list[_Cluster] = []
        edges_u, edges_v = list(inter_u) + list(inter_v), list(inter_v) + list(inter_u)
        if self._pen is None:
            edges_w = [1.0] * (2 * len(inter_u))
        else:
            cross = (1.0 + 0.5 * (self._pen[self._node_cell_arr(inter_u)] + self._pen[self._node_cell_arr(inter_v)])).tolist()
            edges_w = cross + cross
        node_cells = np.asarray(self._node_cell, dtype=np.int64)
        node_cluster = np.empty(len(node_cells), dtype=np.int32)
        for cr in range(rows):
            for cc in range(cols):
                r0, c0 = cr * cluster, cc * cluster
                sub = fp[r0 + 1 : min(r0 + cluster, h) + 1, c0 + 1 : min(c0 + cluster, w) + 1]
                rr, cc_ = np.nonzero(sub)
                cells = (rr + r0 + 1) * self._w + (cc_ + c0 + 1)
                cid = len(self._clusters)
                self._cluster_of[cells] = cid
                self._local_of[cells] = np.arange(cells.size, dtype=np.int32)
                g = graph[cells][:, cells].tocsr()
                self._clusters.append(_Cluster(cells, g, [], np.zeros(0, dtype=np.int32), np.zeros((0, 0), dtype=np.int32)))
        for n, cell in enumerate(node_cells):
            cid = int(self._cluster_of[cell])
            node_cluster[n] = cid
            self._clusters[cid].nodes.append(n)
        for cl in self._clusters:
            if not cl.nodes:
                continue
            cl.local = self._local_of[node_cells[cl.nodes]]
            dist, pred = dijkstra(cl.graph, indices=cl.local, return_predecessors=True)
            cl.pred = pred.astype(np.int32)
            sub = dist[:, cl.local]
            i, j = np.nonzero(np.isfinite(sub) & (sub > 0))
            nodes = np.asarray(cl.nodes)
            edges_u.extend(nodes[i].tolist())
            edges_v.extend(nodes[j].tolist())
            edges_w.extend(sub[i, j].tolist())
        self._node_cluster = node_cluster
        self.n_nodes = len(self._node_cell)
        self._eu = np.asarray(edges_u, dtype=np.int64)
        self._ev = np.asarray(edges_v, dtype=np.int64)
        self._ew = np.asarray(edges_w, dtype=np.float64)

    def _node_cell_arr(self, nodes: list[int]) -> np.ndarray:
        return np.asarray(self._node_cell, dtype=np.int64)[np.asarray(nodes, dtype=np.int64)]

    # -- query -------------------------------------------------------------------------------
    def plan(self, start: tuple[int, int], goal: tuple[int, int]) -> PlanResult | None:
        """A path between two free ``(row, col)`` cells through the abstract graph, or ``None``."""
        ex = self.exact
        if not (ex.is_free(*start) and ex.is_free(*goal)):
            return None
        si, gi = ex.flat(*start), ex.flat(*goal)
        if ex._labels[si] != ex._labels[gi]:
            return None
        if si == gi:
            return PlanResult([tuple(start)], 0.0, 0)
        cs, cg = self._clusters[self._cluster_of[si]], self._clusters[self._cluster_of[gi]]
        ls, lg = int(self._local_of[si]), int(self._local_of[gi])
        ds, ps = dijkstra(cs.graph, indices=ls, return_predecessors=True)
        dg, pg = dijkstra(cg.graph, indices=lg, return_predecessors=True)
        n = self.n_nodes
        s_node, g_node = n, n + 1
        su = np.full(len(cs.nodes), s_node)
        sw = ds[cs.local]
        gw = dg[cg.local]
        ok_s, ok_g = np.isfinite(sw), np.isfinite(gw)
        eu = np.concatenate([self._eu, su[ok_s], np.asarray(cg.nodes, dtype=np.int64)[ok_g]])
        ev = np.concatenate([self._ev, np.asarray(cs.nodes, dtype=np.int64)[ok_s], np.full(int(ok_g.sum()), g_node)])
        ew = np.concatenate([self._ew, sw[ok_s], gw[ok_g]])
        direct = ds[lg] if cs is cg else np.inf
        if cs is cg and np.isfinite(direct):
            eu = np.append(eu, s_node)
            ev = np.append(ev, g_node)
            ew = np.append(ew, direct)
        # Zero-length edges (start on a transition cell) must survive the sparse matrix.
        ew = np.maximum(ew, 1e-9)
        a = csr_matrix((ew, (eu, ev)), shape=(n + 2, n + 2))
        dist, pred = dijkstra(a, indices=s_node, return_predecessors=True, limit=np.inf)
        if not np.isfinite(dist[g_node]):
            return None
        chain = [g_node]
        while chain[-1] != s_node:
            chain.append(int(pred[chain[-1]]))
        chain.reverse()
        return self._refine(chain, si, gi, cs, ps, cg, pg)

    def _refine(self, chain: list[int], si: int, gi: int, cs: _Cluster, ps: np.ndarray,
                cg: _Cluster, pg: np.ndarray) -> PlanResult:
        """Turn the abstract node chain back into grid cells (flat padded indices)."""
        n = self.n_nodes
        out: list[int] = []
        inner = chain[1:-1]
        if not inner:  # direct, inside one cluster
            out = _walk(ps, int(self._local_of[gi]), cs.cells)
        else:
            out = _walk(ps, int(self._local_of[self._node_cell[inner[0]]]), cs.cells)
            for a, b in zip(inner, inner[1:]):
                cb = self._node_cell[b]
                cl_a, cl_b = self._node_cluster[a], self._node_cluster[b]
                if cl_a != cl_b:
                    out.append(cb)
                    continue
                cl = self._clusters[cl_a]
                row = cl.nodes.index(a)
                seg = _walk(cl.pred[row], int(self._local_of[cb]), cl.cells)
                out.extend(seg[1:])
            tail = _walk(pg, int(self._local_of[self._node_cell[inner[-1]]]), cg.cells)
            tail.reverse()
            out.extend(tail[1:])
        del n
        cells = [self.exact.cell(c) for c in out]
        cost = 0.0
        for (r0, c0), (r1, c1) in zip(cells, cells[1:]):
            cost += SQRT2 if (r0 != r1 and c0 != c1) else 1.0
        return PlanResult(cells, cost, len(chain))


def _walk(pred: np.ndarray, target: int, cells: np.ndarray) -> list[int]:
    """Flat cells from a predecessor tree's root to ``target`` (local index)."""
    out = [target]
    while True:
        p = int(pred[out[-1]])
        if p < 0:
            break
        out.append(p)
    out.reverse()
    return cells[out].tolist()


def _runs(mask: np.ndarray, cluster: int) -> list[tuple[int, int]]:
    """Maximal runs of True in ``mask``, also split at cluster boundaries (inclusive ends)."""
    m = mask.astype(np.int8)
    edges = np.diff(np.concatenate([[0], m, [0]]))
    starts, ends = np.flatnonzero(edges == 1), np.flatnonzero(edges == -1) - 1
    out = []
    for s, e in zip(starts.tolist(), ends.tolist()):
        while s // cluster != e // cluster:
            cut = (s // cluster + 1) * cluster - 1
            out.append((s, cut))
            s = cut + 1
        out.append((s, e))
    return out


def _transitions(s: int, e: int, spacing: int) -> list[int]:
    """Transition positions along an entrance run: its middle if short, else ends and every ``spacing``."""
    length = e - s + 1
    if length <= spacing:
        return [(s + e) // 2]
    pos = list(range(s, e + 1, spacing))
    if pos[-1] != e:
        pos.append(e)
    return pos
