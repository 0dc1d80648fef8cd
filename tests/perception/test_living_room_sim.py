"""The living room on the simulated HSR's own noisy camera, judged by the world's truth: the bookshelf
is found as stacked boards with vertical sides, and ``find_person`` looks all around (head pans,
the base turns where the head cannot reach) and finds the person sitting behind the robot."""

from __future__ import annotations

import math

import numpy as np
import pytest

pytest.importorskip("pybullet")

from engine.node import SkillNode  # noqa: E402
from engine.runner import Runner  # noqa: E402
from sim.backend import SimBackend  # noqa: E402

START = (8.7, 6.5, 0.0)  # in front of the bookshelf, facing it (east); the couch is behind on the left


def _run(backend, skill: str, params: dict, limit: int = 800):  # type: ignore[no-untyped-def]
    r = Runner(SkillNode(skill, params), backend=backend)
    r.setup()
    s = "running"
    for _ in range(limit):
        s = r.step()
        if s != "running":
            break
    return s, r.blackboard


def _wait(b, h, ticks: int = 80) -> None:  # type: ignore[no-untyped-def]
    for _ in range(ticks):
        b.step(0.05)
        if h.done:
            break
    for _ in range(6):
        b.step(0.05)


@pytest.fixture(scope="module")
def room():  # type: ignore[no-untyped-def]
    b = SimBackend("hsr", seed=0, people=True, echo=None, start=START)
    yield b
    b.close()


def test_the_bookshelf_is_stacked_boards_with_vertical_sides(room) -> None:  # type: ignore[no-untyped-def]
    b = room
    shelf = next(f for f in b.spec.geometry.furniture if f.name == "bookshelf")
    _wait(b, b.robot.head.look_at([shelf.pose[0], shelf.pose[1], 0.9]))
    out, bb = _run(b, "detect_surfaces", {"frames": 1, "unknown": False})
    assert out == "succeeded"
    shelves = [s for s in bb.get("surfaces") if s.kind == "shelf"]
    assert len(shelves) == 1, [(s.kind, s.height) for s in bb.get("surfaces")]
    s = shelves[0]
    assert math.hypot(s.centre[0] - shelf.pose[0], s.centre[1] - shelf.pose[1]) < 0.15
    # the boards' tops from the world's geometry (sim/worlds/layout.py: n boards over the height);
    # a board above the camera shows its underside, one board thickness (2 cm) lower
    sz, n = shelf.size[2], shelf.shelves
    boards = [0.06 + i * (sz - 0.06) / n for i in range(n)]
    assert len(s.levels) >= 2
    for h in s.levels:
        assert min(min(abs(h - z), abs(h - (z - 0.02))) for z in boards) < 0.015, (s.levels, boards)
    # the lowest level seen from above: its top. On the 5 cm map alone the localiser's estimate here
    # was 1.6 / -2.3 cm and 0.35 deg off and this board read 1.505 cm low (0.480 for 0.495); with the
    # 1 cm localisation layer (5c6a0cb) it reads 0.4915 (0.35 cm low): the bias was the estimate's
    assert min(abs(s.levels[0] - z) for z in boards) < 0.015


def test_find_person_looks_all_around_and_turns_where_the_head_cannot(room) -> None:  # type: ignore[no-untyped-def]
    b = room
    _wait(b, b.robot.head.move_to(0.0, 0.0))
    yaw0 = b.oracle.robot_pose().yaw
    jamie = next(p for p in b.spec.geometry.people if p.name == "Jamie")  # yellow, on the couch behind-left
    bearing = math.degrees(math.remainder(math.atan2(jamie.pose[1] - START[1], jamie.pose[0] - START[0]) - yaw0, 2 * math.pi))
    assert bearing > 120  # beyond the head's left limit (100 deg) and its right one the other way (-220 deg)
    # two headings past straight ahead: +135 deg is beyond the head's reach either way round, so
    # the base turns (the default, 8 headings of 45 deg, gets there on its sixth look)
    out, bb = _run(b, "find_person", {"colour": "yellow", "views": 3, "step_deg": 135.0}, limit=1500)
    assert out == "succeeded", bb.get("perception.people")
    p = bb.get("perception.person")
    assert math.dist(p.position[:2], jamie.pose[:2]) < 0.3 and p.shirt_colour == "yellow"
    turned = math.degrees(abs(math.remainder(b.oracle.robot_pose().yaw - yaw0, 2 * math.pi)))
    assert turned > 60  # the base turned to look there
    assert np.isfinite(p.position).all()
