"""From a mission file to a ready runner: validate, build the root, fill the global blackboard.

This is what ``homebot run`` and the golden-trace tests share, so the tests run exactly what a
user runs. Validation always comes first and raises :class:`~engine.errors.SourceErrors`;
nothing here creates a backend, so nothing can move before the file is proven sound.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from engine.blackboard import Blackboard
from engine.dsl import model as m
from engine.dsl.build import build, build_task, input_defaults, task_factory
from engine.dsl.types import matches, value_name
from engine.dsl.validate import MissionFile, Validator
from engine.errors import HomebotError
from engine.node import Node
from engine.task_queue import FailurePolicy, TaskQueue
from engine.tasks import Task


def load(path: str | Path, skills: dict | None = None) -> MissionFile:
    """Validate a mission file (and all it uses); raises SourceErrors listing every problem."""
    return Validator(skills).validate(path)


def queue_tasks(mission: m.QueueMission) -> list[Task]:
    """The tasks of a task-queue mission, with deterministic ids (``t1``, ``t2``... unless given)."""
    return [Task(kind=t.kind, args=dict(t.args), id=t.id or f"t{i + 1}", origin=f"mission {mission.name}")
            for i, t in enumerate(mission.tasks)]


def queue_policy(mission: m.QueueMission) -> FailurePolicy:
    p = mission.policy
    return FailurePolicy(p.on_failure, p.retries if p.on_failure == "retry" else 0)


def root_node(mf: MissionFile, skills: dict | None = None) -> Node:
    """The node the runner ticks: the mission's machine, or a :class:`TaskQueue` of its tasks."""
    mission = mf.mission
    if isinstance(mission, m.QueueMission):
        fallback = task_factory(mf.path.parent / mission.tasks_dir, skills)

        def factory(task: Task) -> Node:
            sub = mf.tasks.get(task.kind)
            return build_task(sub, task) if sub is not None else fallback(task)

        return TaskQueue(factory, queue_tasks(mission), policy=queue_policy(mission), name=mission.name)
    return build(mf)


def global_blackboard(mf: MissionFile, overrides: dict[str, Any] | None = None) -> Blackboard:
    """The global scope before the run: the mission's input defaults, then ``overrides`` (``--set``).

    An input with neither is a :class:`HomebotError` naming it; a value of the wrong type too.
    """
    mission = mf.mission
    overrides = {k: _typed(v, mission.inputs[k].type if k in mission.inputs else "any")
                 for k, v in (overrides or {}).items()}
    values = {**input_defaults(mf), **overrides}
    for key, value in overrides.items():
        decl = mission.inputs.get(key)
        if decl is None:
            from engine.registry import unknown_name_hint

            raise HomebotError(f"mission {mission.name!r} has no input {key!r}",
                               hint=unknown_name_hint(key, set(mission.inputs), "inputs"))
        if not matches(value, decl.type):
            raise HomebotError(f"input {key!r} is declared {decl.type}, but {value!r} is {value_name(value)}",
                               hint=f"pass --set {key}=<a {decl.type}>")
    missing = [k for k in mission.inputs if k not in values]
    if missing:
        raise HomebotError(f"mission {mission.name!r} needs input {missing[0]!r}",
                           hint=f"pass --set {missing[0]}=VALUE, or give the input a default")
    from engine.blackboard import TYPE_NAMES

    bb = Blackboard(types={k: TYPE_NAMES[d.type] for k, d in mission.inputs.items()})
    for key, value in values.items():
        bb.set(key, value)
    return bb


def _typed(text: Any, declared: str) -> Any:
    """A ``--set`` value: the raw text for a str input, else the text read as YAML (3, true, [a, b])."""
    if not isinstance(text, str) or declared == "str":
        return text
    import yaml

    try:
        return yaml.safe_load(text) if text else ""
    except yaml.YAMLError:
        return text
