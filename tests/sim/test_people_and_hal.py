"""People are bodies the sensors see, with their gestures; every HAL part is implemented."""

from __future__ import annotations

import math

import numpy as np
import pybullet as pb
import pytest
from pybullet_utils.bullet_client import BulletClient

import robots.hal as hal
from sim.people import posed_links
from sim.urdfgen import write_urdf
from sim.world import quiet_stdout
from sim.worlds.schema import Person

from simtools import run


def _aabb(tmp_path, gesture: str) -> tuple[np.ndarray, np.ndarray]:  # type: ignore[no-untyped-def]
    p = Person(name="Robin", room="lab", pose=(0.0, 0.0, 0.0), gesture=gesture, height=1.7)
    with quiet_stdout():
        pc = BulletClient(pb.DIRECT)
        bid = pc.loadURDF(str(write_urdf(tmp_path, gesture, posed_links(p))), (0, 0, 0.8), useFixedBase=True,
                          flags=pb.URDF_MERGE_FIXED_LINKS)
    lo, hi = np.array(pc.getAABB(bid, -1)), None
    for j in range(-1, pc.getNumJoints(bid)):
        a = np.array(pc.getAABB(bid, j))
        lo = np.minimum(lo, a[0]) if hi is not None else a[0]
        hi = np.maximum(hi, a[1]) if hi is not None else a[1]
    pc.disconnect()
    return lo, hi


def test_gestures_change_the_body_where_a_camera_sees_it(tmp_path) -> None:
    lo, hi = _aabb(tmp_path, "none")
    assert 1.6 < hi[2] < 1.8 and hi[1] < 0.3 and lo[1] > -0.3  # arms down, 1.7 m tall
    assert _aabb(tmp_path, "raising_left_arm")[1][2] > 1.85  # a hand 15 cm above the head
    assert _aabb(tmp_path, "raising_right_arm")[1][2] > 1.85
    assert _aabb(tmp_path, "pointing_left")[1][1] > 0.6  # the left arm sticks out to the left (+y)
    assert _aabb(tmp_path, "pointing_right")[0][1] < -0.6
    assert _aabb(tmp_path, "waving")[1][2] > 1.7


def test_lidar_and_camera_see_a_person(make_backend) -> None:
    # in the annex, looking at Robin (standing at (5.5, 0.6), facing +y, legs 9 cm either side)
    b = make_backend("hsr", start=(4.8, 2.5, math.degrees(math.atan2(0.6 - 2.5, 5.5 - 4.8))))
    scan = b.robot.lidar.scan()
    pts = scan.points() @ scan.pose[:2, :2].T + scan.pose[:2, 3]
    for leg in ((5.41, 0.6), (5.59, 0.6)):
        assert np.linalg.norm(pts - np.array(leg), axis=1).min() < 0.08, leg
    assert run(b, b.robot.head.look_at((5.5, 0.6, 1.2))).succeeded
    img = b.oracle.segmentation()
    names = b.oracle.names
    person = next(i for i, n in names.items() if n == "person Robin")
    assert (img.segmentation == person).sum() > 2000  # a person fills a good part of the view


def test_waving_is_animated(make_backend) -> None:
    b = make_backend("hsr", world="apartment")
    alex = b.world.people["Alex"]
    seen = set()
    for _ in range(10):
        b.step(0.05)
        seen.add(round(b.pc.getJointState(alex.body, 0)[0], 3))
    assert len(seen) > 5
    # and Alex walks his path
    x0 = b.pc.getBasePositionAndOrientation(alex.body)[0][0]
    for _ in range(20):
        b.step(0.05)
    assert b.pc.getBasePositionAndOrientation(alex.body)[0][0] - x0 > 0.3


PARTS = {"base": hal.MobileBase, "arm": hal.Arm, "gripper": hal.Gripper, "suction": hal.Suction, "head": hal.Head,
         "head_camera": hal.RGBDCamera, "camera": hal.RGBDCamera, "lidar": hal.Lidar, "wrist_ft": hal.ForceTorque,
         "speech": hal.Speech}


@pytest.mark.parametrize("robot", ["hsr", "msr1"])
def test_every_hal_part_the_robot_has_implements_its_protocol(make_backend, robot: str) -> None:
    b = make_backend(robot)
    r = b.robot
    assert isinstance(r, hal.Robot)
    for part, proto in PARTS.items():
        if r.has(part):
            assert isinstance(getattr(r, part), proto), part
        else:
            assert part in ("suction", "head", "head_camera") and robot == "msr1"
    h = run(b, r.speech.say("hello"))
    assert h.succeeded and b.robot.speech.log[-1][1] == "hello"
    js = r.arm.joint_state
    assert len(js.names) == len(js.positions) and set(r.arm.joint_names) <= set(js.names)


@pytest.mark.skipif(__import__("shutil").which("espeak-ng") is None, reason="espeak-ng is not installed")
def test_speech_is_written_as_wav_when_recording(make_backend, tmp_path) -> None:
    import wave

    b = make_backend("hsr", record=str(tmp_path))
    h = run(b, b.robot.speech.say("The cola is on the kitchen table"))
    assert h.succeeded
    wavs = sorted(tmp_path.glob("speech_*.wav"))
    assert [w.name for w in wavs] == ["speech_001.wav"]
    with wave.open(str(wavs[0])) as w:
        assert w.getnframes() / w.getframerate() > 1.0  # a spoken sentence, not an empty file
