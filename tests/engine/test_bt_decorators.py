"""Retry, Timeout, Repeat, Invert, ForceOutcome: tick by tick, on the simulated clock."""

from __future__ import annotations

import pytest

from engine.bt import ForceOutcome, Invert, Repeat, Retry, Sequence, Timeout
from engine.clock import SimClock
from engine.errors import HomebotError
from engine.node import SkillNode
from engine.skill import FAILED, RUNNING, SUCCEEDED
from engine.testing import probe, runner_for

R, S, F = RUNNING, SUCCEEDED, FAILED


def test_retry_reenters_the_child_on_the_next_tick_until_success():
    j = []
    node = Retry("retry", probe("grasp", [F, F, S], j), retries=2)
    run = runner_for(node)
    assert [run.step() for _ in range(3)] == [R, R, S]
    assert j.count(("grasp", "initialise")) == 3
    assert j.count(("grasp", "terminate:failed")) == 2


def test_retry_gives_up_with_the_childs_own_outcome():
    j = []
    child = probe("nav", ["no_valid_path"], j, outcomes=(S, "no_valid_path"))
    node = Retry("retry", child, retries=1)
    assert node.outcomes == (S, "no_valid_path")
    run = runner_for(node)
    assert [run.step() for _ in range(2)] == [R, "no_valid_path"]
    assert j.count(("nav", "initialise")) == 2


def test_retry_zero_is_a_single_attempt():
    j = []
    assert runner_for(Retry("r", probe("a", [F], j), retries=0)).step() == F


def test_timeout_of_30_seconds_fires_after_600_simulated_ticks_and_halts_the_child():
    j = []
    node = Timeout("limit", probe("search", [R], j), seconds=30)
    clock = SimClock(0.05)
    run = runner_for(node, clock=clock)
    statuses = []
    while True:
        s = run.step()
        statuses.append(s)
        if s != R:
            break
    assert s == "timeout"
    assert len(statuses) == 601  # ticks at t = 0, 0.05, ..., 29.95 run the child; t = 30 fires
    assert len([e for n, e in j if e.startswith("update")]) == 600
    assert j[-1] == ("search", "terminate:halted")
    assert node.outcomes == (S, F, "timeout")
    assert "timeout" not in node.success_outcomes


def test_timeout_passes_the_childs_outcome_when_it_finishes_in_time():
    j = []
    run = runner_for(Timeout("t", probe("a", [R, R, S], j), seconds=1.0))
    assert [run.step() for _ in range(3)] == [R, R, S]


def test_timeout_is_measured_from_each_entry():
    j = []
    # each activation lasts 0.05 s of a 0.1 s budget; the deadline is reset on every entry,
    # otherwise the third tick (t = 0.1) would time out
    node = Timeout("t", probe("a", [R, S, R, S], j), seconds=0.1)
    run = runner_for(node)
    assert [run.step() for _ in range(4)] == [R, S, R, S]


def test_repeat_runs_the_child_n_times_then_passes_success():
    j = []
    run = runner_for(Repeat("rep", probe("a", [S], j), times=3))
    assert [run.step() for _ in range(3)] == [R, R, S]
    assert j.count(("a", "initialise")) == 3


def test_repeat_stops_at_a_failure():
    j = []
    run = runner_for(Repeat("rep", probe("a", [S, F], j), times=5))
    assert [run.step() for _ in range(2)] == [R, F]


def test_repeat_forever_keeps_running():
    j = []
    run = runner_for(Repeat("rep", probe("a", [S], j), times=-1))
    assert all(run.step() == R for _ in range(50))


def test_invert_swaps_success_and_failure_and_keeps_running():
    j = []
    run = runner_for(Invert("not", probe("a", [R, S], j)))
    assert [run.step() for _ in range(2)] == [R, F]
    assert runner_for(Invert("not2", probe("b", [F], j))).step() == S


def test_force_outcome_replaces_any_outcome():
    j = []
    node = ForceOutcome("ok", probe("a", [R, F], j), SUCCEEDED)
    run = runner_for(node)
    assert [run.step() for _ in range(2)] == [R, S]
    assert node.success_outcomes == {S}
    forced_fail = ForceOutcome("no", probe("b", [S], j), FAILED)
    assert forced_fail.success_outcomes == frozenset()
    assert runner_for(Sequence("s", [forced_fail])).step() == F


def test_halting_a_decorator_halts_its_child_once():
    j = []
    node = Retry("r", Timeout("t", probe("a", [R], j), seconds=10), retries=3)
    run = runner_for(node)
    run.step()
    node.halt()
    assert [e for n, e in j if e.startswith("terminate")] == ["terminate:halted"]


def test_wait_skill_with_timeout_uses_only_the_runner_clock():
    node = Timeout("t", SkillNode("wait", {"seconds": 2.0}), seconds=1.0)
    run = runner_for(node)
    statuses = [run.step() for _ in range(21)]
    assert statuses[-1] == "timeout" and statuses.count(R) == 20


@pytest.mark.parametrize(
    "make",
    [
        lambda c: Retry("r", c, retries=-1),
        lambda c: Timeout("t", c, seconds=-1),
        lambda c: Repeat("p", c, times=0),
        lambda c: Timeout("t", c, seconds="soon"),
    ],
)
def test_decorators_reject_bad_arguments(make):
    with pytest.raises(HomebotError):
        make(probe("a", [S], []))
