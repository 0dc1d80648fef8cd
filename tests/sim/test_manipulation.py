"""Grasping, suction, doors and drawers, checked on the world state afterwards."""

from __future__ import annotations

import math

import numpy as np
import pybullet as pb
import pytest

from simtools import link_pos, run, settle


def _grasp_can(b):  # type: ignore[no-untyped-def]
    """Drive to the work table, open, put the finger-tip midpoint on the can, squeeze."""
    r = b.robot
    # stand back far enough that the HSR's open hand clears the table's edge (x = 1.3) at neutral;
    # the MSR-1's neutral hand is above the table, and its arm is shorter
    standoff = 1.75 if r.name == "hsr" else 1.6
    assert run(b, r.base.go_abs(standoff, 2.0, math.pi)).succeeded
    assert run(b, r.arm.move_to_neutral()).succeeded
    assert run(b, r.gripper.command(1.2)).succeeded
    T = r.arm.get_end_effector_pose("map")
    mid = sum(link_pos(r, n) for n in r.description.gripper.tip_links) / 2
    # 3.5 cm above the can's middle: the MSR-1's wrist-camera housing, under its tool axis,
    # then clears the table top
    can = b.oracle.object_pose("cola")[:3, 3] + (0.0, 0.0, 0.035)
    approach = T[:3, 2]
    goal = T.copy()
    goal[:3, 3] = can - (mid - T[:3, 3])
    pre = goal.copy()
    pre[:3, 3] -= 0.08 * approach
    assert run(b, r.arm.move_end_effector_pose(pre, "map")).succeeded
    run(b, r.arm.move_end_effector_pose(goal, "map"))
    return run(b, r.gripper.apply_force(10.0)), goal


@pytest.mark.parametrize("robot", ["hsr", "msr1"])
def test_closing_on_a_can_and_lifting_10cm_lifts_the_can(make_backend, robot: str) -> None:
    b = make_backend(robot)
    h, goal = _grasp_can(b)
    assert h.succeeded, h.error
    # read at once: the hand measures its fingers stalled on the can, and the truth says it is held
    # through the step after the squeeze (its contact flickered off then, the hold let go: 29ad90f)
    assert b.robot.gripper.grasp_detected
    for _ in range(3):
        assert b.oracle.held_object() == "cola"
        assert b.robot.gripper.hold is not None  # the hold never let go
        b.step(0.05)
    z0 = b.oracle.object_pose("cola")[2, 3]
    up = goal.copy()
    up[2, 3] += 0.10
    assert run(b, b.robot.arm.move_end_effector_pose(up, "map")).succeeded
    settle(b, 0.5)
    assert b.oracle.object_pose("cola")[2, 3] - z0 > 0.08  # it came along (the table is at 0.72)
    # opening drops it back onto the table
    run(b, b.robot.gripper.command(1.2))
    settle(b, 1.0)
    assert b.oracle.object_pose("cola")[2, 3] < z0 + 0.02


def test_closing_on_nothing_reports_empty(make_backend) -> None:
    b = make_backend("hsr")
    assert run(b, b.robot.arm.move_to_neutral()).succeeded
    h = run(b, b.robot.gripper.apply_force(5.0))
    assert h.done and h.error == "empty" and not b.robot.gripper.grasp_detected
    assert b.oracle.held_object() is None


def _nozzle(r) -> np.ndarray:  # type: ignore[no-untyped-def]
    return r.frame_pose(r.suction.frame)[:3, 3]


def test_suction_lifts_a_postcard_and_drops_it_when_off(make_backend) -> None:
    b = make_backend("hsr")
    r = b.robot
    card = b.oracle.object_pose("postcard")[:3, 3]
    rest = card[2]
    # palm straight down over the card, from above (lift first so the arm clears the table)
    assert run(b, r.base.go_abs(card[0] - 0.078, card[1] + 0.474, -math.pi / 2)).succeeded
    assert run(b, r.arm.move_to_joint_positions({"arm_lift_joint": 0.69, "arm_flex_joint": -1.57, "wrist_flex_joint": -1.57})).succeeded
    assert run(b, r.gripper.command(0.0)).succeeded
    down = np.eye(4)
    down[:3, :3] = np.diag([1.0, -1.0, -1.0])
    down[:3, 3] = (0.474, 0.078, 0.85)
    assert run(b, r.arm.move_end_effector_pose(down)).succeeded
    d = card - _nozzle(r)
    B = r.base.pose.matrix()
    rel = B[:3, :3].T @ np.array([d[0], d[1], 0.0])
    assert run(b, r.base.go_rel(rel[0], rel[1], 0.0)).succeeded

    def nozzle_to(z: float):  # type: ignore[no-untyped-def]
        T = r.arm.get_end_effector_pose()
        T[2, 3] -= _nozzle(r)[2] - z
        return run(b, r.arm.move_end_effector_pose(T))

    top = card[2] + 0.0015
    assert nozzle_to(top + 0.025).succeeded  # hovering 2.5 cm above: no contact
    assert not r.suction.holding
    run(b, r.suction.command(True))
    settle(b, 0.3)
    assert not r.suction.holding  # suction on, touching nothing: holds nothing
    nozzle_to(top - 0.002)  # press onto the card
    settle(b, 0.3)
    assert r.suction.holding and r.suction.pressure_sensor
    assert nozzle_to(top + 0.07).succeeded
    settle(b, 0.5)
    assert b.oracle.object_pose("postcard")[2, 3] - rest > 0.05
    run(b, r.suction.command(False))
    settle(b, 1.5)
    assert not r.suction.holding
    assert abs(b.oracle.object_pose("postcard")[2, 3] - rest) < 0.01  # back on the table


