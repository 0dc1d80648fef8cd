"""The task queue: order, records, append while running, pause/resume, cancel, clear, policies."""

from __future__ import annotations

import threading

import pytest

from engine.errors import HomebotError
from engine.fsm import State, StateMachine
from engine.runner import Runner
from engine.skill import FAILED, HALTED, RUNNING, SUCCEEDED
from engine.task_queue import FailurePolicy, TaskQueue, parse_policy
from engine.tasks import Task
from engine.testing import probe
from engine.trace import Tracer, read_trace


class Factory:
    """Task kinds -> machines of probe leaves; ``scripts[kind]`` is the leaf's status script."""

    def __init__(self, scripts):
        self.scripts = scripts
        self.journal = []
        self.built = []

    def __call__(self, task: Task):
        if task.kind not in self.scripts:
            raise HomebotError(f"no machine for task kind {task.kind!r}")
        self.built.append(task.id)
        leaf = probe(task.kind, self.scripts[task.kind], self.journal)
        return StateMachine(task.kind, [State(leaf)], outcomes=(SUCCEEDED, FAILED))


def T(kind, n, **args):
    return Task(kind=kind, args=args, id=f"t{n}")


def outcomes(q):
    return [(r.task.id, r.outcome) for r in q.records]


def test_tasks_run_in_order_and_each_outcome_is_recorded():
    f = Factory({"navigate": ["running", "succeeded"], "pick": ["succeeded"]})
    q = TaskQueue(f, [T("navigate", 1, to="kitchen"), T("pick", 2, object="cola")])
    r = Runner(q).run()
    assert r.outcome == SUCCEEDED and r.succeeded
    assert outcomes(q) == [("t1", SUCCEEDED), ("t2", SUCCEEDED)]
    rec = q.records[0]
    assert (rec.attempts, rec.started, rec.ended) == (1, 0.0, 0.05)


def test_append_while_running_from_another_thread_keeps_alive_queue_waiting():
    f = Factory({"wait": ["running"] * 5 + ["succeeded"], "say": ["succeeded"]})
    q = TaskQueue(f, [T("wait", 1)], keep_alive=True)
    runner = Runner(q, max_ticks=40)
    ready, appended = threading.Event(), threading.Event()

    def hook(info):  # hold the runner at tick 2 until the other thread has appended
        if info.tick == 2:
            ready.set()
            appended.wait(5)

    runner.add_hook(hook)

    def repl():
        ready.wait(5)
        q.append(T("say", 2))
        appended.set()

    th = threading.Thread(target=repl)
    th.start()
    r = runner.run()
    th.join()
    assert r.reason == "max_ticks"  # keep_alive: waits for more tasks
    assert outcomes(q) == [("t1", SUCCEEDED), ("t2", SUCCEEDED)]


def test_commands_apply_at_the_next_tick_boundary():
    f = Factory({"a": ["succeeded"]})
    q = TaskQueue(f, keep_alive=True)
    runner = Runner(q)
    runner.step()
    q.append(T("a", 1))
    assert q.pending == () and q.snapshot().inbox == 1
    runner.step()
    assert outcomes(q) == [("t1", SUCCEEDED)]


def test_pause_waits_at_the_task_boundary_and_resume_continues():
    f = Factory({"a": ["running", "running", "succeeded"], "b": ["succeeded"]})
    q = TaskQueue(f, [T("a", 1), T("b", 2)])
    runner = Runner(q)
    runner.step()
    q.pause()
    for _ in range(5):
        assert runner.step() == RUNNING
    assert outcomes(q) == [("t1", SUCCEEDED)]  # the current task finished, the next did not start
    assert q.paused and [t.id for t in q.pending] == ["t2"]
    q.resume()
    assert runner.step() == SUCCEEDED
    assert outcomes(q) == [("t1", SUCCEEDED), ("t2", SUCCEEDED)]


def test_pause_with_halt_stops_the_current_task_and_resume_restarts_it():
    f = Factory({"a": ["running"] * 3 + ["succeeded"]})
    q = TaskQueue(f, [T("a", 1)])
    runner = Runner(q)
    runner.step()
    q.pause(halt=True)
    runner.step()
    assert q.current is None and [t.id for t in q.pending] == ["t1"]
    assert f.journal.count(("a", "terminate:halted")) == 1
    q.resume()
    statuses = [runner.step() for _ in range(4)]
    assert statuses == [RUNNING] * 3 + [SUCCEEDED]
    assert f.built == ["t1", "t1"]  # a fresh machine for the restart


def test_cancel_halts_the_current_machine_once_and_goes_on():
    f = Factory({"a": ["running"], "b": ["succeeded"]})
    q = TaskQueue(f, [T("a", 1), T("b", 2)])
    runner = Runner(q)
    runner.step()
    machine = q.machine
    q.cancel()
    assert runner.step() == SUCCEEDED
    assert outcomes(q) == [("t1", "cancelled"), ("t2", SUCCEEDED)]
    assert machine.status == HALTED
    assert f.journal.count(("a", "terminate:halted")) == 1


def test_clear_drops_pending_tasks_only():
    f = Factory({"a": ["running", "succeeded"], "b": ["succeeded"]})
    q = TaskQueue(f, [T("a", 1), T("b", 2), T("b", 3)])
    runner = Runner(q)
    runner.step()
    q.clear()
    assert runner.step() == SUCCEEDED
    assert outcomes(q) == [("t1", SUCCEEDED)]


