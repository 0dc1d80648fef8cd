"""homebot's engine under ``../shared/benchmarks/peers/bt_tick.py --adapter``.

Builds the benchmark's tree (nested composites over ``succeed``/``fail`` skill leaves, real
:class:`engine.node.SkillNode` objects with the full skill lifecycle) and the chain machine (a
:class:`engine.fsm.StateMachine` of ``n`` ``succeed`` states, ``s_i -> s_{i+1} -> ... -> s_0``)
and times :meth:`engine.runner.Runner.step`, i.e. a whole runner tick: tick boundary, root tick,
clock advance and the trace written for the tick.

Tracing is ON by default, through the real :class:`engine.trace.Tracer` writing to
``/dev/null`` (set ``HOMEBOT_BENCH_TRACE=off`` for the tracing-off variant, or
``HOMEBOT_BENCH_TRACE=/path/file.jsonl`` to keep the trace; ``HOMEBOT_BENCH_FLUSH=line`` flushes
every line instead of every tick)::

    python ../shared/benchmarks/peers/bt_tick.py --adapter benchmarks/bt_tick_adapter.py --only adapter
    HOMEBOT_BENCH_TRACE=off python ../shared/benchmarks/peers/bt_tick.py --adapter benchmarks/bt_tick_adapter.py --only adapter

One chain-machine step is one runner tick in which the machine takes ``n`` transitions (its
``max_steps`` is ``n``, so it runs once round the chain per tick).
"""

from __future__ import annotations

import os
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from engine.bt import Fallback, Parallel, Sequence  # noqa: E402
from engine.builtin_skills import Fail, Succeed  # noqa: E402
from engine.fsm import State, StateMachine  # noqa: E402
from engine.node import Node, SkillNode  # noqa: E402
from engine.runner import Runner  # noqa: E402
from engine.skill import RUNNING  # noqa: E402
from engine.trace import NULL_TRACER, Tracer  # noqa: E402

_MODE = os.environ.get("HOMEBOT_BENCH_TRACE", "on")
_FLUSH = os.environ.get("HOMEBOT_BENCH_FLUSH", "tick")
NAME = f"homebot (tracing {'off' if _MODE == 'off' else 'on, flush=' + _FLUSH})"


def _tracer():
    if _MODE == "off":
        return NULL_TRACER
    return Tracer(os.devnull if _MODE == "on" else _MODE, flush=_FLUSH)


def build_tree(shape: list[int], composite: str):
    leaf_cls = Fail if composite == "selector" else Succeed
    count = 0

    def make(name: str, children: list[Node]) -> Node:
        if composite == "sequence":
            return Sequence(name, children, memory=True)
        if composite == "selector":
            return Fallback(name, children, memory=True)
        return Parallel(name, children, success="all", failure="one")

    def build(level: int, name: str) -> Node:
        nonlocal count
        count += 1
        fanout = shape[level]
        if level == len(shape) - 1:
            count += fanout
            return make(name, [SkillNode(leaf_cls, name=f"leaf{i}") for i in range(fanout)])
        return make(name, [build(level + 1, f"c{i}") for i in range(fanout)])

    root = build(0, "root")
    runner = Runner(root, tracer=_tracer())
    status = runner.step()
    expected = "failed" if composite == "selector" else "succeeded"
    if status != expected:
        raise RuntimeError(f"root ended {status!r}, expected {expected!r}")
    return runner.step, count


def build_chain_fsm(n_states: int):
    states = [
        State(SkillNode(Succeed, name=f"s{i}"), {"succeeded": f"s{(i + 1) % n_states}"}) for i in range(n_states)
    ]
    machine = StateMachine("chain", states, outcomes=("succeeded",), max_steps=n_states)
    runner = Runner(machine, tracer=_tracer())
    if runner.step() != RUNNING or machine.current != "s0":
        raise RuntimeError("chain machine did not come back to s0 after one lap")
    return runner.step, n_states
