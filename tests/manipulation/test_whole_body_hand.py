"""take_from_person and hand_over with a simulated person's hand on the HSR, judged from the
world's truth: the object ends in the robot's hand, then in the person's (a person in the tests
is their hand's actions, injected by name: ``person_gives``, ``person_takes``)."""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))

from manip_helpers import SimBackend, held_by_gripper, inject, run_skill

from skills.perception.models import Person


def test_hsr_takes_an_apple_from_a_person_then_hands_it_back_into_their_hand() -> None:
    b = SimBackend("hsr", world="lab", seed=0, echo=None, people=False)
    try:
        person = Person(position=[3.0, 2.0, 1.2])
        logs: list[str] = []
        state: dict = {"since": None, "given": False}

        def person_gives(info) -> None:  # type: ignore[no-untyped-def]
            if not state["given"] and any("holding the hand open" in line for line in logs):
                state["since"] = info.t if state["since"] is None else state["since"]
                if info.t - state["since"] > 1.0:
                    assert not held_by_gripper(b, "apple")  # nothing taken before it is given
                    inject(b, "person_gives", name="apple")
                    state["given"] = True

        out, r, _ = run_skill(b, "take_from_person", {"what": "apple"}, {"person": person}, hooks=(person_gives,), logs=logs)
        assert out == "succeeded", logs
        assert r.blackboard.get("held") == "apple"
        assert held_by_gripper(b, "apple") and b.oracle.object_pose("apple")[2, 3] > 0.7  # in the hand, not dropped
        # back to the person: their hand grips it where the robot holds it out and pulls
        logs2: list[str] = []
        grip: dict = {"at": None}

        def person_takes(info) -> None:  # type: ignore[no-untyped-def]
            if grip["at"] is None and any("waiting for a pull" in line for line in logs2):
                grip["at"] = b.oracle.object_pose("apple")[:3, 3].copy() + np.array([0.04, 0.0, 0.0])
                inject(b, "person_takes", name="apple", pull=(0.04, 0.0, 0.0))

        out, _, _ = run_skill(b, "hand_over", {"timeout": 10.0}, {"person": person}, hooks=(person_takes,), logs=logs2)
        assert out == "succeeded", logs2
        for _ in range(20):
            b.step(0.05)
        apple = b.oracle.object_pose("apple")[:3, 3]
        assert not held_by_gripper(b, "apple")
        assert grip["at"] is not None and float(np.linalg.norm(apple - grip["at"])) < 0.06  # in the person's hand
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
