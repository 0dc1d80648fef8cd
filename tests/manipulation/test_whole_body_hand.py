"""take_from_person and hand_over with a simulated person's hand (``sim.people_hands``),
judged from the world's truth: the person puts the object into the robot's open hand and it ends
in the gripper; held out to them, the person grips it and pulls (the wrist feels it), the robot
lets go and it ends in the person's hand. The robot finds the person with its own camera (the
people detector): nothing tells it where they stand."""

from __future__ import annotations

import math
import re
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
sys.path.insert(0, str(HERE.parents[1] / "benchmarks"))

from _manipulation_scenes import hand_scene
from manip_helpers import SimBackend, held_by_gripper, run_skill

from sim.people_hands import PersonHand
from skills.perception.models import Person


def _last_sighting(logs: list[str]) -> tuple[float, float]:
    got = [m for line in logs for m in re.findall(r"(?:seen at|person is at) \[([-0-9.]+), ([-0-9.]+)\]", line)]
    assert got, logs  # the skill looked for the person and says where it saw them
    return float(got[-1][0]), float(got[-1][1])


def test_hsr_finds_a_person_takes_the_object_from_them_then_hands_it_back(tmp_path: Path) -> None:
    """A seeded room (the benchmark's), the person 1.3-2.2 m away and nobody told the robot
    where: take_from_person and hand_over find them with the head camera, face them at arm's
    length and hold the hand out at their chest height (the object ends near 0.72 of their
    height)."""
    sc = hand_scene("take", "hsr", 250, out_dir=tmp_path)  # an apple
    b = SimBackend("hsr", world=sc.path, seed=250, echo=None, people=True)
    try:
        hand = PersonHand(b, sc.person)
        hand.give(sc.object)
        out, r, logs = run_skill(b, "take_from_person", {"what": sc.object}, {}, hooks=(hand.hook,))
        assert out == "succeeded", logs
        x, y = _last_sighting(logs)
        px, py, _ = hand.stance()
        assert math.hypot(x - px, y - py) < 0.25, logs  # where the camera saw them, not a given position
        pose = b.oracle.robot_pose()
        assert 0.6 < math.hypot(px - pose.x, py - pose.y) < 1.2  # at arm's length
        assert abs(math.remainder(math.atan2(py - pose.y, px - pose.x) - pose.yaw, 2 * math.pi)) < math.radians(15.0)  # facing them
        assert any(f"puts {sc.object}" in e for _, e in hand.events), hand.events  # the person did give it
        assert r.blackboard.get("held") == sc.object
        assert held_by_gripper(b, sc.object) and b.oracle.object_pose(sc.object)[2, 3] > 1.0  # in the hand at chest height
        logs: list[str] = []

        def reach_when_offered(info) -> None:  # type: ignore[no-untyped-def]
            if hand.mode != "take" and any("waiting for a pull" in line for line in logs):
                hand.take()  # the person reaches for it once it is held out to them
            hand.hook(info)

        out, _, _ = run_skill(b, "hand_over", {"timeout": 15.0}, {}, hooks=(reach_when_offered,), logs=logs)
        assert out == "succeeded", logs
        for _ in range(30):
            hand.step(b.time)
            b.step(0.05)
        assert any(f"grips {sc.object} and pulls" in e for _, e in hand.events), hand.events  # released on the pull, not before
        assert not held_by_gripper(b, sc.object) and hand.holds(sc.object), hand.events  # in the person's hand
    finally:
        b.close()


def test_a_robot_that_holds_nothing_out_gets_no_pull_and_says_so() -> None:
    """hand_over with an empty hand: ``not_holding``, and the person takes nothing."""
    b = SimBackend("msr1", world="lab", seed=0, echo=None, people=False)
    try:
        h = b.robot.gripper.command(b.robot.description.gripper.command_range[0])
        for _ in range(30):
            b.step(0.05)
        assert h.done
        hand = PersonHand(b, (3.0, 2.0, math.pi))
        hand.take()
        out, _, logs = run_skill(b, "hand_over", {"timeout": 2.0}, {"person": Person(position=[3.0, 2.0, 1.2])}, hooks=(hand.hook,))
        assert out == "not_holding", logs
        assert hand.phase == "waiting" and not hand.events
    finally:
        b.close()


def test_nothing_given_withdraws_the_open_hand() -> None:
    b = SimBackend("msr1", world="lab", seed=0, echo=None, people=False)
    try:
        out, _, logs = run_skill(b, "take_from_person", {"timeout": 1.5}, {"person": Person(position=[3.0, 2.0, 1.2])})
        assert out == "nothing_given", logs
        assert b.robot.gripper.get_distance() > 0.05  # left open: nothing in it
    finally:
        b.close()
