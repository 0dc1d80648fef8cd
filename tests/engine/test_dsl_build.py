"""The builder: validated files become the runtime's nodes with the scoping the DSL promises."""

from __future__ import annotations

import textwrap
from pathlib import Path

import pytest

from engine.builtin_skills import Check, Log, Set, Succeed
from engine.dsl.build import task_factory
from engine.dsl.mission import global_blackboard, load, root_node
from engine.errors import SourceErrors
from engine.runner import Runner
from engine.skill import SUCCEEDED, Skill
from engine.tasks import Task


class Detect(Skill):
    """Writes a detection into its output port ``found``."""

    name = "detect"
    outputs = {"found": str}

    def update(self) -> str:
        self.write("found", "cola")
        return SUCCEEDED


class Measure(Skill):
    """Two outputs: a test of remapping one and not the other."""

    name = "measure"
    outputs = {"width": float, "height": float}

    def update(self) -> str:
        self.write("width", 0.5)
        self.write("height", 1.25)
        return SUCCEEDED


class Announce(Skill):
    """Reads its input port ``what`` and logs it."""

    name = "announce"
    inputs = {"what": str}

    def update(self) -> str:
        self.ctx.log(f"I see {self.read('what')}")
        return SUCCEEDED


SKILLS = {c.name: c for c in (Detect, Measure, Announce, Log, Set, Check, Succeed)}


GREET_TASK = """\
    version: 1
    name: greet
    inputs:
      who: {type: str}
    outcomes: [succeeded, failed]
    initial: hello
    states:
      hello:
        skill: log
        params: {message: $who}
    """
"""A task machine whose one input, ``who``, is logged: the queue tests' task kind."""


def write(tmp_path: Path, name: str, text: str) -> Path:
    path = tmp_path / name
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(textwrap.dedent(text))
    return path


def run(path: Path, overrides=None):
    mf = load(path, SKILLS)
    logs: list[str] = []
    runner = Runner(root_node(mf, SKILLS), blackboard=global_blackboard(mf, overrides), log=lambda p, m: logs.append(m))
    return runner.run(), logs, runner


def test_skill_ports_are_remapped(tmp_path: Path) -> None:
    path = write(tmp_path, "m.yaml", """\
        version: 1
        name: m
        blackboard:
          object: {type: str, default: none}
        outcomes: [succeeded, failed]
        initial: look
        states:
          look:
            skill: detect
            remap: {found: object}
            transitions: {succeeded: tell}
          tell:
            skill: announce
            remap: {what: object}
        """)
    result, logs, _ = run(path)
    assert result.succeeded
    assert logs == ["I see cola"]


def test_unremapped_port_must_be_written_somewhere(tmp_path: Path) -> None:
    path = write(tmp_path, "m.yaml", """\
        version: 1
        name: m
        outcomes: [succeeded, failed]
        initial: tell
        states:
          tell: {skill: announce}
        """)
    with pytest.raises(SourceErrors) as info:
        load(path, SKILLS)
    (p,) = info.value.problems
    assert p.message == "blackboard key 'what' is read by input 'what' of skill 'announce' but nothing writes it"
    assert (p.line, p.column) == (6, 17)


def test_inline_machine_shares_its_files_keys_but_keeps_its_own(tmp_path: Path) -> None:
    path = write(tmp_path, "m.yaml", """\
        version: 1
        name: m
        blackboard:
          count: {type: int, default: 0}
        outcomes: [succeeded, failed]
        initial: inner
        states:
          inner:
            machine:
              blackboard:
                scratch: {type: int, default: 7}
              outcomes: [succeeded, failed]
              initial: bump
              states:
                bump:
                  skill: set
                  params: {key: count, value: 5}
            transitions: {succeeded: verify}
          verify:
            skill: check
            params: {condition: "$count == 5"}
        """)
    result, _, runner = run(path)
    assert result.succeeded
    inner = runner.root.states[0].node
    assert "scratch" in inner.scope.local() and "scratch" not in runner.root.scope.local()
    assert runner.root.scope.local()["count"] == 5


def test_mission_inputs_can_be_set_and_are_type_checked(tmp_path: Path) -> None:
    path = write(tmp_path, "m.yaml", """\
        version: 1
        name: m
        inputs:
          n: {type: int, default: 1}
        outcomes: [succeeded, failed]
        initial: c
        states:
          c:
            skill: check
            params: {condition: "$n == 3"}
        """)
    assert not run(path)[0].succeeded
    assert run(path, {"n": "3"})[0].succeeded
    from engine.errors import HomebotError

    with pytest.raises(HomebotError, match="input 'n' is declared int"):
        run(path, {"n": "three"})


def test_task_factory_builds_the_kind_with_args_as_inputs(tmp_path: Path) -> None:
    write(tmp_path, "tasks/greet.yaml", """\
        version: 1
        name: greet
        inputs:
          who: {type: str}
          times: {type: int, default: 1}
        outcomes: [succeeded, failed]
        initial: hello
        states:
          hello:
            skill: log
            params: {message: $who}
        """)
    factory = task_factory(tmp_path / "tasks", SKILLS)
    machine = factory(Task(kind="greet", args={"who": "Ana"}, id="t9"))
    logs: list[str] = []
    result = Runner(machine, log=lambda p, m: logs.append(m)).run()
    assert result.succeeded and logs == ["Ana"]
    assert machine.name == "greet"


