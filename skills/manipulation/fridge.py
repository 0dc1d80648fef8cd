"""The refrigerator (4.4.3): an inward-opening hinged door (it swings toward the robot) held shut
by a magnetic seal. Its geometry as the robot knows and measures it.

The world file annotates the refrigerator (pose, size, which side its hinge is on); the door's
front plane and its handle bar are measured in depth (the points standing 2-6 cm off the plane,
3.3.3), and the hinge axis is taken one door thickness behind the measured front at the annotated
side. Opening keeps the gripper at a constant distance and angle from the hinge: the grasp is
rigid on the door, so the whole robot turns about the hinge axis with its arm held still, the
base following that circle. Closing is the same circle back with the closed hand pressing on the
door's outer face; the leaf's angle is measured in depth from the points about the hinge.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import yaml

from robots.hal import Pose2D, normalize_angle
from skills.manipulation.sensing import cloud

DOOR_T = 0.05
"""A refrigerator door's usual thickness (m): the hinge axis lies this far behind its front."""


@dataclass(frozen=True)
class FridgeFrame:
    """What the map says of a refrigerator (map frame): its front plane and hinge side."""

    name: str
    front: np.ndarray
    """The middle of the closed door's front face (x, y)."""
    normal: np.ndarray
    """Unit vector out of the door toward the room (the robot's side)."""
    hinge: np.ndarray
    """The hinge axis (x, y), one door thickness behind the front at the hinge edge."""
    width: float
    height: float

    @property
    def along(self) -> np.ndarray:
        """Unit vector from the hinge toward the free edge."""
        v = self.front + self.normal * DOOR_T - self.hinge
        v = v - (v @ self.normal) * self.normal
        return v / np.linalg.norm(v)

    def opening_sign(self) -> float:
        """+1 if the door opens counter-clockwise (seen from above) about its hinge, else -1:
        the free edge moves out toward the room."""
        a = self.along
        perp = np.array([-a[1], a[0]])
        return 1.0 if perp @ self.normal > 0 else -1.0


def fridge_frame(world_path: str | Path, name: str) -> FridgeFrame:
    """The refrigerator ``name`` of a world file (KeyError naming the known ones when absent)."""
    doc = yaml.safe_load(Path(world_path).read_text(encoding="utf-8"))
    fr = {f.get("name"): f for f in doc.get("furniture", []) if f.get("kind") == "refrigerator"}
    if name not in fr:
        raise KeyError(f"no refrigerator {name!r} in {Path(world_path).name}; its refrigerators: {', '.join(sorted(map(str, fr))) or '(none)'}")
    f = fr[name]
    x, y, yaw_deg = (float(v) for v in f["pose"])
    sx, sy, sz = (float(v) for v in f["size"])
    yaw = math.radians(yaw_deg)
    fwd = np.array([math.cos(yaw), math.sin(yaw)])  # the piece's +x: out of its front
    left = np.array([-fwd[1], fwd[0]])
    centre = np.array([x, y])
    hy = -sy / 2 if f.get("door_hinge", "left") == "left" else sy / 2
    front = centre + (sx / 2) * fwd
    hinge = centre + (sx / 2 - DOOR_T) * fwd + hy * left
    return FridgeFrame(name, front, fwd, hinge, sy, sz)


def find_fridge_handle(image, frame: FridgeFrame) -> tuple[np.ndarray, float] | None:  # type: ignore[no-untyped-def]
    """(the handle bar's middle in ``map``, the measured front plane's offset along the normal)
    from the points 2-6 cm off the door's front plane at 0.5-1.4 m, or None."""
    hint = np.array([*frame.front, 0.95])
    P = cloud(image, hint, 0.8)
    n = frame.normal
    lat = (P[:, :2] - frame.front) @ np.array([-n[1], n[0]])
    P = P[(np.abs(lat) < frame.width / 2 - 0.01) & (P[:, 2] > 0.5) & (P[:, 2] < 1.4)]
    if len(P) < 100:
        return None
    off = (P[:, :2] - frame.front) @ n
    hist, edges = np.histogram(off, np.arange(-0.15, 0.15, 0.005))
    plane = float(edges[int(np.argmax(hist))] + 0.0025)
    bar = P[(off > plane + 0.02) & (off < plane + 0.06)]
    if len(bar) < 20:
        return None
    c = np.median(bar, axis=0)
    lo, hi = np.percentile(bar[:, 2], [5, 95])
    c[2] = (lo + hi) / 2
    return c, plane


def about_hinge(hinge: np.ndarray, pose: Pose2D, angle: float) -> Pose2D:
    """``pose`` turned rigidly by ``angle`` about the vertical axis through ``hinge``."""
    c, s = math.cos(angle), math.sin(angle)
    dx, dy = pose.x - hinge[0], pose.y - hinge[1]
    return Pose2D(float(hinge[0] + c * dx - s * dy), float(hinge[1] + s * dx + c * dy), normalize_angle(pose.yaw + angle))


