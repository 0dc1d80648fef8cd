"""What manipulation measures for itself with the robot's own RGB-D camera, near a known spot.

The perception package (``skills/perception``) finds and labels objects, surfaces and handles in
the whole view. Manipulation, before it touches something, re-measures it close up (the paper's
re-perception after the approach, and after a missed grasp): it aims the camera at the last
estimate, back-projects the depth pixels around it, takes the support plane as the densest height
level below it, and the object as the points standing above that plane. Only the camera image and
its pose are used; never the simulator's truth.

The same depth cloud gives the two other things 4.4 needs: a door's leaf plane and the lever
handle standing off it (3.3.3: points farther than a threshold from the primary vertical surface).
"""

from __future__ import annotations

import math
from typing import Any

import cv2
import numpy as np

from skills.perception.models import Handle, ObjectPose, Surface


def cloud(image: Any, centre: np.ndarray | None = None, radius: float = 0.3, stride: int = 1) -> np.ndarray:
    """Map-frame points (N, 3) of a capture; only those within ``radius`` (xy) of ``centre`` if given."""
    depth = np.asarray(image.depth, float)
    K = image.intrinsics
    h, w = depth.shape
    vs, us = np.mgrid[0:h:stride, 0:w:stride]
    d = depth[::stride, ::stride]
    ok = np.isfinite(d) & (d > 0.05)
    x = (us[ok] - K.cx) / K.fx * d[ok]
    y = (vs[ok] - K.cy) / K.fy * d[ok]
    P = np.column_stack([x, y, d[ok], np.ones(ok.sum())]) @ np.asarray(image.pose, float).T
    P = P[:, :3]
    if centre is not None:
        P = P[np.hypot(P[:, 0] - centre[0], P[:, 1] - centre[1]) < radius]
    return P


def support_height(P: np.ndarray, below: float, highest: bool = False) -> float | None:
    """The densest 1 cm height level under ``below`` (a table top, a shelf, a drawer bottom, the
    floor); with ``highest``, the highest level holding at least a fifth of the densest one's
    points (the table top in front rather than the floor around it)."""
    z = P[P[:, 2] < below, 2]
    if len(z) < 30:
        return None
    bins = np.arange(z.min() - 0.005, z.max() + 0.015, 0.01)
    hist, edges = np.histogram(z, bins)
    k = int(np.argmax(hist))
    if highest:
        big = np.nonzero(hist >= max(0.2 * hist[k], 30))[0]
        k = int(big.max())
    sel = z[(z >= edges[k] - 0.005) & (z < edges[k + 1] + 0.005)]
    return float(np.median(sel))


