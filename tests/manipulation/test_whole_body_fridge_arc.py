"""The refrigerator's arc planning (no simulator): how far the whole robot may turn about the
hinge holding the handle before its footprint meets what the lidar sees, the apartment kitchen's
case (the hinge 0.18 m from the wall) and an open room."""

from __future__ import annotations

import math
from types import SimpleNamespace

import numpy as np

from robots.hal import Pose2D
from skills.manipulation.approach import FOOTPRINT_MARGIN
from skills.manipulation.fridge import about_hinge
from skills.manipulation.whole_body import free_arc

BODY = SimpleNamespace(desc=SimpleNamespace(footprint_radius=0.215))
HINGE = np.array([0.225, 8.2])
B0 = Pose2D(0.98, 7.6, math.pi / 2)  # before the door, facing it, holding the handle
WALL = np.column_stack([np.full(120, 0.05), np.linspace(6.0, 9.0, 120)])  # the kitchen's west wall


def test_the_wall_beside_the_hinge_cuts_the_turn_short_and_every_pose_before_it_is_free() -> None:
    arc = math.radians(72.0)
    free = free_arc(BODY, HINGE, B0, -1.0, arc, WALL)
    assert math.radians(35.0) < free < math.radians(60.0)  # the base met the wall at ~50 deg in the sim
    r = BODY.desc.footprint_radius + FOOTPRINT_MARGIN
    for a in np.linspace(0.0, free, 10):
        p = about_hinge(HINGE, B0, -a)
        assert p.x - 0.05 > r  # clear of the wall
    beyond = about_hinge(HINGE, B0, -(free + math.radians(4.0)))
    assert beyond.x - 0.05 < r + 0.03  # and the next steps are not (within the margin kept)


def test_an_open_room_leaves_the_whole_arc() -> None:
    arc = math.radians(72.0)
    assert free_arc(BODY, HINGE, B0, -1.0, arc, None) == arc
    far = WALL - np.array([3.0, 0.0])  # the wall 3 m further away
    assert free_arc(BODY, HINGE, B0, -1.0, arc, far) == arc
