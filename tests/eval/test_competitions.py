"""Competition missions: each validates and runs its whole logic on dry (skills stubbed, outputs
written as perception would), each stager sets up a world the loader accepts, and each score sheet
gives full points for a world where the job was done and none for the untouched set-up (the
sheets read a truth object here, the simulator's oracle in ``homebot eval``)."""

from __future__ import annotations

import io
import json
import math
from pathlib import Path
from types import SimpleNamespace
from typing import Any

import pytest

from engine.dsl.validate import Validator
from sim.competitions import COMPETITIONS, MISSIONS_DIR, on_piece, stage
from sim.worlds import world_path
from skills.perception.models import ObjectPose

WORLD = world_path("apartment").resolve()


def run_dry(path: Path, stubs: dict[str, tuple[list[str], dict[str, Any]]], inputs: dict[str, Any] | None = None) -> tuple[str, list[dict]]:
    """Run a mission on dry with stubs that also write their output ports (perception's results)."""
    from engine.dry import create_backend
    from engine.dsl.mission import global_blackboard, load, root_node
    from engine.registry import skills as registered
    from engine.runner import Runner
    from engine.stubs import Stub, apply_stubs, check_stubs, parse_steps
    from engine.trace import Tracer

    mf = load(path)
    root = root_node(mf)
    table = {n: Stub(n, [st for t in texts for st in parse_steps(t, n)], writes) for n, (texts, writes) in stubs.items()}
    check_stubs(table, registered())
    apply_stubs(root, table)
    bb = global_blackboard(mf)
    for k, v in (inputs or {}).items():
        bb.set(k, v)
    sink = io.StringIO()
    result = Runner(root, backend=create_backend(seed=0), tracer=Tracer(sink), blackboard=bb, max_time=3000).run()
    return result.outcome, [json.loads(x) for x in sink.getvalue().splitlines()]


def seen(label: str) -> ObjectPose:
    return ObjectPose(label=label, position=[1.0, 6.0, 0.8])


def said(trace: list[dict]) -> list[str]:
    return [e["message"][5:] for e in trace if str(e.get("message", "")).startswith("say: ")]


OK = {"navigate": (["succeeded@3"], {}), "find_object": (["succeeded@2"], {"object": seen("cola")}),
      "pick": (["succeeded@3"], {}), "place": (["succeeded@2"], {}), "find_person": (["succeeded@1"], {}),
      "move_hand_to": (["succeeded@1"], {}), "gripper": (["succeeded@1"], {}), "arm_pose": (["succeeded@1"], {}),
      "ask": (["succeeded@1"], {"answer": "cola"}), "follow_person": (["succeeded@20"], {}),
      "go_to_person": (["succeeded@3"], {}), "storage_location": (["succeeded"], {"location": "desk"}),
      "hand_over": (["succeeded@2"], {})}


@pytest.mark.parametrize("name", sorted(COMPETITIONS))
def test_every_competition_mission_is_valid(name: str) -> None:
    Validator().validate(MISSIONS_DIR / f"{name}.yaml")


def test_storing_groceries_stores_until_the_table_is_clear_on_dry() -> None:
    detect = (["succeeded@1"] * 3 + ["not_found@1"] * 2, {"object": seen("cola")})
    outcome, trace = run_dry(MISSIONS_DIR / "storing_groceries.yaml", {**OK, "detect_objects": detect})
    assert outcome == "succeeded"
    places = [e for e in trace if e.get("event") == "enter" and e["path"].endswith("/put/put_down")]
    assert len(places) == 3  # three objects stored, then the table was seen empty twice: the repeat stopped
    assert said(trace)[-1] == "I have stored the groceries."


def test_tidy_up_takes_each_object_where_its_category_belongs_on_dry() -> None:
    outcome, trace = run_dry(MISSIONS_DIR / "tidy_up_here.yaml", {**OK, "detect_objects": (["succeeded@1"], {"object": seen("soap")})})
    assert outcome == "succeeded"
    assert sum(e.get("event") == "enter" and e["path"].endswith("tidy_one/belongs") for e in trace) == 3


def test_egpsr_takes_the_request_of_the_person_raising_a_hand_on_dry() -> None:
    outcome, trace = run_dry(MISSIONS_DIR / "egpsr.yaml", {**OK, "detect_objects": (["not_found@1"], {}),
                                                            "ask": (["succeeded@1"], {"answer": "bring me a cola"})})
    assert outcome == "succeeded"
    assert "You asked me: bring me a cola. I will tell the operator." in said(trace)


