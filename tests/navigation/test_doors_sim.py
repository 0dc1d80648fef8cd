"""Doors and the shipped apartment map: the map is closed at the front door (no plan leaves the
house), the bedroom is mapped, and the bedroom door's state comes from the lidar: closed, the
navigate skill ends ``no_valid_path`` naming the door; open, the robot arrives (checked with the
oracle's true pose)."""

from __future__ import annotations

import math
from pathlib import Path

import pytest

from skills.navigation.doors import load_doors
from skills.navigation.mapio import load_map
from skills.navigation.planner import NavPlanner

MAP = Path(__file__).resolve().parents[2] / "skills" / "navigation" / "maps" / "apartment.yaml"


def test_no_plan_leaves_the_house(capsys):
    from engine.cli import main

    assert main(["nav", "plan", str(MAP), "--start=4.5,2", "--goal=4.5,-3"]) == 1
    err = capsys.readouterr().err
    assert "goal" in err and "Traceback" not in err
    g = load_map(MAP)
    planner = NavPlanner(g, 0.255)
    # the front door's doorway is a wall in the map, and nothing outside is free
    r, c = g.world_to_cell(4.5, 0.0)
    assert g.data[r, c] == 100
    rows, cols = (g.data == 0).nonzero()
    xs, ys = g.cell_to_world(rows, cols)
    assert ys.min() > -0.1 and xs.min() > -0.1 and xs.max() < 10.1 and ys.max() < 9.1
    # the bedroom is mapped: its approach poses are reachable from the hallway through the door
    for goal in [(7.4, 3.2), (8.95, 2.14)]:  # bed, bedside table
        assert planner.plan((4.5, 2.0), goal).length > 3.0
    assert {d.name: d.kind for d in load_doors(MAP)} == {"front door": "boundary", "bedroom door": "door"}


def _navigate(backend, to: str | None, ticks: int = 1500, pose: list[float] | None = None):
    from engine.clock import SimClock
    from engine.node import SkillNode
    from engine.runner import Runner

    logs: list[str] = []
    params = {"to": to} if pose is None else {"pose": pose}
    r = Runner(SkillNode("navigate", {**params, "map": str(MAP)}), backend=backend, clock=SimClock(0.1),
               log=lambda path, msg: logs.append(msg))
    s = "running"
    for _ in range(ticks):
        s = r.step()
        if s != "running":
            break
    return s, logs


def test_the_bedroom_door_is_seen_by_the_lidar():
    """Closed: ``no_valid_path`` at once, naming the door (the lidar sees it from the hallway).
    Opened by a stage hand: the same robot, the same map, drives into the bedroom."""
    pytest.importorskip("pybullet")
    from sim.backend import SimBackend

    b = SimBackend("hsr", world="apartment", seed=2, echo=None, people=False, map=MAP)
    try:
        out, logs = _navigate(b, "bed")
        assert out == "no_valid_path", logs
        assert any("the door to the bedroom is closed" in m for m in logs), logs
        assert b.time < 1.0  # no drive into the door
        b.oracle.set_door("bedroom door", True)
        b.step(0.1)  # the physics (and so the lidar) sees the leaf where it is now after a step
        goal = (6.6, 2.6, 0.0)  # just inside the bedroom
        out, logs = _navigate(b, None, pose=list(goal))
        assert out == "succeeded", logs
        t = b.oracle.robot_pose()
        assert math.hypot(t.x - goal[0], t.y - goal[1]) < 0.05
        assert abs(math.degrees(math.remainder(t.yaw - goal[2], 2 * math.pi))) < 5.0
    finally:
        b.close()


def test_the_repl_shows_why_a_task_failed():
    from types import SimpleNamespace

    from engine.cli.repl import Session

    printed: list[str] = []
    s = Session.__new__(Session)
    s.out = SimpleNamespace(print=lambda text, **kw: printed.append(text))
    s._reported = 0
    s._log("/queue/t1/navigate", "navigation no_valid_path: no path to (7.40, 3.20): the door to the bedroom is "
                                 "closed (the lidar sees it shut)\n  hint: open the door")
    rec = SimpleNamespace(succeeded=False, note="", outcome="no_valid_path", task=SimpleNamespace(brief=lambda: "navigate(to=bedroom)"))
    snap = SimpleNamespace(records=[rec], current=None)
    s._report(SimpleNamespace(t=0.1, active=(), queue=SimpleNamespace(snapshot=lambda: snap)))
    assert printed and "the door to the bedroom is closed" in printed[0] and "hint" not in printed[0]


def test_a_door_shut_mid_trip_stops_the_robot_before_it():
    """The door layer reads every tick's scan, not only the one taken when the plan was made: the
    bedroom door, open when the robot set off for the bed, is shut by a stage hand while it is
    still in the hallway; the navigator stops and ends ``no_valid_path`` naming the door before
    reaching the leaf (checked with the oracle's true pose)."""
    pytest.importorskip("pybullet")
    from engine.clock import SimClock
    from engine.node import SkillNode
    from engine.runner import Runner
    from sim.backend import SimBackend

    b = SimBackend("hsr", world="apartment", seed=3, echo=None, people=False, map=MAP, open_doors=("bedroom door",))
    try:
        logs: list[str] = []
        r = Runner(SkillNode("navigate", {"to": "bed", "map": str(MAP)}), backend=b, clock=SimClock(0.1),
                   log=lambda path, msg: logs.append(msg))
        assert r.step() == "running"  # planned through the open door
        b.oracle.set_door("bedroom door", False)
        shut_at, s = b.time, "running"
        for _ in range(100):
            s = r.step()
            if s != "running":
                break
        assert s == "no_valid_path", logs
        assert any("the door to the bedroom is closed" in m for m in logs), logs
        assert b.time - shut_at < 2.0
        t = b.oracle.robot_pose()
        assert t.x < 5.5 - 0.2, t  # the leaf is on x = 5.5: the robot stopped in the hallway, short of it
    finally:
        b.close()
