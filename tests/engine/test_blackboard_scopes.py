"""Blackboard scopes, shadowing, port remapping, declared types, $key references."""

from __future__ import annotations

from typing import Any

import pytest

from engine.blackboard import Blackboard, BlackboardTypeError, type_matches
from engine.errors import HomebotError
from engine.fsm import State, StateMachine
from engine.node import SkillError, SkillNode
from engine.skill import SUCCEEDED, Skill
from engine.testing import runner_for
from engine.trace import Tracer, read_trace


def test_child_sees_parent_keys_unless_shadowed_and_writes_stay_local():
    root = Blackboard()
    root.set("room", "kitchen")
    child = root.child("m")
    assert child.get("room") == "kitchen"
    child.set("room", "bedroom")  # shadows
    assert child.get("room") == "bedroom" and root.get("room") == "kitchen"
    child.set("scratch", 1)
    assert "scratch" not in root


def test_remapped_ports_read_and_write_the_parent_key():
    root = Blackboard()
    root.set("object_name", "cola")
    child = root.child("pick", remap={"target": "object_name", "grasped": "holding"})
    assert child.get("target") == "cola"
    child.set("grasped", True)
    assert root.get("holding") is True and "grasped" not in root.local()
    grand = child.child("grasp", remap={"what": "target"})  # two hops
    assert grand.get("what") == "cola"
    grand.set("what", "milk")
    assert root.get("object_name") == "milk"


def test_declared_types_are_checked_on_write_with_a_clear_message():
    bb = Blackboard(types={"count": int, "ratio": float, "names": list[str]})
    bb.set("count", 3)
    bb.set("ratio", 2)  # an int is a fine float
    bb.set("names", ["a"])
    with pytest.raises(BlackboardTypeError, match="'count' .* declared int but was given str 'three'"):
        bb.set("count", "three")
    with pytest.raises(BlackboardTypeError):
        bb.set("count", True)  # a bool is not a count


def test_type_matches_handles_typing_forms():
    assert type_matches(None, int | None)
    assert type_matches("a", "str") and not type_matches(1, "str")
    assert type_matches(object(), Any)
    assert not type_matches({"a": 1}, list[int])


def _writer(key: str, value: Any, outputs: dict | None = None) -> type[Skill]:
    class Writer(Skill):
        def update(self) -> str:
            self.write(key, value)
            return SUCCEEDED

    Writer.outputs = outputs or {}
    Writer.outcomes = (SUCCEEDED,)
    return Writer


def test_machine_outputs_leave_the_scope_and_locals_do_not():
    inner = StateMachine(
        "find",
        [State(SkillNode(_writer("found", "cola"), name="w1"), {SUCCEEDED: "w2"}), State(SkillNode(_writer("tmp", 1), name="w2"))],
        outcomes=(SUCCEEDED,),
        outputs={"found": str},
        remap={"found": "it"},
    )
    run = runner_for(inner)
    assert run.step() == SUCCEEDED
    assert run.blackboard.local() == {"it": "cola"}
    assert inner.scope.local() == {"tmp": 1}


def test_port_type_declared_by_a_machine_is_enforced_in_the_parent_scope():
    inner = StateMachine("m", [State(SkillNode(_writer("n", "x"), name="w"))], outcomes=(SUCCEEDED,), outputs={"n": int})
    run = runner_for(inner)
    with pytest.raises(HomebotError, match="declared int"):
        run.step()


def test_a_skill_breaking_its_own_output_type_fails_at_the_write():
    node = SkillNode(_writer("pose", "north", outputs={"pose": float}), name="w")
    with pytest.raises(SkillError, match="output 'pose' declared float"):
        runner_for(node).step()


def test_dollar_references_are_resolved_at_each_state_entry(tmp_path):
    seen = []

    class Echo(Skill):
        from pydantic import BaseModel as _B

        class Params(_B):
            what: str
            where: list[str]

        outcomes = (SUCCEEDED,)

        def update(self) -> str:
            seen.append((self.params.what, self.params.where))
            return SUCCEEDED

    m = StateMachine(
        "m",
        [
            State(SkillNode("set", {"key": "obj", "value": "cola"}, name="set1"), {SUCCEEDED: "echo1"}),
            State(SkillNode(Echo, {"what": "$obj", "where": ["$room", "$$literal"]}, name="echo1"), {SUCCEEDED: "set2"}),
            State(SkillNode("set", {"key": "obj", "value": "milk"}, name="set2"), {SUCCEEDED: "echo2"}),
            State(SkillNode(Echo, {"what": "$obj", "where": ["$room"]}, name="echo2"), {SUCCEEDED: "succeeded"}),
        ],
    )
    bb = Blackboard(types={"room": str})
    bb.set("room", "kitchen")
    run = runner_for(m, blackboard=bb, tracer=Tracer(tmp_path / "t.jsonl"))
    assert run.run().outcome == SUCCEEDED
    assert seen == [("cola", ["kitchen", "$literal"]), ("milk", ["kitchen"])]
    bb_events = [(e["path"], e["key"], e["value"]) for e in read_trace(tmp_path / "t.jsonl") if e["event"] == "bb"]
    # the run's inputs first (written before the run), then each write with its scope's path
    assert bb_events == [("", "room", "kitchen"), ("m", "obj", "cola"), ("m", "obj", "milk")]


def test_a_reference_to_an_unset_key_names_the_state_and_key():
    node = SkillNode("log", {"message": "$nothing"}, name="say_it")
    with pytest.raises(SkillError, match=r"say_it: parameter \$nothing: blackboard key 'nothing' is not set"):
        runner_for(node).step()


def test_resolved_parameters_are_validated_against_the_skill_params():
    bb = Blackboard()
    bb.set("secs", "soon")
    node = SkillNode("wait", {"seconds": "$secs"}, name="w")
    with pytest.raises(SkillError, match="bad parameters: seconds"):
        runner_for(node, blackboard=bb).step()


def test_static_parameters_are_validated_when_the_node_is_built():
    with pytest.raises(SkillError, match="bad parameters"):
        SkillNode("wait", {"seconds": -1})
    with pytest.raises(SkillError, match="bad parameters"):
        SkillNode("wait", {"secs": 1})


def test_machine_defaults_are_written_on_each_entry():
    m = StateMachine("m", [State(SkillNode("check", {"condition": "$tries == 0"}, name="c"))], defaults={"tries": 0}, types={"tries": int})
    run = runner_for(m)
    assert run.step() == SUCCEEDED
    m.scope.set("tries", 5)
    assert run.step() == SUCCEEDED  # re-entered: defaults restored
