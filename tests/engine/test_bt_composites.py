"""Sequence, Fallback and Parallel, tick by tick, memory vs reactive, and what halting does."""

from __future__ import annotations

import pytest

from engine.bt import Fallback, Parallel, Sequence
from engine.errors import HomebotError
from engine.skill import FAILED, HALTED, RUNNING, SUCCEEDED
from engine.testing import probe, runner_for

R, S, F = RUNNING, SUCCEEDED, FAILED


def updates(journal, name):
    return [e for n, e in journal if n == name and e.startswith("update")]


# -- Sequence ---------------------------------------------------------------------------------


def test_sequence_memory_does_not_retick_finished_children():
    j = []
    a = probe("a", [S], j)
    b = probe("b", [R, R, S], j)
    seq = Sequence("seq", [a, b], memory=True)
    run = runner_for(seq)
    assert [run.step() for _ in range(3)] == [R, R, S]
    assert updates(j, "a") == ["update:succeeded"]  # ticked once, then remembered
    assert updates(j, "b") == ["update:running", "update:running", "update:succeeded"]
    assert j.count(("a", "terminate:succeeded")) == 1 and j.count(("b", "terminate:succeeded")) == 1


def test_sequence_fails_at_first_failure_and_skips_the_rest():
    j = []
    seq = Sequence("seq", [probe("a", [S], j), probe("b", [F], j), probe("c", [S], j)])
    assert runner_for(seq).step() == F
    assert updates(j, "c") == []


def test_sequence_reactive_reticks_from_the_first_child_each_tick():
    j = []
    a = probe("a", [S], j)
    b = probe("b", [R, R, S], j)
    seq = Sequence("seq", [a, b], memory=False)
    run = runner_for(seq)
    assert [run.step() for _ in range(3)] == [R, R, S]
    assert updates(j, "a") == ["update:succeeded"] * 3  # a condition re-checked every tick
    assert j.count(("a", "initialise")) == 3


def test_sequence_reactive_halts_the_running_child_when_an_earlier_one_fails():
    j = []
    guard = probe("guard", [S, S, F], j)
    work = probe("work", [R], j)
    seq = Sequence("seq", [guard, work], memory=False)
    run = runner_for(seq)
    assert [run.step() for _ in range(3)] == [R, R, F]
    assert ("work", "terminate:halted") in j
    assert work.status == HALTED
    assert j.count(("work", "terminate:halted")) == 1


def test_sequence_reentered_after_finishing_starts_again():
    j = []
    seq = Sequence("seq", [probe("a", [S], j), probe("b", [S], j)])
    run = runner_for(seq)
    assert run.step() == S and run.step() == S
    assert j.count(("a", "initialise")) == 2 and j.count(("b", "initialise")) == 2


# -- Fallback ---------------------------------------------------------------------------------


def test_fallback_memory_resumes_at_the_running_child():
    j = []
    fb = Fallback("fb", [probe("a", [F], j), probe("b", [R, S], j), probe("c", [S], j)], memory=True)
    run = runner_for(fb)
    assert [run.step() for _ in range(2)] == [R, S]
    assert updates(j, "a") == ["update:failed"]
    assert updates(j, "c") == []


def test_fallback_fails_when_all_fail():
    j = []
    fb = Fallback("fb", [probe("a", [F], j), probe("b", [F], j)])
    assert runner_for(fb).step() == F


def test_fallback_reactive_higher_priority_preempts_the_running_child():
    j = []
    high = probe("high", [F, F, S], j)
    low = probe("low", [R], j)
    fb = Fallback("fb", [high, low], memory=False)
    run = runner_for(fb)
    assert [run.step() for _ in range(3)] == [R, R, S]
    assert updates(j, "high") == ["update:failed", "update:failed", "update:succeeded"]
    assert j.count(("low", "terminate:halted")) == 1
    assert j.index(("low", "terminate:halted")) > j.index(("high", "update:succeeded"))


# -- Parallel ---------------------------------------------------------------------------------


def test_parallel_all_succeeds_when_every_child_did_and_remembers_finished_ones():
    j = []
    par = Parallel("par", [probe("a", [S], j), probe("b", [R, R, S], j)], success="all")
    run = runner_for(par)
    assert [run.step() for _ in range(3)] == [R, R, S]
    assert updates(j, "a") == ["update:succeeded"]


def test_parallel_reactive_reticks_finished_children():
    j = []
    par = Parallel("par", [probe("a", [S], j), probe("b", [R, R, S], j)], success="all", memory=False)
    run = runner_for(par)
    assert [run.step() for _ in range(3)] == [R, R, S]
    assert updates(j, "a") == ["update:succeeded"] * 3


