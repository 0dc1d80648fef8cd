"""A walking person waits for the robot in their way instead of walking through it (the kinematic
walk shoved the robot 5 cm at 390 N as it stood at its goal: tour seed 1, the coffee table)."""

from __future__ import annotations

import math

from robots.hal import Pose2D
from sim.backend import PERSON_CLEARANCE, SimBackend


def test_a_walking_person_waits_for_the_robot_in_their_way_and_goes_on_when_it_leaves() -> None:
    b = SimBackend("hsr", seed=1, echo=None)  # Alex walks (5, 6) <-> (8.5, 6) at 0.4 m/s
    try:
        alex = b.world.people["Alex"]
        assert alex.walker.active and alex.walker.points[0] == (5.0, 6.0)
        b.oracle.teleport_robot(Pose2D(6.2, 6.0, 0.0))
        b.step(0.05)
        start = b.oracle.robot_pose()
        keep = b.robot.description.footprint_radius + PERSON_CLEARANCE
        for _ in range(60):  # 3 s: at 0.4 m/s Alex would have walked through the robot by now
            b.step(0.05)
            ax = b.agents.position("Alex")[0]
            assert math.hypot(ax - 6.2, b.agents.position("Alex")[1] - 6.0) > keep - 0.03
        moved = b.oracle.robot_pose()
        assert math.hypot(moved.x - start.x, moved.y - start.y) < 0.005  # nobody shoved the robot
        waited_at = b.agents.position("Alex")[0]
        b.oracle.teleport_robot(Pose2D(6.2, 7.2, 0.0))  # out of the way: the walk goes on
        for _ in range(20):
            b.step(0.05)
        assert b.agents.position("Alex")[0] > waited_at + 0.3
    finally:
        b.close()
