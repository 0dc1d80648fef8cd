"""The runner: owns the clock, ticks the root, steps the backend. Cooperative; never blocks.

One tick of :meth:`Runner.step`:

1. apply commands that arrived from other threads (``cancel``) - at the tick boundary only, so a
   run is a deterministic function of its seed and of *when* (which tick) commands arrive;
2. ``tracer.begin_tick(tick, clock.now())`` and ``root.tick()``;
3. ``backend.step(clock.period)`` - the simulation advances only here, by exactly one period;
4. ``clock.advance()``, hooks are called with a :class:`TickInfo` (tick, time, status, the
   active state paths, the task queue if the root is one), the tick's trace lines are flushed.

:meth:`Runner.run` repeats this until the root finishes, ``max_ticks`` or ``max_time`` is reached,
or :meth:`Runner.cancel` was called; in the last three cases the root is halted, so every
running skill cleans up (a Ctrl-C also halts the tree, ends the trace with reason
``interrupted`` and is re-raised for the CLI). An exception from a skill halts the tree, writes ``error`` and
``end`` lines, closes the trace and propagates (a :class:`engine.errors.HomebotError` naming
the state path). With ``realtime=True`` the runner sleeps between ticks to keep pace with the
wall clock (for a GUI or a real robot); the ticks themselves never sleep.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from engine.blackboard import Blackboard
from engine.clock import SimClock
from engine.node import Node, Runtime, active_paths
from engine.skill import HALTED, RUNNING
from engine.trace import NULL_TRACER


@dataclass(frozen=True)
class TickInfo:
    """What a live-view hook receives after each tick."""

    tick: int
    t: float
    status: str
    active: list[str]
    queue: Any = None
    """The :class:`engine.task_queue.TaskQueue` when the root is one (read its ``snapshot()``)."""


@dataclass
class RunResult:
    """How a run ended.

    ``outcome`` is the root's outcome, or ``halted`` when a limit or a cancel stopped it;
    ``reason`` is one of finished, max_ticks, max_time, cancelled (or the reason given to
    :meth:`Runner.cancel`), interrupted, error.
    """

    outcome: str
    reason: str
    ticks: int
    time: float
    succeeded: bool
    blackboard: dict[str, Any] = field(default_factory=dict)


Hook = Callable[[TickInfo], None]


class Runner:
    """Runs one tree.

    Args:
        root: the node to run (a machine, a composite, a task queue...).
        backend: an object with ``.robot``, ``.step(dt)``, ``.close()``, ``.world_path``
            (the backend contract), or ``None`` for no backend at all.
        clock: default :class:`engine.clock.SimClock` (0.05 s per tick).
        tracer: a :class:`engine.trace.Tracer`, default tracing off.
        blackboard: the global scope (default: a fresh one).
        max_ticks, max_time: stop conditions (time on the runner clock).
        realtime: pace ticks to the wall clock.
        meta: extra fields for the trace's ``start`` line (``seed``, ``mission``...); must be
            deterministic values.
        hooks: callables receiving a :class:`TickInfo` after each tick.
        log: callable ``(path, message)`` receiving skill log lines as they happen.
    """

    def __init__(
        self,
        root: Node,
        *,
        backend: Any = None,
        clock: Any = None,
        tracer: Any = None,
        blackboard: Blackboard | None = None,
        max_ticks: int | None = None,
        max_time: float | None = None,
        realtime: bool = False,
        meta: dict[str, Any] | None = None,
        hooks: list[Hook] | tuple[Hook, ...] = (),
        log: Callable[[str, str], None] | None = None,
    ) -> None:
        self.root = root
        self.backend = backend
        self.clock = clock if clock is not None else SimClock()
        self.tracer = tracer if tracer is not None else NULL_TRACER
        self.blackboard = blackboard if blackboard is not None else Blackboard()
        self.max_ticks = max_ticks
        self.max_time = max_time
        self.realtime = realtime
        self.meta = dict(meta or {})
        self.hooks: list[Hook] = list(hooks)
        self.log = log
        self.status: str | None = None
        self.ticks = 0
        self.finished: RunResult | None = None
        self._cancel: str | None = None
        self._set_up = False
        self._is_queue = hasattr(root, "snapshot")
        if self.tracer.enabled:
            tr = self.tracer
            self.blackboard._recorder = lambda scope, key, value: tr.event(scope, "bb", key=key, value=value)  # noqa: SLF001

    def add_hook(self, hook: Hook) -> None:
        self.hooks.append(hook)

    def setup(self) -> None:
        """Bind the tree to the runtime and write the ``start`` line (done by the first step)."""
        if self._set_up:
            return
        robot = getattr(self.backend, "robot", None)
        world = getattr(self.backend, "world_path", None)
        rt = Runtime(
            clock=self.clock,
            tracer=self.tracer,
            robot=robot,
            world_path=Path(world) if world is not None else None,
            blackboard=self.blackboard,
            log=self.log,
        )
        self.tracer.event("", "start", root=self.root.name, period=self.clock.period, **self.meta)
        if self.tracer.enabled:  # the inputs the run starts from, so a trace is self-contained
            for key, value in self.blackboard.local().items():
                self.tracer.event("", "bb", key=key, value=value)
        self.root.setup(rt, "", self.blackboard)
        self._set_up = True

    def cancel(self, reason: str = "cancelled") -> None:
        """Ask the run to stop at the next tick boundary (safe from any thread)."""
        self._cancel = reason

    def step(self) -> str:
        """One tick; returns the root's status. Raises once the run is over."""
        if self.finished is not None:
            raise RuntimeError("the run is over")
        self.setup()
        clock = self.clock
        tracer = self.tracer
        tracer.begin_tick(self.ticks, clock.now())
        try:
            s = self.root.tick()
            if self.backend is not None:
                self.backend.step(clock.period)
            self.status = s
            self.ticks += 1
            clock.advance()
            if self.hooks:
                info = TickInfo(self.ticks - 1, clock.now(), s, active_paths(self.root), self.root if self._is_queue else None)
                for h in self.hooks:
                    h(info)
        except BaseException as exc:  # a skill, the backend or a hook failed: clean up first
            self._abort(exc)
            raise
        tracer.end_tick()
        return s

    def _abort(self, exc: BaseException) -> None:
        tracer = self.tracer
        try:
            self.root.halt()
        except Exception:  # noqa: BLE001 - the first error is the one to report
            pass
        reason = "interrupted" if isinstance(exc, KeyboardInterrupt) else "error"
        if reason == "error":
            msg = getattr(exc, "message", None) or f"{type(exc).__name__}: {exc}"
            tracer.event("", "error", message=msg)
        tracer.event("", "end", status=HALTED, reason=reason)
        tracer.close()
        self.finished = RunResult(HALTED, reason, self.ticks, self.clock.now(), False, self.blackboard.local())

    def _stop(self, reason: str) -> RunResult:
        """Halt the root and end the run with ``reason``."""
        self.tracer.begin_tick(self.ticks, self.clock.now())
        self.root.halt()
        return self._end(HALTED, reason)

    def _end(self, outcome: str, reason: str) -> RunResult:
        self.tracer.event("", "end", status=outcome, reason=reason)
        self.tracer.end_tick()
        succeeded = reason == "finished" and outcome in self.root.success_outcomes
        self.finished = RunResult(outcome, reason, self.ticks, self.clock.now(), succeeded, self.blackboard.local())
        return self.finished

    def run(self) -> RunResult:
        """Tick until the root finishes or a stop condition holds; returns a :class:`RunResult`.
        The trace is closed at the end; the backend is left to its owner to close."""
        try:
            self.setup()
            wall0 = time.monotonic()
            while True:
                if self._cancel is not None:
                    return self._stop(self._cancel)
                if self.max_ticks is not None and self.ticks >= self.max_ticks:
                    return self._stop("max_ticks")
                if self.max_time is not None and self.clock.now() >= self.max_time - 1e-9:
                    return self._stop("max_time")
                s = self.step()
                if s != RUNNING:
                    return self._end(s, "finished")
                if self.realtime:
                    delay = wall0 + self.ticks * self.clock.period - time.monotonic()
                    if delay > 0:
                        try:
                            time.sleep(delay)
                        except KeyboardInterrupt:  # Ctrl-C between ticks: clean up, then re-raise
                            self._stop("interrupted")
                            raise
        finally:
            self.tracer.close()
