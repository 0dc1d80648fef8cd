"""The builder: a validated :class:`~engine.dsl.validate.MissionFile` -> the runtime's nodes.

Only files the validator proved sound reach this module, so it maps one to one and never has to
report a user's mistake: a machine becomes an :class:`engine.fsm.StateMachine`, a skill state an
:class:`engine.node.SkillNode`, composites and decorators their :mod:`engine.bt` classes.

Scopes, as the runtime defines them (:mod:`engine.blackboard`): each machine owns a scope; reads
fall through to enclosing scopes, writes stay in the scope unless the key is a port.

* A **file** (the mission, an included machine, a task machine) is a machine whose ports are its
  ``inputs`` and ``outputs``, remapped by the including state's ``remap``. An input with a default
  that the includer does not remap is a local key holding that default (so a default never
  overwrites the caller's value); ``blackboard:`` keys are local, with their defaults written
  on each entry. An output's default is written on each entry too, except onto a key that an
  input also reads (``with: {object: $found}`` beside ``remap: {it: found}``): inputs are bound
  first and keep their value (:class:`engine.fsm.StateMachine`).
* An **inline** ``machine:`` shares its file's keys: every key of the file's scope that it does
  not declare itself is a port with the identity remap, so its writes reach the file's scope.
* ``retry: {attempts: N}`` is the runtime's ``Retry(retries=N-1)``: attempts count every run.

:func:`task_factory` builds the machine of ``missions/tasks/<kind>.yaml`` for a task, with the
task's ``args`` as the machine's inputs: the executor's ``machine_factory``.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from pydantic import BaseModel

from engine.blackboard import TYPE_NAMES
from engine.bt import Fallback, ForceOutcome, Invert, Parallel, Repeat, Retry, Sequence, Timeout
from engine.dsl import model as m
from engine.dsl.validate import (MissionFile, child_name, decorated_name, expression_params, reference,
                                 success_outcomes)
from engine.fsm import State, StateMachine
from engine.node import Node, SkillNode


def _params(cls: type, params: dict[str, Any]) -> dict[str, Any]:
    """Raw parameters for a SkillNode; condition parameters are handed over compiled, so the
    runtime never mistakes ``"$count >= 3"`` for a reference to a key named ``count >= 3``."""
    exprs = expression_params(cls)
    if not exprs:
        return dict(params)
    from engine.expr import compile_expr

    return {k: compile_expr(v) if k in exprs and isinstance(v, str) else v for k, v in params.items()}


def _types(decls: dict[str, m.KeyDecl]) -> dict[str, Any]:
    return {k: TYPE_NAMES[d.type] for k, d in decls.items()}


class Builder:
    """Builds runtime nodes from validated files."""

    def machine_of_file(self, mf: MissionFile, name: str, remap: dict[str, str] | None = None,
                        args: dict[str, Any] | None = None) -> StateMachine:
        """The machine of a whole file.

        Args:
            remap: from the including state (port -> outer key).
            args: values for inputs (a task's ``args``, an include's ``with``): a literal makes the
                input a local key written on each entry, a ``$key`` a port remapped to ``key``.
        """
        mission = mf.mission
        assert isinstance(mission, m.MachineMission)
        given = dict(args or {})
        # a `$key` value reads the caller's key live (a port remapped to it) ...
        remap = {**(remap or {}), **{k: reference(v) for k, v in given.items()
                                     if reference(v) and k in mission.inputs}}
        literal = {k: v for k, v in given.items() if not reference(v)}
        # ... an input is a port when remapped; else a local key holding its given value or its
        # default; else (no value, no default) a port of the same name in the caller's scope
        inputs: dict[str, Any] = {k: TYPE_NAMES[d.type] for k, d in mission.inputs.items()
                                  if k in remap or (k not in literal and not d.has_default)}
        local_inputs = {k: d for k, d in mission.inputs.items() if k not in inputs}
        outputs = _types(mission.outputs)
        types = {**_types(mission.blackboard), **_types(local_inputs)}
        defaults = {k: d.default for k, d in {**local_inputs, **mission.blackboard}.items() if d.has_default}
        defaults.update({k: d.default for k, d in mission.outputs.items() if d.has_default})
        defaults.update(literal)
        return self._machine(mf, mission, (), name, inputs=inputs, outputs=outputs, remap=remap, types=types,
                             defaults=defaults)

    def _machine(self, mf: MissionFile, machine: m.Machine, path: tuple, name: str, **scope: Any) -> StateMachine:
        states = []
        for sname, state in machine.states.items():
            spath = path + ("states", sname)
            states.append(State(
                node=self.node(mf, state, spath, sname),
                transitions=dict(state.transitions),
                on_entry=self._actions(mf, state.on_entry, spath + ("on_entry",)),
                on_exit=self._actions(mf, state.on_exit, spath + ("on_exit",)),
            ))
        return StateMachine(
            name, states, initial=machine.initial, outcomes=tuple(machine.outcomes),
            success_outcomes=tuple(success_outcomes(machine)),
            on_entry=self._actions(mf, machine.on_entry, path + ("on_entry",)),
            on_exit=self._actions(mf, machine.on_exit, path + ("on_exit",)), **scope,
        )

    def _actions(self, mf: MissionFile, actions: list[m.Action], path: tuple) -> tuple[Node, ...]:
        return tuple(SkillNode(mf.skills[path + (i,)], _params(mf.skills[path + (i,)], a.params), name=f"{a.skill}_{i}")
                     for i, a in enumerate(actions))

    def node(self, mf: MissionFile, state: BaseModel, path: tuple, name: str) -> Node:
        """The runtime node of one state (recursively)."""
        if isinstance(state, m.SkillState):
            cls = mf.skills[path]
            params = _params(cls, state.params)
            if state.remap:  # a skill's ports are remapped by a one-state machine around it
                return self._remapped_skill(cls, params, state.remap, name)
            return SkillNode(cls, params, name=name)
        if isinstance(state, m.MachineState):
            inner = state.machine
            own = set(inner.blackboard)
            shared = {k: TYPE_NAMES.get(t, Any) for k, t in mf.key_types.items() if k not in own}
            return self._machine(mf, inner, path + ("machine",), name, outputs=shared,
                                 types=_types(inner.blackboard),
                                 defaults={k: d.default for k, d in inner.blackboard.items() if d.has_default})
        if isinstance(state, m.IncludeState):
            return self.machine_of_file(mf.includes[path], name, state.remap, args=state.with_)
        kind = m.kind_of(state)
        if kind in m.COMPOSITES:
            kids = [self.node(mf, c, path + (kind, i), child_name(c, i)) for i, c in m.children(state)]
            if isinstance(state, m.SequenceState):
                return Sequence(name, kids, memory=state.memory)
            if isinstance(state, m.FallbackState):
                return Fallback(name, kids, memory=state.memory)
            assert isinstance(state, m.ParallelState)
            return Parallel(name, kids, success=state.policy.success, failure=state.policy.failure,
                            memory=state.memory)
        (step, child), = m.children(state)
        inner_node = self.node(mf, child, path + (step,), decorated_name(child))
        if isinstance(state, m.RetryState):
            return Retry(name, inner_node, state.attempts - 1)
        if isinstance(state, m.TimeoutState):
            return Timeout(name, inner_node, state.seconds)
        if isinstance(state, m.RepeatState):
            return Repeat(name, inner_node, -1 if state.times == "forever" else state.times)
        if isinstance(state, m.InvertState):
            return Invert(name, inner_node)
        assert isinstance(state, m.ForceOutcomeState)
        return ForceOutcome(name, inner_node, state.outcome)

    def _remapped_skill(self, cls: type, params: dict[str, Any], remap: dict[str, str], name: str) -> Node:
        # every declared port passes through (identity unless remapped), so an output that is not
        # remapped still lands in the enclosing scope instead of the wrapper's own
        ports_in = dict(cls.inputs)
        ports_out = dict(cls.outputs)
        leaf = SkillNode(cls, params, name=cls.name)
        outcomes = tuple(cls.outcomes)
        return StateMachine(name, [State(leaf, {o: o for o in outcomes})], initial=cls.name, outcomes=outcomes,
                            success_outcomes=tuple(cls.success_outcomes), inputs=ports_in, outputs=ports_out,
                            remap=dict(remap), max_steps=1)


def build(mf: MissionFile, name: str | None = None) -> Node:
    """The root node of a validated machine mission (a task-queue mission: see :func:`build_queue`)."""
    ports = {k: k for k in mf.mission.inputs}  # the runner's global scope holds the inputs (--set)
    return Builder().machine_of_file(mf, name or mf.mission.name, ports)


def input_defaults(mf: MissionFile) -> dict[str, Any]:
    """The defaults of a mission's inputs: what the global blackboard holds before a run starts."""
    return {k: d.default for k, d in mf.mission.inputs.items() if d.has_default}


