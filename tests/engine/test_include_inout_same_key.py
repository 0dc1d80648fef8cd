"""An include that maps a ``with:`` input and an output onto the same key of the includer.

``missions/competitions/clean_the_table.yaml`` hit it: ``pick`` included with
``with: {object: $found}`` and ``remap: {it: found}`` saw ``object`` as ``null``, because on
entry the included machine wrote its output's default (``it: null``) through the port into
``found`` before anything read the input. The rule now: inputs are bound first, then outputs
are initialised, and a key that is both keeps the input's value.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import pytest

from engine.blackboard import Blackboard
from engine.fsm import State, StateMachine
from engine.node import SkillNode
from engine.skill import SUCCEEDED, Skill
from engine.testing import assert_golden, run_mission, runner_for

HERE = Path(__file__).resolve().parent
MISSION = HERE / "missions" / "include_same_key.yaml"


def _writes(run, key: str) -> list:
    return [e["value"] for e in run.trace if e["event"] == "bb" and e["key"] == key]


def test_input_survives_an_output_remapped_onto_the_same_key() -> None:
    run = run_mission(MISSION)
    assert run.outcome == "succeeded"
    assert run.exits("include_same_key/take/seen") == ["succeeded"]  # the include read `cup`
    # `found`: its default, the value found, then the include's own output - never reset to null
    assert _writes(run, "found") == [None, "cup", "cup in hand"]


def test_golden_trace_of_the_shared_key_include(request: pytest.FixtureRequest) -> None:
    assert_golden(run_mission(MISSION), HERE / "golden" / "include_same_key.jsonl",
                  update=bool(request.config.getoption("--update-goldens")))


# -- the runtime rule, without the DSL ---------------------------------------------------------
def _reader(seen: list, key: str) -> type[Skill]:
    class Reader(Skill):
        outcomes = (SUCCEEDED,)

        def update(self) -> str:
            seen.append(self.ctx.blackboard.get(key, "<unset>"))
            return SUCCEEDED

    return Reader


def _machine(seen: list, **ports: Any) -> StateMachine:
    return StateMachine("take", [State(SkillNode(_reader(seen, "object"), name="read"))], outcomes=(SUCCEEDED,),
                        inputs={"object": Any}, outputs={"it": Any}, defaults={"it": None}, **ports)


def test_an_output_aliasing_an_input_keeps_the_input_value_on_every_entry() -> None:
    seen: list = []
    bb = Blackboard()
    bb.set("found", "cup")
    run = runner_for(_machine(seen, remap={"object": "found", "it": "found"}), blackboard=bb)
    assert run.step() == SUCCEEDED
    bb.set("found", "plate")  # re-entered: the input is read afresh, still not reset
    assert run.step() == SUCCEEDED
    assert seen == ["cup", "plate"] and bb.get("found") == "plate"


def test_an_aliased_output_whose_input_is_unset_still_gets_its_default() -> None:
    seen: list = []
    bb = Blackboard()
    run = runner_for(_machine(seen, remap={"object": "found", "it": "found"}), blackboard=bb)
    assert run.step() == SUCCEEDED
    assert seen == [None] and bb.local() == {"found": None}


def test_an_output_on_its_own_key_is_still_reset_on_entry() -> None:
    seen: list = []
    bb = Blackboard()
    bb.set("found", "cup")
    bb.set("carried", "old plate")
    run = runner_for(_machine(seen, remap={"object": "found", "it": "carried"}), blackboard=bb)
    assert run.step() == SUCCEEDED
    assert seen == ["cup"] and bb.get("carried") is None
