"""open_fridge / close_fridge on the simulated HSR in the lab, judged from the door's hinge angle
(oracle) afterwards: open past 60 degrees through the magnetic seal, then shut again."""

from __future__ import annotations

import math
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

from manip_helpers import SimBackend, inject, run_skill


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
        assert any("close_fridge: shut:" in line for line in logs), logs  # confirmed by a measurement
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



def _judged_from_truth(b: SimBackend, out: str, logs: list[str]) -> float:
    """Issue 10's standard: the door is shut (< 5 deg, truth) and the skill said succeeded, or
    the skill did not say succeeded and said why. The door's true angle (deg)."""
    deg = math.degrees(b.oracle.fridge_angle("refrigerator"))
    if out == "succeeded":
        assert deg < 5.0, (deg, logs)
    else:
        assert out in ("door_stuck", "not_found", "not_reachable"), logs
        assert any(out in line for line in logs), logs  # the failure says why
    return deg


def test_hsr_close_fridge_fails_honestly_on_a_door_held_open() -> None:
    """A stage hand holds the refrigerator's door open at 70 deg: the push cannot shut it, so
    the honest outcome is a failure with the reason (judged from the hinge angle)."""
    b = SimBackend("hsr", world="lab", seed=0, echo=None, people=False, start=(5.6, 3.0, 0.0))
    try:
        inject(b, "fridge_held", deg=70.0)
        out, _, logs = run_skill(b, "close_fridge", {}, {})
        deg = _judged_from_truth(b, out, logs)
        assert deg > 60.0 and out != "succeeded", (deg, logs)
    finally:
        b.close()


def test_hsr_close_fridge_does_not_take_no_leaf_seen_for_shut(monkeypatch) -> None:  # type: ignore[no-untyped-def]
    """Issue 10's flaw itself: the door held open at 70 deg and, after the first measurement of
    the leaf, depth no longer finds the leaf (a perception fault). close_fridge used to say
    ``succeeded`` here (door 70 deg open): "no leaf seen" was taken for shut. Now only a
    positive measurement of the closed door counts, so it must not say succeeded."""
    from skills.manipulation import fridge

    real, seen = fridge.leaf_angle, []

    def blind_after_first(image, frame, **kw):  # type: ignore[no-untyped-def]
        if seen:
            return None
        a = real(image, frame, **kw)
        if a is not None:
            seen.append(a)
        return a

    monkeypatch.setattr(fridge, "leaf_angle", blind_after_first)
    b = SimBackend("hsr", world="lab", seed=0, echo=None, people=False, start=(5.6, 3.0, 0.0))
    try:
        inject(b, "fridge_held", deg=70.0)
        out, _, logs = run_skill(b, "close_fridge", {}, {})
        deg = _judged_from_truth(b, out, logs)
        assert seen and deg > 60.0 and out == "door_stuck", (deg, logs)
    finally:
        b.close()
