"""The model ICP (``fit_model``) on synthetic views, and the lidar leg detector on scans with no-return beams.

The clouds are a class model's own camera-facing samples, moved to a known pose and noised, so the
fit must bring back that pose: the box centre (what ``object_pose`` reports) and the heading.
"""

from __future__ import annotations

import math
import warnings

import numpy as np
import pytest

from robots.hal import LaserScan
from skills.perception.library import ObjectClass, model_cloud
from skills.perception.objects import fit_model
from skills.perception.people import leg_clusters
from skills.perception.pose import yaw_error


def _view(cls: ObjectClass, yaw: float, xy: tuple[float, float], cam: np.ndarray, rng: np.random.Generator,
          table: float = 0.72) -> tuple[np.ndarray, np.ndarray]:
    """(the faces of the model at ``yaw``/``xy`` on a table that the camera sees, noised; the true box centre)."""
    mp, mn = model_cloud(cls.shape, cls.size, 0.004)
    c, s = math.cos(yaw), math.sin(yaw)
    R = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
    t = np.array([xy[0], xy[1], table])
    wp, wn = mp @ R.T + t, mn @ R.T
    seen = np.einsum("ij,ij->i", wn, cam - wp) > 0.02 * np.linalg.norm(cam - wp, axis=1)
    pts = wp[seen] + rng.normal(0, 0.0015, (int(seen.sum()), 3))
    centre = t + R @ (0.5 * (mp.min(axis=0) + mp.max(axis=0)))
    return pts, centre


@pytest.mark.parametrize(("shape", "size", "yaw"), [("box", (0.16, 0.06, 0.22), 0.5), ("box", (0.2, 0.12, 0.05), -1.1),
                                                    ("mug", (0.12, 0.08, 0.1), 2.2), ("cylinder", (0.066, 0.066, 0.12), 0.0)])
def test_fit_model_recovers_the_box_centre_and_heading(shape, size, yaw) -> None:  # type: ignore[no-untyped-def]
    rng = np.random.default_rng(3)
    cls = ObjectClass(name="thing", shape=shape, size=size, mass=0.2)
    cam = np.array([0.0, 0.0, 1.1])
    pts, centre = _view(cls, yaw, (0.9, 0.25), cam, rng)
    from skills.perception.pose import horizontal_yaw

    yaw0, _ = horizontal_yaw(pts)
    T, th, rmse = fit_model(pts, cam, cls, 0.72, yaw0)
    mp, _ = model_cloud(cls.shape, cls.size)
    est = T[:3, 3] + T[:3, :3] @ (0.5 * (mp.min(axis=0) + mp.max(axis=0)))
    # the visible surface's centroid is centimetres off; the fit puts the model's centre back
    assert np.linalg.norm(est - centre) < 0.006, (est, centre)
    assert rmse < 0.006  # the model is sampled every centimetre
    if shape == "box":
        assert math.degrees(yaw_error(th, yaw)) < 3.0
    if shape == "mug":  # a mug is not symmetric under a half turn: its handle says which way
        assert abs(math.degrees((th - yaw + math.pi) % (2 * math.pi) - math.pi)) < 5.0


def test_leg_clusters_on_a_scan_with_no_returns_warns_nothing() -> None:
    # two legs 2 m ahead, and everything else out of range (inf) or invalid (nan)
    n = 360
    angles = np.linspace(-math.pi, math.pi, n, endpoint=False)
    ranges = np.full(n, np.inf)
    ranges[::7] = np.nan
    for centre in (-0.1, 0.1):
        a = math.atan2(centre, 2.0)
        near = np.abs(angles - a) < 0.025
        ranges[near] = 2.0
    scan = LaserScan(ranges, float(angles[0]), float(angles[1] - angles[0]), 0.05, 10.0)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        legs = leg_clusters(scan)
    assert len(legs) == 1
    assert math.dist(legs[0], (2.0, 0.0)) < 0.05
