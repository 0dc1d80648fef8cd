"""AsyncSkill: straight-line skills stepped by the tick, halted by closing the coroutine."""

from __future__ import annotations

import pytest

from engine.async_skill import AsyncSkill
from engine.clock import SimClock
from engine.node import SkillError, SkillNode
from engine.runner import Runner
from engine.skill import HALTED, RUNNING, SUCCEEDED
from engine.testing import runner_for


def test_a_linear_skill_sleeps_on_the_runner_clock_and_returns_its_outcome():
    marks = []

    class Patrol(AsyncSkill):
        outcomes = (SUCCEEDED, "tired")

        async def run(self):
            marks.append(("start", self.ctx.clock.now()))
            await self.sleep(1.0)
            marks.append(("woke", self.ctx.clock.now()))
            await self.next_tick()
            return "tired"

    r = Runner(SkillNode(Patrol, name="patrol"), clock=SimClock(0.25)).run()
    assert (r.outcome, r.ticks) == ("tired", 6)
    assert marks == [("start", 0.0), ("woke", 1.0)]


def test_until_with_timeout_and_none_means_succeeded():
    class WaitFor(AsyncSkill):
        outcomes = (SUCCEEDED, "timeout")

        async def run(self):
            ok = await self.until(lambda: self.read("door") == "open", timeout=0.5)
            return None if ok else "timeout"

    run = runner_for(SkillNode(WaitFor, name="w"))
    assert [run.step() for _ in range(11)][-1] == "timeout"
    run2 = runner_for(SkillNode(WaitFor, name="w2"))
    run2.step()
    run2.blackboard.set("door", "open")
    assert run2.step() == SUCCEEDED


def test_halting_closes_the_coroutine_and_finally_runs_once():
    cleaned = []

    class Drive(AsyncSkill):
        async def run(self):
            try:
                while True:
                    await self.next_tick()
            finally:
                cleaned.append(self.ctx.clock.now())

    node = SkillNode(Drive, name="drive")
    run = runner_for(node)
    assert [run.step() for _ in range(3)] == [RUNNING] * 3
    node.halt()
    node.halt()
    assert cleaned == [0.15] and node.status == HALTED


def test_wait_for_a_motion_handle():
    class Handle:
        done = False
        succeeded = False

    h = Handle()

    class Speak(AsyncSkill):
        outcomes = (SUCCEEDED, "failed")

        async def run(self):
            return SUCCEEDED if await self.wait_for(h) else "failed"

    run = runner_for(SkillNode(Speak, name="speak"))
    assert run.step() == RUNNING
    h.done = h.succeeded = True
    assert run.step() == SUCCEEDED


def test_awaiting_a_foreign_awaitable_is_a_clear_error():
    class Foreign:  # what an asyncio future or another framework's awaitable looks like to us
        def __await__(self):
            yield "not-a-tick"

    class Wrong(AsyncSkill):
        async def run(self):
            await Foreign()

    with pytest.raises(SkillError, match="awaited str, which the tick cannot resume"):
        Runner(SkillNode(Wrong, name="wrong")).run()
