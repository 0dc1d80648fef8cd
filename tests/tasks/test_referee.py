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
    assert [p["location"] for p in st.data["placements"] if p["object"] == "cola"] == [st.objects["cola"]]


@pytest.mark.parametrize(("sentence", "name", "spots"), [
    ("Navigate to the kitchen counter then look for an apple and grasp it and bring it to me", "apple", {"kitchen counter"}),
    ("Bring me a cola", "cola", {"side table"}),               # in the refrigerator by the seed: the open drinks placement
    ("Bring me the decorations", None, {"bedside table"}),     # the candidates' open one (the bookshelf is deep)
])
def test_the_named_object_is_put_on_the_reachable_part_of_an_open_placement(sentence: str, name: str | None, spots: set) -> None:
    """Eval seed 406: an apple staged 0.5 m back on the 0.6 m deep counter (z 0.94) was out of every
    base pose's reach; an orange 'from the refrigerator' would be behind its shut door."""
    import math
    import tempfile
    from pathlib import Path

    from sim.worlds.loader import load_world

    for seed in (0, 1) if name == "apple" else (0,):
        st = stage(WORLD, tasks_of(sentence), seed=seed)
        ((obj, spot),) = st.objects.items()
        assert (name is None or obj == name) and spot in spots
        f = next(f for f in st.data["furniture"] if f["name"] == spot)
        with tempfile.TemporaryDirectory() as tmp:
            world = load_world(st.write(Path(tmp)), seed=seed)
        o = next(o for o in world.objects if o.name == obj)
        half = f["size"][0] / 2  # the piece's front faces its yaw
        yaw = math.radians(f["pose"][2])
        along = (o.x - f["pose"][0]) * math.cos(yaw) + (o.y - f["pose"][1]) * math.sin(yaw)
        assert half - 0.25 <= along <= half, f"{obj} {half - along:.2f} m in from the {spot}'s front edge"


@pytest.mark.parametrize(("sentence", "name", "spot"), [
    ("Give me an orange from the refrigerator", "orange", "refrigerator"),
    ("take a spoon from the bookshelf and bring it to me", "spoon", "bookshelf"),
])
def test_an_object_named_in_a_shut_or_deep_placement_is_put_there(sentence: str, name: str, spot: str) -> None:
    """The command says where it is, and the arena offers that placement (``placement: true``): the
    referee puts it inside, on a shelf, not on an easier open table (the robot opens the door and
    reaches in, or fails and says so)."""
    st = stage(WORLD, tasks_of(sentence), seed=0)
    assert st.objects == {name: spot}
    assert [p["location"] for p in st.data["placements"] if p["object"] == name] == [spot]


@pytest.mark.parametrize("sentence", ["Please grasp the cola from the bed, place it on the refrigerator",
                                      "Tell me what is the biggest dish on the refrigerator",
                                      "tell me how many snacks there are on the refrigerator"])
def test_commands_about_the_refrigerator_are_staged_and_run(sentence: str) -> None:
    """The refrigerator is a placement of this arena: such commands are run (and judged), not set aside
    as unstageable, however hard they are for the robot."""
    stage(WORLD, tasks_of(sentence), seed=0)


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


