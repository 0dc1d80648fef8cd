"""The static validator: a mission file is proven sound before anything moves.

Two passes per file. The *structural* pass is pydantic over the models of :mod:`engine.dsl.model`
(unknown keys with the nearest known key, wrong types, missing keys), located through the
document's position table. When a file's structure is sound, the *semantic* pass checks what a
schema cannot:

* every skill exists in the registry (nearest names otherwise) and its parameters validate
  against the skill's own pydantic ``Params``, literal values and ``$key`` references alike;
* every transition leaves from an outcome the state really has and goes to a state or to an
  outcome of the machine; every outcome of every state has a transition; the initial state
  exists; every state is reachable from it;
* every blackboard key read (skill inputs, ``$key`` parameters, an include's inputs, a task's
  ``$key`` args) is written by something (a default, an input, a skill output, an include's
  output); types agree across skill ports, declarations and ``remap`` (a port type mismatch);
* ``include:`` files exist and do not include each other in a cycle (the cycle is named).

Every problem of every file is collected and raised at once as :class:`SourceErrors`.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from pydantic import BaseModel, TypeAdapter, ValidationError

from engine.dsl import model as m
from engine.dsl.problems import problems_from
from engine.dsl.source import Document, Path_, load_file
from engine.dsl.types import annotation_names, compatible, matches, type_name, value_name
from engine.errors import SourceErrors, SourceProblem
from engine.registry import did_you_mean
from engine.skill import FAILED, SUCCEEDED, Skill

KEY = re.compile(r"^[A-Za-z_][A-Za-z0-9_]*$")
"""What a blackboard key looks like (a whole key: fields are read in conditions, ``$pose.x``)."""

COMPOSITE_OUTCOMES = (SUCCEEDED, FAILED)
"""What every composite (and ``invert``) ends with."""

TIMEOUT = "timeout"
"""The outcome a ``timeout`` decorator adds to its child's."""

_MISSION = TypeAdapter(m.Mission)


def reference(value: Any) -> str | None:
    """The blackboard key a parameter value refers to, or None for a literal.

    The runtime's rule (:func:`engine.node.resolve_refs`): a string ``$key`` is a reference,
    ``$$text`` is the literal ``$text``.
    """
    if isinstance(value, str) and value.startswith("$") and len(value) > 1 and not value.startswith("$$"):
        return value[1:]
    return None


def nested_references(value: Any, path: Path_ = ()) -> list[tuple[str, Path_]]:
    """Every ``$key`` inside a value (lists and mappings at any depth), with its path."""
    key = reference(value)
    if key is not None:
        return [(key, path)]
    found: list[tuple[str, Path_]] = []
    if isinstance(value, dict):
        for k, v in value.items():
            found.extend(nested_references(v, path + (k,)))
    elif isinstance(value, list):
        for i, v in enumerate(value):
            found.extend(nested_references(v, path + (i,)))
    return found


def success_outcomes(machine: m.Machine) -> list[str]:
    """The outcomes of a machine that count as success (explicit, else ``succeeded`` if it has it)."""
    if machine.success_outcomes is not None:
        return list(machine.success_outcomes)
    return [SUCCEEDED] if SUCCEEDED in machine.outcomes else []


@dataclass
class MissionFile:
    """A validated mission file and everything it pulls in, ready for the builder and the grapher."""

    path: Path
    doc: Document
    mission: m.MachineMission | m.QueueMission
    includes: dict[Path_, "MissionFile"] = field(default_factory=dict)
    """Include states by their document path -> the included file."""
    tasks: dict[str, "MissionFile"] = field(default_factory=dict)
    """For a task-queue mission: task kind -> the machine file of that kind."""
    skills: dict[Path_, type[Skill]] = field(default_factory=dict)
    """Skill states and actions by their document path -> the registered class."""
    key_types: dict[str, str] = field(default_factory=dict)
    """Every blackboard key of this file's scope -> its type word."""
    outcomes: dict[Path_, tuple[str, ...]] = field(default_factory=dict)
    """Every state (by document path) -> its outcomes, as the runtime will have them."""

    @property
    def is_queue(self) -> bool:
        return isinstance(self.mission, m.QueueMission)