def _push(b, body: int, link: int, force, point, seconds: float) -> None:  # type: ignore[no-untyped-def]
    for _ in range(int(seconds / 0.05)):
        for _ in range(12):  # external forces last one physics step: apply before each
            b.pc.applyExternalForce(body, link, force, point, pb.WORLD_FRAME)
            b.pc.stepSimulation()
        b.world.before_tick()


def test_door_swings_when_pushed_only_after_its_lever_is_turned(make_backend) -> None:
    b = make_backend("hsr")
    door = b.world.doors["lab door"]
    push_at = (4.0, 2.25, 1.0)  # on the leaf, toward the free edge
    _push(b, door.body, door.hinge, (60.0, 0.0, 0.0), push_at, 1.0)  # into the annex
    hinge, lever = b.oracle.door_angles("lab door")
    assert hinge < math.radians(1.0), "a latched door must not open"
    # press the lever down (40 N at the handle's end) while pushing the door
    handle_end = np.array(b.pc.getLinkState(door.body, door.lever)[0])
    for _ in range(20):
        for _ in range(12):
            b.pc.applyExternalForce(door.body, door.lever, (0.0, 0.0, -40.0), handle_end.tolist(), pb.WORLD_FRAME)
            b.pc.applyExternalForce(door.body, door.hinge, (60.0, 0.0, 0.0), push_at, pb.WORLD_FRAME)
            b.pc.stepSimulation()
        b.world.before_tick()
    hinge, lever = b.oracle.door_angles("lab door")
    assert lever > door.latch_angle, "40 N on the handle turns the lever past the latch"
    assert hinge > math.radians(10), f"the unlatched door swung only {math.degrees(hinge):.1f} deg"
    settle(b, 1.5)
    _, lever = b.oracle.door_angles("lab door")
    assert lever < math.radians(5), "the lever's spring returns it"


def test_drawer_slides_out_when_pulled(make_backend) -> None:
    b = make_backend("hsr")
    key = "drawer cabinet/drawer_2"
    d = b.world.drawers[key]
    assert b.oracle.drawer_opening(key) < 0.005
    handle = b.pc.getLinkState(d.body, d.joint)[0]
    _push(b, d.body, d.joint, (-25.0, 0.0, 0.0), handle, 1.0)  # the cabinet faces -x
    assert b.oracle.drawer_opening(key) > 0.10
    settle(b, 1.0)  # friction holds it where it was left
    assert b.oracle.drawer_opening(key) > 0.10


def test_refrigerator_door_magnet_closes_it_near_shut_only(make_backend) -> None:
    b = make_backend("hsr")
    f = b.world.fridge_doors["refrigerator"]
    b.pc.resetJointState(f.body, f.joint, math.radians(4))
    settle(b, 1.5)
    assert b.oracle.fridge_angle("refrigerator") < math.radians(0.5)
    b.pc.resetJointState(f.body, f.joint, math.radians(40))
    settle(b, 1.5)
    assert b.oracle.fridge_angle("refrigerator") > math.radians(35)


def _twist_shut(b, door, seconds: float) -> None:  # type: ignore[no-untyped-def]
    """A torque about the hinge towards shut (what a hand pushing the leaf's face applies); the
    hinge axis may point up or down, so the sense that opens it further is turned round."""
    sign = 1.0
    for i in range(int(seconds / 0.05)):
        before = abs(b.oracle.door_angles(door.name)[0])
        for _ in range(12):
            b.pc.applyExternalTorque(door.body, door.hinge, (0.0, 0.0, sign * 20.0), pb.WORLD_FRAME)
            b.pc.stepSimulation()
        b.world.before_tick()
        if i == 0 and abs(b.oracle.door_angles(door.name)[0]) > before + 1e-4:
            sign = -sign


def test_a_door_staged_open_for_closing_is_held_by_its_hinge_friction_only(make_backend) -> None:
    """The referee opens a door a command says to close with ``wedged=False``: a push shuts it;
    a door opened wedged (the GPSR arena's open doors) stays where it is (issue #11: no robot could
    pass 'close the bedroom door' while the staged door was held at 5000 N)."""
    b = make_backend("hsr")
    door = b.world.doors["lab door"]
    b.oracle.set_door("lab door", True)
    a0 = abs(b.oracle.door_angles("lab door")[0])
    _twist_shut(b, door, 0.5)
    assert abs(abs(b.oracle.door_angles("lab door")[0]) - a0) < math.radians(1), "a wedged door must stay"
    b.oracle.set_door("lab door", True, wedged=False)
    _twist_shut(b, door, 0.5)
    assert abs(b.oracle.door_angles("lab door")[0]) < a0 - math.radians(10), "a loose door swings back"