def measure_object(image: Any, hint: np.ndarray, radius: float = 0.11, viewer: np.ndarray | None = None,
                   label: str = "unknown") -> tuple[ObjectPose, Surface] | None:
    """The object standing nearest ``hint`` (map xyz) and the surface it stands on, from one capture."""
    hint = np.asarray(hint, float)
    P = cloud(image, hint, radius + 0.35)
    if len(P) < 50:
        return None
    # the support: the densest level at most 25 cm under the hint (an object's middle is never
    # higher above its support); a wrist camera looking down past a low table's front sees more
    # floor than table top, and the densest level overall would be the floor
    Q = P[np.hypot(P[:, 0] - hint[0], P[:, 1] - hint[1]) < radius + 0.35]
    plane = support_height(Q[Q[:, 2] > hint[2] - 0.25], hint[2] + 0.005)
    if plane is None:
        plane = support_height(Q, hint[2] + 0.005)
    if plane is None:
        return None
    near = np.hypot(P[:, 0] - hint[0], P[:, 1] - hint[1]) < radius
    obj = P[near & (P[:, 2] > plane + 0.004) & (P[:, 2] < plane + 0.5)]
    if len(obj) < 8:
        # a thin, flat thing (a postcard, 3 mm): only a millimetre band over the support's level
        # tells it apart (the support's own points lie within +-2 mm of it)
        obj = P[near & (P[:, 2] > plane + 0.002) & (P[:, 2] < plane + 0.02)]
    if len(obj) < 8:
        return None
    # keep the connected blob nearest the hint: 1 cm cells of the top view, 8-connected
    from scipy import ndimage

    lo = obj[:, :2].min(0)
    ij = ((obj[:, :2] - lo) / 0.01).astype(int)
    grid = np.zeros(ij.max(0) + 1, bool)
    grid[ij[:, 0], ij[:, 1]] = True
    labels, _ = ndimage.label(ndimage.binary_closing(grid, np.ones((2, 2), bool)) | grid, np.ones((3, 3), int))
    start = int(np.argmin(np.hypot(obj[:, 0] - hint[0], obj[:, 1] - hint[1])))
    obj = obj[labels[ij[:, 0], ij[:, 1]] == labels[ij[start, 0], ij[start, 1]]]
    top = float(np.percentile(obj[:, 2], 98))
    height = max(top - plane, 0.003)
    xy = obj[:, :2].astype(np.float32)
    (cx, cy), (w, l), ang = cv2.minAreaRect(xy)
    c = np.array([cx, cy])
    # the camera sees the near side only: push the centre away from it by what is hidden
    if viewer is not None:
        view = c - np.asarray(viewer[:2], float)
        view /= max(np.linalg.norm(view), 1e-9)
        side = np.array([-view[1], view[0]])
        along, across = (xy - c) @ view, (xy - c) @ side
        seen_depth = float(along.max() - along.min())
        width = float(across.max() - across.min())
        if top - plane > 0.03 and width > seen_depth:  # a standing thing seen from the side
            near_edge = float(along.min())
            c = c + view * (near_edge + min(width, 0.12) / 2.0)
    d = xy - xy.mean(0)
    evals, evecs = np.linalg.eigh(d.T @ d / max(len(d), 1))
    major = evecs[:, 1]
    yaw = math.atan2(major[1], major[0])
    lengths = sorted([w, l], reverse=True)
    pose = ObjectPose(label=label, position=[float(c[0]), float(c[1]), float(plane + height / 2.0)],
                      axes=[[float(major[0]), float(major[1]), 0.0], [float(-major[1]), float(major[0]), 0.0], [0.0, 0.0, 1.0]],
                      extent=[float(lengths[0]), float(lengths[1]), float(height)], yaw=float(yaw), n_points=len(obj),
                      stamp=float(image.stamp), support_height=float(plane))
    surf = measure_surface(P, plane, c, viewer)
    return pose, surf


def measure_surface(P: np.ndarray, plane: float, centre: np.ndarray, viewer: np.ndarray | None) -> Surface:
    """The support's visible top (points within 1 cm of its height): its edge facing the viewer and
    the approach heading square to that edge (3.3.1)."""
    top = P[np.abs(P[:, 2] - plane) < 0.01]
    kind = "floor" if plane < 0.03 else "table"
    approach = edge = None
    if len(top) > 30 and viewer is not None:
        (cx, cy), (w, l), ang = cv2.minAreaRect(top[:, :2].astype(np.float32))
        a = math.radians(ang)
        axes = [np.array([math.cos(a), math.sin(a)]), np.array([-math.sin(a), math.cos(a)])]
        v = np.asarray(centre[:2], float) - np.asarray(viewer[:2], float)
        v /= max(np.linalg.norm(v), 1e-9)
        best = max(axes, key=lambda u: abs(float(u @ v)))
        best = best if best @ v > 0 else -best
        approach = math.atan2(best[1], best[0])
        along = (top[:, :2] - centre[:2]) @ best
        edge_d = float(np.percentile(along, 1))
        e = np.asarray(centre[:2], float) + edge_d * best
        edge = [float(e[0]), float(e[1]), float(plane)]
    return Surface(kind=kind if kind == "floor" else "table", height=float(plane),
                   centre=[float(centre[0]), float(centre[1]), float(plane)], approach_yaw=approach, edge_point=edge)


