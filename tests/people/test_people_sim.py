"""People perception on rendered, noisy RGB-D frames of seeded scenes (loose floors; the bench holds the targets)."""

from __future__ import annotations

import math

import pytest

pytest.importorskip("pybullet")

SEEDS = [0, 3, 6, 8]


@pytest.fixture(scope="module")
def frames():  # type: ignore[no-untyped-def]
    from sim.people_scenes import people_frames

    return list(people_frames("apartment", SEEDS))


def _nearest(found, truth):  # type: ignore[no-untyped-def]
    best = min(found, key=lambda p: math.dist(p.position[:2], truth.pose[:2]), default=None)
    return best if best is not None and math.dist(best.position[:2], truth.pose[:2]) < 0.5 else None


def test_upright_people_pose_gesture_and_position(frames) -> None:  # type: ignore[no-untyped-def]
    from skills.perception.people import PeopleDetector

    det = PeopleDetector()
    upright = [(fr, next(p for p in fr.truth if p.name == fr.target)) for fr in frames]
    upright = [(fr, t) for fr, t in upright if t.posture != "lying"]
    assert len(upright) >= 3
    pose_ok = gesture_ok = 0
    errors = []
    for fr, truth in upright:
        got = _nearest(det.detect(fr.image), truth)
        if got is None:
            continue
        pose_ok += got.pose == truth.posture
        gesture_ok += got.gesture == truth.gesture
        errors.append(math.dist(got.position[:2], truth.pose[:2]))
    n = len(upright)
    assert pose_ok / n >= 0.7 and gesture_ok / n >= 0.6, (pose_ok, gesture_ok, n)
    assert sorted(errors)[len(errors) // 2] < 0.1


def test_detect_people_skill_writes_typed_people(frames) -> None:  # type: ignore[no-untyped-def]
    from types import SimpleNamespace

    from engine.skill import SUCCEEDED
    from skills.perception.models import Person
    from skills.perception.people_skills import DetectPeople

    fr = frames[0]

    class Robot:
        camera = SimpleNamespace(capture=lambda: fr.image, frame_id=fr.image.frame_id)
        base = SimpleNamespace(pose=None)

        def has(self, part: str) -> bool:
            return part == "camera"

    board: dict = {}
    ctx = SimpleNamespace(robot=Robot(), clock=SimpleNamespace(now=lambda: 1.0), log=print, path="t",
                          blackboard=SimpleNamespace(get=lambda k, d=None: board.get(k, d), set=board.__setitem__))
    skill = DetectPeople(DetectPeople.Params(), ctx)
    skill.initialise()
    skill._t0 = -10.0  # the camera has settled
    assert skill.update() == SUCCEEDED
    people = board["perception.people"]
    assert people and all(isinstance(p, Person) for p in people)
    assert isinstance(board["perception.person"], Person)
    target = next(p for p in fr.truth if p.name == fr.target)
    assert min(math.dist(p.position[:2], target.pose[:2]) for p in people) < 0.4


@pytest.fixture(scope="module")
def bed_frames():  # type: ignore[no-untyped-def]
    from sim.people_scenes import people_frames

    # seeds whose person on the bed was lost before the cut above the measured mattress: a blue
    # jacket whose side reached below a fixed 10.5 cm under the head, a head shaded into the sheet
    return [fr for fr in people_frames("apartment", [403, 426])
            if next(p for p in fr.truth if p.name == fr.target).posture == "lying"]


def test_people_lying_on_the_bed_are_found_whole_with_their_clothes(bed_frames) -> None:  # type: ignore[no-untyped-def]
    from skills.perception.people import PeopleDetector

    assert len(bed_frames) == 2
    det = PeopleDetector()
    for fr in bed_frames:
        truth = next(p for p in fr.truth if p.name == fr.target)
        found = det.detect(fr.image)
        got = _nearest(found, truth)
        assert got is not None, [p.position for p in found]
        assert got.pose == "lying" and got.gesture == "none"
        assert math.dist(got.position[:2], truth.pose[:2]) < 0.2  # the pelvis, from the whole body's length
        parts = det.last_parts[found.index(got)]
        assert parts.features["mask_px"] > 5000  # the body, not only the head
        assert got.clothing == truth.clothing.type.replace("-", " ")
