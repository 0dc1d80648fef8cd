"""The motion parameters of each robot (paper section 2: "a new robot needs drivers, kinematics and
motion parameters, nothing else").

Heights decide which of the six parameterised arm motions of section 4.3 is used:

* ``high_min``: the gripper height of the default arm configuration (HSR ``neutral`` with the
  lift down: 0.673 m). An object above it is *high*: horizontal or vertical grasp.
* ``low_max``: the lowest shoulder height (HSR: the shoulder at lift 0, 0.34 m; MSR-1: its fixed
  shoulder less a margin). Below it an object is *low*: flipped horizontal grasp or vertical grasp.
* between the two, *medium*: the straight-arm grasp with the base advancing.

Everything else here is a geometric margin: how far the finger-tip midpoint sits in front of the
palm frame, how far the base front keeps from a table edge, grasp efforts and the thresholds that
confirm a grasp from the finger gap and the wrist force-torque load.
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class MotionParams:
    high_min: float
    low_max: float
    tip_depth: float
    """Finger-tip midpoint in front of ``ee_link`` along its z (the approach axis), metres."""
    base_clearance: float
    """Base centre to a table edge, at least (footprint radius plus a margin)."""
    effort: float
    """Grasp force, N."""
    min_gap: float
    """A closed hand with the fingers further apart than this holds something (metres)."""
    min_load: float
    """Change of wrist force on lifting that proves the object is carried (N)."""
    grip_clearance: float = 0.025
    """Lowest finger-tip height above the support in a horizontal grasp (the MSR-1's wrist camera
    housing hangs under its tool axis and must clear the table top)."""
    lever_arc_deg: float = 45.0
    """How far the finger tips turn a door lever about its pivot (the latch gives at 30)."""
    pregrasp: float = 0.10
    """Distance the hand starts behind (or above) its grasp pose."""
    shoulder_height: float = 0.34
    ease_off: float = 0.004
    """How far a vertical grasp rises after the finger tips felt the support, before closing, over
    what the fingers swing down as they close (the HSR's; ``grasp._swing``): the MSR-1's finger
    ends reach 6 mm below the tip midpoint, and a 5 mm spoon handle needs them almost on the table."""
    finger_end: float = 0.006
    """How far the finger ends reach below the tip midpoint, the hand nearly closed and pointing
    down (the HSR's distal pads: 4.5 cm); where a vertical descent slows down."""
    chest_height: float = 1.0
    """Where a hand-over holds the object (section 4.3, 'handing over')."""


PARAMS: dict[str, MotionParams] = {
    "hsr": MotionParams(high_min=0.673, low_max=0.34, tip_depth=0.05, base_clearance=0.25, effort=10.0,
                        min_gap=0.006, min_load=0.2, grip_clearance=0.06, shoulder_height=0.34, chest_height=0.95, lever_arc_deg=55.0,
                        ease_off=0.0, finger_end=0.045),
    "msr1": MotionParams(high_min=0.70, low_max=0.55, tip_depth=0.055, base_clearance=0.39, effort=30.0,
                         min_gap=0.006, min_load=0.2, grip_clearance=0.095, shoulder_height=0.64, chest_height=1.0, ease_off=0.001),
}


def params_for(robot: object) -> MotionParams:
    """The parameters of a robot (by its description name); an unknown robot borrows the HSR's."""
    name = getattr(robot, "name", "hsr")
    return PARAMS.get(name, PARAMS["hsr"])