@dataclass
class _Access:
    key: str
    type: str | set[str]
    path: Path_
    what: str


class Validator:
    """Validates mission files against a skill registry; reuses files shared by several includes."""

    def __init__(self, skills: dict[str, type[Skill]] | None = None) -> None:
        if skills is None:
            from engine.errors import HomebotError
            from engine.registry import skills as registered

            try:
                skills = registered()
            except ImportError as exc:  # a skill plug-in whose module does not import
                raise HomebotError(f"a skill plug-in could not be loaded: {exc}",
                                   hint="fix or uninstall that plug-in; `pip install -e .` refreshes entry points",
                                   reference="plugin-import") from exc
        self.skills = skills
        self.problems: list[SourceProblem] = []
        self._files: dict[Path, MissionFile | None] = {}

    # -- entry points ---------------------------------------------------------------------------
    def validate(self, path: str | Path) -> MissionFile:
        """Validate ``path`` and all it includes; raise :class:`SourceErrors` with every problem."""
        found = self._file(Path(path), display=str(path), stack=())
        if self.problems:
            raise SourceErrors(self.problems)
        assert found is not None
        return found

    # -- loading ----------------------------------------------------------------------------------
    def _file(self, path: Path, display: str, stack: tuple[Path, ...]) -> MissionFile | None:
        real = path.resolve()
        if real in self._files:
            return self._files[real]
        self._files[real] = None  # visiting
        try:
            doc = load_file(path, display)
        except SourceErrors as exc:
            self.problems.extend(exc.problems)
            return None
        try:
            mission = _MISSION.validate_python(doc.data)
        except ValidationError as exc:
            self.problems.extend(problems_from(doc, exc))
            return None
        mf = MissionFile(path, doc, mission)
        _FileChecker(self, mf, stack + (real,)).check()
        self._files[real] = mf
        return mf


def _scope_decls(mission: m.MissionHeader | m.Machine) -> list[tuple[str, m.KeyDecl, Path_]]:
    out: list[tuple[str, m.KeyDecl, Path_]] = []
    for section in ("inputs", "outputs", "blackboard"):
        for key, decl in (getattr(mission, section, None) or {}).items():
            out.append((key, decl, (section, key)))
    return out


