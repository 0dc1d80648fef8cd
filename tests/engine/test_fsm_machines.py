"""Hierarchical state machines: transitions, nesting, entry/exit actions, per-part parallels."""

from __future__ import annotations

import pytest

from engine.bt import Parallel, Retry
from engine.errors import HomebotError
from engine.fsm import State, StateMachine
from engine.node import SkillNode
from engine.skill import FAILED, HALTED, RUNNING, SUCCEEDED
from engine.testing import probe, runner_for
from engine.trace import Tracer, read_trace

R, S, F = RUNNING, SUCCEEDED, FAILED


def log(msg):
    return SkillNode("log", {"message": msg}, name=f"log_{msg}")


def test_transitions_follow_outcomes_and_states_chain_within_a_tick():
    j = []
    m = StateMachine(
        "m",
        [
            State(probe("a", [S], j), {S: "b", F: "failed"}),
            State(probe("b", [R, "again"], j, outcomes=(S, "again")), {"again": "a", S: "succeeded"}),
        ],
    )
    run = runner_for(m)
    assert run.step() == R  # a succeeds, b entered in the same tick and runs
    assert m.current == "b"
    assert run.step() == R  # b -> again -> a (succeeds, script eventually S) -> b (eventually again...)
    names = [n for n, e in j if e == "initialise"]
    assert names[:3] == ["a", "b", "a"]


def test_a_loop_of_instant_states_yields_after_max_steps():
    j = []
    m = StateMachine("loop", [State(probe("a", [S], j), {S: "b"}), State(probe("b", [S], j), {S: "a"})], outcomes=(F,))
    run = runner_for(m)
    assert run.step() == R
    assert len([e for _, e in j if e.startswith("update")]) == 2  # default max_steps = 2 states
    assert run.step() == R
    assert len([e for _, e in j if e.startswith("update")]) == 4


def test_machine_outcomes_pass_through_by_name_and_decide_success():
    j = []
    m = StateMachine("m", [State(probe("a", [F], j))], outcomes=(S, F))
    assert runner_for(m).step() == F
    assert F not in m.success_outcomes


def test_nested_machines_three_levels():
    j = []
    leaf = StateMachine("grasp", [State(probe("close", [R, S], j), {S: "succeeded"})], outcomes=(S, F))
    mid = StateMachine("pick", [State(probe("approach", [S], j), {S: "grasp"}), State(leaf, {S: "succeeded", F: "failed"})])
    top = StateMachine("task", [State(mid, {S: "say", F: "failed"}), State(probe("say", [S], j), {S: "succeeded"})])
    run = runner_for(top)
    assert run.step() == R
    assert top.current == "pick" and mid.current == "grasp" and leaf.current == "close"
    assert j[-1] == ("close", "update:running")
    assert run.step() == S
    assert leaf.path == "task/pick/grasp" and leaf.states[0].node.path == "task/pick/grasp/close"


def test_entry_and_exit_actions_order(tmp_path):
    j = []
    m = StateMachine(
        "m",
        [
            State(probe("a", [S], j), {S: "b"}, on_entry=[log("in_a")], on_exit=[log("out_a")]),
            State(probe("b", [S], j), {S: "succeeded"}, on_entry=[log("in_b")]),
        ],
        on_entry=[log("start")],
        on_exit=[log("stop")],
    )
    run = runner_for(m, tracer=Tracer(tmp_path / "t.jsonl"))
    assert run.run().outcome == S
    msgs = [e["message"] for e in read_trace(tmp_path / "t.jsonl") if e["event"] == "log"]
    assert msgs == ["start", "in_a", "out_a", "in_b", "stop"]


def test_halting_a_machine_halts_the_current_state_and_runs_exit_actions(tmp_path):
    j = []
    inner = StateMachine("inner", [State(probe("work", [R], j), on_exit=[log("cleanup")])], outcomes=(S, F))
    m = StateMachine("m", [State(inner)], on_exit=[log("bye")])
    run = runner_for(m, tracer=Tracer(tmp_path / "t.jsonl"))
    run.step()
    m.halt()
    run.tracer.close()
    assert j[-1] == ("work", "terminate:halted")
    assert inner.status == HALTED
    events = [(e["event"], e["path"]) for e in read_trace(tmp_path / "t.jsonl") if e["event"] in ("halt", "log")]
    assert events == [
        ("halt", "m/inner/work"),
        ("log", "m/inner/work/on_exit/log_cleanup"),
        ("halt", "m/inner"),
        ("log", "m/on_exit/log_bye"),
        ("halt", "m"),
    ]


def test_an_action_that_does_not_finish_in_one_tick_is_an_error():
    j = []
    m = StateMachine("m", [State(probe("a", [S], j), on_entry=[SkillNode("wait", {"seconds": 1})])])
    run = runner_for(m)
    with pytest.raises(HomebotError, match="did not finish in one tick"):
        run.step()


def test_per_body_part_machines_run_concurrently():
    j = []
    base = StateMachine("base", [State(probe("drive", [R, R, S], j))], outcomes=(S, F))
    head = StateMachine("head", [State(probe("look", [R, S], j))], outcomes=(S, F))
    arm = StateMachine("arm", [State(Retry("r", probe("lift", [F, S], j), retries=1))], outcomes=(S, F))
    body = Parallel("body", [base, head, arm], success="all", failure="one")
    run = runner_for(body)
    assert [run.step() for _ in range(3)] == [R, R, S]
    # on tick 0 all three parts were updated
    first_tick = [n for n, e in j[:6] if e.startswith("update")]
    assert first_tick == ["drive", "look", "lift"]


def test_construction_errors_name_the_problem():
    j = []
    with pytest.raises(HomebotError, match="no transition"):
        StateMachine("m", [State(probe("a", [S], j), {})], outcomes=("done",))
    with pytest.raises(HomebotError, match="unknown 'nowhere'"):
        StateMachine("m", [State(probe("a", [S], j), {S: "nowhere"})])
    with pytest.raises(HomebotError, match="initial state 'zz'"):
        StateMachine("m", [State(probe("a", [S], j))], initial="zz")
    with pytest.raises(HomebotError, match="two states named"):
        StateMachine("m", [State(probe("a", [S], j)), State(probe("a", [S], j))])
    with pytest.raises(HomebotError, match="never returns"):
        StateMachine("m", [State(probe("a", [S], j), {"timeout": "failed"})])
    with pytest.raises(HomebotError, match="name of one of the machine's outcomes"):
        StateMachine("m", [State(probe("succeeded", [S], j))])


def test_initial_state_is_honoured():
    j = []
    m = StateMachine("m", [State(probe("a", [S], j)), State(probe("b", [S], j))], initial="b")
    assert runner_for(m).step() == S
    assert [n for n, e in j if e == "initialise"] == ["b"]


def test_a_state_entered_but_not_yet_ticked_still_runs_its_exit_actions_when_halted(tmp_path):
    j = []
    # max_steps=1: after 'a' finishes, 'b' is entered (on_entry runs) and ticked only next tick
    m = StateMachine(
        "m",
        [State(probe("a", [S], j), {S: "b"}), State(probe("b", [R], j), on_entry=[log("in_b")], on_exit=[log("out_b")])],
        max_steps=1,
    )
    run = runner_for(m, tracer=Tracer(tmp_path / "t.jsonl"))
    assert run.step() == R and m.current == "b"
    m.halt()
    run.tracer.close()
    msgs = [e["message"] for e in read_trace(tmp_path / "t.jsonl") if e["event"] == "log"]
    assert msgs == ["in_b", "out_b"]
    assert ("b", "initialise") not in j
