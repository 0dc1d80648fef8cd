"""The referee's staging (no simulator) and the shape of an eval episode's JSON line."""

from __future__ import annotations

import json

import pytest

from engine.language.understand import front_end
from sim.eval_cli import episode, summary
from sim.referee import Unstageable, stage
from sim.worlds import world_path

WORLD = world_path("apartment")
FIELDS = ["sentence", "seed", "robot", "tasks", "outcome", "success", "score", "checks", "sim_s", "wall_s", "failure"]


def tasks_of(sentence: str) -> list:
    return front_end(WORLD).tasks_for(sentence)


def test_the_named_object_goes_where_the_command_says() -> None:
    st = stage(WORLD, tasks_of("Go to the kitchen then find a cola and get it and bring it to me"), seed=1)
    assert st.objects["cola"] in ("kitchen table", "kitchen counter")  # the open placements of the kitchen
    assert {"object": "cola", "location": st.objects["cola"]} in st.data["placements"]
    assert sum(p["object"] == "cola" for p in st.data["placements"]) == 1


def test_the_named_person_stands_by_the_named_place() -> None:
    st = stage(WORLD, tasks_of("Guide Robin from the desk to the kitchen"), seed=2)
    robin = st.people["Robin"]
    assert robin["room"] == "office" and robin["posture"] == "standing" and robin["path"] == []
    desk = next(f for f in st.data["furniture"] if f["name"] == "desk")
    assert 0.3 < ((robin["pose"][0] - desk["approach"][0]) ** 2 + (robin["pose"][1] - desk["approach"][1]) ** 2) ** 0.5 < 2.2
    assert len({p["name"] for p in st.data["people"]}) == len(st.data["people"])  # names stay unique


def test_a_waving_person_is_staged_waving() -> None:
    st = stage(WORLD, tasks_of("answer a question to the waving person in the bedroom"), seed=3)
    (person,) = st.people.values()
    assert person["gesture"] == "waving" and person["room"] == "bedroom"


def test_a_place_the_world_lacks_is_unstageable() -> None:
    from engine.tasks import Task

    with pytest.raises(Unstageable, match="no place 'garage'"):
        stage(WORLD, [Task(kind="find_object", args={"object": "cola", "where": "garage"})], seed=0)


def test_an_episode_line_has_exactly_the_issue_fields_and_says_why_it_did_not_run(monkeypatch: pytest.MonkeyPatch) -> None:
    import sim.referee

    def refuse(*_a: object, **_k: object) -> None:
        raise Unstageable("room 'hallway' has no open placement to put an object on")

    monkeypatch.setattr(sim.referee, "stage", refuse)
    line = episode({"sentence": "bring me a banana from the hallway cabinet", "seed": 4, "robot": "hsr",
                    "world": "apartment", "time_limit": 10.0, "record": None})
    assert list(line) == FIELDS
    assert line["outcome"] == "unstageable" and line["success"] is False
    assert "hallway" in line["failure"]["reason"] and line["tasks"][0] == "navigate(to=hallway cabinet)"
    json.dumps(line)
    bad = episode({"sentence": "fly to the moon", "seed": 0, "robot": "hsr", "world": "apartment", "time_limit": 10.0, "record": None})
    assert bad["outcome"] == "not_understood" and list(bad) == FIELDS
    per, reasons = summary([line, bad])
    assert per["navigate"] == [1, 0] and sum(reasons.values()) == 2


def test_a_person_met_before_walks_on_to_the_next_place_named() -> None:
    st = stage(WORLD, tasks_of("meet Robin at the coat rack then locate them in the living room"), seed=200)
    robin = st.people["Robin"]
    assert robin["room"] == "hallway"  # met at the coat rack first
    ((at, who, pose),) = st.moves
    tasks = tasks_of("meet Robin at the coat rack then locate them in the living room")
    assert who == "Robin" and tasks[at].kind == "navigate" and tasks[at].args["to"] == "living room"
    assert 3.5 <= pose[0] <= 10.0 and 4.5 <= pose[1] <= 9.0  # a spot in the living room
