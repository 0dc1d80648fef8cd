"""Test helpers shipped with the engine (as py_trees ships ``py_trees.tests``).

:func:`probe` makes a scripted skill that also writes every lifecycle call into a journal, so a
test can assert not only statuses but *which* skill was initialised, updated and terminated,
with which outcome, in which order (halting deepest first, terminate exactly once).
:func:`tick` runs a tree for a number of ticks on a fresh :class:`engine.runner.Runner` and
returns the status of each tick. :func:`stub` substitutes scripted leaves for named skills in a
built tree (BehaviorTree.CPP's substitution rules, without the JSON), so a mission that drives
the robot can be tested on the dry backend: ``stub(root, {"navigate": ["running", "succeeded"]})``.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

from engine.node import Node, SkillNode
from engine.runner import Runner
from engine.skill import FAILED, SUCCEEDED, Skill

Journal = list[tuple[str, str]]


def probe(
    name: str,
    script: Sequence[str],
    journal: Journal,
    *,
    eventually: str | None = None,
    outcomes: tuple[str, ...] = (SUCCEEDED, FAILED),
    success_outcomes: tuple[str, ...] = (SUCCEEDED,),
) -> SkillNode:
    """A leaf named ``name`` returning ``script`` one status per tick (across activations),
    then ``eventually`` (default: the last scripted status) forever.

    Journal entries: ``(name, "initialise")``, ``(name, "update:<status>")``,
    ``(name, "terminate:<outcome>")``.
    """
    statuses = list(script)
    last = eventually if eventually is not None else statuses[-1]

    class Probe(Skill):
        def __init__(self, params: Any, ctx: Any) -> None:
            super().__init__(params, ctx)
            self.i = 0

        def initialise(self) -> None:
            journal.append((name, "initialise"))

        def update(self) -> str:
            s = statuses[self.i] if self.i < len(statuses) else last
            self.i += 1
            journal.append((name, f"update:{s}"))
            return s

        def terminate(self, outcome: str) -> None:
            journal.append((name, f"terminate:{outcome}"))

    Probe.outcomes = outcomes
    Probe.success_outcomes = success_outcomes
    Probe.__name__ = Probe.__qualname__ = f"Probe_{name}"
    return SkillNode(Probe, name=name)


def stub(root: Node, scripts: dict[str, Sequence[str]]) -> list[str]:
    """Replace every skill named in ``scripts`` by a scripted leaf with the same outcomes.

    Call before the tree runs. The stub ignores the parameters, needs no robot part, and returns
    its script one status per tick (across activations), then repeats the last status. Returns
    the paths (names, before set-up) of the nodes replaced.
    """
    replaced = []
    for node in root.walk():
        if isinstance(node, SkillNode) and node.skill_cls.name in scripts:
            script = list(scripts[node.skill_cls.name])
            bad = [x for x in script if x != "running" and x not in node.outcomes]
            if bad:
                raise ValueError(f"stub for {node.skill_cls.name!r}: {bad} are not among its outcomes {list(node.outcomes)}")
            original = node.skill_cls

            class Stub(Skill):
                def __init__(self, params: Any, ctx: Any, _script: list[str] = script) -> None:
                    super().__init__(params, ctx)
                    self.script = _script
                    self.i = 0

                def update(self) -> str:
                    s = self.script[min(self.i, len(self.script) - 1)]
                    self.i += 1
                    return s

            Stub.name = original.name
            Stub.outcomes = original.outcomes
            Stub.success_outcomes = original.success_outcomes
            Stub.outputs = {}
            Stub.__qualname__ = Stub.__name__ = f"Stub_{original.name}"
            node.skill_cls = Stub
            node.raw_params = {}
            node._dynamic = False  # noqa: SLF001 - the stub takes no parameters
            node.params = None
            replaced.append(node.path)
    return replaced


def tick(root: Node, n: int, **runner_options: Any) -> list[str]:
    """Tick ``root`` ``n`` times (stopping early once it finished); the status of each tick."""
    runner = Runner(root, **runner_options)
    out = []
    for _ in range(n):
        s = runner.step()
        out.append(s)
        if s != "running":
            break
    return out


def runner_for(root: Node, **runner_options: Any) -> Runner:
    """A runner on ``root`` (SimClock, tracing off unless given), set up and ready to ``step``."""
    r = Runner(root, **runner_options)
    r.setup()
    return r
