"""open_fridge / close_fridge on the simulated HSR in the lab, judged from the door's hinge angle
(oracle) afterwards: open past 60 degrees through the magnetic seal, then shut again."""

from __future__ import annotations

import math
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

from manip_helpers import SimBackend, run_skill


def test_hsr_opens_the_refrigerator_along_the_hinge_arc_then_shuts_it() -> None:
    b = SimBackend("hsr", world="lab", seed=0, echo=None, people=False, start=(5.6, 3.0, 0.0))
    try:
        out, r, logs = run_skill(b, "open_fridge", {}, {})
        assert out == "succeeded", logs
        deg = math.degrees(b.oracle.fridge_angle("refrigerator"))
        assert deg > 60.0, logs
        assert abs(math.degrees(r.blackboard.get("fridge.angle")) - deg) < 10.0  # what the camera measured
        out, _, logs = run_skill(b, "close_fridge", {}, {})
        assert out == "succeeded", logs
        assert math.degrees(b.oracle.fridge_angle("refrigerator")) < 3.0, logs  # held by the seal
    finally:
        b.close()


def test_halted_mid_arc_the_base_stops_and_the_hand_keeps_the_door_where_it_is() -> None:
    b = SimBackend("hsr", world="lab", seed=0, echo=None, people=False, start=(5.6, 3.0, 0.0))
    try:
        out, _, logs = run_skill(b, "open_fridge", {}, {}, max_time=33.0)  # the arc runs from ~28 s
        assert out == "halted", logs
        deg = math.degrees(b.oracle.fridge_angle("refrigerator"))
        assert 10.0 < deg < 65.0, logs  # caught between closed and open
        p0 = b.oracle.robot_pose()
        for _ in range(20):
            b.step(0.05)
        p1 = b.oracle.robot_pose()
        assert math.hypot(p1.x - p0.x, p1.y - p0.y) < 0.01 and not b.robot.base.is_moving()
        assert abs(math.degrees(b.oracle.fridge_angle("refrigerator")) - deg) < 3.0  # held, not let go
    finally:
        b.close()
