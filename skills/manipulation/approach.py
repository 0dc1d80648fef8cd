"""The approach of section 4.1: the base faces the object and stands where the arm's motion is short.

The paper decouples the whole-body grasp: "the base motion moves the robot in front of the target
object so that the target object and gripper are aligned", then one parameterised arm motion runs
with the base still. :func:`plan_approach` finds that base pose: facing the table edge perception
found (``Surface.approach_yaw``; else straight at the object), shifted sideways by the arm plane's
offset (the HSR's shoulder is 7.8 cm left of its centre), at the distance in the middle of the
interval where the analytic IK reaches both the grasp and the pre-grasp poses with theta1 = 0 and
the base front keeps clear of the table edge. ``None`` when no distance works: ``not_reachable``.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import replace

import numpy as np
from scipy.spatial.transform import Rotation

from robots.hal import Pose2D
from skills.manipulation.body import R_DOWN, Body, heading_to, rz, to_base
from skills.manipulation.motions import Grip, grip_for
from skills.perception.models import ObjectPose, Surface

MAX_SKEW = 0.6
"""How far (rad) the base may turn away from square to the table edge to line up with a long thin
object (35 degrees: the arm still reaches over the edge)."""


def approach_yaw(body: Body, obj: ObjectPose, surface: Surface | None) -> float:
    """Square to the edge perception found (else straight at the object). A long thin thing (a
    fork: grasped from above) is approached along its long axis as far as ``MAX_SKEW`` allows, so
    the fingers close across it *sideways* to the robot: a palm pitched off vertical (the HSR's
    top-down reach at table height is a 1 cm band) then keeps both finger tips at one height."""
    yaw = float(surface.approach_yaw) if _edged(surface) else heading_to(body.base_pose(), obj.position)
    if _long_thin(obj):
        d = math.remainder(float(obj.yaw) - yaw, math.pi)  # the long axis nearest the heading
        yaw = yaw + max(-MAX_SKEW, min(MAX_SKEW, d))
    return math.remainder(yaw, 2 * math.pi)


def _long_thin(obj: ObjectPose) -> bool:
    length, width, height = (list(obj.extent) + [0.0, 0.0, 0.0])[:3]
    return 0.0 < height < 0.03 and length > 2.5 * max(width, 1e-3)


def _edged(surface: Surface | None) -> bool:
    """Whether the support has an edge to face and keep clear of (the floor has none)."""
    return surface is not None and surface.approach_yaw is not None and surface.kind != "floor"


def _normal(surface: Surface | None, fwd: np.ndarray) -> np.ndarray:
    """The edge's inward normal (the direction square to the edge), else the heading."""
    if _edged(surface):
        return np.array([math.cos(surface.approach_yaw), math.sin(surface.approach_yaw)])
    return fwd


def reachable_from(body: Body, grip: Grip, base: Pose2D) -> bool:
    """Whether the grasp, pre-grasp and lift tips are reachable with theta1 = 0 from ``base`` (for a
    straight-arm grasp ``base`` is where the base ends; the arm pose does not change on the way)."""
    c, s = math.cos(base.yaw), math.sin(base.yaw)
    R = np.array([[c, s, 0.0], [-s, c, 0.0], [0.0, 0.0, 1.0]]) @ grip.R
    keys = [grip.tip, grip.tip + grip.lift] + ([] if grip.base_advance else [grip.tip + grip.pre])
    if grip.vertical:  # the descent's line, and past the grasp pose until the wrist feels the support
        keys += [grip.tip + k * grip.pre for k in (0.75, 0.5, 0.25)] + [grip.tip - np.array([0.0, 0.0, 0.02])]
    for tip_map in keys:
        T = body.palm_for_tip(R, to_base(base, tip_map))
        if body.solve(T, seed=body.kin.default_seed) is None and body.solve(T) is None:
            return False
    return True


FOOTPRINT_MARGIN = 0.015
"""Lidar hits keep this far outside the base's footprint circle at an approach pose (m)."""


def scan_obstacles(robot) -> np.ndarray | None:  # type: ignore[no-untyped-def]
    """Map-frame xy (N, 2) of what the base laser hits now (legs, cabinets, walls, chairs: what the
    base could run into), or None for a robot without one."""
    if not robot.has("lidar"):
        return None
    s = robot.lidar.scan()
    r = np.asarray(s.ranges, float)
    a = s.angle_min + np.arange(len(r)) * s.angle_increment
    ok = np.isfinite(r) & (r > s.range_min) & (r < min(s.range_max, 4.0))
    P = np.column_stack([r[ok] * np.cos(a[ok]), r[ok] * np.sin(a[ok]), np.zeros(ok.sum()), np.ones(ok.sum())])
    return (P @ np.asarray(s.pose, float).T)[:, :2]