class _FileChecker:
    """The semantic pass over one structurally valid file."""

    def __init__(self, validator: Validator, mf: MissionFile, stack: tuple[Path, ...]) -> None:
        self.v = validator
        self.mf = mf
        self.doc = mf.doc
        self.stack = stack
        self.declared: dict[str, tuple[str, Path_]] = {}
        self.provided: set[str] = set()
        self.reads: list[_Access] = []
        self.writes: list[_Access] = []
        self.types: dict[str, tuple[str, str]] = {}

    def problem(self, path: Path_, message: str, hint: str | None = None, *, key: bool = False,
                reference: str = "invalid") -> None:
        self.v.problems.append(self.doc.problem(path, message, hint, key=key, reference=reference))

    # -- the whole file -----------------------------------------------------------------------------
    def check(self) -> None:
        mission = self.mf.mission
        for key, decl, path in _scope_decls(mission):
            self.declare(key, decl, path)
            if path[0] == "inputs" or decl.has_default:
                self.provided.add(key)
        if isinstance(mission, m.QueueMission):
            self.check_queue(mission)
        else:
            self.check_machine(mission, ())
        self.check_dataflow()
        self.mf.key_types = {k: t for k, (t, _) in self.types.items()}

    def declare(self, key: str, decl: m.KeyDecl, path: Path_) -> None:
        if decl.has_default and not matches(decl.default, decl.type):
            self.problem(path + ("default",), f"default of {key!r} is a {value_name(decl.default)}, "
                         f"but the key is declared {decl.type}", f"give a {decl.type} default or change the type",
                         reference="bad-default")
        if key in self.declared and self.declared[key][0] != decl.type:
            first_type, first_path = self.declared[key]
            mark = self.doc.where(first_path, key=True)
            self.problem(path, f"blackboard key {key!r} is declared {decl.type} here but {first_type} "
                         f"at line {mark.line}", "a key has one type in a scope", key=True,
                         reference="type-mismatch")
            return
        self.declared.setdefault(key, (decl.type, path))

    # -- machines -------------------------------------------------------------------------------------
    def check_machine(self, machine: m.Machine, path: Path_) -> None:
        names = list(machine.states)
        if path:  # an inline machine's own declarations join the scope
            for key, decl in machine.blackboard.items():
                self.declare(key, decl, path + ("blackboard", key))
                if decl.has_default:
                    self.provided.add(key)
        if machine.initial not in machine.states:
            self.problem(path + ("initial",), f"initial state {machine.initial!r} is not a state of this machine",
                         _near(machine.initial, names, "states"), reference="unknown-initial")
        for outcome in machine.success_outcomes or []:
            if outcome not in machine.outcomes:
                self.problem(path + ("success_outcomes",), f"success outcome {outcome!r} is not an outcome "
                             "of this machine", _near(outcome, machine.outcomes, "outcomes"),
                             reference="unknown-outcome")
        if not success_outcomes(machine):
            self.problem(path + ("outcomes",), "no outcome of this machine counts as success",
                         "add `succeeded` to `outcomes`, or list them in `success_outcomes:`",
                         reference="no-success")
        for outcome in machine.outcomes:
            if outcome in machine.states:
                self.problem(path + ("outcomes",), f"{outcome!r} is both a state and an outcome of the machine",
                             "rename the state", reference="ambiguous-target")
        self.actions(machine.on_entry, path + ("on_entry",))
        self.actions(machine.on_exit, path + ("on_exit",))
        targets = set(names) | set(machine.outcomes)
        edges: dict[str, set[str]] = {}
        for name, state in machine.states.items():
            spath = path + ("states", name)
            outcomes = self.state(state, spath, in_machine=True)
            if outcomes is not None:
                self.mf.outcomes[spath] = outcomes
            edges[name] = set(state.transitions.values())
            for outcome, target in state.transitions.items():
                if outcomes is not None and outcome not in outcomes:
                    self.problem(spath + ("transitions", outcome), f"state {name!r} has no outcome {outcome!r}",
                                 _near(outcome, outcomes, "outcomes of this state"), key=True,
                                 reference="unknown-outcome")
                if target not in targets:
                    self.problem(spath + ("transitions", outcome),
                                 f"transition {outcome!r} of state {name!r} goes to unknown state {target!r}",
                                 _near(target, sorted(targets), "states and outcomes"),
                                 reference="unknown-target")
            for outcome in outcomes or ():
                if outcome not in state.transitions and outcome in machine.outcomes:
                    edges[name].add(outcome)  # the runtime's rule: an unmapped machine outcome ends the machine
                elif outcome not in state.transitions:
                    self.problem(spath, f"outcome {outcome!r} of state {name!r} has no transition",
                                 f"add `{outcome}: <state or machine outcome>` under `transitions:` (an "
                                 "outcome named like one of the machine's outcomes needs none)",
                                 key=True, reference="missing-transition")
        seen = {machine.initial} if machine.initial in machine.states else set()
        todo = list(seen)
        while todo:
            for nxt in edges.get(todo.pop(), ()):
                if nxt in machine.states and nxt not in seen:
                    seen.add(nxt)
                    todo.append(nxt)
        if machine.initial in machine.states:
            for name in names:
                if name not in seen:
                    self.problem(path + ("states", name), f"state {name!r} is unreachable from the initial "
                                 f"state {machine.initial!r}", "add a transition to it, or remove it", key=True,
                                 reference="unreachable")

    # -- states -----------------------------------------------------------------------------------------
    def state(self, state: BaseModel, path: Path_, *, in_machine: bool) -> tuple[str, ...] | None:
        """Check one state; return its outcomes (None when they cannot be known)."""
        assert isinstance(state, m._StateBase)
        if not in_machine and state.transitions:
            self.problem(path + ("transitions",), "a child of a composite or decorator has no transitions",
                         "its outcome goes to its parent; put transitions on the composite", key=True,
                         reference="child-transitions")
        self.actions(state.on_entry, path + ("on_entry",))
        self.actions(state.on_exit, path + ("on_exit",))
        kind = m.kind_of(state)
        if isinstance(state, m.SkillState):
            cls = self.skill(state.skill, state.params, path, remap=state.remap)
            return tuple(cls.outcomes) if cls else None
        if isinstance(state, m.MachineState):
            self.check_machine(state.machine, path + ("machine",))
            return tuple(state.machine.outcomes)
        if isinstance(state, m.IncludeState):
            return self.include(state, path)
        if isinstance(state, m.ParallelState):
            n = len(state.parallel)
            for which in ("success", "failure"):
                value = getattr(state.policy, which)
                if isinstance(value, int) and value > n:
                    self.problem(path + ("policy", which), f"{which} policy {value} is more than the {n} "
                                 "children of this parallel", f"use a count from 1 to {n}, `one` or `all`",
                                 reference="bad-policy")
        names: set[str] = set()
        child_outcomes: tuple[str, ...] | None = None
        for step, child in m.children(state):
            cpath = path + (kind, step) if isinstance(step, int) else path + (step,)
            if isinstance(step, int):
                cname = child_name(child, step)
                if cname in names:
                    self.problem(cpath, f"two children of this {kind} are named {cname!r}",
                                 "give them distinct `name:`s", reference="duplicate-child")
                names.add(cname)
            child_outcomes = self.state(child, cpath, in_machine=False)
        return decorated_outcomes(state, child_outcomes)

    def actions(self, actions: list[m.Action], path: Path_) -> None:
        for i, action in enumerate(actions):
            self.skill(action.skill, action.params, path + (i,), remap={})

    def skill(self, name: str, params: dict[str, Any], path: Path_, *, remap: dict[str, str]) -> type[Skill] | None:
        cls = self.v.skills.get(name)
        if cls is None:
            self.problem(path + ("skill",), f"unknown skill {name!r}", _near(name, self.v.skills, "skills"),
                         reference="unknown-skill")
            return None
        self.mf.skills[path] = cls
        expressions = expression_params(cls)
        for pname in expressions & set(params):
            self.expression(params[pname], path + ("params", pname), f"parameter {pname!r} of skill {name!r}")
        params = {p: v for p, v in params.items() if p not in expressions}
        refs = {p: reference(v) for p, v in params.items() if reference(v)}
        nested = {p: nested_references(v) for p, v in params.items() if p not in refs and nested_references(v)}
        literal = {p: _unescape(v) for p, v in params.items() if p not in refs and p not in nested}
        for key, kpath in [(k, (p,)) for p, k in refs.items()] + [(k, (p,) + q) for p, ks in nested.items()
                                                                  for k, q in ks]:
            if not KEY.match(key):
                hint = (f"a parameter reads a whole key (`${key.split('.')[0]}`); read a field in a `check` "
                        "condition" if "." in key and KEY.match(key.split(".")[0]) else
                        "keys are letters, digits and `_`; write `$$` for a literal `$`")
                self.problem(path + ("params",) + kpath, f"{'$' + key!r} is not a blackboard reference", hint,
                             reference="bad-reference")
        fields = cls.Params.model_fields
        try:
            cls.Params.model_validate(literal)
        except ValidationError as exc:
            for error in exc.errors(include_url=False):
                loc = tuple(error["loc"])
                if loc and (loc[0] in refs or loc[0] in nested or loc[0] in expressions):
                    continue
                if not loc and (refs or nested or expressions & set(params)):
                    # A model-level rule ("exactly one of to/pose") may depend on a `$key` value
                    # that exists only at run time; the runtime applies it on entry.
                    continue
                ppath = path + ("params",) + loc
                if error["type"] == "missing":
                    self.problem(path + ("params",) if params else path + ("skill",),
                                 f"skill {name!r} needs parameter {'.'.join(map(str, loc))!r}",
                                 _param_hint(cls), reference="missing-param")
                elif error["type"] == "extra_forbidden":
                    self.problem(ppath, f"skill {name!r} has no parameter {loc[-1]!r}",
                                 _near(str(loc[-1]), fields, "parameters"), key=True, reference="unknown-param")
                else:
                    msg = str(error["msg"])
                    self.problem(ppath, f"parameter {'.'.join(map(str, loc))!r} of skill {name!r}: "
                                 f"{msg[0].lower() + msg[1:]}", _param_hint(cls), reference="bad-param")
        for param, key in refs.items():
            finfo = fields.get(param)
            if finfo is None:
                self.problem(path + ("params", param), f"skill {name!r} has no parameter {param!r}",
                             _near(param, fields, "parameters"), key=True, reference="unknown-param")
                continue
            if KEY.match(key):
                self.reads.append(_Access(key, annotation_names(finfo.annotation), path + ("params", param),
                                          f"parameter {param!r} of skill {name!r}"))
        for param, found in nested.items():
            for key, q in found:
                if not KEY.match(key):
                    continue
                self.reads.append(_Access(key, "any", path + ("params", param) + q,
                                          f"parameter {param!r} of skill {name!r}"))
        for port in remap:
            if port not in cls.inputs and port not in cls.outputs:
                self.problem(path + ("remap", port), f"skill {name!r} has no port {port!r}",
                             _near(port, list(cls.inputs) + list(cls.outputs), "ports"), key=True,
                             reference="unknown-port")
        for port, tp in cls.inputs.items():
            self.reads.append(_Access(remap.get(port, port), type_name(tp), path + (("remap", port) if port in remap
                                      else ("skill",)), f"input {port!r} of skill {name!r}"))
        for port, tp in cls.outputs.items():
            self.writes.append(_Access(remap.get(port, port), type_name(tp), path + (("remap", port) if port in remap
                                       else ("skill",)), f"output {port!r} of skill {name!r}"))
        for key, tp in dynamic_writes(cls, literal).items():
            self.writes.append(_Access(key, tp, path + ("params",), f"skill {name!r}"))
        return cls

    def expression(self, text: Any, path: Path_, what: str) -> None:
        """A condition parameter: compile it here (error at its column), record the keys it reads."""
        from engine.expr import ExprError, compile_expr

        if not isinstance(text, str):
            self.problem(path, f"{what}: must be a string expression, got {type(text).__name__}",
                         "write the condition as text, for example: \"$count > 2 and $found\"",
                         reference="bad-expression")
            return
        try:
            expr = compile_expr(text)
        except ExprError as exc:
            mark = self.doc.where(path)
            column = mark.column + (exc.column or 1) - 1 + (1 if self._quoted(path) else 0)
            self.v.problems.append(SourceProblem(self.doc.file, mark.line, column, f"{what}: {exc.message}",
                                                 exc.hint, "bad-expression"))
            return
        for key in expr.keys:
            self.reads.append(_Access(key, "any", path, what))

    def _quoted(self, path: Path_) -> bool:
        mark = self.doc.where(path)
        lines = self.doc.source_lines
        if 0 < mark.line <= len(lines):
            line = lines[mark.line - 1]
            return mark.column - 1 < len(line) and line[mark.column - 1] in "'\""
        return False

    def include(self, state: m.IncludeState, path: Path_) -> tuple[str, ...] | None:
        if Path(state.include).is_absolute():
            self.problem(path + ("include",), f"include path {state.include!r} is absolute",
                         "write it relative to this file, so the mission works from any checkout",
                         reference="include-absolute")
            return None
        target = (self.mf.path.parent / state.include)
        real = target.resolve()
        if real in self.stack:
            cycle = self.stack[self.stack.index(real):] + (real,)
            names = " -> ".join(_short(p, self.mf.path) for p in cycle)
            self.problem(path + ("include",), f"include cycle: {names}",
                         "a machine cannot include itself, directly or through other files",
                         reference="include-cycle")
            return None
        if not target.exists():
            self.problem(path + ("include",), f"included file {state.include!r} not found "
                         f"(looked for {target})", "paths are relative to the including file",
                         reference="include-missing")
            return None
        sub = self.v._file(target, display=_display(target), stack=self.stack)
        if sub is None:
            return None
        if sub.is_queue:
            self.problem(path + ("include",), f"{state.include!r} is a task-queue mission, not a machine",
                         "include machine files only", reference="include-queue")
            return None
        self.mf.includes[path] = sub
        inner = sub.mission
        ports = {**{k: ("input", d) for k, d in inner.inputs.items()},
                 **{k: ("output", d) for k, d in inner.outputs.items()}}
        for port, outer in state.remap.items():
            if port not in ports:
                self.problem(path + ("remap", port), f"{state.include!r} has no input or output {port!r}",
                             _near(port, ports, "inputs and outputs"), key=True, reference="unknown-port")
        given = state.with_
        for port, value in given.items():
            wpath = path + ("with", port)
            if port not in inner.inputs:
                self.problem(wpath, f"{state.include!r} has no input {port!r}", _near(port, inner.inputs, "inputs"),
                             key=True, reference="unknown-port")
                continue
            if port in state.remap:
                self.problem(wpath, f"input {port!r} is given both in `with` and in `remap`",
                             "give it a value, or remap it to a key, not both", key=True, reference="ambiguous-input")
                continue
            key = reference(value)
            decl = inner.inputs[port]
            if key is not None:
                if KEY.match(key):
                    self.reads.append(_Access(key, decl.type, wpath, f"input {port!r} of {state.include!r}"))
            elif not matches(value, decl.type):
                self.problem(wpath, f"input {port!r} of {state.include!r} is {decl.type}, but {value!r} is "
                             f"{value_name(value)}", reference="bad-arg")
        for port, decl in inner.inputs.items():
            if port in given or (decl.has_default and port not in state.remap):
                continue
            self.reads.append(_Access(state.remap.get(port, port), decl.type,
                                      path + (("remap", port) if port in state.remap else ("include",)),
                                      f"input {port!r} of {state.include!r}"))
        for port, decl in inner.outputs.items():
            self.writes.append(_Access(state.remap.get(port, port), decl.type,
                                       path + (("remap", port) if port in state.remap else ("include",)),
                                       f"output {port!r} of {state.include!r}"))
        assert isinstance(inner, m.MachineMission)
        return tuple(inner.outcomes)

    # -- task queues ---------------------------------------------------------------------------------------
    def check_queue(self, mission: m.QueueMission) -> None:
        folder = self.mf.path.parent / mission.tasks_dir
        ids: dict[str, int] = {}
        for i, task in enumerate(mission.tasks):
            tpath = ("tasks", i)
            tid = task.id or f"t{i + 1}"
            if tid in ids:
                self.problem(tpath + (("id",) if task.id else ()), f"task id {tid!r} is used twice (also task "
                             f"{ids[tid] + 1})", "ids name tasks in traces and the REPL; make them unique",
                             reference="duplicate-task-id")
            ids.setdefault(tid, i)
            target = folder / f"{task.kind}.yaml"
            if not target.exists():
                known = sorted(p.stem for p in folder.glob("*.yaml")) if folder.is_dir() else []
                self.problem(tpath + ("kind",), f"no machine for task kind {task.kind!r} (looked for {target})",
                             _near(task.kind, known, "task kinds"), reference="unknown-task")
                continue
            sub = self.mf.tasks.get(task.kind) or self.v._file(target, display=_display(target), stack=self.stack)
            if sub is None or sub.is_queue:
                continue
            self.mf.tasks[task.kind] = sub
            inputs = sub.mission.inputs
            for arg, value in task.args.items():
                if arg not in inputs:
                    self.problem(tpath + ("args", arg), f"task {task.kind!r} has no input {arg!r}",
                                 _near(arg, inputs, "inputs"), key=True, reference="unknown-arg")
                    continue
                key = reference(value)
                if key is not None:
                    self.reads.append(_Access(key, inputs[arg].type, tpath + ("args", arg),
                                              f"argument {arg!r} of task {task.kind!r}"))
                elif not matches(value, inputs[arg].type):
                    self.problem(tpath + ("args", arg), f"argument {arg!r} of task {task.kind!r} is a "
                                 f"{value_name(value)}, expected {inputs[arg].type}", reference="bad-arg")
            for name, decl in inputs.items():
                if name not in task.args and not decl.has_default:
                    self.problem(tpath, f"task {task.kind!r} needs argument {name!r}",
                                 f"add `{name}: ...` under `args:`", reference="missing-arg")

    # -- blackboard data flow ----------------------------------------------------------------------------
    def check_dataflow(self) -> None:
        written = set(self.provided) | {w.key for w in self.writes}
        known = sorted(set(self.declared) | written)
        types: dict[str, tuple[str, str]] = {k: (t, "declared") for k, (t, _) in self.declared.items()}
        self.types = types
        for w in self.writes:
            have = types.get(w.key)
            wtype = w.type if isinstance(w.type, str) else "any"
            if have is None:
                types[w.key] = (wtype, w.what)
            elif not compatible(wtype, have[0]):
                self.problem(w.path, f"port type mismatch: {w.what} writes {wtype} into {w.key!r}, "
                             f"which is {have[0]} ({have[1]})", "remap the port to a key of the same type",
                             reference="type-mismatch")
        for r in self.reads:
            if r.key not in written:
                self.problem(r.path, f"blackboard key {r.key!r} is read by {r.what} but nothing writes it",
                             _near(r.key, known, "keys") + "; or declare it under `blackboard:` with a default",
                             reference="unwritten-key")
                continue
            have = types.get(r.key)
            if have is not None and not compatible(have[0], r.type):
                want = r.type if isinstance(r.type, str) else " or ".join(sorted(r.type))
                self.problem(r.path, f"port type mismatch: {r.what} expects {want}, but {r.key!r} is "
                             f"{have[0]} ({have[1]})", "remap to a key of the expected type",
                             reference="type-mismatch")
        for key in self.mf.mission.outputs:
            if key not in written:
                self.problem(("outputs", key), f"output {key!r} is never written", "give it a default, or "
                             "write it from a state", key=True, reference="unwritten-output")


