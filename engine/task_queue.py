"""The task queue and its executor: typed tasks run one after another, each by its own machine.

:class:`TaskQueue` is a node (usually the runner's root). Each task kind is bound to a machine
by the caller's ``machine_factory(task) -> Node`` (the mission loader builds it from
``missions/tasks/<kind>.yaml``; tests pass lambdas). The factory is called when the task
starts, so a task's machine is always fresh.

Commands - :meth:`append`, :meth:`extend`, :meth:`pause`, :meth:`resume`, :meth:`cancel`,
:meth:`clear` - may come from any thread (the REPL's). They go into an inbox (a deque, whose
``append`` is atomic) and are applied at the start of the queue's next tick, in arrival order,
so a run stays deterministic given the tick at which each command arrived.

Semantics:

- ``append(task)``: add at the end (a task may be appended while another runs).
- ``pause()``: start no new task; the current task runs to its end. ``pause(halt=True)`` halts
  the current task now and puts it back at the head of the queue; ``resume()`` restarts it.
- ``cancel()``: halt the current task (its skills clean up); it is recorded as ``cancelled``
  and the queue goes on with the next. ``clear()`` drops every pending task (not the current).
- Failure policy when a task ends in an outcome that is not a success of its machine:
  ``abort`` (default; record the rest as ``skipped`` and end ``failed``), ``skip`` (go on with
  the next) or ``retry(n)`` (run the task again with a fresh machine, up to n more times,
  then apply ``abort``). :func:`parse_policy` reads ``"abort-rest"``, ``"skip"``, ``"retry(2)"``.
- The queue ends when it is empty - ``succeeded`` unless a task finally failed (after its
  retries; a cancelled task is not a failure), ``failed`` otherwise - unless ``keep_alive``
  (the REPL), in which case it stays RUNNING, waiting for more.

Every change is a ``queue`` trace line; :attr:`records` keep each task's outcome and times.
:meth:`snapshot` is what another thread (the REPL, the live view) reads: an immutable view
published at the end of each queue tick. Because the factory runs when a task starts, a task
machine file edited while the queue runs is picked up by the next task (reload between tasks).
"""

from __future__ import annotations

import re
from collections import deque
from collections.abc import Callable, Iterable
from dataclasses import dataclass, field
from typing import Any

from engine.blackboard import Blackboard
from engine.errors import HomebotError
from engine.node import Node, Runtime
from engine.skill import FAILED, RUNNING, SUCCEEDED
from engine.tasks import Task

CANCELLED = "cancelled"
SKIPPED = "skipped"


@dataclass(frozen=True)
class FailurePolicy:
    """What the queue does when a task fails: ``abort``, ``skip`` or ``retry`` (``retries`` times)."""

    kind: str = "abort"
    retries: int = 0

    def __post_init__(self) -> None:
        if self.kind not in ("abort", "skip", "retry"):
            raise HomebotError(f"unknown failure policy {self.kind!r}", hint="use abort-rest, skip or retry(N)")
        if self.retries < 0 or (self.kind == "retry" and self.retries < 1):
            raise HomebotError(f"failure policy retry needs a count >= 1, got {self.retries}", hint="e.g. retry(2)")

    def __str__(self) -> str:
        return f"retry({self.retries})" if self.kind == "retry" else ("abort-rest" if self.kind == "abort" else "skip")


def parse_policy(text: str | FailurePolicy) -> FailurePolicy:
    """``"abort-rest"`` / ``"abort"``, ``"skip"``, ``"retry(N)"`` -> :class:`FailurePolicy`."""
    if isinstance(text, FailurePolicy):
        return text
    t = text.strip()
    if t in ("abort", "abort-rest", "abort_rest"):
        return FailurePolicy("abort")
    if t == "skip":
        return FailurePolicy("skip")
    m = re.fullmatch(r"retry\((\d+)\)", t)
    if m:
        return FailurePolicy("retry", int(m.group(1)))
    raise HomebotError(f"unknown failure policy {text!r}", hint="use abort-rest, skip or retry(N), e.g. retry(2)")


