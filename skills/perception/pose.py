"""Centroid + PCA pose of a cloud (3.1.3) and point-to-point ICP (against an object's model).

PCA: the covariance's eigenvectors, longest axis first, right-handed. ``yaw`` of an object is the
heading of its longest *horizontal* direction, folded to ``[-pi/2, pi/2)`` (a box turned by pi is
the same box). ICP: Besl-McKay point-to-point with a cKDTree of the target and SVD (Kabsch)
steps, optionally restricted to rotations about z (an upright object on a table).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np


@dataclass
class PCAPose:
    centroid: np.ndarray
    axes: np.ndarray  # rows: principal axes, longest first
    eigenvalues: np.ndarray  # variances along the axes (m^2), descending
    extent: np.ndarray  # size of the cloud along each axis (max - min)


def pca(points: np.ndarray) -> PCAPose:
    c = points.mean(axis=0)
    q = points - c
    cov = np.einsum("ni,nj->ij", q, q) / max(1, len(points) - 1)  # one thread (see cloud.transform)
    w, v = np.linalg.eigh(cov)
    order = np.argsort(w)[::-1]
    w, v = w[order], v[:, order]
    if np.linalg.det(v) < 0:
        v[:, 2] *= -1
    proj = np.einsum("ni,ij->nj", q, v)
    ext = proj.max(axis=0) - proj.min(axis=0) if len(points) else np.zeros(3)
    return PCAPose(c, v.T.copy(), w, ext)


def horizontal_yaw(points: np.ndarray) -> tuple[float, float]:
    """(yaw of the longest horizontal axis in [-pi/2, pi/2), elongation = sqrt(l1/l2) of the xy spread)."""
    xy = points[:, :2] - points[:, :2].mean(axis=0)
    cov = np.einsum("ni,nj->ij", xy, xy) / max(1, len(xy) - 1)
    w, v = np.linalg.eigh(cov)
    a = v[:, 1]
    yaw = fold_yaw(math.atan2(a[1], a[0]))
    return yaw, float(math.sqrt(max(w[1], 1e-12) / max(w[0], 1e-12)))


def fold_yaw(yaw: float) -> float:
    """An axis direction's heading folded to [-pi/2, pi/2)."""
    return (yaw + math.pi / 2) % math.pi - math.pi / 2


def yaw_error(a: float, b: float) -> float:
    """Difference between two axis headings modulo pi, in [0, pi/2]."""
    d = abs(fold_yaw(a - b))
    return min(d, math.pi - d)


def kabsch(a: np.ndarray, b: np.ndarray, planar: bool = False) -> tuple[np.ndarray, np.ndarray]:
    """R, t minimising |R a + t - b| (rotation about z only when ``planar``)."""
    ca, cb = a.mean(axis=0), b.mean(axis=0)
    A, B = a - ca, b - cb
    if planar:
        H = np.einsum("ni,nj->ij", A[:, :2], B[:, :2])  # one thread (see cloud.transform)
        th = math.atan2(H[0, 1] - H[1, 0], H[0, 0] + H[1, 1])
        c, s = math.cos(th), math.sin(th)
        R = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
    else:
        U, _, Vt = np.linalg.svd(A.T @ B)
        D = np.diag([1.0, 1.0, np.sign(np.linalg.det(Vt.T @ U.T))])
        R = Vt.T @ D @ U.T
    return R, cb - R @ ca


def icp(source: np.ndarray, target: np.ndarray | object, init: np.ndarray | None = None, iterations: int = 30,
        max_distance: float = 0.02, planar: bool = False, tolerance: float = 1e-6) -> tuple[np.ndarray, float, float]:
    """Transform T (4x4) taking ``source`` onto ``target`` (points or a cKDTree): (T, fitness, inlier RMSE)."""
    from scipy.spatial import cKDTree

    tree = target if isinstance(target, cKDTree) else cKDTree(np.asarray(target))
    dst = tree.data
    T = np.eye(4) if init is None else np.array(init, dtype=float)
    cur = source @ T[:3, :3].T + T[:3, 3]
    prev = np.inf
    for _ in range(iterations):
        d, j = tree.query(cur, distance_upper_bound=max_distance)
        m = np.isfinite(d)
        if m.sum() < 3:
            break
        R, t = kabsch(cur[m], dst[j[m]], planar)
        cur = cur @ R.T + t
        step = np.eye(4)
        step[:3, :3], step[:3, 3] = R, t
        T = step @ T
        err = float(np.mean(d[m] ** 2))
        if abs(prev - err) < tolerance * tolerance:
            break
        prev = err
    d, _ = tree.query(cur, distance_upper_bound=max_distance)
    m = np.isfinite(d)
    return T, float(m.mean()) if len(m) else 0.0, float(np.sqrt(np.mean(d[m] ** 2))) if m.any() else math.nan
