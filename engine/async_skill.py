"""Skills written as straight-line ``async def`` code, stepped by the tick.

A long action as a state machine of flags inside ``update()`` is where skill bugs live
(py_trees #420, BT.CPP #233). :class:`AsyncSkill` lets the same cooperative skill read top to
bottom::

    class Greet(AsyncSkill):
        name = "greet"
        outcomes = ("succeeded", "nobody")

        async def run(self) -> str:
            if not await self.until(lambda: self.read("person") is not None, timeout=10):
                return "nobody"
            handle = self.ctx.robot.speech.say("Hello!")
            try:
                await self.wait_for(handle)
            finally:                     # runs when halted too: the engine closes the coroutine
                handle.cancel()
            return "succeeded"

There is no event loop and no thread: each tick the engine resumes the coroutine once; every
``await self.next_tick()`` / ``self.sleep(s)`` / ``self.until(...)`` / ``self.wait_for(handle)``
gives the tick back. Time comes from the runner's clock, so it is as deterministic and as fast
to test as any other skill. Halting closes the coroutine: ``GeneratorExit`` is raised at the
pending ``await`` and ``finally`` blocks clean up, exactly once. Awaiting anything else (an
asyncio future) is an error naming the skill, because nothing here would ever resume it.
"""

from __future__ import annotations

from collections.abc import Callable, Coroutine, Generator
from typing import Any

from engine.errors import HomebotError
from engine.skill import HALTED, RUNNING, SUCCEEDED, Skill


class _NextTick:
    """The one awaitable the driver understands: give this tick back."""

    __slots__ = ()

    def __await__(self) -> Generator[_NextTick, None, None]:
        yield self


_NEXT_TICK = _NextTick()


class AsyncSkill(Skill):
    """A skill whose work is ``async def run(self) -> outcome`` (``None`` means ``succeeded``)."""

    async def run(self) -> str | None:
        raise NotImplementedError

    # -- what run() awaits ---------------------------------------------------------------------
    async def next_tick(self) -> None:
        """Wait for the next tick."""
        await _NEXT_TICK

    async def sleep(self, seconds: float) -> None:
        """Wait ``seconds`` of runner-clock time (at least one tick)."""
        clock = self.ctx.clock
        until = clock.now() + seconds - 1e-9
        await _NEXT_TICK
        while clock.now() < until:
            await _NEXT_TICK

    async def until(self, predicate: Callable[[], bool], timeout: float | None = None) -> bool:
        """Wait until ``predicate()`` holds (checked once per tick, first right away); ``False``
        when ``timeout`` seconds of runner time passed first."""
        clock = self.ctx.clock
        deadline = None if timeout is None else clock.now() + timeout - 1e-9
        while not predicate():
            if deadline is not None and clock.now() >= deadline:
                return False
            await _NEXT_TICK
        return True

    async def wait_for(self, handle: Any, timeout: float | None = None) -> bool:
        """Wait for a HAL motion handle to finish; its ``succeeded`` (``False`` on timeout)."""
        if not await self.until(lambda: handle.done, timeout):
            return False
        return bool(handle.succeeded)

    # -- the Skill lifecycle, driven by the engine ------------------------------------------------
    def initialise(self) -> None:
        self._coro: Coroutine[Any, Any, str | None] | None = self.run()

    def update(self) -> str:
        coro = self._coro
        try:
            yielded = coro.send(None)  # type: ignore[union-attr]
        except StopIteration as stop:
            self._coro = None
            return SUCCEEDED if stop.value is None else stop.value
        if yielded is not _NEXT_TICK:
            coro.close()  # type: ignore[union-attr]
            self._coro = None
            raise HomebotError(
                f"skill {self.name!r} awaited {type(yielded).__name__}, which the tick cannot resume",
                hint="inside AsyncSkill.run await only self.next_tick(), self.sleep(), self.until() or self.wait_for()",
            )
        return RUNNING

    def terminate(self, outcome: str) -> None:
        coro = self._coro
        self._coro = None
        if coro is not None and outcome == HALTED:
            coro.close()  # GeneratorExit at the pending await: the skill's finally blocks run