def footprint_clear(xy: np.ndarray, obstacles: np.ndarray | None, radius: float) -> bool:
    """No obstacle point inside the footprint circle at ``xy``."""
    if obstacles is None or len(obstacles) == 0:
        return True
    return bool(np.min(np.hypot(*(obstacles - np.asarray(xy, float)[:2]).T)) > radius)


def path_clear(start: np.ndarray, goal: np.ndarray, obstacles: np.ndarray | None, radius: float) -> bool:
    """No obstacle point within ``radius`` of the straight segment the base drives (``go_abs``)."""
    if obstacles is None or len(obstacles) == 0:
        return True
    a, b = np.asarray(start, float)[:2], np.asarray(goal, float)[:2]
    d = b - a
    t = np.clip(((obstacles - a) @ d) / max(float(d @ d), 1e-9), 0.0, 1.0)
    return bool(np.min(np.hypot(*(obstacles - (a + t[:, None] * d)).T)) > radius)


LINK_RADIUS = 0.045
"""Half the thickness of the arm's links: how far above a table top (and before its edge) the
arm's joint polyline must keep."""


def arm_clears_edge(body: Body, grip: Grip, base: Pose2D, surface: Surface | None) -> bool:
    """Whether the arm's links (its joint polyline, :meth:`Body.skeleton`) pass above the support's
    top wherever they are over it, at the grasp and the pre-grasp. The HSR's torso low and its arm
    rising to a hand just over a 0.79 m table ran the arm link into the table edge (428 N, the
    hand stalled 3 cm high and 2 cm short)."""
    if grip.motion not in ("high_horizontal", "medium_straight"):  # a door's lever, a drawer handle: no top
        return True
    if surface is None or surface.edge_point is None or surface.kind == "floor":
        return True
    c, s_ = math.cos(base.yaw), math.sin(base.yaw)
    n = _normal(surface, np.array([c, s_]))
    e = np.asarray(surface.edge_point[:2], float)
    top = float(surface.height)
    R = np.array([[c, s_, 0.0], [-s_, c, 0.0], [0.0, 0.0, 1.0]]) @ grip.R
    for tip_map in (grip.tip, grip.tip + grip.pre):
        T = body.palm_for_tip(R, to_base(base, tip_map))
        q = body.solve(T, seed=body.kin.default_seed)
        if q is None:
            q = body.solve(T)
        if q is None:
            continue  # reachable_from decides reach
        P = body.skeleton(q)[:-1]  # up to the wrist: the hand's own clearance is grip_clearance's
        u = np.linspace(0.0, 1.0, 8)[:, None]
        pts = np.concatenate([a + u * (b - a) for a, b in itertools.pairwise(P)])
        xy = np.column_stack([base.x + c * pts[:, 0] - s_ * pts[:, 1], base.y + s_ * pts[:, 0] + c * pts[:, 1]])
        over = (xy - e) @ n > -LINK_RADIUS
        if np.any(over & (pts[:, 2] < top + LINK_RADIUS)):
            return False
    return True


