"""The per-object point cloud and pose of a detection (paper 3.1.2-3.1.3).

1. the detector's box crops the depth image, which is back-projected into ``map`` through the
   camera pose the robot believes (:func:`skills.perception.cloud.camera_pose`);
2. points near the support planes are removed: the planes tracked over the frame stream when a
   :class:`~skills.perception.planes.PlaneTracker` is given, else a horizontal RANSAC plane fitted in
   the crop (200 hypotheses), and everything below the support goes with it;
3. k-nearest-neighbour clustering (1 cm) keeps the cluster nearest the ray through the box centre; the
   crop is an organised cloud, so each point's neighbours are its pixel neighbours
   (:func:`~skills.perception.cluster.grid_clusters`, PCL's organised neighbour search), no tree;
4. the pose is the centroid plus the PCA axes; with ``refine="icp"`` and a known class, the class's
   model (its library shape and size, only the faces turned to the camera) is fitted to the cloud by
   point-to-point ICP about the vertical axis, which moves the position from the visible surface's
   centroid to the object's true centre.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache
from typing import Literal

import numpy as np

from skills.perception.cloud import backproject, transform
from skills.perception.cluster import grid_clusters, nearest_cluster_to_ray
from skills.perception.library import ObjectClass, model_cloud
from skills.perception.models import Detection, ObjectPose
from skills.perception.planes import PlaneTracker, ransac_plane
from skills.perception.pose import fold_yaw, horizontal_yaw, kabsch, pca
from robots.hal import RGBDImage

UP = np.array([0.0, 0.0, 1.0])


@dataclass
class ObjectCloud:
    """The points of one object in ``map`` (and in the camera frame), with the support it stands on."""

    points: np.ndarray
    points_cam: np.ndarray
    pixels: np.ndarray
    support_height: float | None
    crop_points: int


def _support_plane(pts: np.ndarray, threshold: float, rng: np.random.Generator, pts_cam: np.ndarray | None = None,
                   ray: np.ndarray | None = None) -> float | None:
    """Height of the support under the object in a crop, when no planes are tracked.

    Up to three horizontal planes holding a tenth of the crop each are candidates; the
    support is the highest one that the points around the box-centre ray stand on (their lowest
    is within 3 cm above it): a box's own big top has nothing standing on it, the floor under a
    table has the table's front in between.
    """
    if len(pts) < 50:
        return None
    # horizontal planes are peaks of the height histogram (one-point hypotheses with the normal
    # known): cheaper and surer than three-point RANSAC when most of a crop is the object's sides
    z = pts[:, 2]
    lo = float(z.min())
    nb = int((float(z.max()) - lo) / threshold) + 2
    hist = np.bincount(((z - lo) / threshold).astype(np.int64), minlength=nb)
    win = hist + np.concatenate([[0], hist[:-1]]) + np.concatenate([hist[1:], [0]])
    cands: list[float] = []
    left = np.ones(len(pts), dtype=bool)
    for _ in range(3):
        i = int(np.argmax(win))
        if win[i] < max(30, 0.10 * len(pts)):
            break
        h0 = lo + (i + 0.5) * threshold
        on = left & (np.abs(z - h0) < threshold)
        cands.append(float(np.median(z[on])))
        left &= ~on
        win[max(0, i - 2):i + 3] = 0
    if len(cands) == 1:
        return cands[0]
    for h in sorted(cands, reverse=True):
        foot = left & (pts[:, 2] > h + threshold) & (pts[:, 2] < h + 0.03)
        if foot.sum() >= max(20, 0.02 * len(pts)):  # something stands on it
            return h
    return cands[0]


def _tracked_support(pm: np.ndarray, tracker: PlaneTracker, threshold: float) -> tuple[np.ndarray, float | None]:
    """Points on no tracked plane (inside the plane's extent), and the height of the tracked
    horizontal plane the rest stands on (the highest one below the rest's median)."""
    keep = np.ones(len(pm), dtype=bool)
    heights = []
    c_lo, c_hi = pm.min(axis=0), pm.max(axis=0)
    for t in tracker.tracks:
        lo, hi = t.bounds()
        lo, hi = lo - 0.05, hi + 0.05
        if np.any(lo > c_hi) or np.any(hi < c_lo):
            continue  # a plane elsewhere in the room: nothing of this crop is on it
        inside = np.all((pm >= lo) & (pm <= hi), axis=1)
        # elementwise, not a BLAS matrix-vector product: a threaded gemv on a few thousand points
        # waits for its helper threads, which costs more than it saves on a busy machine
        nx, ny, nz = t.normal
        on = inside & (np.abs(pm[:, 0] * nx + pm[:, 1] * ny + pm[:, 2] * nz + t.d) < threshold)
        keep &= ~on
        if t.kind == "horizontal" and inside.any():
            heights.append(float(-t.d / t.normal[2]))
    if not keep.any():
        return keep, None
    zmed = float(np.median(pm[keep, 2]))
    below = [h for h in heights if h < zmed]
    return keep, (max(below) if below else None)


def object_cloud(image: RGBDImage, box: tuple[float, float, float, float], T_map_cam: np.ndarray,
                 tracker: PlaneTracker | None = None, plane_threshold: float = 0.01, tolerance: float = 0.01,
                 min_points: int = 20, pad: int = 3, stride: int = 0, rng: np.random.Generator | int | None = 0,
                 max_depth: float = 4.0, max_points: int = 2500) -> ObjectCloud | None:
    """Steps 1-3: the cloud of the object in ``box`` (pixels u0 v0 u1 v1), or None when nothing is left.

    ``stride`` 0 picks the pixel step that leaves about ``max_points`` pixels in the crop (a
    close-up bowl has ten thousand; its pose needs no more than a couple of thousand).
    """
    rng = rng if isinstance(rng, np.random.Generator) else np.random.default_rng(rng)
    u0, v0, u1, v1 = box
    if stride <= 0:  # automatic: about max_points pixels whatever the box's size
        stride = max(1, int(math.ceil(math.sqrt((u1 - u0 + 2 * pad) * (v1 - v0 + 2 * pad) / max_points))))
    crop = (int(math.floor(u0)) - pad, int(math.floor(v0)) - pad, int(math.ceil(u1)) + pad + 1, int(math.ceil(v1)) + pad + 1)
    pc, pix = backproject(image.depth, image.intrinsics, crop, stride, max_depth)
    n_crop = len(pc)
    if n_crop < min_points:
        return None
    pm = transform(pc, T_map_cam)
    K = image.intrinsics
    cu, cv = 0.5 * (u0 + u1), 0.5 * (v0 + v1)
    ray = np.array([(cu - K.cx) / K.fx, (cv - K.cy) / K.fy, 1.0])
    if tracker is not None and tracker.tracks:
        keep, support = _tracked_support(pm, tracker, max(plane_threshold, tracker.threshold))
    else:
        keep, support = np.ones(n_crop, dtype=bool), _support_plane(pm, plane_threshold, rng, pc, ray)
    if support is not None:
        keep &= pm[:, 2] > support + plane_threshold
    pm, pc, pix = pm[keep], pc[keep], pix[keep]
    if len(pm) < min_points:
        return None
    # the spacing of neighbouring samples on the support's plane grows as the view grazes it
    # (a plate 1 m away, seen 12 degrees from edge-on, has its pixel rows 1 cm apart): the
    # tolerance follows it, capped at 3 cm
    graze = max(abs(float((T_map_cam[:3, :3] @ ray) @ UP)) / np.linalg.norm(ray), 0.25)
    spacing = stride * float(np.median(pc[:, 2])) / K.fx / graze
    w = image.depth.shape[1]
    labels = grid_clusters(pm, (pix // w) // stride, (pix % w) // stride, min(max(tolerance, 1.5 * spacing), 0.03), min_points)
    k = nearest_cluster_to_ray(pc, labels, ray / np.linalg.norm(ray))
    if k < 0:
        return None
    m = labels == k
    return ObjectCloud(pm[m], pc[m], pix[m], support, n_crop)


def face_heading(points: np.ndarray, k: int = 12) -> float | None:
    """Heading (mod 90 deg) of the vertical faces of a box-like cloud, from its local normals."""
    from scipy.spatial import cKDTree

    if len(points) < k + 3:
        return None
    _, idx = cKDTree(points).query(points, k=k)
    nb = points[idx] - points[idx].mean(axis=1, keepdims=True)
    cov = np.einsum("nki,nkj->nij", nb, nb)
    _, v = np.linalg.eigh(cov)
    n = v[:, :, 0]
    vertical_face = np.abs(n[:, 2]) < 0.3
    if vertical_face.sum() < 10:
        return None
    th = np.arctan2(n[vertical_face, 1], n[vertical_face, 0])
    z = np.exp(4j * th).mean()
    if abs(z) < 0.3:  # no dominant pair of directions
        return None
    return float(np.angle(z) / 4)


@lru_cache(maxsize=128)
def _model(shape: str, size: tuple[float, float, float], spacing: float) -> tuple[np.ndarray, np.ndarray, object, np.ndarray]:
    """A class's model samples, normals, their cKDTree (in the model's own frame, built once per
    class and kept) and the model's box centre."""
    from scipy.spatial import cKDTree

    mp, mn = model_cloud(shape, size, spacing)
    return mp, mn, cKDTree(mp), 0.5 * (mp.min(axis=0) + mp.max(axis=0))


def fit_model(points: np.ndarray, cam_origin: np.ndarray, cls: ObjectClass, support: float | None,
              yaw0: float, iterations: int = 6, max_distance: float = 0.03, max_points: int = 200,
              keep: int = 2, probe: int = 3, spacing: float = 0.01) -> tuple[np.ndarray, float, float]:
    """ICP of the class model onto the cloud, rotating about z only: (model pose 4x4, yaw, RMSE).

    Each cloud point is matched to the nearest model point that faces the camera (of its ``4``
    nearest: the model's cKDTree is built once per class, the cloud is moved into the model's
    frame instead of the model into the map); every start heading runs ``probe`` iterations and
    only the ``keep`` best go on to convergence (at most ``iterations``). Starts: the PCA heading
    and, for a box, its side faces' heading, each turned by quarter or half turns.
    """
    if len(points) > max_points:
        points = points[:: int(math.ceil(len(points) / max_points))]
    mp, mn, tree, _ = _model(cls.shape, tuple(float(v) for v in cls.size), spacing)
    n_model = len(mp)
    sx, sy, sz = cls.size
    base_z = support if support is not None else float(points[:, 2].min())
    c = points.mean(axis=0)
    symmetric = cls.shape in ("cylinder", "plate", "cup", "bowl", "sphere")
    if symmetric:
        yaws = [0.0]
    else:
        # the PCA heading, and for a box the heading of its side faces: the normals of the
        # vertical faces seen are the box's axes modulo 90 degrees (an L of two faces puts PCA
        # on the diagonal; the faces' normals still point along the sides)
        n_turns = 4 if cls.shape == "mug" else 2
        rect = face_heading(points) if cls.shape == "box" else None
        rect = yaw0 if rect is None else rect
        yaws = []
        for y in (y + k * math.pi / 2 for y in (yaw0, rect) for k in range(n_turns)):
            if all(abs((y - u + math.pi) % (2 * math.pi) - math.pi) > 0.05 for u in yaws):
                yaws.append(y)  # the same start twice (no box, or faces along PCA) is run once
    lo_m, hi_m = mp.min(axis=0), mp.max(axis=0)
    rows = np.arange(len(points))

    def step(th: float, t: np.ndarray) -> tuple[float, np.ndarray, np.ndarray, bool]:
        """One ICP iteration from (th, t): the new (th, t), the distances, converged."""
        cth, sth = math.cos(th), math.sin(th)
        R = np.array([[cth, -sth, 0.0], [sth, cth, 0.0], [0.0, 0.0, 1.0]])
        local = (points - t) @ R  # the cloud in the model's frame (R^T (p - t))
        cam_m = (cam_origin - t) @ R
        d, j = tree.query(local, k=4, distance_upper_bound=max_distance)
        jj = np.minimum(j, n_model - 1)
        facing = np.einsum("nkj,nkj->nk", mn[jj], cam_m - mp[jj]) > 0
        ok = np.isfinite(d) & facing
        first = np.argmax(ok, axis=1)
        has = ok[rows, first]
        dist = np.where(has, d[rows, first], np.inf)
        if has.sum() < 5:
            return th, t, dist, True
        matched = mp[jj[rows, first][has]] @ R.T + t
        dR, dt = kabsch(matched, points[has], planar=True)
        dth = math.atan2(dR[1, 0], dR[0, 0])
        t = dR @ t + dt
        if support is not None:
            t[2] = base_z  # it stands on the support
        return th + dth, t, dist, bool(np.linalg.norm(dt) < 1e-4 and abs(dth) < 1e-4)

    def score(dist: np.ndarray) -> tuple[float, float]:
        rmse = float(np.sqrt(np.mean(np.minimum(dist, max_distance) ** 2)))
        return float(np.mean(dist < 0.01)) - rmse, rmse  # share of points on the model first, then the residual

    runs = []
    for y0 in yaws:
        th = y0
        # start with the model's faces that look at the camera on the cloud's near extremes
        a = np.array([math.cos(th), math.sin(th)])
        b = np.array([-a[1], a[0]])
        t2 = np.zeros(2)
        for ax, lo, hi in ((a, lo_m[0], hi_m[0]), (b, lo_m[1], hi_m[1])):
            s_pts = points[:, 0] * ax[0] + points[:, 1] * ax[1]
            if (cam_origin[:2] - c[:2]) @ ax > 0:
                t2 += ax * (s_pts.max() - hi)
            else:
                t2 += ax * (s_pts.min() - lo)
        t = np.array([t2[0], t2[1], base_z])
        dist, done = np.full(len(points), np.inf), False
        for _ in range(min(probe, iterations)):
            th, t, dist, done = step(th, t)
            if done:
                break
        runs.append([score(dist)[0], th, t, dist, done])
    # only the most promising starts are iterated to the end
    runs.sort(key=lambda r: -r[0])
    for r in runs[:keep]:
        _, th, t, dist, done = r
        for _ in range(iterations - probe):
            if done:
                break
            th, t, dist, done = step(th, t)
        r[:] = [score(dist)[0], th, t, dist, done]
    best = max(runs[:keep], key=lambda r: r[0])
    _, th, t, dist, _ = best
    rmse = score(dist)[1]
    T = np.eye(4)
    T[:3, :3] = [[math.cos(th), -math.sin(th), 0], [math.sin(th), math.cos(th), 0], [0, 0, 1]]
    T[:3, 3] = t
    return T, th, rmse


def object_pose(label: str, oc: ObjectCloud, T_map_cam: np.ndarray, cls: ObjectClass | None = None,
                refine: Literal["pca", "icp"] = "pca", detection: Detection | None = None, stamp: float = 0.0) -> ObjectPose:
    """Step 4: centroid + PCA (and the model fit with ``refine="icp"``) as an :class:`ObjectPose` in ``map``."""
    p = pca(oc.points)
    yaw, elong = horizontal_yaw(oc.points)
    position = p.centroid
    if cls is not None and cls.size[2] < 0.04 and oc.support_height is not None:
        # flat things (a plate, a card, cutlery): the camera sees nearly all of the top, whose
        # centroid is the centre; ICP of a disc slides freely under a partial view
        position = np.array([p.centroid[0], p.centroid[1], oc.support_height + cls.size[2] / 2])
    elif refine == "icp" and cls is not None and len(oc.points) >= 10:
        T, th, _ = fit_model(oc.points, T_map_cam[:3, 3], cls, oc.support_height, yaw)
        centre = _model(cls.shape, tuple(float(v) for v in cls.size), 0.01)[3]
        position = T[:3, 3] + T[:3, :3] @ centre  # the model's box centre
        sx, sy, _ = cls.size
        yaw = fold_yaw(th if sx >= sy else th + math.pi / 2)
    return ObjectPose(label=label, category=cls.category if cls else None, position=[float(v) for v in position],
                      axes=[[float(v) for v in a] for a in p.axes], extent=[float(v) for v in p.extent], yaw=float(yaw),
                      n_points=int(len(oc.points)), score=detection.score if detection else 1.0, frame="map", stamp=stamp,
                      support_height=oc.support_height, detection=detection)
