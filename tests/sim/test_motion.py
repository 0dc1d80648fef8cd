"""Base and arm motion on the real physics: goals reached within tolerance, limits respected."""

from __future__ import annotations

import math

import numpy as np
import pytest

from simtools import link_pos, run, yaw_error


@pytest.mark.parametrize("robot", ["hsr", "msr1"])
def test_go_abs_stops_within_2cm_and_2deg(make_backend, robot: str) -> None:
    b = make_backend(robot)
    goal = (2.6, 3.0, math.radians(60))  # 1.2 m away, turning 120 degrees
    h = run(b, b.robot.base.go_abs(*goal), 40)
    assert h.succeeded, h.error
    p = b.robot.base.pose
    assert math.hypot(p.x - goal[0], p.y - goal[1]) < 0.02
    assert yaw_error(p.yaw, goal[2]) < math.radians(2)
    # and it stays there: the base is at rest, not drifting
    for _ in range(10):
        b.step(0.05)
    q = b.robot.base.pose
    assert math.hypot(q.x - p.x, q.y - p.y) < 0.005


def test_base_speed_within_the_robot_limit(make_backend) -> None:
    b = make_backend("hsr")
    base = b.robot.base
    h = base.go_abs(3.5, 2.0, math.pi)  # 1.5 m straight ahead... behind: the HSR faces -x
    last = base.pose
    fastest = 0.0
    for _ in range(60):
        b.step(0.05)
        p = base.pose
        fastest = max(fastest, math.hypot(p.x - last.x, p.y - last.y) / 0.05)
        last = p
    assert fastest <= b.robot.description.max_linear_speed * 1.05
    assert fastest > 0.5 * b.robot.description.max_linear_speed
    h.cancel()


def test_driving_into_a_wall_fails_with_collision(make_backend) -> None:
    b = make_backend("hsr")
    h = run(b, b.robot.base.go_abs(2.0, 5.0, math.pi), 40)  # through the north wall at y = 4
    assert h.done and not h.succeeded and h.error == "collision"
    assert b.robot.base.pose.y < 4.0 - 0.05 - 0.2  # the body stopped at the wall's face


@pytest.mark.parametrize("robot", ["hsr", "msr1"])
def test_hand_reaches_ik_target_within_1cm(make_backend, robot: str) -> None:
    b = make_backend(robot)
    arm = b.robot.arm
    assert run(b, arm.move_to_neutral()).succeeded
    T = arm.get_end_effector_pose()
    target = T.copy()
    target[:3, 3] += (0.2, 0.0, -0.2)
    h = arm.move_end_effector_pose(target)
    limits = b.robot.description.velocity_limits
    fastest = {n: 0.0 for n in arm.joint_names}
    while not h.done:
        before = dict(arm.joint_positions)
        b.step(0.05)
        for n in fastest:
            fastest[n] = max(fastest[n], abs(arm.joint_positions[n] - before[n]) / 0.05)
    assert h.succeeded, h.error
    for n, v in fastest.items():  # the trajectory keeps every joint under its speed limit
        assert v <= limits[n] * 1.1, (n, v, limits[n])
    reached = arm.get_end_effector_pose()  # read back from the physics link state
    assert np.linalg.norm(reached[:3, 3] - target[:3, 3]) < 0.01
    # the same pose through the description's FK of the measured joints
    kin = b.robot.description.kinematics
    q = [0.0] + [arm.joint_positions[n] for n in kin.joint_names[1:]]
    assert np.linalg.norm(kin.fk(q)[:3, 3] - target[:3, 3]) < 0.01


def test_unreachable_pose_and_limits_fail_up_front(make_backend) -> None:
    b = make_backend("hsr")
    arm = b.robot.arm
    far = np.eye(4)
    far[:3, 3] = (3.0, 0.0, 1.0)
    h = arm.move_end_effector_pose(far)
    assert h.done and h.error == "unreachable"
    h = arm.move_to_joint_positions({"arm_lift_joint": 0.9})
    assert h.done and not h.succeeded and "arm_lift_joint" in h.error


def test_hsr_torso_rides_at_half_the_lift(make_backend) -> None:
    b = make_backend("hsr")
    r = b.robot
    assert run(b, r.arm.move_to_joint_positions({"arm_lift_joint": 0.4})).succeeded
    assert abs(r.q("arm_lift_joint") - 0.4) < 0.005
    assert abs(r.q("torso_lift_joint") - 0.2) < 0.005
    # the head camera went up with the torso
    assert link_pos(r, "head_rgbd_sensor_link")[2] > 0.967 + 0.2 - 0.02


def test_head_look_at_points_the_camera(make_backend) -> None:
    b = make_backend("hsr")
    r = b.robot
    point = np.array([1.0, 2.0, 0.72])  # the work table's top, ahead and below
    assert run(b, r.head.look_at(point)).succeeded
    T = r.camera.pose()
    ray = point - T[:3, 3]
    angle = math.acos(float(ray @ T[:3, 2]) / np.linalg.norm(ray))
    assert angle < math.radians(3)


def test_msr1_has_no_suction_and_no_head(make_backend) -> None:
    from engine.errors import NotAvailable

    b = make_backend("msr1")
    r = b.robot
    assert not r.has("suction") and not r.has("head")
    with pytest.raises(NotAvailable, match="suction"):
        r.suction.command(True)


@pytest.mark.parametrize("robot", ["hsr", "msr1"])
def test_robots_drive_through_the_apartment_doorways(make_backend, robot: str) -> None:
    """From the hallway into the living room (1.2 m doorway) and on into the kitchen (1.2 m)."""
    b = make_backend(robot, world="apartment", people=False)
    for goal in ((4.5, 5.3, math.pi / 2), (4.2, 6.5, math.pi), (2.8, 6.5, math.pi)):
        h = run(b, b.robot.base.go_abs(*goal), 40)
        assert h.succeeded, (goal, h.error)
    assert b.spec.room_of(b.robot.base.pose.x, b.robot.base.pose.y) == "kitchen"


def test_timed_base_trajectory_is_tracked(make_backend) -> None:
    from robots.hal import Pose2D

    b = make_backend("msr1")  # faster base: 1 m/s
    base = b.robot.base
    poses = [Pose2D(2.0, 2.8, math.pi), Pose2D(2.8, 2.8, math.pi / 2), Pose2D(2.8, 2.0, 0.0)]
    times = [2.0, 4.0, 6.0]
    h = base.follow_trajectory(poses, times)
    errors = []
    for k in range(1, 121):
        b.step(0.05)
        if abs(k * 0.05 - 4.0) < 1e-9:  # on time at the middle pose
            errors.append(math.hypot(base.pose.x - 2.8, base.pose.y - 2.8))
    assert errors and errors[0] < 0.1
    run(b, h, 10)
    assert h.succeeded
    p = base.pose
    assert math.hypot(p.x - 2.8, p.y - 2.0) < 0.02 and yaw_error(p.yaw, 0.0) < math.radians(2)
