"""Behaviour-tree composites: Sequence, Fallback, Parallel.

You rarely need a new composite: these three, the decorators and state machines (which
express any "go to that state when this happens" flow) cover the patterns of RoboCup@Home
missions. Write a skill instead when the logic is about the world, not about control flow.

A child counts as *succeeded* when its outcome is in that child's ``success_outcomes``, and as
*failed* otherwise; composites themselves end in ``succeeded`` or ``failed``.

Memory vs reactive (the surprise behind py_trees #329 and BT.CPP #488, stated exactly):

**Sequence(memory=True)** (BT.CPP ``SequenceWithMemory``, py_trees ``memory=True``): on
entry starts at the first child. On each tick it resumes at the child that returned RUNNING
last tick; children that already succeeded are *not* ticked again during this activation.
Succeeds when the last child succeeds; fails at the first child that fails.

**Sequence(memory=False)**, reactive (BT.CPP ``ReactiveSequence``): every tick starts again at
the first child, so earlier children act as conditions re-checked each tick. If an earlier child
now returns RUNNING or fails while a later child was RUNNING, that later child is halted
before the sequence returns.

**Fallback(memory=True)** (a selector with memory): resumes at the running child; children that
already failed are not re-ticked. Succeeds at the first child that succeeds; fails when all fail.

**Fallback(memory=False)**, reactive (BT.CPP ``ReactiveFallback``, py_trees' priority
selector): every tick starts at the first child, so a higher-priority child that now succeeds or
runs preempts (halts) a lower-priority child that was RUNNING.

**Parallel(success=S, failure=F, memory=True)**: ticks every child each tick, in order. With
memory (BT.CPP ``ParallelNode``, py_trees ``synchronise=True``) a child that finished keeps its
result and is not ticked again during this activation; reactive (``memory=False``) re-ticks
finished children every tick, re-entering them, and counts only this tick's results. ``S`` and
``F`` are ``"all"``, ``"one"`` or a count N. It succeeds once S children succeeded; it fails
once F children failed or once S successes can no longer be reached; the success test is made
first. ``S`` may instead name children (py_trees' ``SuccessOnSelected``): it succeeds when
those all succeeded, whatever the others are still doing, and fails if one of them fails (or
by the failure policy, which still counts every child). When it ends,
every child still RUNNING is halted. The per-body-part machines of the paper (base, arm, head)
are a ``Parallel`` of machines; ``success=["base"]`` ends the task when the base machine arrives
and halts the head machine that was tracking the operator.

Halting a composite halts its RUNNING children (each halts its own descendants first), so
halting runs deepest first and every running skill gets ``terminate(HALTED)`` exactly once.
Composites reached on a re-tick after finishing are entered afresh.
"""

from __future__ import annotations

from collections.abc import Sequence as Seq

from engine.blackboard import Blackboard
from engine.errors import HomebotError
from engine.node import Node, Runtime
from engine.skill import FAILED, RUNNING, SUCCEEDED


class Composite(Node):
    """A node with an ordered list of children, all of whose names are distinct."""

    __slots__ = ("_children", "memory", "_i")

    kind = "composite"

    def __init__(self, name: str, children: Seq[Node], *, memory: bool = True) -> None:
        super().__init__(name, (SUCCEEDED, FAILED))
        if not children:
            raise HomebotError(f"{self.kind} {name!r} has no children", hint="give it at least one child")
        seen: set[str] = set()
        for c in children:
            if not isinstance(c, Node):
                raise HomebotError(f"{self.kind} {name!r}: child {c!r} is not a node")
            if c.name in seen:
                raise HomebotError(f"{self.kind} {name!r} has two children named {c.name!r}", hint="child names must be unique")
            seen.add(c.name)
        self._children: tuple[Node, ...] = tuple(children)
        self.memory = memory
        self._i = 0

    @property
    def children(self) -> tuple[Node, ...]:
        return self._children

    def _setup(self, rt: Runtime, scope: Blackboard) -> None:
        for c in self._children:
            c.setup(rt, self.path, scope)

    def _enter(self) -> None:
        self._i = 0

    def _halt(self) -> None:
        for c in self._children:
            c.halt()