@pytest.mark.parametrize(("sentence", "posture", "seat"), [
    ("find a sitting person in the living room and answer a question", "sitting", "referee chair 1"),  # Jamie has the couch
    ("find a sitting person in the bedroom and answer a question", "sitting", "referee chair 1"),  # no chair: one is brought
    ("find a sitting person in the office and answer a question", "sitting", "office chair"),       # the room's free chair
    ("look for a lying person in the kitchen and answer a quiz", "lying", "referee mat 1"),        # no bed: a mat on the floor
])
def test_a_sitting_or_lying_person_is_staged_so_and_on_something(sentence: str, posture: str, seat: str) -> None:
    """Eval: "the sitting person" was staged standing and could never be found as sitting."""
    from sim.worlds.loader import load_world

    st = stage(WORLD, tasks_of(sentence), seed=5)
    (person,) = st.people.values()
    assert person["posture"] == posture
    assert person["seat"] == seat
    piece = next(f for f in st.data["furniture"] if f["name"] == seat)
    assert piece["room"] == person["room"]
    assert ((person["pose"][0] - piece["pose"][0]) ** 2 + (person["pose"][1] - piece["pose"][1]) ** 2) ** 0.5 < 0.2
    for f in st.data["furniture"]:  # nobody on a place's approach pose (the robot must stand there)
        if f.get("approach"):
            assert ((person["pose"][0] - f["approach"][0]) ** 2 + (person["pose"][1] - f["approach"][1]) ** 2) ** 0.5 >= 0.75
    import tempfile
    from pathlib import Path

    with tempfile.TemporaryDirectory() as tmp:
        load_world(st.write(Path(tmp)))  # the staged world is valid (the piece fits, no approach pose blocked)


def test_the_count_judge_counts_only_people_with_every_attribute_named() -> None:
    from types import SimpleNamespace

    from sim.referee import _true_count, _wears
    from sim.worlds.schema import Clothing

    assert _wears(Clothing(colour="white", type="shirt"), "white", "shirts")
    assert not _wears(Clothing(colour="white", type="t-shirt"), "white", "shirts")
    assert _wears(Clothing(colour="white", type="t-shirt"), "white", "t shirts")
    assert not _wears(Clothing(colour="grey", type="shirt"), "white", None)
    assert _wears(Clothing(colour="grey", type="shirt"), "gray", None)

    spec = lambda **k: SimpleNamespace(spec=SimpleNamespace(**{"gesture": "none", "gender": "male", "posture": "standing",
                                                               "clothing": Clothing(), **k}))
    people = {"A": spec(posture="sitting"), "B": spec(), "C": spec(posture="sitting", clothing=Clothing(colour="white", type="shirt"))}
    pos = {"A": (1.0, 5.0), "B": (1.5, 5.0), "C": (2.0, 5.0)}  # all in the apartment's kitchen
    import yaml

    truth = SimpleNamespace(d=yaml.safe_load(WORLD.read_text()), b=SimpleNamespace(world=SimpleNamespace(people=people)),
                            person=lambda n: pos[n])
    assert _true_count(truth, {"what": "persons", "where": "kitchen"}) == 3
    assert _true_count(truth, {"what": "persons", "pose": "sitting", "where": "kitchen"}) == 2
    assert _true_count(truth, {"what": "persons", "color": "white", "clothes": "shirts", "where": "kitchen"}) == 1
    assert _true_count(truth, {"what": "persons", "where": "office"}) == 0


def test_the_judge_follows_a_categorys_it_to_the_member_picked_and_a_give_of_nothing_fails() -> None:
    """"Bring me the decorations": `$it` is whichever decoration was found; the give check had
    passed with nothing in the hand (any person holding nothing 'held' None)."""
    from types import SimpleNamespace

    import yaml

    from engine.tasks import Task
    from sim.referee import judge

    d = yaml.safe_load(WORLD.read_text())
    tasks = [Task(kind="find_object", args={"category": "decorations"}), Task(kind="pick", args={"object": "$it"}),
             Task(kind="navigate", args={"to": "operator"}), Task(kind="give", args={"object": "$it", "to": "operator"})]
    start = d["robot_start"]
    at_shelf = {"postcard": (9.6, 6.5, 0.9), "candle": (9.6, 6.3, 1.3)}
    in_hand = {"postcard": (8.9, 6.5, 0.95), "candle": (9.6, 6.3, 1.3)}
    snaps = {0: {"robot": (9.0, 6.5), "objects": at_shelf}, 1: {"robot": (9.0, 6.5), "objects": in_hand},
             2: {"robot": (start[0], start[1]), "objects": in_hand}}
    nobody = SimpleNamespace(agents={"Alex": SimpleNamespace(name="Alex", holding=None)})
    truth = SimpleNamespace(d=d, b=SimpleNamespace(agents=nobody), robot=lambda: (start[0], start[1]),
                            obj=lambda n: (start[0] + 3.0, start[1], 0.9) if n == "postcard" else None)
    checks = {c["what"]: c for c in judge(truth, tasks, snaps, ["succeeded"] * 4)}
    assert checks["robot found one of the decorations"]["ok"]
    assert checks["postcard in the robot's hand"]["ok"]  # the one the pick moved
    assert not checks["postcard handed to the operator"]["ok"]  # 3 m away, nobody holds it
    nothing = judge(truth, [Task(kind="give", args={"object": "$it", "to": "Alex"})], {}, ["succeeded"])
    assert nothing[0]["ok"] is False


