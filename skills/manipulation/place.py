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
from dataclasses import dataclass
from typing import Any

import cv2
import numpy as np

from skills.manipulation.approach import (
    approach_yaw,
    plan_approach,
    reachable_from,
    variants,
)
from skills.manipulation.motions import Grip, grip_for
from skills.manipulation.sensing import cloud, support_height
from skills.perception.models import ObjectPose, Surface

CELL = 0.01


def free_spot(image: Any | list[Any], centre: np.ndarray, footprint: float, robot_xy: np.ndarray, height: float | None = None,
              radius: float = 0.6, margin: float = 0.03,
              exclude: tuple[np.ndarray, float] | list[tuple[np.ndarray, float] | None] | None = None,
              spots_out: list[np.ndarray] | None = None) -> tuple[np.ndarray, float] | None:
    """A free spot (map xyz on the support) for a thing ``footprint`` m across near ``centre``, and the
    support's height; None when the support is not seen or full. ``image`` may be several captures
    (a wrist camera's views at two rolls, the held object hiding a different part in each). ``exclude`` (map xyz, radius; one per
    image): a ball whose points are dropped, the held object's own (a wrist camera sees the object in the
    hand a few centimetres ahead, over the support's near part: taken for something standing
    there, it filled every spot the arm reaches). ``spots_out``, if given, is filled with up to
    ``MAX_SPOTS`` free spots best first (the first is the one returned), for a caller whose arm
    may not reach the best."""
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
    # beyond the height map's border nothing was seen: no support (cv2's default border passes
    # erosion, and a spot on the border, 1.6 cm past a table's edge, was taken: the soap fell off)
    ok = cv2.erode(free, disc, borderType=cv2.BORDER_CONSTANT, borderValue=0)
    ys, xs = np.nonzero(ok)
    if len(xs) == 0:
        return None
    pts = lo + (np.column_stack([xs, ys]) + 0.5) * CELL
    # nearest the robot, but 8 cm in from the support's near edge at least (the erosion's margin)
    d = np.hypot(pts[:, 0] - robot_xy[0], pts[:, 1] - robot_xy[1])
    order = np.argsort(d + 0.5 * np.hypot(*(pts - centre[:2]).T), kind="stable")
    if spots_out is not None:  # the others, best first, SPOT_SPACING apart (the arm may not reach the first)
        kept: list[np.ndarray] = []
        for k in order:
            if all(float(np.hypot(*(pts[k] - q))) >= SPOT_SPACING for q in kept):
                kept.append(pts[k])
                if len(kept) >= MAX_SPOTS:
                    break
        spots_out[:] = [np.array([q[0], q[1], h]) for q in kept]
    k = int(order[0])
    return np.array([pts[k, 0], pts[k, 1], h]), float(h)


SPOT_SPACING = 0.04
"""How far apart (m) the free spots :func:`free_spot` offers besides its best are."""
MAX_SPOTS = 12


FOOTPRINT_MARGIN = 0.05
"""How far (m) the base's front keeps from where the support may begin, at a place pose."""


def base_clearance(body: Any, yaw: float, normal_yaw: float | None = None) -> float:
    """How far the base's centre must stay from a support edge square to ``normal_yaw`` (default:
    the heading ``yaw``): the footprint polygon's reach toward it plus a margin, when the robot
    file gives one, else the motion parameters' circle (``base_clearance``). The MSR-1's base is a
    0.50 x 0.45 m box: facing the table its front is 0.25 m ahead, not its 0.336 m circle's; held
    from above, a thing its arm reaches only 0.40 m ahead had no spot it could put it on."""
    poly = getattr(getattr(getattr(body.desc, "data", None), "base", None), "footprint", None)
    if not poly:
        return float(body.p.base_clearance)
    a = (normal_yaw if normal_yaw is not None else yaw) - yaw  # the normal in the base frame
    n = np.array([math.cos(a), math.sin(a)])
    return min(float(max(np.asarray(poly, float) @ n)) + FOOTPRINT_MARGIN, float(body.p.base_clearance))