def plan_approach(body: Body, grip: Grip, yaw: float, surface: Surface | None,
                  obstacles: np.ndarray | None = None, clearance: float | None = None) -> Pose2D | None:
    """The base pose for ``grip`` facing ``yaw`` (module docstring); the *starting* pose of a
    straight-arm grasp, whose base then advances ``grip.base_advance``. With ``obstacles`` (map
    xy, the lidar's hits) only poses whose footprint holds none of them. ``clearance``: the base
    centre's least distance to the edge (default the motion parameters' ``base_clearance``)."""
    radius = float(body.desc.footprint_radius) + FOOTPRINT_MARGIN
    fwd = np.array([math.cos(yaw), math.sin(yaw)])
    left = np.array([-fwd[1], fwd[0]])
    off = float(getattr(body.kin, "arm_plane_offset", 0.0))
    tip = grip.tip[:2]
    edge = np.array(surface.edge_point[:2]) if surface is not None and surface.edge_point is not None \
        and surface.kind != "floor" else None
    normal = _normal(surface, fwd)
    ok: list[float] = []
    for s in np.arange(0.15, 1.0, 0.01):
        xy = tip - s * fwd - off * left
        final = Pose2D(float(xy[0]), float(xy[1]), yaw)
        clear = float((edge - xy) @ normal) if edge is not None else float(s)
        if clear < (body.p.base_clearance if clearance is None else clearance):
            continue
        if not footprint_clear(xy - grip.base_advance * fwd, obstacles, radius):
            continue
        if reachable_from(body, grip, final) and arm_clears_edge(body, grip, final, surface):
            ok.append(float(s))
    if not ok:
        return None
    runs, cur = [], [ok[0]]
    for s in ok[1:]:
        if s - cur[-1] < 0.015:
            cur.append(s)
        else:
            runs.append(cur)
            cur = [s]
    runs.append(cur)
    best = max(runs, key=len)
    # the middle of the widest interval leaves the most room for base error, but no further out
    # than 6 cm beyond its near end: a short arm motion is the point of the approach
    # 3 cm inside the interval's near end where it allows (the base stops within 1 cm of its
    # goal and localisation errs by about as much), else its middle
    s = best[0] + 0.03 if best[-1] - best[0] >= 0.06 else best[len(best) // 2]
    xy = tip - (s + grip.base_advance) * fwd - off * left
    return Pose2D(float(xy[0]), float(xy[1]), yaw)


def variants(grip: Grip, yaw: float) -> list[Grip]:
    """``grip`` and, for a hand coming from above, its relaxations: a lower start above the object
    (the HSR's lift tops out at 1.03 m of shoulder height) and the palm pitched up to 29 degrees
    off vertical about the robot's lateral axis (the HSR's wrist reaches straight down only with
    the arm level, a 2 cm band of reach; the MSR-1, its base 0.39 m from the edge, reaches a spoon
    20 cm in from it only pitched 0.5 rad)."""
    if not grip.vertical:
        return [grip]
    out = []
    left = np.array([-math.sin(yaw), math.cos(yaw), 0.0])
    # pitched, the fingers close sideways (along ``left``, the pitch axis: both tips at one
    # height) when the object's long axis is within 60 degrees of the heading
    x_now = grip.R[:, 0]
    sideways = rz(yaw) @ R_DOWN if abs(math.remainder(math.atan2(x_now[1], x_now[0]) - yaw, math.pi)) < 1.05 else None
    for tilt in (0.0, 0.18, -0.18, 0.35, -0.35, 0.5, -0.5):
        if tilt and sideways is None and grip.motion != "suction":
            continue  # a pitched palm closing along the heading puts one finger tip lower
        base_R = grip.R if not tilt or grip.motion == "suction" else sideways
        R = Rotation.from_rotvec(tilt * left).as_matrix() @ base_R
        for k in (1.0, 0.6, 0.4, 0.25):
            out.append(replace(grip, R=R, pre=grip.pre * k, lift=grip.lift * k))
    return out


SKEWS = (0.0, 0.25, -0.25, 0.5, -0.5)
"""Turns (rad) off the square approach tried when something stands where the base would."""


def grip_and_base(body: Body, obj: ObjectPose, surface: Surface | None, motion: str,
                  obstacles: np.ndarray | None | str = "scan") -> tuple[Grip, Pose2D | None]:
    """The motion's key poses and a collision-free base pose for them: the first of
    :func:`variants` with a base pose whose footprint the lidar sees free (``obstacles="scan"``:
    this instant's scan), square to the edge if it can, else turned by :data:`SKEWS`; of those,
    one whose straight drive from here is free too, if any (``base_to`` drives straight). When no
    pose is free by the scan, the pose planned without it (the drive then tells)."""
    if isinstance(obstacles, str):
        obstacles = scan_obstacles(body.robot) if obstacles == "scan" else None
    yaw0 = approach_yaw(body, obj, surface)
    here = body.base_pose()
    radius = float(body.desc.footprint_radius) + FOOTPRINT_MARGIN
    fallback: tuple[Grip, Pose2D] | None = None
    first = grip_for(motion, obj, yaw0, body.p)
    for skew in SKEWS if obstacles is not None else (0.0,):
        yaw = math.remainder(yaw0 + skew, 2 * math.pi)
        grip = grip_for(motion, obj, yaw, body.p)
        for g in variants(grip, yaw):
            goal = plan_approach(body, g, yaw, surface, obstacles)
            if goal is None:
                continue
            # the base shrinks the circle by the margin on the way (it passes, it does not stand)
            if path_clear(np.array([here.x, here.y]), np.array([goal.x, goal.y]), obstacles, radius - FOOTPRINT_MARGIN):
                return g, goal
            fallback = fallback or (g, goal)
            break
    if fallback is not None:
        return fallback
    if obstacles is not None:  # nothing the lidar sees free: as before it looked (the drive may tell)
        return grip_and_base(body, obj, surface, motion, obstacles=None)
    return first, None


def fit_grip(body: Body, grip: Grip, base: Pose2D) -> Grip | None:
    """The first of ``grip``'s :func:`variants` reachable from ``base``; None if none is."""
    for g in variants(grip, base.yaw):
        if reachable_from(body, g, base):
            return g
    return None


__all__ = ["approach_yaw", "fit_grip", "footprint_clear", "grip_and_base", "path_clear", "plan_approach", "reachable_from",
           "scan_obstacles", "variants"]
