"""close_door on the simulated HSR, judged from the door's hinge and latch (truth) afterwards:
the robot stands in the room the lab door opens into, the door wide open as ``open_door`` leaves
it (staged), and shuts it until the latch catches."""

from __future__ import annotations

import math
import sys
from pathlib import Path

import pybullet as pb

sys.path.insert(0, str(Path(__file__).resolve().parent))

from manip_helpers import SimBackend, run_skill


def test_hsr_shuts_the_open_lab_door_from_the_annex_and_it_latches() -> None:
    b = SimBackend("hsr", world="lab", seed=0, echo=None, people=False, start=(5.0, 1.95, 0.0))
    try:
        b.oracle.set_door("lab door", True)
        door = b.world.doors["lab door"]
        # not wedged: only the hinge's friction, as after the robot pushed it open
        b.pc.setJointMotorControl2(door.body, door.hinge, pb.VELOCITY_CONTROL, targetVelocity=0.0, force=door.friction)
        assert math.degrees(b.oracle.door_angles("lab door")[0]) > 60.0
        out, _, logs = run_skill(b, "close_door", {"door": "lab door"}, {})
        assert out == "succeeded", logs
        for _ in range(10):
            b.step(0.05)
        assert math.degrees(b.oracle.door_angles("lab door")[0]) < 2.0, logs
        assert door.latched  # the bolt caught: shut, not just pushed to
        assert b.oracle.robot_pose().x > 4.2  # still in the annex
    finally:
        b.close()


def test_hsr_close_door_never_says_shut_what_stays_open_bedroom_door_wedged() -> None:
    """Issue 10 (eval seed 3, "close the bedroom door"): the referee opens the door wedged at
    86 deg; the robot in the bedroom pushes, the leaf does not follow. The skill used to say
    ``succeeded`` because the depth look did not see the leaf afterwards. Judged from truth: the
    door is shut and the skill said so, or the skill did not say succeeded (and gave a reason)."""
    b = SimBackend("hsr", world="apartment", seed=3, echo=None, people=False, start=(6.9, 2.7, 180.0))
    try:
        b.oracle.set_door("bedroom door", True)  # as the eval's referee stages it: wide open, wedged
        out, _, logs = run_skill(b, "close_door", {"door": "bedroom door"}, {})
        for _ in range(10):
            b.step(0.05)
        angle = abs(math.degrees(b.oracle.door_angles("bedroom door")[0]))
        assert out in ("succeeded", "door_stuck", "not_found", "not_reachable", "failed"), logs
        if out == "succeeded":
            assert angle < 5.0, (angle, logs)
        else:
            assert any(out in line for line in logs), logs  # the failure says why
    finally:
        b.close()