def test_an_incomplete_command_gets_its_place_from_the_operator() -> None:
    """"Follow Jamie" (2019, incomplete): the robot asks the operator where Jamie is; the referee
    stages Jamie at a place and answers as the operator (it was unstageable: no place '$answer')."""
    from skills.hri.knowledge import read_reply
    from skills.hri.skills import phrase_question

    st = stage(WORLD, tasks_of("Follow Jamie"), seed=433)
    ((question, reply),) = st.operator.items()
    asked, expect = phrase_question("where is Jamie")
    assert question in asked.lower() and expect == "place"
    place = read_reply(reply, expect)
    f = next(f for f in st.data["furniture"] if f["name"] == place)
    jamie = st.people["Jamie"]
    assert jamie["room"] == f["room"]
    assert ((jamie["pose"][0] - f["approach"][0]) ** 2 + (jamie["pose"][1] - f["approach"][1]) ** 2) ** 0.5 < 2.2


def test_a_person_guided_to_a_place_counts_by_its_approach_pose() -> None:
    """Eval seed 437: the robot stopped on the coat rack's approach pose, Jamie 1 m behind it:
    2.2 m from the coat rack itself, judged 'not at the coat rack'."""
    from types import SimpleNamespace

    import yaml

    from engine.tasks import Task
    from sim.referee import judge

    d = yaml.safe_load(WORLD.read_text())
    for where, ok in (((3.95, 2.3), True), ((4.6, 3.9), False)):  # 1.1 m behind the approach pose (3.91, 1.2); across the hallway
        truth = SimpleNamespace(d=d, person=lambda n, w=where: w, robot=lambda: (3.91, 1.2))
        (check,) = judge(truth, [Task(kind="guide", args={"person": "Jamie", "to": "coat rack"})], {}, ["succeeded"])
        assert check["ok"] is ok, check


def test_the_staged_world_keeps_the_object_library_beside_it(tmp_path) -> None:  # type: ignore[no-untyped-def]
    """Perception reads objects/library.yaml beside the world file: the staged copy in a temporary
    folder had none, so every object was seen with no category, model or mass (eval seeds 472, 475:
    'the three lightest drinks on the side table' saw water, iced tea and cola and matched no drink)."""
    from skills.perception.library import load_library

    st = stage(WORLD, tasks_of("Tell me which are the three lightest drinks on the side table"), seed=475)
    lib = load_library(st.write(tmp_path))
    assert lib["cola"].category == "drinks" and lib["cola"].mass > 0


def test_on_a_piece_is_within_its_footprint() -> None:
    """Eval seeds 520, 521: an apple 11 cm in from the foot of the 2 m bed (0.9 m from its centre)
    was judged not on it; the floor beside it, or past its end, is not on it."""
    import yaml

    from sim.referee import _on_piece

    d = yaml.safe_load(WORLD.read_text())
    assert _on_piece(d, "bed", (8.06, 3.2, 0.59)) and _on_piece(d, "bed", (8.07, 3.01, 0.65))
    assert not _on_piece(d, "bed", (7.8, 3.2, 0.59)) and not _on_piece(d, "bed", (8.06, 3.2, 0.05))
