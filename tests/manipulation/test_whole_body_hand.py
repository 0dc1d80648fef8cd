"""take_from_person and hand_over with a simulated person's hand (``sim.people_hands``) on the
HSR, judged from the world's truth: the person puts the apple into the robot's open hand and it
ends in the gripper; held out to them, the person grips it and pulls (the wrist feels it), the
robot lets go and it ends in the person's hand."""

from __future__ import annotations

import math
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

from manip_helpers import SimBackend, held_by_gripper, run_skill

from sim.people_hands import PersonHand
from skills.perception.models import Person


def test_hsr_takes_an_apple_from_a_person_then_hands_it_back_into_their_hand() -> None:
    b = SimBackend("hsr", world="lab", seed=0, echo=None, people=False)
    try:
        stance = (3.0, 2.0, math.pi)  # a metre behind the robot's start, facing it
        hand = PersonHand(b, stance)
        hand.give("apple")
        person = Person(position=[stance[0], stance[1], 1.2])
        out, r, logs = run_skill(b, "take_from_person", {"what": "apple"}, {"person": person}, hooks=(hand.hook,))
        assert out == "succeeded", logs
        assert any("puts apple" in e for _, e in hand.events), hand.events  # the person did give it
        assert r.blackboard.get("held") == "apple"
        assert held_by_gripper(b, "apple") and b.oracle.object_pose("apple")[2, 3] > 0.7  # in the hand, not dropped
        hand.take()
        out, _, logs = run_skill(b, "hand_over", {"timeout": 15.0}, {"person": person}, hooks=(hand.hook,))
        assert out == "succeeded", logs
        for _ in range(30):
            hand.step(b.time)
            b.step(0.05)
        assert any("grips apple and pulls" in e for _, e in hand.events), hand.events  # released on the pull, not before
        assert not held_by_gripper(b, "apple") and hand.holds("apple"), hand.events  # in the person's hand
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
