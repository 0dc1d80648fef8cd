"""The runner: stop conditions, cancel at tick boundaries, hooks, backend stepping, skill errors."""

from __future__ import annotations

import threading
from pathlib import Path

import pytest

from engine.bt import Parallel, Sequence
from engine.clock import SimClock, WallClock
from engine.dry import DryBackend, create_backend
from engine.errors import HomebotError, NotAvailable
from engine.fsm import State, StateMachine
from engine.node import SkillError, SkillNode
from engine.runner import Runner
from engine.skill import FAILED, HALTED, RUNNING, SUCCEEDED, Skill
from engine.testing import probe
from engine.trace import Tracer, read_trace


def test_run_to_completion_steps_the_backend_once_per_tick_by_the_period():
    backend = create_backend(seed=3)
    r = Runner(SkillNode("wait", {"seconds": 1.0}), backend=backend, clock=SimClock(0.1)).run()
    assert (r.outcome, r.reason, r.succeeded) == (SUCCEEDED, "finished", True)
    assert r.ticks == 11 and backend.steps == 11
    assert backend.time == pytest.approx(1.1)
    assert r.time == pytest.approx(1.1)


def test_max_ticks_halts_the_root_and_reports_halted():
    j = []
    r = Runner(probe("forever", ["running"], j), max_ticks=5).run()
    assert (r.outcome, r.reason, r.ticks, r.succeeded) == (HALTED, "max_ticks", 5, False)
    assert j[-1] == ("forever", "terminate:halted")


def test_max_time_uses_the_runner_clock():
    j = []
    r = Runner(probe("forever", ["running"], j), clock=SimClock(0.5), max_time=2.0).run()
    assert (r.reason, r.ticks) == ("max_time", 4)


def test_a_failed_outcome_is_not_success():
    r = Runner(SkillNode("fail")).run()
    assert (r.outcome, r.reason, r.succeeded) == (FAILED, "finished", False)


def test_cancel_from_another_thread_stops_at_a_tick_boundary():
    j = []
    ticked = threading.Event()

    def hook(info):
        if info.tick == 10:
            ticked.set()

    runner = Runner(probe("long", ["running"], j), hooks=[hook])
    worker = threading.Thread(target=lambda: (ticked.wait(5), runner.cancel()))
    worker.start()
    result = runner.run()
    worker.join()
    assert result.reason == "cancelled" and result.outcome == HALTED
    assert j.count(("long", "terminate:halted")) == 1
    assert result.ticks >= 11


def test_hooks_see_the_active_paths():
    j = []
    seen = []
    tree = Parallel("body", [StateMachine("base", [State(probe("drive", ["running", "running", "succeeded"], j))], outcomes=(SUCCEEDED, FAILED)),
                             StateMachine("head", [State(probe("look", ["running", "succeeded"], j))], outcomes=(SUCCEEDED, FAILED))])
    Runner(tree, hooks=[lambda info: seen.append((info.tick, info.status, info.active))]).run()
    assert seen == [
        (0, RUNNING, ["body/base/drive", "body/head/look"]),
        (1, RUNNING, ["body/base/drive"]),
        (2, SUCCEEDED, []),
    ]


def test_a_skill_exception_names_the_state_halts_the_tree_and_ends_the_trace(tmp_path):
    j = []

    class Broken(Skill):
        outcomes = (SUCCEEDED,)

        def update(self) -> str:
            raise ZeroDivisionError("division by zero")

    tree = Parallel("p", [probe("other", ["running"], j), SkillNode(Broken, name="broken")])
    runner = Runner(tree, tracer=Tracer(tmp_path / "t.jsonl"))
    with pytest.raises(SkillError, match="error in state p/broken: ZeroDivisionError: division by zero") as info:
        runner.run()
    assert isinstance(info.value, HomebotError) and isinstance(info.value.__cause__, ZeroDivisionError)
    assert j[-1] == ("other", "terminate:halted")
    events = read_trace(tmp_path / "t.jsonl")
    assert events[-2]["event"] == "error" and "ZeroDivisionError" in events[-2]["message"]
    assert events[-1]["event"] == "end" and events[-1]["reason"] == "error"


def test_a_required_part_missing_fails_the_skill_with_the_reason(tmp_path):
    class Drive(Skill):
        requires = ("base",)

        def update(self) -> str:
            return SUCCEEDED

    runner = Runner(SkillNode(Drive, name="drive"), backend=DryBackend(), tracer=Tracer(tmp_path / "t.jsonl"))
    assert runner.run().outcome == FAILED
    errors = [e for e in read_trace(tmp_path / "t.jsonl") if e["event"] == "error"]
    assert errors[0]["path"] == "drive" and "needs the robot's base" in errors[0]["message"]


def test_not_available_inside_a_skill_becomes_failed():
    class Suck(Skill):
        def update(self) -> str:
            raise NotAvailable("robot 'msr1' has no suction")

    log = []
    r = Runner(SkillNode(Suck, name="suck"), log=lambda path, msg: log.append((path, msg))).run()
    assert r.outcome == FAILED and log == [("suck", "robot 'msr1' has no suction")]


def test_an_undeclared_outcome_is_an_error():
    class Liar(Skill):
        def update(self) -> str:
            return "maybe"

    with pytest.raises(SkillError, match="returned 'maybe', not one of its outcomes"):
        Runner(SkillNode(Liar, name="liar")).run()


