"""The REPL shows what perception last saw, the active states and the queue (``:tasks``, ``:watch``),
at the end of input waits for the running task, and ``:speed`` paces the robot's clock (on dry,
in-process)."""

from __future__ import annotations

import io
from pathlib import Path

from rich.console import Console

from engine.cli.repl import Session, parse_speed
from engine.cli.repl_view import PerceptionWatch, describe_value

SEEN = """\
version: 1
name: {kind}
inputs:
  to: {{type: str, default: ""}}
  object: {{type: str, default: ""}}
  where: {{type: str, default: ""}}
  category: {{type: str, default: ""}}
outcomes: [succeeded, failed]
initial: act
states:
  act:
    skill: wait
    params: {{seconds: {seconds}}}
    transitions: {{succeeded: see}}
  see:
    skill: set
    params: {{key: it, value: {{label: cup, position: [1.0, 2.0, 0.8]}}}}
    transitions: {{succeeded: succeeded}}
"""


def _session(tmp_path: Path, drive: float = 10.0) -> tuple[Session, io.StringIO]:
    tasks = tmp_path / "tasks"
    tasks.mkdir()
    for kind in ("navigate", "find_object", "pick", "give"):
        (tasks / f"{kind}.yaml").write_text(SEEN.format(kind=kind, seconds=drive if kind == "navigate" else 0.2))
    buf = io.StringIO()
    con = Console(file=buf, width=200, force_terminal=False, highlight=False)
    return Session(None, "dry", "hsr", None, con, str(tasks), con), buf


def test_tasks_shows_what_perception_last_saw_and_the_queue(tmp_path: Path) -> None:
    s, buf = _session(tmp_path)
    try:
        s.handle("Go to the kitchen then find a cup and take it and bring it to me")
        s.handle(":wait running 300")
        s.handle(":tasks")  # the first navigate takes 10 s: it is running, the rest queued
        s.handle(":cancel")
        s.handle(":speed max")  # the second navigate's 10 s of robot time, unpaced
        s.handle(":wait 300")
        s.handle(":tasks")
    finally:
        s.close()
    out = buf.getvalue()
    first, last = out.split("queue idle")
    first = first.split("cancelling the running task")[0]
    assert "running  " in first and "pending  give(object=cup, to=operator)" in first  # running and queued at once
    assert "active: command/" in first or "active: " in first
    assert "perception: t=" in last and "it: cup at (1.00, 2.00, 0.80)" in last
    assert last.count("done     ") == 5 and "-> cancelled" in last
    assert "speed: max (unpaced)" in out


def test_gui_on_dry_says_there_is_nothing_to_show(tmp_path: Path) -> None:
    tasks = tmp_path / "tasks"
    tasks.mkdir()
    (tasks / "navigate.yaml").write_text(SEEN.format(kind="navigate", seconds=0.1))
    buf = io.StringIO()
    con = Console(file=buf, width=200, force_terminal=False, highlight=False)
    s = Session(None, "dry", "hsr", None, con, str(tasks), con, speed=None, gui=True)
    try:
        s.handle("go to the kitchen")
        s.handle(":wait 30")
    finally:
        s.close()
    assert "--gui: the dry backend has no robot to show" in buf.getvalue() and "queue idle" in buf.getvalue()


def test_speed_words() -> None:
    assert parse_speed("4") == 4.0 and parse_speed("MAX") is None
    for bad in ("0", "-2", "nan", "inf", "fast"):
        try:
            parse_speed(bad)
        except ValueError:
            continue
        raise AssertionError(f"{bad!r} was accepted")


def test_end_of_input_waits_for_the_running_task(tmp_path: Path) -> None:
    s, buf = _session(tmp_path, drive=0.5)
    try:
        s.handle("go to the kitchen")
        s.drain(interactive=False)
        snap = s.queue.snapshot()
    finally:
        s.close()
    assert "end of input: waiting for 1 task(s)" in buf.getvalue()
    assert [r.outcome for r in snap.records] == ["succeeded"]


def test_perception_values_in_words() -> None:
    person = {"position": [4.2, 6.1, 1.0], "pose": "standing", "gesture": "waving", "gender": "male", "shirt_colour": "red",
              "clothing": "t shirt", "signature": [0.1], "name": None}
    assert describe_value(person) == "man, standing, waving, red t shirt at (4.20, 6.10, 1.00)"
    assert describe_value([person, person]).startswith("2: man, standing")
    assert describe_value(3) == "3"
    w = PerceptionWatch()
    w.write('{"v":1,"tick":3,"t":0.15,"path":"x","event":"bb","key":"perception.people","value":[]}\n')
    assert w.line() == "nothing yet"  # a port's empty default is not something seen
    w.write('{"v":1,"tick":9,"t":0.45,"path":"x","event":"bb","key":"perception.count","value":2}\n'
            '{"v":1,"tick":9,"t":0.45,"path":"x","event":"bb","key":"name","value":"Alex"}\n')
    assert w.line() == "t=0.4s perception.count: 2" or w.line() == "t=0.5s perception.count: 2"