def expression_params(cls: type[Skill]) -> set[str]:
    """Parameters of a skill that hold an :mod:`engine.expr` condition, not a value or a reference.

    A skill declares them as ``expression_params = ("condition",)``; the built-in ``check``
    skill is known here (its ``condition`` reads ``$keys`` inside the text).
    """
    declared = getattr(cls, "expression_params", None)
    if declared is not None:
        return set(declared)
    if cls.name == "check" and cls.__module__ == "engine.builtin_skills":
        return {"condition"}
    return set()


def dynamic_writes(cls: type[Skill], literal: dict[str, Any]) -> dict[str, str]:
    """Blackboard keys a skill writes that depend on its parameters (``set``'s ``key``).

    A skill can declare them with a classmethod ``dynamic_outputs(params: dict) -> {key: type}``;
    the built-in ``set`` skill is known here: it writes ``key`` with the type of ``value``.
    """
    hook = getattr(cls, "dynamic_outputs", None)
    if callable(hook):
        try:
            return {k: type_name(t) for k, t in hook(literal).items()}
        except Exception:  # noqa: BLE001 - a bad literal is already reported by Params
            return {}
    if cls.name == "set" and cls.__module__ == "engine.builtin_skills":
        key = literal.get("key")
        if isinstance(key, str):
            return {key: value_name(literal["value"]) if "value" in literal else "any"}
    return {}


