"""open_drawer / close_drawer on the simulated HSR in the lab, judged from the drawer's joint
(oracle) afterwards; the stuck drawer is a named fault (``manip_helpers.inject``)."""

from __future__ import annotations

import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parent))

from manip_helpers import SimBackend, inject, run_skill

START = (5.9, 1.0, 0.0)  # the drawer cabinet's approach pose in the lab


@pytest.fixture
def annex():
    made = []

    def make(robot: str = "hsr"):  # type: ignore[no-untyped-def]
        b = SimBackend(robot, world="lab", seed=0, echo=None, people=False, start=START)
        made.append(b)
        return b

    yield make
    for b in made:
        b.close()


def test_hsr_opens_the_middle_drawer_to_its_stop_then_closes_it(annex) -> None:  # type: ignore[no-untyped-def]
    b = annex("hsr")
    key = "drawer cabinet/drawer_2"
    out, r, logs = run_skill(b, "open_drawer", {"drawer": 2}, {})
    assert out == "succeeded", logs
    assert b.oracle.drawer_opening(key) > 0.2, logs  # pulled out (its stop is at 0.36 m)
    others = [b.oracle.drawer_opening(k) for k in b.world.drawers if k != key]
    assert max(others) < 0.01  # only that drawer
    assert r.blackboard.get("drawer.opening") > 0.2
    out, _, logs = run_skill(b, "close_drawer", {}, {})
    assert out == "succeeded", logs
    assert b.oracle.drawer_opening(key) < 0.02, logs


def test_a_stuck_drawer_is_drawer_stuck_never_done(annex) -> None:  # type: ignore[no-untyped-def]
    b = annex("hsr")
    key = "drawer cabinet/drawer_2"
    inject(b, "drawer_stuck", drawer=key)
    out, _, logs = run_skill(b, "open_drawer", {"drawer": 2, "attempts": 1}, {})
    assert out == "drawer_stuck", logs
    assert "did not move" in logs[-1] or "held" in logs[-1]
    assert b.oracle.drawer_opening(key) < 0.01


def test_hsr_opens_the_bottom_drawer_with_its_torso_low_and_arm_sloping_down(annex) -> None:  # type: ignore[no-untyped-def]
    """Issue 10: the bottom drawer's handle (0.2 m) is in the HSR's reach held level only in a
    12 cm band ahead of the base, with the lift near 0: the base stands where that band puts the
    hand. Judged from the drawer's joint (truth)."""
    b = annex("hsr")
    key = "drawer cabinet/drawer_1"
    out, r, logs = run_skill(b, "open_drawer", {"drawer": 1}, {})
    assert out == "succeeded", logs
    assert b.oracle.drawer_opening(key) > 0.2, logs
    assert max(b.oracle.drawer_opening(k) for k in b.world.drawers if k != key) < 0.01
