"""Approach (4.1) picks a base pose whose footprint the lidar sees free: a chair where the square
approach would stand turns the approach, and the arm still reaches from there (no simulator)."""

from __future__ import annotations

import math
from types import SimpleNamespace

import numpy as np
import pytest

from robots import load_robot
from robots.hal import Pose2D
from skills.manipulation.approach import (
    FOOTPRINT_MARGIN,
    footprint_clear,
    grip_and_base,
    path_clear,
    reachable_from,
)
from skills.manipulation.body import Body
from skills.perception.models import ObjectPose, Surface


def _body(robot: str) -> Body:
    desc = load_robot(robot)
    fake = SimpleNamespace(description=desc, name=robot, arm=SimpleNamespace(joint_positions={}),
                           base=SimpleNamespace(pose=Pose2D(2.5, 2.0, math.pi)), has=lambda part: False)
    body = Body(SimpleNamespace(ctx=SimpleNamespace(robot=fake)))
    body.q = lambda: np.array(body.kin.default_seed)  # type: ignore[method-assign]
    return body


CAN = ObjectPose(label="cola", position=[1.15, 2.0, 0.78], extent=[0.066, 0.066, 0.122], support_height=0.72)
EDGE = Surface(height=0.72, centre=[1.0, 2.0, 0.72], approach_yaw=math.pi, edge_point=[1.3, 2.0, 0.72])


def _ring(c, r: float = 0.2, n: int = 24) -> np.ndarray:  # type: ignore[no-untyped-def]
    a = np.linspace(0, 2 * math.pi, n, endpoint=False)
    return np.column_stack([c[0] + r * np.cos(a), c[1] + r * np.sin(a)])


@pytest.mark.parametrize("robot", ["hsr", "msr1"])
def test_an_obstacle_on_the_square_approach_pose_turns_the_approach(robot: str) -> None:
    body = _body(robot)
    _, free = grip_and_base(body, CAN, EDGE, "high_horizontal", obstacles=None)
    assert free is not None and abs(free.yaw - math.pi) < 1e-9  # square to the edge when nothing is there
    chair = _ring((free.x + 0.02, free.y + 0.12, 0.0), 0.02)  # a chair leg beside where the base would stand
    grip2, goal = grip_and_base(body, CAN, EDGE, "high_horizontal", obstacles=chair)
    assert goal is not None
    radius = float(body.desc.footprint_radius) + FOOTPRINT_MARGIN
    assert footprint_clear(np.array([goal.x, goal.y]), chair, radius)
    assert abs(math.remainder(goal.yaw - math.pi, 2 * math.pi)) > 0.2  # turned off square
    assert reachable_from(body, grip2, goal)  # and the arm reaches the can from there
    assert (goal.x - 1.3) >= body.p.base_clearance - 0.08  # still off the table edge (its normal: +x)


def test_path_clear_sees_a_leg_on_the_way() -> None:
    leg = np.array([[1.0, 0.02]])
    assert not path_clear(np.array([0.0, 0.0]), np.array([2.0, 0.0]), leg, 0.2)
    assert path_clear(np.array([0.0, 0.5]), np.array([2.0, 0.5]), leg, 0.2)
