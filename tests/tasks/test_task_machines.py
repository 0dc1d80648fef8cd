"""Task machines on dry with stubs: one machine per task kind, their recovery paths, golden traces.

The logic of each machine (which state follows which outcome) is proved here without a robot;
``tests/tasks/test_hri.py`` tests the conversation skills they use.
"""

from __future__ import annotations

from pathlib import Path

import pytest

from engine.dsl.validate import Validator
from engine.tasks import KINDS
from engine.testing import assert_golden, run_mission

ROOT = Path(__file__).resolve().parents[2]
TASKS = ROOT / "missions" / "tasks"
DATA = Path(__file__).parent / "data"
GOLDEN = ROOT / "tests" / "golden" / "tasks"
HAND = {"find_person": "succeeded@1", "move_hand_to": "succeeded@1", "gripper": "succeeded@1",
        "arm_pose": "succeeded@1", "hand_over": "succeeded@3"}


@pytest.mark.parametrize("kind", sorted(k for k in KINDS if k != "for_each"))
def test_every_kind_has_a_valid_machine_taking_its_arguments(kind: str) -> None:
    mf = Validator().validate(TASKS / f"{kind}.yaml")
    declared = set(mf.mission.inputs)
    assert KINDS[kind][0] <= declared, f"{kind}: the language's arguments {sorted(KINDS[kind][0] - declared)} are not inputs"


def test_headline_sentence_runs_every_task(update_goldens: bool) -> None:
    run = run_mission(DATA / "headline.yaml", stubs={"navigate": "succeeded@5", "find_object": "succeeded@3",
                                                     "pick": "succeeded@4", **HAND})
    assert run.outcome == "succeeded"
    assert "say: Here is the cola. Please take it." in run.logs()
    assert_golden(run, GOLDEN / "headline.jsonl", update=update_goldens)


def test_pick_recovers_by_approaching_again_after_a_missed_grasp(update_goldens: bool) -> None:
    run = run_mission(DATA / "headline.yaml", stubs={"navigate": "succeeded@5", "find_object": "succeeded@3",
                                                     "pick": "grasp_failed@2,succeeded@4", "approach": "succeeded@2", **HAND})
    assert run.outcome == "succeeded"
    assert run.entered("headline/t3/pick/reapproach")
    assert_golden(run, GOLDEN / "headline_regrasp.jsonl", update=update_goldens)


def test_find_object_searches_elsewhere_then_reports_aloud() -> None:
    run = run_mission(DATA / "headline.yaml", stubs={"navigate": "succeeded@5", "find_object": "not_found@3", **HAND})
    assert run.outcome == "failed"
    assert run.entered("headline/t2/find_object/search_elsewhere")
    assert "say: I could not find the cola." in run.logs()
    assert not run.entered("headline/t3/pick/grasp")  # abort policy: the rest is skipped


def test_serve_loops_over_the_people_found() -> None:
    run = run_mission(DATA / "serve.yaml", stubs={"ask": "succeeded@1", "find_object": "succeeded@2",
                                                  "pick": "succeeded@2", **HAND})
    assert run.outcome == "succeeded"
    assert "for_each: 2 element(s), 8 step(s)" in run.logs()
    assert run.entered("serve/t1/for_each/loop/t1_2_4/give/hand_over")


def test_ask_asks_again_once_then_reports() -> None:
    run = run_mission(DATA / "serve.yaml", stubs={"ask": "no_answer@1", "find_object": "succeeded@2",
                                                  "pick": "succeeded@2", **HAND})
    assert run.entered("serve/t1/for_each/loop/t1_1_1/ask/ask_again")
    assert "say: Nobody answered my question." in run.logs()


COMPETITIONS = ROOT / "missions" / "competitions"


def test_receptionist_welcomes_two_guests_on_dry() -> None:
    run = run_mission(COMPETITIONS / "receptionist.yaml", stubs={"navigate": "succeeded@3", "find_person": "succeeded@1",
                                                                "ask": "succeeded@1"})
    assert run.outcome == "succeeded"
    assert sum("please take a seat on the couch" in line for line in run.logs()) == 2
    assert "say: All guests are seated." in run.logs()


def test_receptionist_gives_up_when_a_guest_never_answers() -> None:
    run = run_mission(COMPETITIONS / "receptionist.yaml", stubs={"navigate": "succeeded@3", "find_person": "succeeded@1",
                                                                "ask": "no_answer@1"})
    assert run.outcome == "failed"
    assert "say: I could not welcome every guest." in run.logs()


def test_close_door_drives_into_the_room_and_tries_a_stuck_door_once_more() -> None:
    run = run_mission(TASKS / "close_door.yaml", stubs={"navigate": "succeeded@5", "close_door": "door_stuck@8,succeeded@8"},
                      inputs={"to": "bedroom"})
    assert run.outcome == "succeeded" and run.entered("close_door/into_room") and run.entered("close_door/close_again")
    run = run_mission(TASKS / "close_door.yaml", stubs={"close_door": "not_found@2"}, inputs={"door": "bedroom door"})
    assert run.outcome == "failed" and "say: I cannot close the bedroom door. Could someone please close it for me?" in run.logs()


