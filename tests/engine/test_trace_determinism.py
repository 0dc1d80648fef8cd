"""Traces: schema v1, byte-identical runs, flushed as they happen (a SIGKILL loses no earlier tick)."""

from __future__ import annotations

import dataclasses
import json
import os
import signal
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

from engine.trace import TRACE_VERSION, TraceError, Tracer, jsonable, read_trace

ROOT = Path(__file__).resolve().parents[2]

MISSION = textwrap.dedent(
    """
    import sys
    from engine.bt import Fallback, Parallel, Retry, Sequence, Timeout
    from engine.fsm import State, StateMachine
    from engine.node import SkillNode
    from engine.runner import Runner
    from engine.task_queue import TaskQueue
    from engine.tasks import Task
    from engine.trace import Tracer

    def machine(task):
        n = SkillNode
        body = Parallel("body", [
            StateMachine("base", [State(n("wait", {"seconds": 0.3}, name="drive"))], outcomes=("succeeded", "failed")),
            StateMachine("head", [State(Timeout("look", n("counter", {"ticks": 50}), seconds=0.2))],
                         outcomes=("succeeded", "failed", "timeout")),
        ], success="one", failure="all")
        return StateMachine(task.kind, [
            State(n("set", {"key": "target", "value": task.args.get("to", "none")}, name="remember"), {"succeeded": "body"}),
            State(body, {"succeeded": "check", "failed": "failed"}),
            State(Retry("check", n("check", {"condition": "$target != 'garage'"}), retries=2),
                  {"succeeded": "succeeded", "failed": "failed"}),
        ], outputs={"target": str})

    tasks = [Task(kind="navigate", args={"to": "kitchen"}, id="t1"),
             Task(kind="navigate", args={"to": "garage"}, id="t2"),
             Task(kind="navigate", args={"to": "bedroom"}, id="t3")]
    queue = TaskQueue(machine, tasks, policy="skip")
    flush = sys.argv[2] if len(sys.argv) > 2 else "tick"
    result = Runner(queue, tracer=Tracer(sys.argv[1], flush=flush), meta={"seed": 7}).run()
    print(result.outcome, result.ticks)
    """
)

CRASH = textwrap.dedent(
    """
    import os, signal, sys
    from engine.node import SkillNode
    from engine.bt import Sequence
    from engine.runner import Runner
    from engine.skill import Skill, RUNNING
    from engine.trace import Tracer

    class Crash(Skill):
        outcomes = ("succeeded",)
        def initialise(self):
            self.n = 0
        def update(self):
            self.n += 1
            self.ctx.log(f"tick {self.n}")
            if self.n == 50:
                os.kill(os.getpid(), signal.SIGKILL)   # a hard crash in the middle of tick 49
            return RUNNING

    tree = Sequence("root", [SkillNode("log", {"message": "hello"}), SkillNode(Crash, name="crash")])
    Runner(tree, tracer=Tracer(sys.argv[1], flush=sys.argv[2])).run()
    """
)


def _run(script: str, *args: str, hashseed: str = "0") -> subprocess.CompletedProcess:
    env = dict(os.environ, PYTHONHASHSEED=hashseed, PYTHONPATH=str(ROOT))
    return subprocess.run([sys.executable, "-c", script, *args], capture_output=True, text=True, env=env, timeout=60)


def test_two_runs_are_byte_identical_even_across_processes(tmp_path):
    a, b = tmp_path / "a.jsonl", tmp_path / "b.jsonl"
    ra = _run(MISSION, str(a), hashseed="1")
    rb = _run(MISSION, str(b), hashseed="12345")
    assert ra.returncode == 0 and rb.returncode == 0, ra.stderr + rb.stderr
    assert ra.stdout == rb.stdout
    assert a.read_bytes() == b.read_bytes()
    events = read_trace(a)
    assert events[0]["event"] == "start" and events[0]["seed"] == 7 and events[-1]["event"] == "end"
    finishes = [(e["task"]["id"], e["status"]) for e in events if e["event"] == "queue" and e["op"] == "finish"]
    assert finishes == [("t1", "succeeded"), ("t2", "failed"), ("t3", "succeeded")]
    # the line format: version first, then tick, time, path, event
    first = json.loads(a.read_text().splitlines()[1])
    assert list(first)[:5] == ["v", "tick", "t", "path", "event"] and first["v"] == TRACE_VERSION


def test_line_mode_writes_the_same_trace(tmp_path):
    a, b = tmp_path / "a.jsonl", tmp_path / "b.jsonl"
    assert _run(MISSION, str(a), "tick").returncode == 0
    assert _run(MISSION, str(b), "line").returncode == 0
    assert a.read_bytes() == b.read_bytes()


