"""Euclidean cluster extraction (PCL's ``EuclideanClusterExtraction``) on a scipy cKDTree.

Two points belong to one cluster when a chain of neighbours closer than ``tolerance`` joins
them; clusters outside ``[min_size, max_size]`` are dropped (label -1), as in PCL. Implemented as
the connected components of the tolerance graph (``query_pairs`` + scipy's csgraph), which gives
exactly PCL's clusters.
"""

from __future__ import annotations

import numpy as np


def euclidean_clusters(points: np.ndarray, tolerance: float = 0.02, min_size: int = 100,
                       max_size: int | None = 25000) -> np.ndarray:
    """Per-point cluster labels, ``0..k-1`` ordered by decreasing size, ``-1`` for dropped points."""
    from scipy.sparse import coo_matrix
    from scipy.spatial import cKDTree

    n = len(points)
    if n == 0:
        return np.zeros(0, dtype=np.int64)
    pairs = cKDTree(points).query_pairs(tolerance, output_type="ndarray")
    g = coo_matrix((np.ones(len(pairs), dtype=np.int8), (pairs[:, 0], pairs[:, 1])), shape=(n, n))
    return _sized_components(g, min_size, max_size)


def knn_clusters(points: np.ndarray, tolerance: float = 0.01, k: int = 8, min_size: int = 20,
                 max_size: int | None = None) -> np.ndarray:
    """k-nearest-neighbour clustering (the paper's 3.1.2): each point is joined to its ``k``
    nearest neighbours closer than ``tolerance``; clusters are the connected components.

    On a dense depth-image crop this gives the Euclidean clusters (neighbours closer than the
    tolerance always include the k nearest) at a fraction of the cost: ``k`` edges per point
    instead of every pair within the radius (a 1 cm ball holds ~80 points at 1 m).
    """
    from scipy.sparse import csr_matrix
    from scipy.spatial import cKDTree

    n = len(points)
    if n == 0:
        return np.zeros(0, dtype=np.int64)
    kk = min(k + 1, n)
    d, j = cKDTree(points).query(points, k=kk, distance_upper_bound=tolerance)
    d, j = d.reshape(n, kk), j.reshape(n, kk)
    ok = np.isfinite(d)
    cols = j[ok].astype(np.int32)  # row-major: each row's neighbours in order, as CSR wants them
    indptr = np.zeros(n + 1, dtype=np.int32)
    np.cumsum(ok.sum(axis=1), out=indptr[1:])
    g = csr_matrix((np.ones(len(cols), dtype=np.int8), cols, indptr), shape=(n, n))
    return _sized_components(g, min_size, max_size)



def grid_clusters(points: np.ndarray, rows: np.ndarray, cols: np.ndarray, tolerance: float = 0.01,
                  min_size: int = 20, max_size: int | None = None) -> np.ndarray:
    """k-nearest-neighbour clustering of an *organised* cloud (a depth image's crop): each point's
    neighbours are the points of the pixels beside, below and diagonally below-right of it,
    joined when closer than ``tolerance``; clusters are the connected components, labelled as
    :func:`knn_clusters` labels them.

    On a depth image a pixel's spatial nearest neighbours are its image neighbours (PCL's
    ``OrganizedNeighbor`` searches them so), so this gives the clusters of :func:`knn_clusters`
    without a tree: four vectorised distance tests per point, and the components found by
    OpenCV's labelling of a twice-as-fine image in which a pixel stands for a point and the
    pixels between two points for the edge joining them (4-connected: exactly the graph's
    components). ``rows``/``cols`` are each point's pixel position on the (strided) grid.
    """
    import cv2

    n = len(points)
    if n == 0:
        return np.zeros(0, dtype=np.int64)
    rr = rows - rows.min()
    cc = cols - cols.min()
    h, w = int(rr.max()) + 2, int(cc.max()) + 2
    grid = np.full(h * w, -1, dtype=np.int32)
    flat = rr * w + cc
    grid[flat] = np.arange(n, dtype=np.int32)
    p = np.asarray(points, dtype=np.float32)
    tol2 = np.float32(tolerance * tolerance)
    img = np.zeros((2 * h, 2 * w), dtype=np.uint8)
    img[2 * rr, 2 * cc] = 1
    for dr, dc in ((0, 1), (1, 0), (1, 1)):
        j = grid[flat + (dr * w + dc)]
        d = p - p[j]
        close = (j >= 0) & (np.einsum("ij,ij->i", d, d) < tol2)
        img[2 * rr[close] + dr, 2 * cc[close] + dc] = 1
    _, lab_img = cv2.connectedComponents(img, connectivity=4)
    lab = lab_img[2 * rr, 2 * cc]
    counts = np.bincount(lab)
    keep = counts >= min_size
    keep[0] = False
    if max_size is not None:
        keep &= counts <= max_size
    order = np.argsort(-counts, kind="stable")
    order = order[keep[order]]
    remap = np.full(len(counts), -1, dtype=np.int64)
    remap[order] = np.arange(len(order))
    return remap[lab]


def _sized_components(g, min_size: int, max_size: int | None) -> np.ndarray:  # type: ignore[no-untyped-def]
    """Cluster labels of the graph's connected components: 0 the largest, -1 for a component
    outside ``[min_size, max_size]`` (PCL's min/max cluster size)."""
    from scipy.sparse.csgraph import connected_components

    _, lab = connected_components(g, directed=False)
    counts = np.bincount(lab)
    keep = counts >= min_size
    if max_size is not None:
        keep &= counts <= max_size
    order = np.argsort(-counts, kind="stable")
    order = order[keep[order]]
    remap = np.full(len(counts), -1, dtype=np.int64)
    remap[order] = np.arange(len(order))
    return remap[lab]


def cluster_sizes(labels: np.ndarray) -> list[int]:
    """Sizes of clusters 0..k-1 (largest first)."""
    lab = labels[labels >= 0]
    return np.bincount(lab).tolist() if len(lab) else []


def nearest_cluster(points: np.ndarray, labels: np.ndarray, target: np.ndarray) -> int:
    """The cluster holding the point nearest ``target`` (e.g. the 3-D point under the box centre), -1 if none."""
    ok = labels >= 0
    if not ok.any():
        return -1
    d = np.linalg.norm(points[ok] - target, axis=1)
    return int(labels[ok][np.argmin(d)])


def nearest_cluster_to_ray(points_cam: np.ndarray, labels: np.ndarray, ray: np.ndarray, min_share: float = 0.15) -> int:
    """The cluster nearest the viewing ray through the box centre, among clusters big enough to matter.

    ``ray`` is a unit direction in the camera frame. A cluster's distance is the perpendicular
    distance of its centroid to the ray; clusters smaller than ``min_share`` of the biggest one are
    ignored (the stray specks at a box's border).
    """
    ok = labels >= 0
    if not ok.any():
        return -1
    sizes = np.bincount(labels[ok])
    best, best_d = -1, np.inf
    for k in np.flatnonzero(sizes >= max(1, min_share * sizes.max())):
        c = points_cam[labels == k].mean(axis=0)
        d = np.linalg.norm(c - (c @ ray) * ray)
        if d < best_d:
            best, best_d = int(k), d
    return best