def test_task_factory_reports_an_unknown_kind(tmp_path: Path) -> None:
    write(tmp_path, "tasks/flee.yaml", "version: 1\n")
    factory = task_factory(tmp_path / "tasks", SKILLS)
    from engine.errors import HomebotError

    with pytest.raises(HomebotError, match="no machine for task kind 'fly'") as info:
        factory(Task(kind="fly", id="t1"))
    assert "did you mean 'flee'" in info.value.hint
    with pytest.raises(SourceErrors):  # a kind whose file is invalid: its located problems
        factory(Task(kind="flee", id="t2"))


def test_queue_mission_checks_task_args(tmp_path: Path) -> None:
    write(tmp_path, "tasks/greet.yaml", GREET_TASK)
    path = write(tmp_path, "q.yaml", """\
        version: 1
        name: q
        tasks:
          - {kind: greet, args: {whom: Ana}}
          - {kind: great}
        """)
    with pytest.raises(SourceErrors) as info:
        load(path, SKILLS)
    got = [(p.line, p.column, p.message) for p in info.value.problems]
    assert got == [
        (4, 5, "task 'greet' needs argument 'who'"),
        (4, 26, "task 'greet' has no input 'whom'"),
        (5, 12, f"no machine for task kind 'great' (looked for {tmp_path / 'tasks' / 'great.yaml'})"),
    ]


def test_an_output_left_unremapped_still_reaches_the_scope(tmp_path: Path) -> None:
    path = write(tmp_path, "m.yaml", """\
        version: 1
        name: m
        outcomes: [succeeded, failed]
        initial: size
        states:
          size:
            skill: measure
            remap: {width: box_width}
            transitions: {succeeded: verify}
          verify:
            skill: check
            params: {condition: "$box_width == 0.5 and $height == 1.25"}
        """)
    result, _, _ = run(path)
    assert result.succeeded


def test_queue_task_args_that_are_references_read_the_missions_keys(tmp_path: Path) -> None:
    write(tmp_path, "tasks/greet.yaml", GREET_TASK)
    path = write(tmp_path, "q.yaml", """\
        version: 1
        name: q
        inputs:
          person: {type: str, default: Ana}
        tasks:
          - {kind: greet, args: {who: $person}}
          - {kind: greet, args: {who: Bo}}
        """)
    result, logs, _ = run(path)
    assert result.succeeded
    assert logs == ["Ana", "Bo"]


def test_include_with_gives_input_values(tmp_path: Path) -> None:
    write(tmp_path, "parts/visit.yaml", """\
        version: 1
        name: visit
        inputs:
          target: {type: str}
          speed: {type: float, default: 0.3}
        outputs:
          report: {type: str}
        outcomes: [succeeded, failed]
        initial: go
        states:
          go:
            skill: set
            params: {key: report, value: $target}
            transitions: {succeeded: tell}
          tell:
            skill: log
            params: {message: $report}
        """)
    path = write(tmp_path, "m.yaml", """\
        version: 1
        name: m
        blackboard:
          there: {type: str, default: bedroom}
          r1: {type: str, default: ""}
          r2: {type: str, default: ""}
        outcomes: [succeeded, failed]
        initial: first
        states:
          first:
            include: parts/visit.yaml
            with: {target: kitchen, speed: 1}
            remap: {report: r1}
            transitions: {succeeded: second}
          second:
            include: parts/visit.yaml
            with: {target: $there}
            remap: {report: r2}
            transitions: {succeeded: verify}
          verify:
            skill: check
            params: {condition: "$r1 == 'kitchen' and $r2 == 'bedroom'"}
        """)
    result, logs, _ = run(path)
    assert result.succeeded and logs == ["kitchen", "bedroom"]


def test_include_with_is_checked(tmp_path: Path) -> None:
    write(tmp_path, "sub.yaml", """\
        version: 1
        name: sub
        inputs:
          n: {type: int}
        outcomes: [succeeded, failed]
        initial: s
        states:
          s: {skill: check, params: {condition: "$n > 1"}}
        """)
    path = write(tmp_path, "m.yaml", """\
        version: 1
        name: m
        outcomes: [succeeded, failed]
        initial: a
        states:
          a:
            include: sub.yaml
            with: {n: many, m: 2}
        """)
    with pytest.raises(SourceErrors) as info:
        load(path, SKILLS)
    got = [(p.line, p.column, p.message) for p in info.value.problems]
    assert got == [(8, 15, "input 'n' of 'sub.yaml' is int, but 'many' is str"),
                   (8, 21, "'sub.yaml' has no input 'm'")]


def test_task_factory_reloads_an_edited_machine_and_revalidates_it(tmp_path: Path) -> None:
    import os

    body = """\
        version: 1
        name: greet
        outcomes: [succeeded, failed]
        initial: hello
        states:
          hello:
            skill: log
            params: {message: WORDS}
        """
    path = write(tmp_path, "tasks/greet.yaml", body.replace("WORDS", "first"))
    factory = task_factory(tmp_path / "tasks", SKILLS)

    def said() -> list[str]:
        logs: list[str] = []
        Runner(factory(Task(kind="greet", id="t1")), log=lambda p, m: logs.append(m)).run()
        return logs

    assert said() == ["first"]
    write(tmp_path, "tasks/greet.yaml", body.replace("WORDS", "second version"))
    os.utime(path, ns=(path.stat().st_atime_ns, path.stat().st_mtime_ns + 10**9))
    assert said() == ["second version"]
    write(tmp_path, "tasks/greet.yaml", body.replace("log", "lgo"))
    os.utime(path, ns=(path.stat().st_atime_ns, path.stat().st_mtime_ns + 2 * 10**9))
    with pytest.raises(SourceErrors, match="unknown skill 'lgo'"):
        said()