def near_edge(image: Any | list[Any], centre: np.ndarray, height: float, robot_xy: np.ndarray, normal_yaw: float,
              radius: float = 0.6, exclude: list[tuple[np.ndarray, float] | None] | None = None) -> np.ndarray | None:
    """Where the support's near edge is (map xyz): of the points at the support's ``height`` seen
    in ``image`` (the held object's ball in ``exclude`` dropped), the nearest to the robot along
    the edge's inward normal ``normal_yaw`` (the 1st percentile: a stray point is no edge). A
    place facing that normal keeps the base its clearance from there, not from the spot (a spot
    is a disc of support: the edge is at least its radius nearer; a rotated table's corner
    stopped the base, and a spot 0.33 m ahead had the base's front over the edge)."""
    images = list(image) if isinstance(image, (list, tuple)) else [image]
    balls = list(exclude) if exclude is not None else [None] * len(images)
    parts = []
    for im, ball in zip(images, balls):
        Q = cloud(im, centre, radius)
        if ball is not None:
            Q = Q[np.linalg.norm(Q - np.asarray(ball[0], float), axis=1) > ball[1]]
        parts.append(Q[np.abs(Q[:, 2] - height) < 0.008])
    P = np.concatenate(parts)
    if len(P) < 100:
        return None
    n = np.array([math.cos(normal_yaw), math.sin(normal_yaw)])
    d = float(np.percentile((P[:, :2] - np.asarray(robot_xy, float)[:2]) @ n, 1.0))
    xy = np.asarray(robot_xy, float)[:2] + d * n
    return np.array([xy[0], xy[1], height])


@dataclass
class PlacePlan:
    """One way to put the held thing down: the spot, the object as it will stand there (``ghost``,
    what the look afterwards checks), the motion's key poses and the base pose they are reached
    from; ``slack``: the largest of ``SLACKS`` the base may stop short of or past it and the
    motion still reach (0: only right there)."""

    spot: np.ndarray
    ghost: ObjectPose
    grip: Grip
    base: Any
    slack: float

    @property
    def tolerant(self) -> bool:
        return self.slack >= SLACKS[0]


SLACKS = (0.03, 0.015)
"""Base errors (m) a place plan is checked against, the first enough to stop looking (the base
stops within about 1 cm): the MSR-1's reach from above at some table heights is a 1-2 cm band,
and the hand, 1 cm off, could not reach above the spot; a spot at the stretched arm's end (its
key poses reached with 1.5 cm to spare) failed on the line in."""


def line_in(body: Any, grip: Grip, base: Any, steps: int = 10) -> bool:
    """Whether the palm's straight line from the pre-place pose down or in to the spot has an IK
    path from ``base`` (what :meth:`Body.line` will ask): the key poses alone were reachable at
    the MSR-1's folded reach 0.39 m ahead, and the line in failed (the arm must flip its elbow)."""
    from skills.manipulation.body import YAW_TOL, to_base

    c, s_ = math.cos(base.yaw), math.sin(base.yaw)
    R = np.array([[c, s_, 0.0], [-s_, c, 0.0], [0.0, 0.0, 1.0]]) @ grip.R
    a, b = to_base(base, grip.tip + grip.pre), to_base(base, grip.tip)
    q0 = body.solve(body.palm_for_tip(R, a))
    if q0 is None:
        return False
    Ts = np.array([body.palm_for_tip(R, a + k / steps * (b - a)) for k in range(1, steps + 1)])
    qs, ok = body.kin.ik_path(Ts, seed=q0, max_step=0.35)
    return bool(ok) and all(abs(q[0]) <= YAW_TOL for q in qs)


BACK_OFFS = (0.02, 0.04, 0.06, 0.08, 0.10)
"""How much further back (m) than :func:`plan_approach`'s pose a place plan without slack tries."""


