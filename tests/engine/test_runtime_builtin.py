"""Built-in skills by their registered names, and the dry backend through the registry."""

from __future__ import annotations

import pytest

from engine import registry
from engine.blackboard import Blackboard
from engine.bt import Retry
from engine.node import SkillError, SkillNode
from engine.runner import Runner
from engine.skill import FAILED, RUNNING, SUCCEEDED
from engine.testing import runner_for, tick

BUILTIN = {"succeed", "fail", "wait", "say", "log", "set", "check", "status_queue", "counter"}


def test_every_builtin_is_registered():
    assert BUILTIN <= set(registry.skills())


def test_dry_backend_comes_from_the_registry():
    backend = registry.backend_factory("dry")(robot="hsr", world="apartment", seed=1, gui=False, record=None)
    assert backend.robot is None and backend.world_path is None
    backend.step(0.05)
    backend.close()


def test_succeed_fail():
    assert tick(SkillNode("succeed"), 1) == [SUCCEEDED]
    assert tick(SkillNode("fail"), 1) == [FAILED]


def test_wait_counts_runner_time_from_entry():
    assert tick(SkillNode("wait", {"seconds": 0.2}), 10) == [RUNNING] * 4 + [SUCCEEDED]
    assert tick(SkillNode("wait", {"seconds": 0}), 10) == [SUCCEEDED]


def test_set_and_check():
    bb = Blackboard()
    assert tick(SkillNode("set", {"key": "count", "value": 4}), 1, blackboard=bb) == [SUCCEEDED]
    assert bb.get("count") == 4
    assert tick(SkillNode("check", {"condition": "$count >= 3"}), 1, blackboard=bb) == [SUCCEEDED]
    assert tick(SkillNode("check", {"condition": "$count > 10"}), 1, blackboard=bb) == [FAILED]


def test_check_refuses_a_bad_condition_when_built():
    with pytest.raises(SkillError, match="bad condition at column 8"):
        SkillNode("check", {"condition": "$count >"})
    with pytest.raises(SkillError, match="bad parameters"):
        SkillNode("set", {"key": "not a key", "value": 1})


def test_status_queue_scripts_statuses_then_eventually():
    node = SkillNode("status_queue", {"statuses": ["running", "failed"], "eventually": "succeeded"})
    run = runner_for(Retry("r", node, retries=3))
    assert [run.step() for _ in range(3)] == [RUNNING, RUNNING, SUCCEEDED]


def test_status_queue_cycles_without_eventually():
    node = SkillNode("status_queue", {"statuses": ["succeeded", "failed"]})
    run = runner_for(node)
    assert [run.step() for _ in range(4)] == [SUCCEEDED, FAILED, SUCCEEDED, FAILED]


def test_counter_runs_n_ticks_per_activation():
    run = runner_for(SkillNode("counter", {"ticks": 2, "outcome": "failed"}))
    assert [run.step() for _ in range(6)] == [RUNNING, RUNNING, FAILED] * 2


def test_log_writes_to_the_log_sink():
    lines = []
    Runner(SkillNode("log", {"message": "at the door"}, name="note"), log=lambda p, m: lines.append((p, m))).run()
    assert lines == [("note", "at the door")]


def test_unknown_skill_gets_a_did_you_mean():
    with pytest.raises(Exception, match="unknown skill 'wiat'") as info:
        SkillNode("wiat", {})
    assert "did you mean 'wait'" in info.value.hint
