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
