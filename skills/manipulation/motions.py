"""The six parameterised arm motions of section 4.3 and the rules that choose one.

A motion is a few Cartesian key poses of the finger-tip midpoint, solved by the analytic IK
(4.2) into joint trajectories: where the hand waits before the grasp (*pre*), where it grasps,
how it gets there (a straight line of the palm, or the base driving forward) and how it leaves.

Selection (4.3), from what perception measured:

* thin, flat things (``extent[2]`` < 1 cm: postcards) -> ``suction`` (HSR only; the MSR-1 has no
  suction and says so);
* no horizontal access (inside a drawer, ``access="top"``) or a long, low object (forks,
  spoons: height < 3 cm and length > 2.5 x width) -> vertical: ``high_vertical`` above
  ``low_max``, ``low_vertical`` below;
* otherwise by the object's height: above the default gripper height ``high_min`` ->
  ``high_horizontal``; between the lowest shoulder height ``low_max`` and ``high_min`` ->
  ``medium_straight`` (the stretched horizontal arm and the base advancing); below ``low_max`` ->
  ``low_vertical`` when it is reachable from above (nothing over it, ``clear_above``) and
  ``low_horizontal`` (flip, grasp, unflip) when it is not.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Literal

import numpy as np

from skills.manipulation.body import R_DOWN, R_HORIZONTAL, rz
from skills.manipulation.params import MotionParams
from skills.perception.models import ObjectPose

MotionName = Literal["high_horizontal", "high_vertical", "medium_straight", "low_horizontal", "low_vertical", "suction"]
MOTIONS: tuple[str, ...] = ("high_horizontal", "high_vertical", "medium_straight", "low_horizontal", "low_vertical", "suction")


def select_motion(obj: ObjectPose, p: MotionParams, access: Literal["any", "top", "side"] = "any",
                  clear_above: bool = True) -> str:
    """The paper's selection rules (module docstring) for an object as perceived."""
    length, width, height = (list(obj.extent) + [0.0, 0.0, 0.0])[:3]
    z = obj.position[2]
    if 0.0 < height < 0.01:
        return "suction"
    elongated = height < 0.03 and length > 2.5 * max(width, 1e-3)
    too_short = height < p.grip_clearance + 0.015  # a horizontal hand would pass over it
    if access == "top" or (elongated and access != "side") or (too_short and z >= p.low_max and access != "side"):
        return "high_vertical" if z > p.low_max else "low_vertical"
    if z >= p.high_min:
        return "high_horizontal"
    if z >= p.low_max:
        return "medium_straight"
    return "low_vertical" if clear_above and access != "side" else "low_horizontal"


@dataclass(frozen=True)
class Grip:
    """Key poses of one motion in the *map* frame: palm orientation ``R`` and the finger-tip
    midpoint ``tip`` at the grasp; ``pre`` is the tip's offset before it (map vector); ``lift`` the
    tip's displacement after closing; ``vertical`` whether the hand comes from above (push-down
    on the support surface); ``base_advance`` how far the base drives the stretched arm in."""

    motion: str
    R: np.ndarray
    tip: np.ndarray
    pre: np.ndarray
    lift: np.ndarray
    vertical: bool = False
    base_advance: float = 0.0
    flip: bool = False
    width: float = 0.0
    """For a flat thing from above (under 3 cm tall), its width across the fingers: the hand opens
    only that much plus a margin (the HSR's fingers swing down as they open wide, below the tip
    midpoint); 0 opens fully (round fruit measured narrow from one side met a finger on top)."""


def grip_for(motion: str, obj: ObjectPose, yaw: float, p: MotionParams) -> Grip:
    """The key poses of ``motion`` for ``obj``, the base facing ``yaw`` (map)."""
    c = np.array(obj.position, float)
    fwd = np.array([math.cos(yaw), math.sin(yaw), 0.0])
    up = np.array([0.0, 0.0, 1.0])
    height = float(obj.extent[2]) if obj.extent else 0.05
    support = obj.support_height if obj.support_height is not None else c[2] - height / 2
    if motion in ("high_horizontal", "low_horizontal", "medium_straight"):
        R = rz(yaw) @ R_HORIZONTAL
        # hold tall things a little below their middle-to-top, short ones at the middle, never
        # lower than 2.5 cm above the support (the finger pads' half height)
        z = max(support + min(height * 0.55, height - 0.015), support + p.grip_clearance) if height > 0.05 \
            else support + max(height / 2, p.grip_clearance)
        tip = np.array([c[0], c[1], z])
        if motion == "medium_straight":
            return Grip(motion, R, tip, -0.15 * fwd, 0.03 * up, base_advance=0.15)
        return Grip(motion, R, tip, -p.pregrasp * fwd, 0.05 * up, flip=motion == "low_horizontal")
    # from above: fingers across the object's long axis (the yaw nearest the robot's heading)
    psi = float(obj.yaw)
    if math.cos(psi - yaw) < 0:
        psi += math.pi
    if math.sin(psi - yaw) > 0.9 or math.sin(psi - yaw) < -0.9:  # across: either way is as good
        psi = yaw + math.copysign(math.pi / 2, math.sin(psi - yaw))
    if abs(obj.extent[0] - obj.extent[1]) < 0.02:  # round: no long axis, keep the robot's heading
        psi = yaw
    R = rz(psi) @ R_DOWN
    grip_z = support + max(min(height - 0.012, 0.03), 0.006)
    if motion == "suction":
        return Grip(motion, R, np.array([c[0], c[1], support + height]), 0.08 * up, 0.08 * up, vertical=True)
    return Grip(motion, R, np.array([c[0], c[1], grip_z]), 0.12 * up, 0.08 * up, vertical=True,
                width=float(min(obj.extent[0], obj.extent[1])) if 0.0 < height < 0.03 and obj.extent[1] > 0 else 0.0)
