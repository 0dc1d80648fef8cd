"""Property: in any tree of composites, decorators and machines, ticked any number of times and
then halted, every skill follows its lifecycle exactly - initialise, updates, one terminate -
and nothing is left running."""

from __future__ import annotations

import itertools

from hypothesis import given, settings
from hypothesis import strategies as st

from engine.bt import Fallback, ForceOutcome, Invert, Parallel, Repeat, Retry, Sequence, Timeout
from engine.fsm import State, StateMachine
from engine.node import Node
from engine.skill import FAILED, RUNNING, SUCCEEDED
from engine.testing import probe, runner_for

statuses = st.sampled_from([RUNNING, SUCCEEDED, FAILED])


@st.composite
def trees(draw, journal, counter, depth=0) -> Node:
    def fresh(prefix: str) -> str:
        return f"{prefix}{next(counter)}"

    if depth >= 3 or draw(st.integers(0, 3)) == 0:
        script = draw(st.lists(statuses, min_size=1, max_size=6))
        return probe(fresh("leaf"), script, journal)
    kind = draw(st.sampled_from(["seq", "fb", "par", "retry", "timeout", "repeat", "invert", "force", "fsm"]))
    if kind in ("seq", "fb", "par", "fsm"):
        kids = [draw(trees(journal, counter, depth + 1)) for _ in range(draw(st.integers(1, 3)))]
        if kind == "seq":
            return Sequence(fresh("seq"), kids, memory=draw(st.booleans()))
        if kind == "fb":
            return Fallback(fresh("fb"), kids, memory=draw(st.booleans()))
        if kind == "par":
            n = len(kids)
            success = draw(st.one_of(st.integers(1, n), st.lists(st.sampled_from([k.name for k in kids]), min_size=1, unique=True)))
            return Parallel(fresh("par"), kids, success=success, failure=draw(st.integers(1, n)), memory=draw(st.booleans()))
        # a machine chaining its children; any non-success outcome ends it failed
        states = []
        for i, k in enumerate(kids):
            nxt = kids[i + 1].name if i + 1 < len(kids) else SUCCEEDED
            table = {o: (nxt if o in k.success_outcomes else FAILED) for o in k.outcomes}
            states.append(State(k, table))
        return StateMachine(fresh("fsm"), states, outcomes=(SUCCEEDED, FAILED))
    child = draw(trees(journal, counter, depth + 1))
    if kind == "retry":
        return Retry(fresh("retry"), child, retries=draw(st.integers(0, 3)))
    if kind == "timeout":
        return Timeout(fresh("timeout"), child, seconds=draw(st.sampled_from([0.0, 0.05, 0.2, 1.0])))
    if kind == "repeat":
        return Repeat(fresh("repeat"), child, times=draw(st.sampled_from([1, 2, 3, -1])))
    if kind == "invert":
        return Invert(fresh("invert"), child)
    return ForceOutcome(fresh("force"), child, draw(st.sampled_from([SUCCEEDED, FAILED])))


@st.composite
def scenarios(draw):
    journal: list = []
    root = draw(trees(journal, itertools.count()))
    return journal, root, draw(st.integers(1, 25))


def check_structure(node: Node) -> None:
    """After a tick: only a RUNNING node has RUNNING children, and a sequence, fallback or
    machine has at most one."""
    running = [c for c in node.children if c.status == RUNNING]
    if node.status != RUNNING:
        assert not running, f"{node.path} is {node.status} but {running[0].path} still runs"
    if isinstance(node, (Sequence, Fallback, StateMachine)):
        assert len(running) <= 1, f"{node.path} runs {[c.path for c in running]} at once"
    for c in node.children:
        check_structure(c)


@settings(max_examples=300, deadline=None)
@given(scenarios())
def test_lifecycle_holds_in_any_tree(scenario):
    journal, root, n_ticks = scenario
    run = runner_for(root)
    for _ in range(n_ticks):
        status = run.step()
        check_structure(root)
        if status != RUNNING:
            break
    root.halt()
    assert all(node.status != RUNNING for node in root.walk())
    active: dict[str, bool] = {}
    last: dict[str, str] = {}
    for name, event in journal:
        if event == "initialise":
            assert not active.get(name), f"{name} initialised twice without terminate"
            active[name] = True
        elif event.startswith("update"):
            assert active.get(name), f"{name} updated while not initialised"
            assert not last.get(name, "").startswith("update:") or last[name] == "update:running", f"{name} updated after it finished"
        else:
            assert active.get(name), f"{name} terminated while not active"
            outcome = event.split(":", 1)[1]
            if outcome == "halted":
                assert last[name] in ("update:running", "initialise"), f"{name} halted after it finished"
            else:
                assert last[name] == f"update:{outcome}", f"{name} terminated with {outcome} after {last[name]}"
            active[name] = False
        last[name] = event
    assert not any(active.values()), "a skill was left without terminate"