def measure_handle(image: Any, hint: np.ndarray, radius: float = 0.35, kind: str = "lever") -> Handle | None:
    """A handle near ``hint`` (map xyz): the vertical leaf as the dominant plane of the points, the
    handle as the points 2-9 cm in front of it (toward the camera), its grasp point their centre."""
    hint = np.asarray(hint, float)
    P = cloud(image, hint, radius)
    P = P[np.abs(P[:, 2] - hint[2]) < 0.25]
    if len(P) < 100:
        return None
    cam = np.asarray(image.pose, float)[:3, 3]
    rng = np.random.default_rng(0)
    best, best_in = None, 0
    for _ in range(60):  # RANSAC on a vertical plane: two points and the vertical
        i, j = rng.choice(len(P), 2, replace=False)
        t = P[j, :2] - P[i, :2]
        if np.linalg.norm(t) < 0.05:
            continue
        n = np.array([-t[1], t[0]]) / np.linalg.norm(t)
        dist = (P[:, :2] - P[i, :2]) @ n
        inl = int((np.abs(dist) < 0.008).sum())
        if inl > best_in:
            best, best_in = (n, float(P[i, :2] @ n)), inl
    if best is None:
        return None
    n, off = best
    if (cam[:2] @ n - off) < 0:  # normal toward the camera
        n, off = -n, -off
    dist = P[:, :2] @ n - off
    stand = P[(dist > 0.02) & (dist < 0.09)]
    if len(stand) < 10:
        return None
    c = np.median(stand, axis=0)
    return Handle(kind=kind, position=[float(c[0]), float(c[1]), float(c[2])], surface_normal=[float(n[0]), float(n[1]), 0.0],
                  stamp=float(image.stamp))


async def aim(skill: Any, point: np.ndarray, body: Any, roll: float = 0.0) -> bool:
    """Point the main camera at ``point``: the head's pan/tilt, or the wrist camera (no head),
    turned about its optical axis from ``roll`` on (the first roll the arm reaches)."""
    robot = skill.ctx.robot
    if robot.has("head"):
        return await body.wait(robot.head.look_at([float(v) for v in point], "map"), 5.0) == "done"
    T = wrist_view(body, point, roll)
    if T is None:
        return False
    return await body.to_pose(T) == "done"


def wrist_view(body: Any, point: np.ndarray, roll: float = 0.0) -> np.ndarray | None:
    """A palm pose (base_footprint) that puts the wrist camera's optical axis through ``point``:
    the first the analytic IK reaches of a few palm positions above and behind the hand's usual
    place, the camera's x axis kept horizontal (an upright image)."""
    robot = body.robot
    world_T_base = robot.base.pose.matrix()
    target = (np.linalg.inv(world_T_base) @ np.array([*point[:3], 1.0]))[:3]
    T_ee = np.array(robot.arm.get_end_effector_pose("base_footprint"), float)
    ee_T_cam = np.linalg.inv(T_ee) @ (np.linalg.inv(world_T_base) @ robot.camera.pose())
    dist = float(np.hypot(target[0], target[1]))
    # the camera sits off the tool axis; an image turned about the optical axis is as good for a
    # depth cloud, so the roll is searched for one that keeps the wrist in the arm's plane
    rolls = roll + np.radians(np.arange(0.0, 360.0, 10.0))
    for u in (0.2, 0.3, 0.1, 0.4):
        for height in (0.4, 0.3, 0.5, 0.2):
            uu = min(u, max(dist - 0.2, 0.05))
            pos = np.array([target[0] * uu / max(dist, 1e-6), target[1] * uu / max(dist, 1e-6), target[2] + height])
            for phi in rolls:
                R_ee = np.eye(3)
                for _ in range(3):
                    z = target - (pos + R_ee @ ee_T_cam[:3, 3])
                    z /= max(np.linalg.norm(z), 1e-9)
                    a = np.cross(-np.array([0.0, 0.0, 1.0]), z)
                    a /= max(np.linalg.norm(a), 1e-9)
                    bb = np.cross(z, a)
                    x = math.cos(phi) * a + math.sin(phi) * bb
                    R_cam = np.column_stack([x, np.cross(z, x), z])
                    R_ee = R_cam @ ee_T_cam[:3, :3].T
                T = np.eye(4)
                T[:3, :3], T[:3, 3] = R_ee, pos
                if body.solve(T) is not None:
                    return T
    return None


async def look_and_measure(skill: Any, body: Any, hint: np.ndarray, label: str = "unknown") -> tuple[ObjectPose, Surface] | None:
    """Aim at ``hint``, let the view settle, capture, and measure the object there."""
    await aim(skill, hint, body)
    await skill.sleep(0.2)
    image = skill.ctx.robot.camera.capture()
    return measure_object(image, hint, viewer=np.asarray(image.pose, float)[:3, 3], label=label)
