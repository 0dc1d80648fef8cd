"""Behaviour-tree decorators: one child, one small rule each.

``Retry(child, retries=n)``      on a failure outcome, enter the child again on the next tick,
                                 up to ``n`` more times (n + 1 attempts in all); then pass the
                                 child's last failure outcome on. Success passes through.
``Timeout(child, seconds=s)``    ends with ``timeout`` once the runner clock has advanced ``s``
                                 seconds since entry, halting the child; checked before each tick
                                 of the child, so a child that finishes on the deadline tick does
                                 not get that tick. Reads only the runner's clock.
``Repeat(child, times=n)``       run the child to success ``n`` times in a row (``-1``: forever),
                                 re-entering it on the next tick each time; a failure outcome
                                 ends the repeat with that outcome.
``Invert(child)``                success becomes ``failed``, failure becomes ``succeeded``.
``ForceOutcome(child, outcome)`` whatever the child ends with, end with ``outcome``
                                 (force success / force failure).

Decorators keep the child's outcome names where that is meaningful (Retry, Timeout, Repeat), so
a machine can still branch on ``no_valid_path`` after a Retry. Halting a decorator halts its
child first. Retry and Repeat wait one tick between attempts, so a child that fails instantly
cannot spin a tick forever.
"""

from __future__ import annotations

from engine.blackboard import Blackboard
from engine.errors import HomebotError
from engine.node import Node, Runtime
from engine.skill import FAILED, RUNNING, SUCCEEDED

TIMEOUT = "timeout"
"""The outcome of a :class:`Timeout` whose deadline passed."""


class Decorator(Node):
    """A node with one child."""

    __slots__ = ("child",)
    kind = "decorator"

    def __init__(self, name: str, child: Node, outcomes: tuple[str, ...] | None = None, success_outcomes=None) -> None:
        if not isinstance(child, Node):
            raise HomebotError(f"{self.kind} {name!r}: child {child!r} is not a node")
        if outcomes is None:
            outcomes, success_outcomes = child.outcomes, tuple(o for o in child.outcomes if o in child.success_outcomes)
        super().__init__(name, outcomes, success_outcomes)
        self.child = child

    @property
    def children(self) -> tuple[Node, ...]:
        return (self.child,)

    def _setup(self, rt: Runtime, scope: Blackboard) -> None:
        self.child.setup(rt, self.path, scope)

    def _halt(self) -> None:
        self.child.halt()


class Retry(Decorator):
    """Retry a failing child up to ``retries`` more times."""

    __slots__ = ("retries", "_left")
    kind = "retry"

    def __init__(self, name: str, child: Node, retries: int) -> None:
        if not isinstance(retries, int) or retries < 0:
            raise HomebotError(f"retry {name!r}: retries must be an integer >= 0, got {retries!r}")
        super().__init__(name, child)
        self.retries = retries
        self._left = retries

    def _enter(self) -> None:
        self._left = self.retries

    def _update(self) -> str:
        c = self.child
        s = c.tick()
        if s == RUNNING or s in c.success_outcomes:
            return s
        if self._left > 0:
            self._left -= 1
            return RUNNING
        return s


class Timeout(Decorator):
    """End with ``timeout`` (halting the child) once ``seconds`` of runner time have passed."""

    __slots__ = ("seconds", "_deadline", "_clock")
    kind = "timeout"

    def __init__(self, name: str, child: Node, seconds: float) -> None:
        if not isinstance(seconds, (int, float)) or isinstance(seconds, bool) or seconds < 0:
            raise HomebotError(f"timeout {name!r}: seconds must be a number >= 0, got {seconds!r}")
        outs = child.outcomes if TIMEOUT in child.outcomes else child.outcomes + (TIMEOUT,)
        super().__init__(name, child, outs, tuple(o for o in child.outcomes if o in child.success_outcomes))
        self.seconds = float(seconds)
        self._deadline = 0.0
        self._clock = None

    def _setup(self, rt: Runtime, scope: Blackboard) -> None:
        self._clock = rt.clock
        super()._setup(rt, scope)

    def _enter(self) -> None:
        self._deadline = self._clock.now() + self.seconds - 1e-9  # type: ignore[union-attr]

    def _update(self) -> str:
        if self._clock.now() >= self._deadline:  # type: ignore[union-attr]
            self.child.halt()
            return TIMEOUT
        return self.child.tick()


class Repeat(Decorator):
    """Run the child to success ``times`` times (``-1``: until it fails or is halted)."""

    __slots__ = ("times", "_done")
    kind = "repeat"

    def __init__(self, name: str, child: Node, times: int) -> None:
        if not isinstance(times, int) or isinstance(times, bool) or (times < 1 and times != -1):
            raise HomebotError(f"repeat {name!r}: times must be an integer >= 1 or -1 (forever), got {times!r}")
        super().__init__(name, child)
        self.times = times
        self._done = 0

    def _enter(self) -> None:
        self._done = 0

    def _update(self) -> str:
        c = self.child
        s = c.tick()
        if s == RUNNING or s not in c.success_outcomes:
            return s
        self._done += 1
        if self._done == self.times:
            return s
        return RUNNING


class Invert(Decorator):
    """Swap success and failure."""

    __slots__ = ()
    kind = "invert"

    def __init__(self, name: str, child: Node) -> None:
        super().__init__(name, child, (SUCCEEDED, FAILED), (SUCCEEDED,))

    def _update(self) -> str:
        c = self.child
        s = c.tick()
        if s == RUNNING:
            return s
        return FAILED if s in c.success_outcomes else SUCCEEDED


class ForceOutcome(Decorator):
    """End with ``outcome`` whatever the child ended with.

    Args:
        outcome: the outcome to report (``succeeded`` forces success, ``failed`` failure).
        success: whether composites count it as success (default: ``outcome == "succeeded"``).
    """

    __slots__ = ("outcome",)
    kind = "force"

    def __init__(self, name: str, child: Node, outcome: str = SUCCEEDED, success: bool | None = None) -> None:
        if success is None:
            success = outcome == SUCCEEDED
        super().__init__(name, child, (outcome,), (outcome,) if success else ())
        self.outcome = outcome

    def _update(self) -> str:
        s = self.child.tick()
        return RUNNING if s == RUNNING else self.outcome