def test_policy_abort_rest_skips_the_remaining_tasks():
    f = Factory({"ok": ["succeeded"], "bad": ["failed"]})
    q = TaskQueue(f, [T("ok", 1), T("bad", 2), T("ok", 3)], policy="abort-rest")
    assert Runner(q).run().outcome == FAILED
    assert outcomes(q) == [("t1", SUCCEEDED), ("t2", FAILED), ("t3", "skipped")]
    assert f.built == ["t1", "t2"]


def test_policy_skip_goes_on_and_the_queue_fails_at_the_end():
    f = Factory({"ok": ["succeeded"], "bad": ["failed"]})
    q = TaskQueue(f, [T("bad", 1), T("ok", 2)], policy="skip")
    assert Runner(q).run().outcome == FAILED
    assert outcomes(q) == [("t1", FAILED), ("t2", SUCCEEDED)]


def test_policy_retry_rebuilds_the_machine_and_succeeds():
    f = Factory({"flaky": ["failed", "failed", "succeeded"]})
    # the probe script is shared per machine build: each build starts the script again, so
    # make every build fail twice-then-succeed by counting builds instead
    builds = []

    def factory(task):
        builds.append(task.id)
        script = ["failed"] if len(builds) < 3 else ["succeeded"]
        return StateMachine("flaky", [State(probe("flaky", script, f.journal))], outcomes=(SUCCEEDED, FAILED))

    q = TaskQueue(factory, [T("flaky", 1)], policy=parse_policy("retry(2)"))
    assert Runner(q).run().outcome == SUCCEEDED
    assert outcomes(q) == [("t1", FAILED), ("t1", FAILED), ("t1", SUCCEEDED)]
    assert [r.attempts for r in q.records] == [1, 2, 3]


def test_policy_retry_exhausted_aborts_the_rest():
    f = Factory({"bad": ["failed"], "ok": ["succeeded"]})
    q = TaskQueue(f, [T("bad", 1), T("ok", 2)], policy=FailurePolicy("retry", 1))
    assert Runner(q).run().outcome == FAILED
    assert outcomes(q) == [("t1", FAILED), ("t1", FAILED), ("t2", "skipped")]


def test_a_factory_error_is_a_failed_task_with_the_reason():
    f = Factory({"ok": ["succeeded"]})
    q = TaskQueue(f, [T("dance", 1), T("ok", 2)], policy="skip")
    Runner(q).run()
    assert outcomes(q) == [("t1", FAILED), ("t2", SUCCEEDED)]
    assert "no machine for task kind 'dance'" in q.records[0].note


def test_stopping_the_run_cancels_the_current_task():
    f = Factory({"a": ["running"]})
    q = TaskQueue(f, [T("a", 1)])
    Runner(q, max_ticks=3).run()
    assert outcomes(q) == [("t1", "cancelled")]


def test_queue_changes_are_traced(tmp_path):
    f = Factory({"a": ["succeeded"], "bad": ["failed"]})
    q = TaskQueue(f, [T("a", 1, to="kitchen"), T("bad", 2), T("a", 3)])
    Runner(q, tracer=Tracer(tmp_path / "t.jsonl")).run()
    ops = [(e["op"], e["task"]["id"]) for e in read_trace(tmp_path / "t.jsonl") if e["event"] == "queue" and "task" in e]
    assert ops == [("append", "t1"), ("append", "t2"), ("append", "t3"), ("start", "t1"), ("finish", "t1"),
                   ("start", "t2"), ("finish", "t2"), ("skip", "t3")]
    machine_paths = {e["path"] for e in read_trace(tmp_path / "t.jsonl") if e["event"] == "enter"}
    assert "queue/t1/a" in machine_paths and "queue/t1/a/a" in machine_paths


@pytest.mark.parametrize("text", ["abort", "retry(0)", "retry", "later"])
def test_bad_policies_are_refused(text):
    if text == "abort":
        assert parse_policy(text) == FailurePolicy("abort")
        return
    with pytest.raises(HomebotError):
        parse_policy(text)


def test_snapshot_is_published_per_tick_for_other_threads():
    f = Factory({"a": ["running", "succeeded"], "b": ["succeeded"]})
    q = TaskQueue(f, [T("a", 1), T("b", 2)])
    runner = Runner(q)
    assert q.snapshot().inbox == 2 and q.snapshot().pending == ()
    runner.step()
    snap = q.snapshot()
    assert snap.current.id == "t1" and [t.id for t in snap.pending] == ["t2"] and snap.current_path == "queue/t1/a"
    q.append(T("b", 3))
    assert q.snapshot().inbox == 1 and len(q.snapshot().pending) == 1  # applied at the next tick
    runner.step()
    assert [r.task.id for r in q.snapshot().records] == ["t1", "t2", "t3"]


def test_many_appends_from_another_thread_all_run_in_order():
    f = Factory({"a": ["succeeded"]})
    q = TaskQueue(f, keep_alive=True)
    runner = Runner(q, max_ticks=100_000)
    runner.add_hook(lambda info: runner.cancel("all done") if len(q.snapshot().records) == 300 else None)

    def repl():
        for i in range(300):
            q.append(T("a", i))

    th = threading.Thread(target=repl)
    th.start()
    result = runner.run()
    th.join()
    assert result.reason == "all done"
    assert [r.task.id for r in q.records] == [f"t{i}" for i in range(300)]
    assert all(r.succeeded for r in q.records)