def test_skills_get_robot_clock_world_path_and_log_from_the_context():
    got = {}

    class Peek(Skill):
        def update(self) -> str:
            got.update(robot=self.ctx.robot, t=self.ctx.clock.now(), world=self.ctx.world_path)
            self.ctx.log("hello")
            return SUCCEEDED

    class Backend:
        robot = "the-robot"
        world_path = "/worlds/apartment.yaml"

        def step(self, dt):
            pass

    logs = []
    Runner(Sequence("s", [SkillNode("wait", {"seconds": 0.05}), SkillNode(Peek, name="peek")]), backend=Backend(),
           log=lambda p, m: logs.append((p, m))).run()
    assert got == {"robot": "the-robot", "t": 0.05, "world": Path("/worlds/apartment.yaml")}
    assert logs == [("s/peek", "hello")]


def test_wall_clock_runs_a_short_mission():
    r = Runner(SkillNode("succeed"), clock=WallClock(0.01)).run()
    assert r.outcome == SUCCEEDED


def test_step_after_the_run_is_over_is_refused():
    runner = Runner(SkillNode("succeed"))
    runner.run()
    with pytest.raises(RuntimeError):
        runner.step()


def test_say_without_speech_logs_the_text():
    logs = []
    r = Runner(SkillNode("say", {"text": "Hello, I am homebot"}), backend=DryBackend(), log=lambda p, m: logs.append(m)).run()
    assert r.outcome == SUCCEEDED and logs == ["say: Hello, I am homebot"]


def test_say_with_speech_waits_for_the_utterance_and_cancels_when_halted():
    class Handle:
        def __init__(self):
            self.done = False
            self.succeeded = False
            self.cancelled = False

        def cancel(self):
            self.cancelled = True
            self.done = True

    class Speech:
        def __init__(self):
            self.handles = []

        def say(self, text):
            h = Handle()
            self.handles.append((text, h))
            return h

    class Robot:
        name = "fake"

        def __init__(self):
            self.speech = Speech()

        def has(self, part):
            return part == "speech"

    class Backend:
        def __init__(self):
            self.robot = Robot()
            self.world_path = None
            self.n = 0

        def step(self, dt):
            self.n += 1
            if self.n == 3:
                h = self.robot.speech.handles[0][1]
                h.done = h.succeeded = True

    b = Backend()
    r = Runner(SkillNode("say", {"text": "hi"}), backend=b).run()
    assert (r.outcome, r.ticks) == (SUCCEEDED, 4)
    b2 = Backend()
    b2.n = -100
    r2 = Runner(SkillNode("say", {"text": "long speech"}), backend=b2, max_ticks=2).run()
    assert r2.reason == "max_ticks" and b2.robot.speech.handles[0][1].cancelled


def test_stubbed_skills_run_a_robot_mission_on_no_robot():
    from engine.testing import stub

    class Navigate(Skill):
        name = "navigate_fake"
        requires = ("base",)
        outcomes = (SUCCEEDED, "no_valid_path")

        def update(self) -> str:
            raise AssertionError("the real skill must not run")

    m = StateMachine("m", [State(SkillNode(Navigate, name="go"), {SUCCEEDED: "succeeded", "no_valid_path": "failed"})])
    assert stub(m, {"navigate_fake": ["running", "no_valid_path"]}) == ["go"]
    r = Runner(m, backend=DryBackend()).run()
    assert (r.outcome, r.ticks) == (FAILED, 2)
    with pytest.raises(ValueError, match="not among its outcomes"):
        stub(StateMachine("n", [State(SkillNode(Navigate, name="go"), {"no_valid_path": "failed"})]), {"navigate_fake": ["timeout"]})


def test_ctrl_c_inside_a_tick_halts_the_tree_and_ends_the_trace(tmp_path):
    j = []

    class Interrupt(Skill):
        def update(self) -> str:
            raise KeyboardInterrupt

    tree = Parallel("p", [probe("busy", ["running"], j), SkillNode(Interrupt, name="ctrl_c")])
    runner = Runner(tree, tracer=Tracer(tmp_path / "t.jsonl"))
    with pytest.raises(KeyboardInterrupt):
        runner.run()
    assert j[-1] == ("busy", "terminate:halted")
    assert read_trace(tmp_path / "t.jsonl")[-1] == {"v": 1, "tick": 0, "t": 0.0, "path": "", "event": "end", "status": HALTED, "reason": "interrupted"}


def test_a_skill_that_cannot_start_is_neither_initialised_nor_terminated():
    calls = []

    class Grip(Skill):
        requires = ("gripper",)

        def initialise(self):
            calls.append("initialise")

        def update(self):
            calls.append("update")
            return SUCCEEDED

        def terminate(self, outcome):
            calls.append(f"terminate:{outcome}")

    class NoHead(Skill):
        def initialise(self):
            raise NotAvailable("robot 'msr1' has no head")

        def terminate(self, outcome):
            calls.append(f"terminate:{outcome}")

    assert Runner(SkillNode(Grip, name="grip")).run().outcome == FAILED
    assert Runner(SkillNode(NoHead, name="look")).run().outcome == FAILED
    assert calls == []


def test_a_failing_hook_or_backend_still_halts_the_tree():
    j = []

    def bad_hook(info):
        raise ValueError("view crashed")

    with pytest.raises(ValueError):
        Runner(probe("drive", ["running"], j), hooks=[bad_hook]).run()
    assert j[-1] == ("drive", "terminate:halted")

    class Crashy:
        robot = None
        world_path = None

        def step(self, dt):
            raise HomebotError("simulator lost its connection")

    with pytest.raises(HomebotError, match="lost its connection"):
        Runner(probe("drive2", ["running"], j), backend=Crashy()).run()
    assert j[-1] == ("drive2", "terminate:halted")