def tolerant(body: Any, grip: Grip, base: Any, error: float) -> bool:
    """Whether ``grip`` stays in reach, the line in too, from ``base`` moved ``error`` back or
    forth along its heading."""
    c, s_ = math.cos(base.yaw), math.sin(base.yaw)
    P = type(base)
    shifted = [P(base.x + d * c, base.y + d * s_, base.yaw) for d in (-error, error)]
    # and a little sideways and turned (the base's error; ``align`` turns it by theta1 before the
    # motion): 3 mm sideways and 0.013 rad off, a folded arm's line in had no path
    shifted += [P(base.x - d * s_, base.y + d * c, base.yaw) for d in (-0.01, 0.01)]
    shifted += [P(base.x, base.y, base.yaw + a) for a in (-0.02, 0.02)]
    return all(reachable_from(body, grip, p) and line_in(body, grip, p) for p in shifted)


def slack(body: Any, grip: Grip, base: Any) -> float:
    """The largest of ``SLACKS`` the plan tolerates; 0 when only the base pose itself works, -1
    when not even that (the line in has no IK path)."""
    if not line_in(body, grip, base):
        return -1.0
    return next((e for e in SLACKS if tolerant(body, grip, base, e)), 0.0)


def place_plans(body: Any, spots: list[np.ndarray], held: dict, motion: str, surface: Surface | None,
                square: bool) -> list[PlacePlan]:
    """Plans for the free ``spots`` (best first): for each, the motion's key poses (the palm as it
    held the thing, never pitched: it would come down tilted) from a base pose
    :func:`plan_approach` finds, keeping :func:`base_clearance` from the support's edge. The
    plans by their slack, most first (the search stops at one with the most), else in the spots'
    order. ``square``: face ``surface``'s edge (one measured here), else face the spot."""
    edge_yaw = surface.approach_yaw if surface is not None and surface.edge_point is not None else None
    plans: list[PlacePlan] = []
    blocked: list[PlacePlan] = []
    for cand in spots:
        ghost = ObjectPose(label="spot", position=[float(cand[0]), float(cand[1]), float(cand[2] + held["height"] / 2)],
                           extent=[held["footprint"], held["footprint"], held["height"]], support_height=float(cand[2]))
        yaw = approach_yaw(body, ghost, surface if square else None)
        grip0 = grip_for(motion, ghost, yaw, body.p)
        grip0.tip[2] = cand[2] + held["tip_above_bottom"] + 0.015
        for g in variants(grip0, yaw):  # from above: a lower start over the spot where the reach ends
            if not np.allclose(g.R, grip0.R):
                continue
            base = plan_approach(body, g, yaw, surface, clearance=base_clearance(body, yaw, edge_yaw))
            if base is None:
                continue
            plan = PlacePlan(np.asarray(cand, float), ghost, g, base, slack(body, g, base))
            c, s_ = math.cos(yaw), math.sin(yaw)
            for back in BACK_OFFS if not plan.tolerant else ():
                # further back (the edge only further off): an arm folded at the near end of its
                # reach flipped its elbow on the line in
                b2 = type(base)(base.x - back * c, base.y - back * s_, base.yaw)
                if not reachable_from(body, g, b2):
                    break
                p2 = PlacePlan(plan.spot, ghost, g, b2, slack(body, g, b2))
                if p2.slack > plan.slack:
                    plan = p2
                if plan.tolerant:
                    break
            if plan.tolerant:
                return [plan]
            if plan.slack < 0:  # no line in: a shorter one (the next variant), else a last resort
                blocked.append(plan)
                continue
            plans.append(plan)
            break  # this spot's first reachable variant; a tolerant one may be at the next spot
    return sorted(plans, key=lambda pl: -pl.slack) or blocked[:1]


def front_point(base: Any, ahead: float = 0.75, z: float = 0.6) -> np.ndarray:
    return np.array([base.x + ahead * math.cos(base.yaw), base.y + ahead * math.sin(base.yaw), z])
