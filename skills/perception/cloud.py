"""Depth image -> point cloud, and where the camera was when it took the image.

Points come from the pinhole model (``x = (u - cx) z / fx``) of the camera's own intrinsics.
The camera pose in ``map`` is composed from what the robot *believes*: its localiser's base pose
(``robot.base.pose``) times the camera's pose on the base from the robot's description and its
joint encoders (forward kinematics over the URDF joints). The capture's own ``pose`` field is
never used for this: in simulation it is the renderer's truth.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from robots.hal import CameraIntrinsics, RGBDImage


def backproject(depth: np.ndarray, K: CameraIntrinsics, box: tuple[int, int, int, int] | None = None,
                stride: int = 1, max_depth: float = np.inf) -> tuple[np.ndarray, np.ndarray]:
    """Camera-frame points (N x 3, float64) of the valid pixels, and their flat pixel indices.

    ``box`` is ``(u0, v0, u1, v1)`` (exclusive end) to crop first; ``stride`` skips pixels (a
    cheap voxel-like thinning of an organised image). Invalid depth is NaN, 0 or beyond ``max_depth``.
    """
    h, w = depth.shape
    u0, v0, u1, v1 = box if box is not None else (0, 0, w, h)
    u0, v0 = max(0, int(u0)), max(0, int(v0))
    u1, v1 = min(w, int(u1)), min(h, int(v1))
    z = depth[v0:v1:stride, u0:u1:stride]
    m = np.isfinite(z) & (z > 0) & (z < max_depth)
    vv, uu = np.nonzero(m)
    uu = uu * stride + u0
    vv = vv * stride + v0
    zz = z[m].astype(np.float64)
    pts = np.empty((len(zz), 3))
    pts[:, 0] = (uu - K.cx) * zz / K.fx
    pts[:, 1] = (vv - K.cy) * zz / K.fy
    pts[:, 2] = zz
    return pts, vv * w + uu


def project(points_cam: np.ndarray, K: CameraIntrinsics) -> np.ndarray:
    """Pixel coordinates (N x 2, u v) of camera-frame points."""
    z = points_cam[:, 2]
    return np.column_stack([points_cam[:, 0] * K.fx / z + K.cx, points_cam[:, 1] * K.fy / z + K.cy])


def transform(points: np.ndarray, T: np.ndarray) -> np.ndarray:
    """Apply a 4x4 rigid transform to N x 3 points.

    A crop's few thousand points go through ``einsum`` (one thread): a threaded BLAS product on
    them waits for helper threads, which on a busy machine costs several times the work itself.
    """
    if len(points) < 50000:
        return np.einsum("nj,ij->ni", points, T[:3, :3]) + T[:3, 3]
    return points @ T[:3, :3].T + T[:3, 3]


def _axis_angle(axis: np.ndarray, q: float) -> np.ndarray:
    a = np.asarray(axis, dtype=float)
    a = a / np.linalg.norm(a)
    x, y, z = a
    c, s, t = np.cos(q), np.sin(q), 1 - np.cos(q)
    return np.array([[t * x * x + c, t * x * y - s * z, t * x * z + s * y],
                     [t * x * y + s * z, t * y * y + c, t * y * z - s * x],
                     [t * x * z - s * y, t * y * z + s * x, t * z * z + c]])


def link_in_base(description: Any, link: str, q: Mapping[str, float]) -> np.ndarray:
    """4x4 pose of ``link`` in the base frame (the child of the planar base joints) from joint values.

    Walks the URDF joints of the description from ``link`` up to the base; followers of a
    ``<mimic>`` joint take their leader's value.
    """
    q = dict(q)
    q.update(description.mimic_targets(q))
    planar = set(description.planar_joint_names)
    by_child = {j.child: j for j in description.data.joints}
    T = np.eye(4)
    while link in by_child and by_child[link].name not in planar:
        j = by_child[link]
        M = description.joint_origin(j.name)
        if j.type in ("revolute", "continuous"):
            J = np.eye(4)
            J[:3, :3] = _axis_angle(np.asarray(j.axis), float(q.get(j.name, 0.0)))
            M = M @ J
        elif j.type == "prismatic":
            J = np.eye(4)
            J[:3, 3] = np.asarray(j.axis, dtype=float) * float(q.get(j.name, 0.0))
            M = M @ J
        T = M @ T
        link = j.parent
    return T


def joint_values(robot: Any) -> dict[str, float]:
    """The robot's encoder readings through the HAL (arm joints, plus head pan and tilt)."""
    q: dict[str, float] = {}
    if robot.has("arm"):
        q.update(robot.arm.joint_positions)
    if robot.has("head"):
        head = robot.description.head
        if head is not None:
            q[head.pan_joint] = float(robot.head.pan)
            q[head.tilt_joint] = float(robot.head.tilt)
    return q


def camera_pose(robot: Any, image: RGBDImage) -> np.ndarray:
    """The optical frame in ``map`` as the robot believes it: base estimate x forward kinematics."""
    base = robot.base.pose.matrix()
    link = image.frame_id or robot.camera.frame_id
    return base @ link_in_base(robot.description, link, joint_values(robot))


def cloud_in_map(image: RGBDImage, T_map_cam: np.ndarray, box: tuple[int, int, int, int] | None = None,
                 stride: int = 1, max_depth: float = np.inf) -> tuple[np.ndarray, np.ndarray]:
    """Back-project (a crop of) a capture and move it into ``map``: (points, flat pixel indices)."""
    pts, idx = backproject(image.depth, image.intrinsics, box, stride, max_depth)
    return transform(pts, T_map_cam), idx
