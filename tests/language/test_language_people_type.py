"""What people type at the REPL: polite frames, the arena's synonyms, counting and opening, an
object without a place, serving everyone; and every task the language produces is a known kind
(engine.tasks.KINDS) with known arguments."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from engine.tasks import KINDS

BARE = "fetch me an apple from the coffee table"
POLITE = ["please could you", "would you mind", "can you", "could you please", "please", "would you please",
          "i need you to", "hey robot, could you", "can you please", "i would like you to"]


@pytest.mark.parametrize("frame", POLITE)
def test_polite_frames_change_nothing(apartment, frame):
    bare = apartment.understand(BARE)
    u = apartment.understand(f"{frame} {BARE}?")
    assert bare.ok and u.ok and u.steps == bare.steps, u.as_json()


def test_would_you_mind_with_the_gerund(apartment):
    assert apartment.understand("Would you mind fetching me an apple from the coffee table?").steps == \
        apartment.understand(BARE).steps


REPL_EXAMPLES = {  # issue #9, point 3: each typed at the REPL, with the tasks it must give
    "count the spoons in the sink": [
        ("navigate", {"to": "sink"}), ("count", {"what": "objects", "object": "spoon", "where": "sink"}),
        ("navigate", {"to": "operator"}), ("say", {"info": "$count", "to": "operator"})],
    "open the door to the bedroom": [("open_door", {"to": "bedroom"})],
    "find someone in the kitchen": [("navigate", {"to": "kitchen"}), ("find_person", {"where": "kitchen"})],
    "could you please fetch me an orange": [
        ("navigate", {"to": "coffee table"}), ("find_object", {"object": "orange", "where": "coffee table"}),
        ("pick", {"object": "orange"}), ("navigate", {"to": "operator"}), ("give", {"object": "orange", "to": "operator"})],
    "put the milk in the fridge": [
        ("find_object", {"object": "milk", "candidates": ["refrigerator", "side table"]}), ("pick", {"object": "milk"}),
        ("navigate", {"to": "refrigerator"}), ("place", {"object": "milk", "on": "refrigerator"})],
}


@pytest.mark.parametrize("sentence", list(REPL_EXAMPLES))
def test_the_five_repl_examples(apartment, sentence):
    u = apartment.understand(sentence)
    assert u.ok, u.as_json()
    assert [(s["kind"], s["args"]) for s in u.steps] == REPL_EXAMPLES[sentence]


MORE = [
    "Could you open the fridge?",
    "Please close the door to the office",
    "How many apples are on the coffee table?",
    "count the people in the living room",
    "Grab the apple and put it on the desk",  # no place said: where apples are kept
    "bring me the milk",  # two places keep drinks: search them
    "would you mind taking the coke from the fridge to the sofa table",  # refused: no such table
    "go to the sofa and find Jamie",
    "serve drinks to everyone in the living room",
    "serve drinks to everyone",
    "Please offer snacks to everybody in the kitchen",
    "Go to the kitchen, find the cola, and bring it to me please",
    "Could you please describe the person sitting at the couch to me",
    "describe the person at the desk",  # no posture said: still a person, not the desk's objects
    "describe the objects on the desk",
    "pour some cereal in a bowl",
]


def test_people_type_golden(apartment, golden):
    golden("language/people_type.json",
           {s: apartment.understand(s).as_json() for s in list(REPL_EXAMPLES) + MORE + [f"{POLITE[0]} {BARE}"]})


@pytest.mark.parametrize(("sentence", "kind"), [
    ("describe the person at the desk", "describePrsAtBeac"), ("describe the person at the desk to me", "describePrsAtBeac"),
    ("describe to me the person at the coat rack", "describePrsAtBeac"), ("describe the objects on the desk", "describeObjOnPlcmt"),
    ("tell me how the person at the desk looks like", "describePrsAtBeac")])
def test_describe_a_person_without_a_posture_is_a_person(apartment, sentence, kind):
    """It parsed (by the fallback) as describing the desk's objects: the grammar wanted a posture."""
    u = apartment.understand(sentence)
    assert u.method == "grammar" and [c["kind"] for c in u.clauses] == [kind], u.as_json()
    if kind == "describePrsAtBeac":
        assert [s["kind"] for s in u.steps][:3] == ["navigate", "find_person", "describe"]


def test_an_object_without_a_place_is_searched_where_it_is_kept(apartment):
    u = apartment.understand("Grab the apple and put it on the desk")
    assert u.steps[:2] == [{"kind": "navigate", "args": {"to": "coffee table"}},
                           {"kind": "find_object", "args": {"object": "apple", "where": "coffee table"}}]


def test_serving_everyone_is_a_loop_over_the_people_found(apartment):
    for sentence in ("serve drinks to everyone in the living room", "Please offer snacks to everybody in the kitchen"):
        steps = apartment.understand(sentence).steps
        assert [s["kind"] for s in steps] == ["navigate", "find_person", "for_each"], sentence
        assert steps == [s for s in steps if s["kind"] != "serve"]
        assert steps[1]["args"]["count"] == "all"
        loop = steps[2]["args"]
        assert loop["over"] == "$people" and loop["item"] == "$person"
        assert [s["kind"] for s in loop["do"]] == ["navigate", "ask", "find_object", "pick", "navigate", "give"]
        assert loop["do"][-1]["args"]["to"] == "$person"


def test_serve_drinks_to_everyone_loops_over_the_people_around_the_robot(apartment):
    steps = apartment.understand("serve drinks to everyone").steps
    assert [s["kind"] for s in steps] == ["find_person", "for_each"]
    assert steps[0]["args"] == {"count": "all"} and steps[1]["args"]["over"] == "$people"


def _steps(obj):
    if isinstance(obj, dict):
        if "kind" in obj and "args" in obj and isinstance(obj["args"], dict):
            yield obj
        for v in obj.values():
            yield from _steps(v)
    elif isinstance(obj, list):
        for v in obj:
            yield from _steps(v)


def test_every_task_in_the_goldens_is_a_known_kind_with_known_arguments():
    golden_dir = Path(__file__).resolve().parents[1] / "golden" / "language"
    seen = set()
    for path in golden_dir.glob("*.json"):
        for row in _steps([v.get("tasks", []) for v in _rows(json.loads(path.read_text()))]):
            kind, args = row["kind"], row["args"]
            assert kind in KINDS, (path.name, kind)
            assert set(args) <= KINDS[kind][0], (path.name, kind, set(args) - KINDS[kind][0])
            seen.add(kind)
    assert {"open_door", "close_door", "pour", "describe", "for_each", "ask"} <= seen


def _rows(data):
    if isinstance(data, dict) and "tasks" in data:
        return [data]
    if isinstance(data, dict):
        return [r for v in data.values() for r in _rows(v)]
    if isinstance(data, list):
        return [r for v in data for r in _rows(v)]
    return []


def test_largest_is_the_describe_skills_biggest(apartment):
    """Eval seed 438: describe_objects refused 'largest' (its words: biggest, smallest, ...)."""
    from typing import get_args

    from skills.perception.skills import Superlative

    u = apartment.understand("Tell me what is the largest object on the bookshelf")
    (describe,) = [s for s in u.steps if s["kind"] == "describe"]
    assert describe["args"]["property"] == "biggest" and "biggest" in get_args(Superlative)