def _about_hinge(image, frame: FridgeFrame) -> tuple[np.ndarray, np.ndarray, np.ndarray]:  # type: ignore[no-untyped-def]
    """The capture's points at door height within 0.9 m of the hinge, as offsets from the hinge
    in the floor plane, their radii, and their bearings from the closed front (positive opening)."""
    P = cloud(image, np.array([*frame.hinge, 0.9]), 0.9)
    P = P[(P[:, 2] > 0.4) & (P[:, 2] < 1.4)]
    v = P[:, :2] - frame.hinge
    r = np.linalg.norm(v, axis=1)
    a0 = math.atan2(frame.along[1], frame.along[0])
    bearing = np.array([normalize_angle(math.atan2(p[1], p[0]) - a0) for p in v]) * frame.opening_sign()
    return v, r, bearing


def leaf_angle(image, frame: FridgeFrame, strict: bool = False) -> float | None:  # type: ignore[no-untyped-def]
    """How far open the door is (rad), from the points about the hinge at 0.3-0.6 m radius and
    door height that lie off the closed front: the median bearing from the closed direction of
    those about the densest bearing (the leaf's plane). None if the leaf is not in view.
    ``strict``: :func:`leaf_angle_rings` instead (close_fridge; open_fridge's figures were measured
    with this one)."""
    if strict:
        return leaf_angle_rings(image, frame)
    _, r, bearing = _about_hinge(image, frame)
    # the outer face runs one door thickness off the axis: its points bear atan(t / r) more
    bearing = bearing - np.arctan2(DOOR_T, np.maximum(r, 1e-3))
    sel = (r > 0.3) & (r < 0.56) & (bearing > math.radians(4)) & (bearing < math.radians(130))
    if int(sel.sum()) < 30:
        return None
    # the leaf is a plane through the axis: its points share one bearing, while a wall or a
    # cabinet side near the hinge spreads over many (the kitchen's wall 0.18 m beyond the hinge,
    # in view beside a leaf at 75 deg, pulled a plain median to 103): the densest bearing's points
    b = bearing[sel]
    hist, edges = np.histogram(b, np.arange(math.radians(4), math.radians(131), math.radians(2)))
    smooth = np.convolve(hist, np.ones(3), mode="same")
    peak = float(edges[int(np.argmax(smooth))] + math.radians(1))
    near = b[np.abs(b - peak) < math.radians(7)]
    if len(near) < 20:
        return None
    return float(np.median(near))


def leaf_angle_rings(image, frame: FridgeFrame) -> float | None:  # type: ignore[no-untyped-def]
    """How far open the door is (rad; measured up to ~100 deg), from the points about the hinge at
    0.3-0.56 m radius and door height that lie off the closed front: the median bearing from the closed direction of
    the points about the bearing that holds points at the most radii (the leaf's plane). None if
    no bearing holds points across ``LEAF_COVER`` of the radii (no leaf in view: a shut door)."""
    v, r, raw = _about_hinge(image, frame)
    # the inner face runs through the axis, the outer one a door thickness off it: the outer
    # face's points bear atan(t / r) more. Which face is in view depends on where the robot stands
    # (beside the leaf's inner side after the kitchen's sweep): both are tried
    faces = (raw - np.arctan2(DOOR_T, np.maximum(r, 1e-3)), raw)
    # nothing more than BEHIND_M behind the hinge along the front is a leaf open up to ~100 deg
    # (the kitchen's wall stands 0.175 m beyond its hinge)
    behind = v @ frame.along < -BEHIND_M
    ring = (r > 0.3) & (r < 0.56) & ~behind
    if int(ring.sum()) < 30:
        return None
    # the leaf is a plane through the axis: its points share one bearing at every radius, while
    # a wall or a cabinet side near the hinge changes bearing with the radius (the kitchen's wall
    # 0.18 m beyond the hinge spans 108-126 deg over these radii). Seen edge-on from beyond the
    # free edge the leaf shows few points, and the wall's dense ones won a count of the points per
    # bearing (a leaf at 75 read 104; the shut door, 111): the bearing whose points fill the most
    # 2 cm rings of radius is the leaf's
    rings = np.arange(0.30, 0.5601, 0.02)
    best: tuple[tuple[int, int], float, np.ndarray] | None = None
    for bearing in faces:
        sel = ring & (bearing > math.radians(4)) & (bearing < math.radians(130))
        b, rr = bearing[sel], r[sel]
        for c in np.arange(math.radians(5), math.radians(130), math.radians(1)):
            m = np.abs(b - c) < math.radians(2.5)
            if int(m.sum()) < 20:
                continue
            hist, _ = np.histogram(rr[m], rings)
            key = (int((hist >= 2).sum()), int(m.sum()))
            if best is None or key > best[0]:
                best = (key, float(c), b)
    if best is None or best[0][0] < LEAF_COVER * (len(rings) - 1):
        return None
    _, peak, b = best
    return float(np.median(b[np.abs(b - peak) < math.radians(2.5)]))

BEHIND_M = 0.12
"""Points this far (m) behind the hinge, along the front toward the hinge side, are not the leaf's."""
LEAF_COVER = 0.6
"""The share of the 2 cm rings of radius (0.3-0.56 m from the hinge) a bearing's points must
fill to be a leaf (a wall beside the hinge fills at most a third at any one bearing)."""