def test_parallel_one_success_halts_the_others():
    j = []
    par = Parallel("par", [probe("base", [R], j), probe("head", [R, S], j), probe("arm", [R], j)], success="one")
    run = runner_for(par)
    assert [run.step() for _ in range(2)] == [R, S]
    assert j.count(("base", "terminate:halted")) == 1 and j.count(("arm", "terminate:halted")) == 1
    assert ("head", "terminate:halted") not in j


def test_parallel_failure_one_fails_fast_and_halts_running():
    j = []
    par = Parallel("par", [probe("a", [R], j), probe("b", [R, F], j)], success="all", failure="one")
    run = runner_for(par)
    assert [run.step() for _ in range(2)] == [R, F]
    assert j.count(("a", "terminate:halted")) == 1


def test_parallel_counts_and_unreachable_success():
    j = []
    # need 2 successes of 3; once two failed, 2 successes are out of reach -> failed
    par = Parallel("par", [probe("a", [F], j), probe("b", [R, F], j), probe("c", [R], j)], success=2, failure="all")
    run = runner_for(par)
    assert [run.step() for _ in range(2)] == [R, F]
    assert j.count(("c", "terminate:halted")) == 1


def test_parallel_n_of_m_succeeds():
    j = []
    par = Parallel("par", [probe("a", [S], j), probe("b", [F], j), probe("c", [R, S], j)], success=2, failure=2)
    run = runner_for(par)
    assert [run.step() for _ in range(2)] == [R, S]


@pytest.mark.parametrize("bad", [0, 4, "most", True])
def test_parallel_rejects_bad_policies(bad):
    j = []
    with pytest.raises(HomebotError, match="policy"):
        Parallel("par", [probe("a", [S], j), probe("b", [S], j), probe("c", [S], j)], success=bad)


# -- halting ---------------------------------------------------------------------------------


def test_halting_runs_deepest_first_and_terminates_each_skill_exactly_once():
    j = []
    inner = Parallel("inner", [probe("x", [R], j), probe("y", [R], j)])
    outer = Sequence("outer", [probe("first", [S], j), Sequence("mid", [inner])])
    run = runner_for(outer)
    assert run.step() == R
    outer.halt()
    outer.halt()  # a second halt is a no-op
    halts = [n for n, e in j if e == "terminate:halted"]
    assert halts == ["x", "y"]
    assert inner.status == HALTED and outer.status == HALTED
    # halted nodes are entered afresh on the next tick
    assert run.step() == R
    assert j.count(("first", "initialise")) == 2


def test_halt_trace_lines_are_deepest_first(tmp_path):
    from engine.trace import Tracer, read_trace

    j = []
    tree = Sequence("root", [Sequence("mid", [probe("leaf", [R], j)])])
    run = runner_for(tree, tracer=Tracer(tmp_path / "t.jsonl"))
    run.step()
    run.cancel()
    run.run()
    halts = [e["path"] for e in read_trace(tmp_path / "t.jsonl") if e["event"] == "halt"]
    assert halts == ["root/mid/leaf", "root/mid", "root"]


def test_composites_reject_duplicate_child_names_and_empty_children():
    j = []
    with pytest.raises(HomebotError, match="two children named"):
        Sequence("s", [probe("a", [S], j), probe("a", [S], j)])
    with pytest.raises(HomebotError, match="no children"):
        Fallback("f", [])


def test_parallel_success_on_selected_children_halts_the_rest():
    j = []
    base = probe("base", [R, R, S], j)
    head = probe("head", [R], j)  # tracks the operator forever
    par = Parallel("body", [base, head], success=["base"])
    run = runner_for(par)
    assert [run.step() for _ in range(3)] == [R, R, S]
    assert j[-1] == ("head", "terminate:halted")


def test_parallel_success_on_selected_fails_when_a_selected_child_fails():
    j = []
    par = Parallel("body", [probe("base", [R, F], j), probe("head", [R], j)], success=["base"], failure="all")
    run = runner_for(par)
    assert [run.step() for _ in range(2)] == [R, F]
    with pytest.raises(HomebotError, match="names \\['arm'\\] children"):
        Parallel("p", [probe("a", [S], j)], success=["arm"])


def test_ascii_tree_shows_kinds_and_statuses():
    from engine.node import ascii_tree

    j = []
    tree = Sequence("root", [probe("a", [S], j), Fallback("fb", [probe("b", [R], j)]), probe("c", [S], j)])
    run = runner_for(tree)
    run.step()
    assert ascii_tree(tree) == "\n".join([
        "* root (sequence)  [running]",
        "-   a (skill)  [succeeded]",
        "*   fb (fallback)  [running]",
        "*     b (skill)  [running]",
        "    c (skill)",
    ])
