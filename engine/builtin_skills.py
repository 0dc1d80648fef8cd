"""Built-in skills: the leaves every mission, test and demo can use with no robot.

``succeed`` / ``fail``       end at once with ``succeeded`` / ``failed``.
``wait(seconds)``            RUNNING until the runner clock advanced ``seconds`` since entry.
``say(text)``                speak through ``robot.speech`` when the robot has it (RUNNING until
                             the utterance ends), else write the text to the trace/log.
``log(message)``             write a line to the trace/log.
``set(key, value)``          write a blackboard value.
``check(condition)``         ``succeeded`` if a :mod:`engine.expr` condition on blackboard values
                             holds (``$count >= 3 and $object != 'none'``), else ``failed``.
``status_queue(statuses, eventually)``  scripted leaf for tests (py_trees' ``StatusQueue``):
                             returns the listed statuses one per tick, then ``eventually``
                             forever (each entry re-entered: the script continues across
                             activations, so a Retry sees failure, failure, success).
``counter(ticks, outcome)``  RUNNING for ``ticks`` ticks after each entry, then ``outcome``
                             (a long action to halt; its enter/exit/halt lines are in the trace).
"""

from __future__ import annotations

from typing import Any, Literal

from pydantic import BaseModel, ConfigDict, Field, field_validator

from engine.errors import HomebotError
from engine.expr import Expr, compile_expr
from engine.skill import FAILED, HALTED, RUNNING, SUCCEEDED, Skill

_EPS = 1e-9


class _P(BaseModel):
    model_config = ConfigDict(extra="forbid")


class Succeed(Skill):
    """End with ``succeeded`` on the first tick."""

    name = "succeed"
    outcomes = (SUCCEEDED,)

    def update(self) -> str:
        return SUCCEEDED


class Fail(Skill):
    """End with ``failed`` on the first tick."""

    name = "fail"
    outcomes = (FAILED,)
    success_outcomes = ()

    def update(self) -> str:
        return FAILED


class WaitParams(_P):
    seconds: float = Field(ge=0, description="how long to wait, seconds of runner time")


class Wait(Skill):
    """Wait ``seconds`` of runner-clock time (simulated by default)."""

    name = "wait"
    Params = WaitParams
    outcomes = (SUCCEEDED,)

    def initialise(self) -> None:
        self._until = self.ctx.clock.now() + self.params.seconds - _EPS

    def update(self) -> str:
        return SUCCEEDED if self.ctx.clock.now() >= self._until else RUNNING


class SayParams(_P):
    text: str


class Say(Skill):
    """Say ``text`` with the robot's speech part, or log it when there is none (dry runs)."""

    name = "say"
    Params = SayParams

    def initialise(self) -> None:
        self._handle = None
        robot = self.ctx.robot
        has = getattr(robot, "has", None)
        if robot is not None and has is not None and has("speech"):
            self._handle = robot.speech.say(self.params.text)
        self.ctx.log(f"say: {self.params.text}")

    def update(self) -> str:
        h = self._handle
        if h is None:
            return SUCCEEDED
        if not h.done:
            return RUNNING
        return SUCCEEDED if h.succeeded else FAILED

    def terminate(self, outcome: str) -> None:
        if outcome == HALTED and self._handle is not None:
            self._handle.cancel()


class LogParams(_P):
    message: str


class Log(Skill):
    """Write ``message`` to the trace and the live view."""

    name = "log"
    Params = LogParams
    outcomes = (SUCCEEDED,)

    def update(self) -> str:
        self.ctx.log(self.params.message)
        return SUCCEEDED


class SetParams(_P):
    key: str = Field(pattern=r"^[A-Za-z_][A-Za-z0-9_]*$")
    value: Any


class Set(Skill):
    """Write ``value`` under ``key`` (the mission loader types the key from the value)."""

    name = "set"
    Params = SetParams
    outcomes = (SUCCEEDED,)

    def update(self) -> str:
        self.write(self.params.key, self.params.value)
        return SUCCEEDED


class CheckParams(_P):
    model_config = ConfigDict(extra="forbid", arbitrary_types_allowed=True)
    condition: Expr

    @field_validator("condition", mode="before")
    @classmethod
    def _compile(cls, v: Any) -> Expr:
        if isinstance(v, Expr):
            return v
        if not isinstance(v, str):
            raise ValueError("a condition is a string such as \"$count >= 3\"")
        try:
            return compile_expr(v)
        except HomebotError as exc:
            raise ValueError(f"{exc.message} ({exc.hint})") from None


class Check(Skill):
    """``succeeded`` when ``condition`` holds on the blackboard, ``failed`` when it does not."""

    name = "check"
    Params = CheckParams

    def update(self) -> str:
        return SUCCEEDED if self.params.condition.truth(self.ctx.blackboard.get) else FAILED


Scripted = Literal["running", "succeeded", "failed"]


class StatusQueueParams(_P):
    statuses: list[Scripted] = Field(min_length=1)
    eventually: Scripted | None = None


class StatusQueue(Skill):
    """Scripted test leaf: one status per tick from ``statuses``, then ``eventually``.

    Without ``eventually`` the script starts again from the top when exhausted.
    """

    name = "status_queue"
    Params = StatusQueueParams

    def __init__(self, params: Any, ctx: Any) -> None:
        super().__init__(params, ctx)
        self._i = 0

    def update(self) -> str:
        p = self.params
        if self._i < len(p.statuses):
            s = p.statuses[self._i]
            self._i += 1
            return s
        if p.eventually is not None:
            return p.eventually
        self._i = 1
        return p.statuses[0]


class CounterParams(_P):
    ticks: int = Field(ge=0, description="ticks to stay RUNNING after entry")
    outcome: Literal["succeeded", "failed"] = SUCCEEDED


class Counter(Skill):
    """Scripted test leaf: RUNNING for ``ticks`` ticks after each entry, then ``outcome``."""

    name = "counter"
    Params = CounterParams

    def initialise(self) -> None:
        self._n = 0

    def update(self) -> str:
        if self._n >= self.params.ticks:
            return self.params.outcome
        self._n += 1
        return RUNNING