@dataclass
class TaskRecord:
    """The outcome of one task: ``outcome`` is the machine's outcome, ``cancelled``,
    ``skipped`` (never ran) or ``failed`` when its machine could not be built (``note`` says why)."""

    task: Task
    outcome: str
    succeeded: bool
    attempts: int = 0
    started: float | None = None
    ended: float | None = None
    note: str = ""


@dataclass(frozen=True)
class QueueSnapshot:
    """A consistent view of the queue for the REPL and the live view."""

    current: Task | None
    current_path: str | None
    pending: tuple[Task, ...]
    records: tuple[TaskRecord, ...]
    paused: bool
    policy: str
    inbox: int = 0
    extra: dict[str, Any] = field(default_factory=dict)


MachineFactory = Callable[[Task], Node]


def _task_json(task: Task) -> dict[str, Any]:
    return {"id": task.id, "kind": task.kind, "args": dict(task.args)}


class TaskQueue(Node):
    """Runs tasks in order, each through the machine ``machine_factory(task)`` returns.

    Args:
        machine_factory: builds the machine of a task (raise HomebotError for an unknown kind).
        tasks: the initial tasks.
        policy: failure policy (:class:`FailurePolicy` or its text form).
        keep_alive: stay RUNNING when empty, waiting for appends (the REPL).
        name: the node name (``queue``).
    """

    __slots__ = (
        "factory", "policy", "keep_alive", "_pending", "_inbox", "_current", "_machine", "_attempts",
        "_records", "_paused", "_aborted", "_started", "_scope", "_rtime", "_failures", "_snap",
    )
    kind = "queue"

    def __init__(
        self,
        machine_factory: MachineFactory,
        tasks: Iterable[Task] = (),
        *,
        policy: str | FailurePolicy = "abort-rest",
        keep_alive: bool = False,
        name: str = "queue",
    ) -> None:
        super().__init__(name, (SUCCEEDED, FAILED))
        self.factory = machine_factory
        self.policy = parse_policy(policy)
        self.keep_alive = keep_alive
        self._pending: deque[Task] = deque()
        self._inbox: deque[tuple[str, Any]] = deque(("append", t) for t in tasks)
        self._current: Task | None = None
        self._machine: Node | None = None
        self._attempts = 0
        self._records: list[TaskRecord] = []
        self._paused = False
        self._aborted = False
        self._failures = 0
        self._started: float | None = None
        self._scope: Blackboard | None = None
        self._rtime: Runtime | None = None
        self._snap = self._make_snapshot()

    # -- commands (any thread; applied at the next tick boundary) ----------------------------
    def append(self, task: Task) -> None:
        self._inbox.append(("append", task))

    def extend(self, tasks: Iterable[Task]) -> None:
        for t in tasks:
            self._inbox.append(("append", t))

    def pause(self, halt: bool = False) -> None:
        self._inbox.append(("pause", halt))

    def resume(self) -> None:
        self._inbox.append(("resume", None))

    def cancel(self) -> None:
        """Cancel the current task (halting its machine)."""
        self._inbox.append(("cancel", None))

    def clear(self) -> None:
        """Drop every pending task (the current one keeps running; cancel it too to stop all)."""
        self._inbox.append(("clear", None))

    # -- inspection --------------------------------------------------------------------------
    @property
    def records(self) -> tuple[TaskRecord, ...]:
        return tuple(self._records)

    @property
    def current(self) -> Task | None:
        return self._current

    @property
    def pending(self) -> tuple[Task, ...]:
        return tuple(self._pending)

    @property
    def paused(self) -> bool:
        return self._paused

    @property
    def machine(self) -> Node | None:
        """The current task's machine (``None`` between tasks)."""
        return self._machine

    @property
    def children(self) -> tuple[Node, ...]:
        return (self._machine,) if self._machine is not None else ()

    def snapshot(self) -> QueueSnapshot:
        """The queue as of the end of its last tick (consistent even when read from another
        thread while the runner ticks), with the number of commands still in the inbox."""
        snap = self._snap
        return QueueSnapshot(snap.current, snap.current_path, snap.pending, snap.records, snap.paused, snap.policy, len(self._inbox))

    def _make_snapshot(self) -> QueueSnapshot:
        m = self._machine
        return QueueSnapshot(
            self._current, m.path if m is not None else None, tuple(self._pending), tuple(self._records),
            self._paused, str(self.policy), 0,
        )

    # -- node --------------------------------------------------------------------------------
    def _setup(self, rt: Runtime, scope: Blackboard) -> None:
        self._rtime = rt
        self._scope = scope

    def _trace(self, op: str, task: Task | None = None, **fields: Any) -> None:
        tr = self._rtime.tracer  # type: ignore[union-attr]
        if tr.enabled:
            if task is not None:
                fields = {"task": _task_json(task), **fields}
            tr.event(self.path, "queue", op=op, **fields)

    def _now(self) -> float:
        return self._rtime.clock.now()  # type: ignore[union-attr]

    def _apply(self, op: str, arg: Any) -> None:
        if op == "append":
            self._pending.append(arg)
            self._trace("append", arg)
        elif op == "pause":
            self._paused = True
            self._trace("pause", halt=bool(arg))
            if arg and self._machine is not None:
                task = self._current
                self._machine.halt()
                self._machine = None
                self._current = None
                self._pending.appendleft(task)  # type: ignore[arg-type]
        elif op == "resume":
            self._paused = False
            self._trace("resume")
        elif op == "cancel":
            if self._machine is not None:
                self._machine.halt()
                self._trace("cancel", self._current)
                self._record(CANCELLED, False)
        elif op == "clear":
            dropped = [t.id for t in self._pending]
            self._pending.clear()
            self._trace("clear", dropped=dropped)

    def _record(self, outcome: str, ok: bool, note: str = "") -> None:
        task = self._current
        self._records.append(TaskRecord(task, outcome, ok, self._attempts, self._started, self._now(), note))  # type: ignore[arg-type]
        self._trace("finish", task, status=outcome, **({"note": note} if note else {}))
        self._current = None
        self._machine = None

    def _start(self, task: Task, attempt: int) -> None:
        self._current = task
        self._attempts = attempt
        self._started = self._now()
        self._trace("start" if attempt == 1 else "retry", task, attempt=attempt)
        try:
            machine = self.factory(task)
            machine.setup(self._rtime, f"{self.path}/{task.id}", self._scope)  # type: ignore[arg-type]
        except HomebotError as exc:
            self._machine = None
            self._rtime.tracer.event(self.path, "error", message=exc.message)  # type: ignore[union-attr]
            self._after_failure(FAILED, exc.message)
            return
        self._machine = machine

    def _after_failure(self, outcome: str, note: str = "") -> None:
        task, attempts = self._current, self._attempts
        pol = self.policy
        self._record(outcome, False, note)
        if pol.kind == "retry" and attempts <= pol.retries:
            self._start(task, attempts + 1)  # type: ignore[arg-type]
            return
        self._failures += 1
        if pol.kind in ("abort", "retry"):
            self._aborted = True
            for t in self._pending:
                self._records.append(TaskRecord(t, SKIPPED, False, 0, None, None, "an earlier task failed"))
                self._trace("skip", t)
            self._pending.clear()

    def _enter(self) -> None:
        self._aborted = False
        self._failures = 0

    def _update(self) -> str:
        s = self._step()
        self._snap = self._make_snapshot()  # one reference assignment: atomic for readers
        return s

    def _step(self) -> str:
        inbox = self._inbox
        while inbox:
            op, arg = inbox.popleft()
            self._apply(op, arg)
        while True:
            m = self._machine
            if m is not None:
                s = m.tick()
                if s == RUNNING:
                    return RUNNING
                if s in m.success_outcomes:
                    self._record(s, True)
                else:
                    self._after_failure(s)
                continue
            if self._aborted and not self.keep_alive:
                return FAILED
            self._aborted = False
            if self._paused:
                return RUNNING
            if self._pending:
                self._start(self._pending.popleft(), 1)
                continue
            if self.keep_alive:
                return RUNNING
            return SUCCEEDED if self._failures == 0 else FAILED

    def _halt(self) -> None:
        if self._machine is not None:
            self._machine.halt()
            self._record(CANCELLED, False, "the run was stopped")
        self._snap = self._make_snapshot()