def test_carry_my_luggage_and_bring_me_run_on_dry() -> None:
    outcome, trace = run_dry(MISSIONS_DIR / "carry_my_luggage.yaml", OK)
    assert outcome == "succeeded" and said(trace)[-1] == "Here is your bag."
    assert "I will follow you, operator. Please walk to the kitchen." in said(trace)
    outcome, trace = run_dry(MISSIONS_DIR / "bring_me.yaml", OK, {"object": "water", "room": "bedroom"})
    assert outcome == "succeeded" and "Here is the water. Please take it." in said(trace)


def test_follow_says_when_the_person_is_lost_and_searches_on_dry() -> None:
    outcome, trace = run_dry(MISSIONS_DIR.parent / "tasks" / "follow.yaml",
                             {**OK, "follow_person": (["lost@5", "succeeded@5"], {})}, {"person": "Alex", "to": "kitchen"})
    assert outcome == "succeeded"
    assert said(trace) == ["I will follow you, Alex. Please walk to the kitchen.", "I lost sight of Alex. Please wait for me.",
                           "I see you again, Alex. Please go on.", "I followed you, Alex."]


# ----------------------------------------------------------------------------- score sheets
class FakeTruth:
    """The judge's view of a world: object positions from the staged placements (or as moved)."""

    def __init__(self, data: dict, moved: dict[str, tuple[float, float, float]] | None = None, said: list[str] | None = None) -> None:
        self.d = data
        self.moved = moved or {}
        self._said = said or []
        self.b = SimpleNamespace(agents=SimpleNamespace(agents={}))

    def obj(self, name: str) -> tuple[float, float, float] | None:
        if name in self.moved:
            return self.moved[name]
        loc = next((p["location"] for p in self.d["placements"] if p["object"] == name), None)
        f = next(f for f in self.d["furniture"] if f["name"] == loc)
        return (f["pose"][0], f["pose"][1], f["size"][2] * 0.6)

    def robot(self) -> tuple[float, float]:
        return tuple(self.d["robot_start"][:2])  # type: ignore[return-value]

    def said(self) -> list[str]:
        return self._said


def at(data: dict, piece: str, dx: float = 0.0, z: float | None = None) -> tuple[float, float, float]:
    f = next(f for f in data["furniture"] if f["name"] == piece)
    return (f["pose"][0] + dx * math.sin(math.radians(f["pose"][2])), f["pose"][1] + dx * math.cos(math.radians(f["pose"][2])),
            z if z is not None else f["size"][2] * 0.5)


@pytest.mark.parametrize("name", ["storing_groceries", "tidy_up_here", "clean_the_table", "bring_me"])
def test_an_untouched_setup_scores_nothing_and_the_stager_fits(name: str) -> None:
    st, setup = stage(name, WORLD, seed=4)
    sheet = COMPETITIONS[name].score(FakeTruth(st.data), setup)
    assert sheet and all(set(i) == {"what", "expected", "observed", "ok", "points", "max"} for i in sheet)
    assert sum(i["points"] for i in sheet if "next to" not in i["what"]) == 0


def test_storing_groceries_sheet_counts_each_object_in_the_cabinet() -> None:
    st, setup = stage("storing_groceries", WORLD, seed=4)
    objs = list(setup.objects)
    moved = {o: at(st.data, "bookshelf", dx=-0.35 + 0.15 * k, z=0.7) for k, o in enumerate(objs[:3])}
    sheet = COMPETITIONS["storing_groceries"].score(FakeTruth(st.data, moved), setup)
    stored = [i for i in sheet if i["what"].endswith("in the bookshelf")]
    assert [i["ok"] for i in stored] == [True, True, True, False, False]
    assert sum(i["points"] for i in sheet if "taken" in i["what"]) == 30


def test_tidy_sheet_wants_each_object_at_its_category_place() -> None:
    st, setup = stage("tidy_up_here", WORLD, seed=5)
    data = st.data
    homes = {o: next(loc["name"] for loc in data["locations"] if loc.get("category") == next(x["category"] for x in data["objects"] if x["name"] == o)
                     and loc.get("placement") and next(f for f in data["furniture"] if f["name"] == loc["name"]).get("kind") not in ("refrigerator", "drawer_cabinet"))
             for o in setup.objects}
    moved = {o: at(data, h) for o, h in homes.items()}
    assert all(on_piece(data, moved[o], h) for o, h in homes.items())
    sheet = COMPETITIONS["tidy_up_here"].score(FakeTruth(data, moved), setup)
    assert sum(i["points"] for i in sheet) == sum(i["max"] for i in sheet) == 30 * len(setup.objects)


def test_clean_the_table_carries_what_it_found_to_the_sink_on_dry() -> None:
    outcome, trace = run_dry(MISSIONS_DIR / "clean_the_table.yaml", OK)
    assert outcome == "succeeded" and "I could not pick up the ." not in said(trace)
    assert sum(e.get("event") == "bb" and e["key"] == "on" and e["value"] == "sink" for e in trace) == 4  # four rounds placed