def decorated_outcomes(state: BaseModel, child: tuple[str, ...] | None) -> tuple[str, ...] | None:
    """The outcomes of a composite or decorator, as the runtime's nodes define them.

    Composites and ``invert`` end in succeeded/failed; ``retry`` and ``repeat`` pass their child's
    outcome through; ``timeout`` adds ``timeout``; ``force_outcome`` has just its outcome.
    """
    if isinstance(state, m.InvertState) or m.kind_of(state) in m.COMPOSITES:
        return COMPOSITE_OUTCOMES
    if isinstance(state, m.ForceOutcomeState):
        return (state.outcome,)
    if child is None:
        return None
    if isinstance(state, m.TimeoutState):
        return child if TIMEOUT in child else child + (TIMEOUT,)
    return child


def decorated_name(child: BaseModel) -> str:
    """The name of a decorator's child: its ``name:``, else its skill, file stem or kind."""
    explicit = getattr(child, "name", None)
    if explicit:
        return explicit
    if isinstance(child, m.SkillState):
        return child.skill
    if isinstance(child, m.IncludeState):
        return Path(child.include).stem
    return m.kind_of(child)


def _unescape(value: Any) -> Any:
    if isinstance(value, str) and value.startswith("$$"):
        return value[1:]
    if isinstance(value, dict):
        return {k: _unescape(v) for k, v in value.items()}
    if isinstance(value, list):
        return [_unescape(v) for v in value]
    return value


