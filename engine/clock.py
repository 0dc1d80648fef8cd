"""The runner's clock: the only source of time for skills, timeouts and waits.

Why a clock object and not ``time.time()``: a mission is a function of its ticks. With
:class:`SimClock` (the default) time advances by a fixed ``period`` per tick, so a 30 s timeout
is 600 ticks and runs in milliseconds, and two runs with one seed are identical to the byte
(BehaviorTree.CPP #781 asks for exactly this and has no answer). :class:`WallClock` reads
``time.monotonic()`` for a robot acting in real time; the runner then paces its ticks.

Default period: **0.05 s (20 Hz)**, the usual rate of a mission-level tick (Nav2 controllers and
py_trees_ros trees run at 10 to 20 Hz); the simulator substeps inside ``backend.step(period)``.

Only the runner calls :meth:`advance`; skills call :meth:`now`.
"""

from __future__ import annotations

import time
from typing import Protocol

DEFAULT_PERIOD = 0.05
"""Seconds of simulated time per tick (20 Hz)."""


class RunnerClock(Protocol):
    """What the runner needs from a clock (skills only see ``now()``)."""

    period: float
    ticks: int

    def now(self) -> float: ...

    def advance(self) -> None: ...


class SimClock:
    """Simulated time: ``now() == ticks * period`` exactly (rounded to the nanosecond).

    Computed from the tick count rather than accumulated, so no float drift over a long run and
    the trace's ``t`` field prints the same digits on every machine.
    """

    __slots__ = ("period", "ticks", "_t")

    def __init__(self, period: float = DEFAULT_PERIOD) -> None:
        if not period > 0:
            raise ValueError(f"clock period must be > 0 seconds, got {period!r}")
        self.period = float(period)
        self.ticks = 0
        self._t = 0.0

    def now(self) -> float:
        """Seconds since the run started (simulated)."""
        return self._t

    def advance(self) -> None:
        """One tick later. Called by the runner only."""
        self.ticks += 1
        self._t = round(self.ticks * self.period, 9)

    def __repr__(self) -> str:
        return f"SimClock(period={self.period}, t={self._t})"


class WallClock:
    """Wall time since the clock was made (``time.monotonic``); for real robots and GUI runs.

    ``period`` is the tick period the runner paces to. Runs on this clock are not deterministic.
    """

    __slots__ = ("period", "ticks", "_start")

    def __init__(self, period: float = DEFAULT_PERIOD) -> None:
        if not period > 0:
            raise ValueError(f"clock period must be > 0 seconds, got {period!r}")
        self.period = float(period)
        self.ticks = 0
        self._start = time.monotonic()

    def now(self) -> float:
        return time.monotonic() - self._start

    def advance(self) -> None:
        self.ticks += 1

    def __repr__(self) -> str:
        return f"WallClock(period={self.period})"