@pytest.mark.parametrize("flush", ["tick", "line"])
def test_a_sigkill_mid_run_leaves_every_earlier_line_intact(tmp_path, flush):
    path = tmp_path / "crash.jsonl"
    proc = _run(CRASH, str(path), flush)
    assert proc.returncode == -signal.SIGKILL
    lines = path.read_text().splitlines()
    events = [json.loads(line) for line in lines]  # every written line is whole JSON
    logs = [e["message"] for e in events if e["event"] == "log"]
    if flush == "tick":  # everything up to the last finished tick (48); the tick in progress is lost
        assert logs == ["hello"] + [f"tick {i}" for i in range(1, 50)]
        assert events[-1]["tick"] == 48
    else:  # every line up to the kill, including the crashing tick's own log line
        assert logs == ["hello"] + [f"tick {i}" for i in range(1, 51)]
        assert events[-1]["tick"] == 49
    assert read_trace(path) == events


def test_reader_drops_a_torn_last_line_and_rejects_bad_lines(tmp_path):
    p = tmp_path / "t.jsonl"
    good = '{"v":1,"tick":0,"t":0.0,"path":"","event":"start"}\n'
    p.write_text(good + '{"v":1,"tick":1,"t":0.05,"pa')
    assert read_trace(p) == [json.loads(good)]
    p.write_text(good + "garbage\n" + good)
    with pytest.raises(TraceError, match=r"t.jsonl:2:1: not a JSON trace line"):
        read_trace(p)
    p.write_text('{"v":2,"tick":0}\n')
    with pytest.raises(TraceError, match="schema version 2"):
        read_trace(p)


def test_values_are_written_without_memory_addresses():
    @dataclasses.dataclass
    class Pose:
        x: float
        y: float

    class Opaque:
        pass

    assert jsonable({"p": Pose(1.0, 2.0), "o": Opaque(), "s": {3, 1}}) == {"p": {"x": 1.0, "y": 2.0}, "o": "<Opaque>", "s": [1, 3]}


def test_tracer_to_an_open_stream_and_close_is_idempotent(tmp_path):
    import io

    buf = io.StringIO()
    tr = Tracer(buf)
    tr.begin_tick(3, 0.15)
    tr.emit(tr.fragment("a/b", "exit", "succeeded"))
    tr.event("a", "log", message="hi")
    tr.close()
    tr.close()
    assert buf.getvalue() == (
        '{"v":1,"tick":3,"t":0.15,"path":"a/b","event":"exit","status":"succeeded"}\n'
        '{"v":1,"tick":3,"t":0.15,"path":"a","event":"log","message":"hi"}\n'
    )


def test_active_by_tick_replays_what_was_running(tmp_path):
    from engine.bt import Sequence
    from engine.node import SkillNode
    from engine.runner import Runner
    from engine.trace import active_by_tick

    tree = Sequence("root", [SkillNode("counter", {"ticks": 2}, name="a"), SkillNode("succeed", name="b")])
    Runner(tree, tracer=Tracer(tmp_path / "t.jsonl")).run()
    replay = active_by_tick(read_trace(tmp_path / "t.jsonl"))
    assert replay == {0: ["root", "root/a"], 2: []}


def test_an_unwritable_trace_path_is_a_clear_error(tmp_path):
    with pytest.raises(TraceError, match="cannot write the trace to .*missing/t.jsonl: No such file or directory"):
        Tracer(tmp_path / "missing" / "t.jsonl")


def test_blackboard_by_tick_replays_the_writes(tmp_path):
    from engine.blackboard import Blackboard
    from engine.fsm import State, StateMachine
    from engine.node import SkillNode
    from engine.runner import Runner
    from engine.trace import blackboard_by_tick

    m = StateMachine("m", [
        State(SkillNode("set", {"key": "n", "value": 1}, name="one"), {"succeeded": "pause"}),
        State(SkillNode("wait", {"seconds": 0.05}, name="pause"), {"succeeded": "two"}),
        State(SkillNode("set", {"key": "n", "value": 2}, name="two"), {"succeeded": "succeeded"}),
    ])
    bb = Blackboard()
    bb.set("who", "Ana")
    Runner(m, blackboard=bb, tracer=Tracer(tmp_path / "t.jsonl")).run()
    assert blackboard_by_tick(read_trace(tmp_path / "t.jsonl")) == {
        0: {"": {"who": "Ana"}, "m": {"n": 1}},
        1: {"": {"who": "Ana"}, "m": {"n": 2}},
    }