class Sequence(Composite):
    """Tick children in order until one fails or runs; succeed when all succeeded."""

    __slots__ = ()
    kind = "sequence"

    def _update(self) -> str:
        children = self._children
        n = len(children)
        if self.memory:
            i = self._i
            while i < n:
                c = children[i]
                s = c.tick()
                if s == RUNNING:
                    self._i = i
                    return RUNNING
                if s not in c.success_outcomes:
                    self._i = i
                    return FAILED
                i += 1
            self._i = i
            return SUCCEEDED
        prev = self._i
        for i in range(n):
            c = children[i]
            s = c.tick()
            if s == RUNNING or s not in c.success_outcomes:
                if prev > i:
                    children[prev].halt()
                self._i = i
                return RUNNING if s == RUNNING else FAILED
        self._i = n
        return SUCCEEDED


class Fallback(Composite):
    """Tick children in order until one succeeds or runs; fail when all failed (a selector)."""

    __slots__ = ()
    kind = "fallback"

    def _update(self) -> str:
        children = self._children
        n = len(children)
        if self.memory:
            i = self._i
            while i < n:
                c = children[i]
                s = c.tick()
                if s == RUNNING:
                    self._i = i
                    return RUNNING
                if s in c.success_outcomes:
                    self._i = i
                    return SUCCEEDED
                i += 1
            self._i = i
            return FAILED
        prev = self._i
        for i in range(n):
            c = children[i]
            s = c.tick()
            if s == RUNNING or s in c.success_outcomes:
                if prev > i:
                    children[prev].halt()
                self._i = i
                return RUNNING if s == RUNNING else SUCCEEDED
        self._i = n
        return FAILED


def _threshold(value: str | int, n: int, what: str, name: str) -> int:
    if value == "all":
        return n
    if value == "one":
        return 1
    if isinstance(value, int) and not isinstance(value, bool) and 1 <= value <= n:
        return value
    raise HomebotError(
        f"parallel {name!r}: {what} policy {value!r} is not 'all', 'one' or a count from 1 to {n}",
        hint="e.g. success: all, failure: one",
    )


class Parallel(Composite):
    """Tick all children every tick; finish by the success and failure policies.

    Args:
        success: ``"all"`` (default), ``"one"``, N, or a list of child names that must succeed.
        failure: ``"one"`` (default), ``"all"`` or N: how many failures make it fail.
        memory: keep finished children's results (default) or re-tick them (reactive).
    """

    __slots__ = ("success_policy", "failure_policy", "_need_s", "_need_f", "_results", "_selected")
    kind = "parallel"

    def __init__(
        self,
        name: str,
        children: Seq[Node],
        *,
        success: str | int | Seq[str] = "all",
        failure: str | int = "one",
        memory: bool = True,
    ) -> None:
        super().__init__(name, children, memory=memory)
        n = len(self._children)
        self.success_policy = success
        self.failure_policy = failure
        self._selected: tuple[int, ...] = ()
        if isinstance(success, (list, tuple)):
            names = [c.name for c in self._children]
            unknown = [x for x in success if x not in names]
            if not success or unknown:
                raise HomebotError(
                    f"parallel {name!r}: success policy names {unknown or 'no'} children",
                    hint=f"name some of its children: {', '.join(names)}",
                )
            self._selected = tuple(names.index(x) for x in success)
            self._need_s = n + 1  # the count test never fires; the selected test decides
        else:
            self._need_s = _threshold(success, n, "success", name)
        self._need_f = _threshold(failure, n, "failure", name)
        self._results: list[bool | None] = [None] * n

    def _enter(self) -> None:
        self._results = [None] * len(self._children)

    def _update(self) -> str:
        res = self._results
        memory = self.memory
        ns = nf = 0
        for i, c in enumerate(self._children):
            r = res[i]
            if r is None or not memory:
                s = c.tick()
                if s == RUNNING:
                    res[i] = None
                    continue
                r = res[i] = s in c.success_outcomes
            if r:
                ns += 1
            else:
                nf += 1
        if self._selected:
            picked = [res[i] for i in self._selected]
            if all(r is True for r in picked):
                self._halt()
                return SUCCEEDED
            if any(r is False for r in picked) or nf >= self._need_f:
                self._halt()
                return FAILED
            return RUNNING
        if ns >= self._need_s:
            self._halt()
            return SUCCEEDED
        running = len(res) - ns - nf
        if nf >= self._need_f or ns + running < self._need_s:
            self._halt()
            return FAILED
        return RUNNING