def test_pick_grasps_what_was_found_before_when_it_is_not_in_view_again() -> None:
    """Eval seed 301 ("bring me the bowl"): the bowl found from the kitchen table's approach pose
    was not seen again by pick's look from the same spot; the recovery hands the pose seen before to
    the pick skill (which approaches and re-perceives it) before searching elsewhere."""
    from skills.perception.models import ObjectPose

    seen = ObjectPose(label="cola", position=[1.8, 6.3, 0.8], axes=[[1, 0, 0], [0, 1, 0], [0, 0, 1]], extent=[0.07, 0.07, 0.12])
    run = run_mission(DATA / "pick_seen.yaml", stubs={"find_object": "not_found@1", "pick": "succeeded@2"}, inputs={"it": seen})
    assert run.outcome == "succeeded"
    assert run.entered("pick_seen/t1/pick/grasp_seen")
    assert not run.entered("pick_seen/t1/pick/search_elsewhere")
    nothing = run_mission(DATA / "pick_seen.yaml", stubs={"find_object": "not_found@1", "pick": "succeeded@2"})
    assert nothing.outcome == "failed" and nothing.entered("pick_seen/t1/pick/search_elsewhere")


def test_follow_steps_into_the_place_the_person_walked_to() -> None:
    """Eval seed 400: Morgan stopped just past the office doorway; 1 m behind, the robot was still
    in the office when follow_person ended ("robot followed to the hallway": office)."""
    run = run_mission(DATA / "follow_to.yaml", stubs={"find_person": "succeeded@1", "follow_person": "succeeded@3",
                                                     "navigate": "succeeded@2"})
    assert run.outcome == "succeeded"
    assert run.entered("follow_to/t1/follow/step_in")
    assert "say: I followed you, Morgan." in run.logs()


def test_describe_objects_without_a_category_looks_the_placement_over_for_anything() -> None:
    """Eval seed 438: find_object's `what` got null ('bad parameters') and the episode stopped."""
    run = run_mission(DATA / "describe_any.yaml", stubs={"find_object": "not_found@2", "describe_objects": "succeeded@1"})
    assert run.outcome == "succeeded"
    assert run.entered("describe_any/t1/describe/look_over_all") and not run.entered("describe_any/t1/describe/look_over")


def test_a_shut_placement_is_opened_before_the_look_and_closed_after_the_pick() -> None:
    """The referee stages an object named IN the refrigerator there, behind its shut door: find_object
    opens it (open_fridge) before it looks, pick closes it (close_fridge) once the cola is held, and a
    count on it opens and closes it itself. A door that will not open is said, not looked through."""
    from engine.registry import skills as registered
    from engine.skill import SUCCEEDED, Skill
    from skills.perception.models import ObjectPose

    real = registered()["find_object"]

    class SeesCola(Skill):  # find_object on dry: the cola seen on the shelf
        name, Params, outcomes, outputs = "find_object", real.Params, real.outcomes, real.outputs

        def update(self) -> str:
            self.write("object", ObjectPose(label="cola", position=[0.5, 8.4, 0.7], axes=[[1, 0, 0], [0, 1, 0], [0, 0, 1]],
                                            extent=[0.066, 0.066, 0.12]))
            return SUCCEEDED

    skills = {**registered(), "find_object": SeesCola}
    stubs = {"shut_placement": "shut@1", "open_fridge": "succeeded@20", "pick": "succeeded@4",
             "close_fridge": "succeeded@15", "count_objects": "succeeded@1"}
    run = run_mission(DATA / "fridge_pick.yaml", stubs=stubs, skills=skills)
    assert run.outcome == "succeeded"
    order = [p for p in ("fridge_pick/t1/find_object/open_it", "fridge_pick/t1/find_object/look_where_said",
                         "fridge_pick/t2/pick/to_placement", "fridge_pick/t2/pick/grasp_inside", "fridge_pick/t2/pick/close_it",
                         "fridge_pick/t3/count/open_it", "fridge_pick/t3/count/count_objects", "fridge_pick/t3/count/close_it")]
    assert all(run.entered(p) for p in order)
    assert not run.entered("fridge_pick/t1/find_object/close_it")  # left open for the pick
    stuck = run_mission(DATA / "fridge_pick.yaml", stubs={**stubs, "open_fridge": "door_stuck@20"}, skills=skills)
    assert stuck.outcome == "failed" and not stuck.entered("fridge_pick/t1/find_object/look_where_said")
    assert "say: I could not open the refrigerator to find the cola." in stuck.logs()
    gone = run_mission(DATA / "fridge_pick.yaml", stubs={**stubs, "find_object": "not_found@3"}, skills=skills)
    assert gone.entered("fridge_pick/t1/find_object/close_it") and gone.entered("fridge_pick/t1/find_object/search_elsewhere")
    # a room said ("the plate in the hallway"): its placements one by one (eval seed 511)
    room = run_mission(DATA / "headline.yaml", stubs={"navigate": "succeeded@5", "find_object": "succeeded@3",
                                                      "shut_placement": "room@1", "pick": "succeeded@4", **HAND})
    assert room.outcome == "succeeded" and room.entered("headline/t2/find_object/look_in_room")
    assert not room.entered("headline/t2/find_object/look_where_said")