def default_tasks_dir() -> Path:
    """``missions/tasks/`` of the installed homebot: where the machine of every task kind lives."""
    import missions

    return Path(missions.__file__).resolve().parent / "tasks"


def task_factory(tasks_dir: str | Path | None = None, skills: dict | None = None):
    """The executor's ``machine_factory``: Task -> the machine of ``<tasks_dir>/<kind>.yaml``.

    ``tasks_dir`` defaults to :func:`default_tasks_dir`. Each kind's file is validated on first
    use and again whenever it changed on disk since (edit a task machine while the REPL runs and
    the next task of that kind uses the new version - hot reload at task boundaries, never inside
    a running task). An invalid or missing file raises :class:`~engine.errors.SourceErrors`, which
    the task queue records as that task's failure. A fresh machine is built per task, with the
    task's ``args`` as the machine's inputs.
    """
    from engine.dsl.validate import Validator

    folder = Path(tasks_dir) if tasks_dir is not None else default_tasks_dir()
    cache: dict[str, tuple[tuple[int, int], MissionFile]] = {}

    def factory(task: Any) -> Node:
        if task.kind == "for_each":  # a loop over a list found at run time (engine.task_loop)
            from engine.task_loop import ForEach

            return ForEach(factory, task)
        path = folder / f"{task.kind}.yaml"
        try:
            stat = path.stat()
            stamp = (stat.st_mtime_ns, stat.st_size)
        except OSError:
            stamp = (0, 0)
        hit = cache.get(task.kind)
        mf = hit[1] if hit is not None and hit[0] == stamp else None
        if mf is None:  # first use, or the file was edited since: validate it (again) first
            if not path.exists():
                from engine.errors import HomebotError
                from engine.registry import unknown_name_hint

                known = {p.stem for p in folder.glob("*.yaml")}
                raise HomebotError(f"no machine for task kind {task.kind!r} (looked for {path})",
                                   hint=unknown_name_hint(task.kind, known, "task kinds"), reference="unknown-task")
            mf = Validator(skills).validate(path)
            cache[task.kind] = (stamp, mf)
        return build_task(mf, task)

    return factory


def build_task(mf: MissionFile, task: Any) -> Node:
    """The machine of one task: its inputs are the task's args (written on each entry)."""
    return Builder().machine_of_file(mf, task.kind, args=dict(task.args))
