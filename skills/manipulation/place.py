"""Placing what the hand holds (4.3: "the designed motions are used for grasping, releasing ..."):
on a table or a shelf level at a free spot found in a height map, inside a drawer, or on a named
placement location.

The free spot comes from the robot's own depth image: the support is the dominant horizontal
level in front of the robot (or the one perception gave), and a 1 cm height map of the points
over it marks every cell as *support seen* or *something standing there*. A spot is free when a
disc of the held object's footprint plus a margin holds support only (an eroded mask, OpenCV);
of the free spots the nearest the robot's side of the support is taken, so the arm motion stays
short. The place motion is the grasp motion in reverse: the hand comes in at the spot's height
plus a little, lowers until the wrist feels the object touch, opens, and leaves the way it came.
"""

from __future__ import annotations

import math
from typing import Any

import cv2
import numpy as np

from skills.manipulation.sensing import cloud, support_height

CELL = 0.01


def free_spot(image: Any | list[Any], centre: np.ndarray, footprint: float, robot_xy: np.ndarray, height: float | None = None,
              radius: float = 0.6, margin: float = 0.03,
              exclude: tuple[np.ndarray, float] | list[tuple[np.ndarray, float] | None] | None = None) -> tuple[np.ndarray, float] | None:
    """A free spot (map xyz on the support) for a thing ``footprint`` m across near ``centre``, and the
    support's height; None when the support is not seen or full. ``image`` may be several captures
    (a wrist camera's views at two rolls, the held object hiding a different part in each). ``exclude`` (map xyz, radius; one per
    image): a ball whose points are dropped, the held object's own (a wrist camera sees the object in the
    hand a few centimetres ahead, over the support's near part: taken for something standing
    there, it filled every spot the arm reaches)."""
    images = list(image) if isinstance(image, (list, tuple)) else [image]
    balls = list(exclude) if isinstance(exclude, list) else [exclude] * len(images)
    parts = []
    for im, ball in zip(images, balls):  # several views: one height map
        Q = cloud(im, centre, radius)
        if ball is not None:
            Q = Q[np.linalg.norm(Q - np.asarray(ball[0], float), axis=1) > ball[1]]
        parts.append(Q)
    P = np.concatenate(parts)
    if len(P) < 100:
        return None
    h = support_height(P, centre[2] + 0.3, highest=True) if height is None else height
    if h is None:
        return None
    lo = P[:, :2].min(0)
    shape = np.ceil((P[:, :2].max(0) - lo) / CELL).astype(int) + 1
    ij = ((P[:, :2] - lo) / CELL).astype(int)
    support = np.zeros(shape[::-1], np.uint8)
    occupied = np.zeros(shape[::-1], np.uint8)
    on = np.abs(P[:, 2] - h) < 0.008
    above = (P[:, 2] > h + 0.008) & (P[:, 2] < h + 0.5)
    support[ij[on, 1], ij[on, 0]] = 1
    occupied[ij[above, 1], ij[above, 0]] = 1
    support = cv2.morphologyEx(support, cv2.MORPH_CLOSE, np.ones((3, 3), np.uint8))  # pixel gaps of a far view
    occupied = cv2.dilate(occupied, np.ones((3, 3), np.uint8))
    free = (support & (1 - occupied)).astype(np.uint8)
    r = int(math.ceil((footprint / 2 + margin) / CELL))
    disc = cv2.getStructuringElement(cv2.MORPH_ELLIPSE, (2 * r + 1, 2 * r + 1))
    ok = cv2.erode(free, disc)
    ys, xs = np.nonzero(ok)
    if len(xs) == 0:
        return None
    pts = lo + (np.column_stack([xs, ys]) + 0.5) * CELL
    # nearest the robot, but 8 cm in from the support's near edge at least (the erosion's margin)
    d = np.hypot(pts[:, 0] - robot_xy[0], pts[:, 1] - robot_xy[1])
    k = int(np.argmin(d + 0.5 * np.hypot(*(pts - centre[:2]).T)))
    return np.array([pts[k, 0], pts[k, 1], h]), float(h)


def front_point(base: Any, ahead: float = 0.75, z: float = 0.6) -> np.ndarray:
    return np.array([base.x + ahead * math.cos(base.yaw), base.y + ahead * math.sin(base.yaw), z])
