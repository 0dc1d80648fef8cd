"""Hierarchical state machines: the paper's task machines, with states that are skills, nested
machines or behaviour-tree composites.

A :class:`StateMachine` is a node. Each :class:`State` wraps a node and maps that node's
outcomes to the next state's name or to one of the machine's own ``outcomes``. An outcome of a
state without an explicit transition goes where the state's catch-all ``else`` says; without
one, an outcome that is also an outcome of the machine ends the machine with it; any other
unmapped outcome is refused when the machine is built.

Ticking. On entry the machine clears its scope, writes its ``defaults``, runs its
``on_entry`` actions and enters ``initial``. Inputs are bound before outputs are initialised: an
output whose port reaches the same parent key as an input (an include's ``with: {object: $found}``
beside ``remap: {it: found}``) keeps the input's value instead of being reset to its default,
which would erase the input before the machine could read it; only when that key holds nothing
yet is the output's default written. Each tick it ticks the current state; when the state
ends, its ``on_exit`` actions run, the transition is taken and the next state's ``on_entry`` actions
run, and the next state is ticked *in the same tick* (run to completion, as SMACH does), until a
state returns RUNNING, the machine reaches one of its outcomes, or ``max_steps`` transitions
were taken this tick (default: the number of states, so a loop of instant states yields to the
runner instead of spinning forever; it resumes on the next tick).

Actions (``on_entry``/``on_exit`` of the machine and of each state) are nodes that must finish in
a single tick: ``set``, ``log``, ``say`` skills. Their outcomes are not used (an action cannot
change where the machine goes; make it a state if it should). One that returns RUNNING is halted
and reported as an error. A state's ``on_exit`` also runs when the machine is halted while in
that state.

Blackboard. The machine owns a scope (:mod:`engine.blackboard`): ``inputs`` and ``outputs`` are
its ports, remapped to parent keys by ``remap`` (child key -> parent key; identity if absent);
``types`` declares the types of keys (ports included) checked on every write; ``defaults`` are
written on each entry.

Concurrent machines for body parts (the paper's base, arm and head FSMs) are a
:class:`engine.bt.Parallel` whose children are machines.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

from engine.blackboard import Blackboard
from engine.errors import HomebotError
from engine.node import Node, Runtime, SkillError
from engine.skill import RUNNING, SUCCEEDED


ELSE = "else"
"""The catch-all transition: ``{succeeded: next, else: failed}`` sends every outcome without a
transition of its own to ``failed`` (before the implicit rule that an outcome named like a
machine outcome ends the machine with it: an explicit ``else`` wins)."""


@dataclass
class State:
    """One state of a machine.

    Args:
        node: what runs in the state (skill node, machine, composite, decorator).
        transitions: outcome of ``node`` -> next state name or machine outcome.
        on_entry: instant action nodes run when the state is entered.
        on_exit: instant action nodes run when the state is left (also when halted).
    """

    node: Node
    transitions: Mapping[str, str] = field(default_factory=dict)
    on_entry: Sequence[Node] = ()
    on_exit: Sequence[Node] = ()

    @property
    def name(self) -> str:
        return self.node.name


class _Slot:
    """A state compiled for the hot loop: the node, its bound ``tick`` and its transition table
    (outcome -> next ``_Slot`` or a machine outcome string)."""

    __slots__ = ("node", "tick", "table", "on_entry", "on_exit", "name")

    def __init__(self, state: State) -> None:
        self.node = state.node
        self.tick = state.node.tick
        self.name = state.node.name
        self.table: dict[str, Any] = {}
        self.on_entry = tuple(state.on_entry)
        self.on_exit = tuple(state.on_exit)


class StateMachine(Node):
    """A hierarchical finite state machine.

    Args:
        name: the machine's name (a path segment).
        states: the states, in order (their node names are the state names).
        initial: the initial state's name (default: the first state).
        outcomes: the machine's own outcomes (default ``("succeeded", "failed")``).
        success_outcomes: those composites count as success (default ``succeeded`` if declared).
        inputs, outputs: port keys with their types (``{"target": str}``).
        remap: child key -> parent key for ports (identity when a port is absent here).
        types: declared types of the machine's own keys.
        defaults: values written into the scope on each entry.
        on_entry, on_exit: instant action nodes run when the machine is entered / left.
        max_steps: transitions allowed per tick (default: number of states).
    """

    __slots__ = (
        "states", "initial", "inputs", "outputs", "remap", "types", "defaults", "on_entry", "on_exit",
        "max_steps", "_slots", "_cur", "scope", "_init_slot", "_in_state", "_bound",
    )
    kind = "machine"

    def __init__(
        self,
        name: str,
        states: Sequence[State],
        *,
        initial: str | None = None,
        outcomes: Sequence[str] = (SUCCEEDED, "failed"),
        success_outcomes: Sequence[str] | None = None,
        inputs: Mapping[str, Any] | None = None,
        outputs: Mapping[str, Any] | None = None,
        remap: Mapping[str, str] | None = None,
        types: Mapping[str, Any] | None = None,
        defaults: Mapping[str, Any] | None = None,
        on_entry: Sequence[Node] = (),
        on_exit: Sequence[Node] = (),
        max_steps: int | None = None,
    ) -> None:
        super().__init__(name, tuple(outcomes), success_outcomes)
        if not states:
            raise HomebotError(f"machine {name!r} has no states", hint="give it at least one state")
        self.states: tuple[State, ...] = tuple(states)
        slots: dict[str, _Slot] = {}
        for st in self.states:
            if st.name in slots:
                raise HomebotError(f"machine {name!r} has two states named {st.name!r}")
            if st.name in self.outcomes:
                raise HomebotError(
                    f"machine {name!r}: state {st.name!r} has the name of one of the machine's outcomes",
                    hint="rename the state or the outcome, so a transition target is unambiguous",
                )
            slots[st.name] = _Slot(st)
        for st in self.states:
            slot = slots[st.name]
            for outcome in st.node.outcomes:
                target = st.transitions.get(outcome, st.transitions.get(ELSE))
                if target is None:
                    if outcome in self.outcomes:
                        slot.table[outcome] = outcome
                        continue
                    raise HomebotError(
                        f"machine {name!r}: outcome {outcome!r} of state {st.name!r} has no transition",
                        hint=f"map it to a state ({', '.join(slots)}) or a machine outcome ({', '.join(self.outcomes)})",
                    )
                if target in slots:
                    slot.table[outcome] = slots[target]
                elif target in self.outcomes:
                    slot.table[outcome] = target
                else:
                    raise HomebotError(
                        f"machine {name!r}: state {st.name!r} transitions on {outcome!r} to unknown {target!r}",
                        hint=f"states: {', '.join(slots)}; outcomes: {', '.join(self.outcomes)}",
                    )
            extra = set(st.transitions) - set(st.node.outcomes) - {ELSE}
            if extra:
                raise HomebotError(
                    f"machine {name!r}: state {st.name!r} has transitions for {sorted(extra)}, which it never returns",
                    hint=f"its outcomes: {', '.join(st.node.outcomes)}",
                )
        initial = initial or self.states[0].name
        if initial not in slots:
            raise HomebotError(f"machine {name!r}: initial state {initial!r} is not one of its states", hint=f"states: {', '.join(slots)}")
        self.initial = initial
        self._slots = slots
        self._init_slot = slots[initial]
        self._cur: _Slot | None = None
        self._in_state = False  # the current state was entered (its on_entry ran), not yet left
        self.inputs = dict(inputs or {})
        self.outputs = dict(outputs or {})
        self.remap = dict(remap or {})
        bad = set(self.remap) - set(self.inputs) - set(self.outputs)
        if bad:
            raise HomebotError(f"machine {name!r}: remap of {sorted(bad)}, which are not inputs or outputs", hint="declare them as ports")
        self.types = dict(types or {})
        self.defaults = dict(defaults or {})
        # outputs whose parent key is also an input's: their default must not overwrite the input
        input_keys = {self.remap.get(k, k) for k in self.inputs}
        self._bound = frozenset(k for k in self.outputs if k in self.defaults and self.remap.get(k, k) in input_keys)
        self.on_entry = tuple(on_entry)
        self.on_exit = tuple(on_exit)
        self.max_steps = max_steps if max_steps is not None else len(self.states)
        if self.max_steps < 1:
            raise HomebotError(f"machine {name!r}: max_steps must be >= 1")
        self.scope: Blackboard | None = None

    # -- structure ---------------------------------------------------------------------------
    @property
    def children(self) -> tuple[Node, ...]:
        return tuple(st.node for st in self.states)

    @property
    def current(self) -> str | None:
        """The name of the current state (``None`` when not running)."""
        return self._cur.name if self._cur is not None and self.status == RUNNING else None

    def _setup(self, rt: Runtime, scope: Blackboard) -> None:
        ports = {k: self.remap.get(k, k) for k in (*self.inputs, *self.outputs)}
        types = dict(self.types)
        self.scope = scope.child(self.path, remap=ports, types=types)
        # a port's declared type is checked where it is stored: declare it there if unset
        for k, typ in (*self.inputs.items(), *self.outputs.items()):
            if typ is not None and scope.declared(ports[k]) is None:
                scope.declare(ports[k], typ)
        for i, a in enumerate(self.on_entry):
            a.setup(rt, self.path + "/on_entry", self.scope)
        for i, a in enumerate(self.on_exit):
            a.setup(rt, self.path + "/on_exit", self.scope)
        for st in self.states:
            st.node.setup(rt, self.path, self.scope)
            for a in st.on_entry:
                a.setup(rt, f"{self.path}/{st.name}/on_entry", self.scope)
            for a in st.on_exit:
                a.setup(rt, f"{self.path}/{st.name}/on_exit", self.scope)

    # -- actions -----------------------------------------------------------------------------
    def _act(self, actions: tuple[Node, ...]) -> None:
        for a in actions:
            if a.tick() == RUNNING:
                a.halt()
                raise SkillError(
                    f"action {a.path!r} did not finish in one tick",
                    hint="on_entry/on_exit take instant actions (set, log, say); make a long action a state",
                )

    # -- lifecycle ---------------------------------------------------------------------------
    def _enter(self) -> None:
        scope = self.scope
        scope.clear_local()  # type: ignore[union-attr]
        bound = self._bound
        for k, v in self.defaults.items():
            if bound and k in bound and k in scope:  # type: ignore[operator]
                continue  # the key is also an input's, already bound: it keeps the input's value
            scope.set(k, v)  # type: ignore[union-attr]
        if self.on_entry:
            self._act(self.on_entry)
        self._cur = self._init_slot
        self._in_state = True
        if self._cur.on_entry:
            self._act(self._cur.on_entry)

    def _update(self) -> str:
        cur = self._cur
        steps = self.max_steps
        while True:
            s = cur.tick()  # type: ignore[union-attr]
            if s == RUNNING:
                return RUNNING
            self._in_state = False
            if cur.on_exit:  # type: ignore[union-attr]
                self._act(cur.on_exit)  # type: ignore[union-attr]
            target = cur.table.get(s)  # type: ignore[union-attr]
            if target is None:
                raise SkillError(f"machine {self.path!r}: state {cur.name!r} ended with {s!r}, which has no transition")  # type: ignore[union-attr]
            if target.__class__ is str:
                return target
            self._cur = cur = target
            self._in_state = True
            if cur.on_entry:
                self._act(cur.on_entry)
            steps -= 1
            if steps == 0:
                return RUNNING

    def _finish(self, outcome: str) -> None:
        if self.on_exit:
            self._act(self.on_exit)

    def _halt(self) -> None:
        cur = self._cur
        if cur is not None:
            cur.node.halt()
            if self._in_state:  # entered - even if its node has not been ticked yet - so leave it
                self._in_state = False
                if cur.on_exit:
                    self._act(cur.on_exit)
        if self.on_exit:
            self._act(self.on_exit)
