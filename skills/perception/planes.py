"""RANSAC planes (PCL's ``SACMODEL_PLANE`` with optimised coefficients), and planes tracked over frames.

:func:`ransac_plane` draws 3-point hypotheses, scores them in batches (on a random subsample when
the cloud is large: the hypothesis ranking barely changes, the cost drops a hundredfold), keeps the
best, refits it by least squares (PCA) on its inliers and reselects the inliers, as PCL's
``setOptimizeCoefficients(true)`` does. :func:`segment_planes` is the tutorials' extraction loop
(take the biggest plane out while more than 30 % of the points remain).

:class:`PlaneTracker` keeps the planes of the frame stream (3.3): each new frame first claims the
points near the planes already known (a least-squares update, no hypotheses), and runs RANSAC only
on what is left, so a table seen in ten frames is one track, refined each time, not ten fits.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from skills.perception.models import Plane


@dataclass
class PlaneFit:
    """A plane ``n . p + d = 0`` (unit normal) and the boolean inlier mask of the cloud it was fitted on."""

    normal: np.ndarray
    d: float
    inliers: np.ndarray

    @property
    def coefficients(self) -> tuple[float, float, float, float]:
        return (float(self.normal[0]), float(self.normal[1]), float(self.normal[2]), float(self.d))

    @property
    def count(self) -> int:
        return int(self.inliers.sum())


def fit_plane_lsq(points: np.ndarray, trim: float | None = None) -> tuple[np.ndarray, float]:
    """Least-squares plane of points: the smallest principal axis through the centroid.

    With ``trim`` (m), refit once on the points within ``trim`` of the first fit: the band of
    inliers of a table also holds the bottom millimetres of everything standing on it, which
    would lift a plain fit.
    """
    c = points.mean(axis=0)
    cov = np.cov((points - c).T)
    w, v = np.linalg.eigh(cov)
    n = v[:, 0]
    d = float(-n @ c)
    if trim is not None:
        m = np.abs(points @ n + d) < trim
        if m.sum() >= 3 and m.sum() < len(points):
            return fit_plane_lsq(points[m])
    return n, d


def ransac_plane(points: np.ndarray, threshold: float = 0.01, iterations: int = 1000,
                 rng: np.random.Generator | int | None = 0, score_subsample: int | None = 20000,
                 refine: bool = True, batch: int = 64, normal_hint: np.ndarray | None = None,
                 max_angle: float | None = None) -> PlaneFit | None:
    """The plane with the most points within ``threshold`` (m); None when fewer than 3 points.

    ``normal_hint`` with ``max_angle`` (rad) keeps only hypotheses whose normal lies within that
    angle of the hint (PCL's ``SACMODEL_PERPENDICULAR_PLANE``-style constraint: horizontal planes).
    """
    n_pts = len(points)
    if n_pts < 3:
        return None
    rng = rng if isinstance(rng, np.random.Generator) else np.random.default_rng(rng)
    p32 = np.ascontiguousarray(points, dtype=np.float32)
    score = p32
    if score_subsample and n_pts > score_subsample:
        score = p32[rng.choice(n_pts, score_subsample, replace=False)]
    idx = rng.integers(0, n_pts, size=(iterations, 3))
    a, b, c = p32[idx[:, 0]], p32[idx[:, 1]], p32[idx[:, 2]]
    nrm = np.cross(b - a, c - a)
    ln = np.linalg.norm(nrm, axis=1)
    ok = ln > 1e-9
    nrm[ok] /= ln[ok, None]
    if normal_hint is not None and max_angle is not None:
        h = np.asarray(normal_hint, dtype=np.float32)
        ok &= np.abs(nrm @ h) >= np.cos(max_angle)
    if not ok.any():
        return None
    nrm, a = nrm[ok], a[ok]
    d = -np.einsum("ij,ij->i", nrm, a)
    best, best_i = -1, 0
    thr = np.float32(threshold)
    for s in range(0, len(nrm), batch):
        cnt = (np.abs(score @ nrm[s:s + batch].T + d[s:s + batch]) < thr).sum(axis=0)
        j = int(np.argmax(cnt))
        if cnt[j] > best:
            best, best_i = int(cnt[j]), s + j
    n, dd = nrm[best_i].astype(np.float64), float(d[best_i])
    inl = np.abs(points @ n + dd) < threshold
    if refine and inl.sum() >= 3:
        n, dd = fit_plane_lsq(points[inl])
        inl = np.abs(points @ n + dd) < threshold
    return PlaneFit(n, dd, inl)


def segment_planes(points: np.ndarray, threshold: float = 0.01, iterations: int = 1000, remaining: float = 0.3,
                   max_planes: int = 10, min_inliers: int = 100, rng: np.random.Generator | int | None = 0,
                   score_subsample: int | None = 20000) -> tuple[list[PlaneFit], np.ndarray]:
    """PCL's extraction loop: planes in order of size, and the mask of the points left over.

    Each plane's ``inliers`` mask refers to the *input* cloud. Stops when no more than ``remaining``
    of the points are left, after ``max_planes``, or when a plane has fewer than ``min_inliers``.
    """
    rng = rng if isinstance(rng, np.random.Generator) else np.random.default_rng(rng)
    left = np.ones(len(points), dtype=bool)
    planes: list[PlaneFit] = []
    total = len(points)
    while left.sum() > remaining * total and len(planes) < max_planes:
        idx = np.flatnonzero(left)
        fit = ransac_plane(points[idx], threshold, iterations, rng, score_subsample)
        if fit is None or fit.count < min_inliers:
            break
        full = np.zeros(total, dtype=bool)
        full[idx[fit.inliers]] = True
        planes.append(PlaneFit(fit.normal, fit.d, full))
        left &= ~full
    return planes, left


def classify(normal: np.ndarray, up: np.ndarray = np.array([0.0, 0.0, 1.0]), tol_deg: float = 10.0) -> str:
    """``horizontal`` / ``vertical`` / ``other`` from the angle between the normal and ``up``."""
    c = abs(float(np.dot(normal, up)))
    if c >= np.cos(np.radians(tol_deg)):
        return "horizontal"
    if c <= np.sin(np.radians(tol_deg)):
        return "vertical"
    return "other"


@dataclass
class PlaneTrack:
    """One plane followed over frames (``map`` frame): running least-squares sums of its inliers."""

    track_id: int
    normal: np.ndarray
    d: float
    kind: str
    points: np.ndarray  # a bounded sample of its inliers (for extent, edges and centre)
    frames: int = 1
    last_seen: float = 0.0
    inliers: int = 0
    _bounds: tuple[np.ndarray, np.ndarray] | None = field(default=None, repr=False, compare=False)

    def bounds(self) -> tuple[np.ndarray, np.ndarray]:
        """The axis-aligned box of the points it holds (cached; :meth:`PlaneTracker._absorb` resets it)."""
        if self._bounds is None:
            self._bounds = (self.points.min(axis=0), self.points.max(axis=0))
        return self._bounds

    def model(self) -> Plane:
        n = self.normal
        return Plane(coefficients=(float(n[0]), float(n[1]), float(n[2]), float(self.d)), inliers=self.inliers,
                     frame="map", kind=self.kind, track_id=self.track_id)  # type: ignore[arg-type]


@dataclass
class PlaneTracker:
    """Planes of the frame stream (``map``), updated from each new cloud before RANSAC looks for new ones.

    ``update(points, stamp)`` returns, per input point, the id of the track that claimed it (-1:
    none). A track claims the points within ``threshold`` of its plane *and* within ``reach`` of
    the points it already holds (two tables at the same height stay two tracks).
    """

    threshold: float = 0.01
    iterations: int = 200
    min_inliers: int = 400
    max_new: int = 4
    reach: float = 0.10
    sample: int = 4000
    min_area: float = 0.06
    tracks: list[PlaneTrack] = field(default_factory=list)
    seed: int = 0
    _next: int = 0

    def __post_init__(self) -> None:
        self._rng = np.random.default_rng(self.seed)

    def _near_track(self, t: PlaneTrack, pts: np.ndarray) -> np.ndarray:
        from scipy.spatial import cKDTree

        m = np.abs(pts @ t.normal + t.d) < self.threshold
        if not m.any():
            return m
        # in-plane proximity to what the track already holds (2-D distance on the plane)
        d, _ = cKDTree(t.points).query(pts[m], distance_upper_bound=self.reach)
        mm = np.zeros_like(m)
        mm[np.flatnonzero(m)[np.isfinite(d)]] = True
        return mm

    def _absorb(self, t: PlaneTrack, pts: np.ndarray, stamp: float) -> None:
        both = np.vstack([t.points, pts])
        if len(both) > self.sample:
            both = both[self._rng.choice(len(both), self.sample, replace=False)]
        n, d = fit_plane_lsq(both, trim=self.threshold / 2)
        if n @ t.normal < 0:
            n, d = -n, -d
        t.normal, t.d, t.points = n, d, both
        t._bounds = None
        t.frames += 1
        t.last_seen = stamp
        t.inliers = len(pts)

    def update(self, points: np.ndarray, stamp: float = 0.0, grow: bool = True) -> np.ndarray:
        """Assign this frame's points to tracks (refining them), then look for new planes in the rest."""
        owner = np.full(len(points), -1, dtype=np.int64)
        for t in self.tracks:
            free = np.flatnonzero(owner < 0)
            m = self._near_track(t, points[free])
            if m.sum() >= max(20, self.min_inliers // 10):
                owner[free[m]] = t.track_id
                self._absorb(t, points[free[m]], stamp)
                # the grown track may now reach further points of the same plane in this frame
                if grow:
                    free = np.flatnonzero(owner < 0)
                    m2 = self._near_track(t, points[free])
                    owner[free[m2]] = t.track_id
        for _ in range(self.max_new + 4):
            free = np.flatnonzero(owner == -1)
            if len(free) < self.min_inliers:
                break
            fit = ransac_plane(points[free], self.threshold, self.iterations, self._rng, 8000)
            if fit is None or fit.count < self.min_inliers:
                break
            inl = free[fit.inliers]
            # keep the largest connected patch only: the same plane equation across the room is
            # two surfaces (a table and a counter of one height)
            inl = _largest_patch(points[inl], inl, self.reach / 2)
            if len(inl) < self.min_inliers or patch_area(points[inl], fit.normal) < self.min_area:
                # too small for a surface of the room (a box's face): leave it to the objects
                owner[inl] = -2
                continue
            n, d = fit_plane_lsq(points[inl], trim=self.threshold / 2)
            if n[2] < 0 or (abs(n[2]) < 1e-6 and n[0] < 0):
                n, d = -n, -d
            pts = points[inl]
            if len(pts) > self.sample:
                pts = pts[self._rng.choice(len(pts), self.sample, replace=False)]
            t = PlaneTrack(self._next, n, d, classify(n), pts, 1, stamp, len(inl))
            self._next += 1
            self.tracks.append(t)
            owner[inl] = t.track_id
        owner[owner == -2] = -1
        return owner

    def models(self) -> list[Plane]:
        return [t.model() for t in self.tracks]

    def remove_near(self, points: np.ndarray, threshold: float | None = None, kinds: tuple[str, ...] = ("horizontal", "vertical", "other")) -> np.ndarray:
        """Mask of points that lie on no tracked plane (within ``threshold``, inside the plane's reach)."""
        keep = np.ones(len(points), dtype=bool)
        thr = self.threshold if threshold is None else threshold
        for t in self.tracks:
            if t.kind not in kinds:
                continue
            m = np.abs(points @ t.normal + t.d) < thr
            keep &= ~m
        return keep


def patch_area(points: np.ndarray, normal: np.ndarray, cell: float = 0.02) -> float:
    """Area (m^2) a plane patch covers: its occupied cells of a ``cell`` grid on the plane."""
    n = normal / np.linalg.norm(normal)
    a = np.cross(n, [1.0, 0.0, 0.0] if abs(n[0]) < 0.9 else [0.0, 1.0, 0.0])
    a /= np.linalg.norm(a)
    b = np.cross(n, a)
    uv = np.floor(np.column_stack([points @ a, points @ b]) / cell).astype(np.int64)
    return len(np.unique(uv, axis=0)) * cell * cell


def _largest_patch(pts: np.ndarray, idx: np.ndarray, tol: float) -> np.ndarray:
    """Indices of the largest Euclidean-connected patch of plane inliers (voxel-thinned for speed)."""
    from skills.perception.cluster import euclidean_clusters

    if len(pts) < 2:
        return idx
    # thin to one point per tol/2 voxel, cluster those, map back
    key = np.floor(pts / (tol / 2)).astype(np.int64)
    _, first, inverse = np.unique(key, axis=0, return_index=True, return_inverse=True)
    labels = euclidean_clusters(pts[first], tol, 1, None)
    lab = labels[inverse.ravel()]
    if (lab >= 0).sum() == 0:
        return idx
    best = np.bincount(lab[lab >= 0]).argmax()
    return idx[lab == best]