def child_name(child: BaseModel, index: int) -> str:
    """The name of a composite's child: its ``name:``, else its skill or kind, with its index."""
    explicit = getattr(child, "name", None)
    if explicit:
        return explicit
    if isinstance(child, m.SkillState):
        return f"{child.skill}_{index}"
    if isinstance(child, m.IncludeState):
        return f"{Path(child.include).stem}_{index}"
    return f"{m.kind_of(child)}_{index}"


def _near(word: str, known: Any, what: str) -> str:
    known = sorted(str(k) for k in known)
    near = did_you_mean(str(word), known)
    listing = ", ".join(known) if len(known) <= 12 else ", ".join(known[:12]) + ", ..."
    if near:
        return f"did you mean {' or '.join(repr(n) for n in near)}? known {what}: {listing}"
    return f"known {what}: {listing}" if known else f"no {what} known"


def _param_hint(cls: type[Skill]) -> str:
    parts = []
    for pname, finfo in cls.Params.model_fields.items():
        tp = " or ".join(sorted(annotation_names(finfo.annotation)))
        parts.append(f"{pname}: {tp}" + ("" if finfo.is_required() else f" = {finfo.default!r}"))
    return f"{cls.name} takes {{{', '.join(parts)}}}" if parts else f"{cls.name} takes no parameters"


def _short(path: Path, relative_to: Path) -> str:
    try:
        return str(path.relative_to(relative_to.parent.resolve()))
    except ValueError:
        return path.name


def _display(path: Path) -> str:
    try:
        return str(path.resolve().relative_to(Path.cwd()))
    except ValueError:
        return str(path)


def validate(paths: list[str | Path] | str | Path, skills: dict[str, type[Skill]] | None = None) -> list[MissionFile]:
    """Validate one or more files with one validator; raise :class:`SourceErrors` listing every problem."""
    if isinstance(paths, str | Path):
        paths = [paths]
    v = Validator(skills)
    files = []
    for p in paths:
        found = v._file(Path(p), display=str(p), stack=())
        if found is not None:
            files.append(found)
    if v.problems:
        raise SourceErrors(v.problems)
    return files
