"""What confirms a grasp and what finds a place, without the simulator: the hold is judged from the
hand's own measurements (the finger tips rose, the wrist carries a *weight*, the fingers stayed
apart), and the free-spot search ignores the held object a wrist camera sees in front of it.

The faults here are the measurements a false "held" came from: a lift that did not happen, a hand
pressed on or caught on something (a large force sideways or upwards), fingers that closed on
nothing or whose tips met under a flat thing that stayed on the table.
"""

from __future__ import annotations

import dataclasses
import math
from types import SimpleNamespace

import numpy as np
import pytest

from robots.hal import CameraIntrinsics, RGBDImage
from skills.manipulation.grasp import confirm_hold
from skills.manipulation.params import PARAMS
from skills.manipulation.place import free_spot

P = PARAMS["hsr"]


def hold(rose=0.08, lift=0.08, f=(0.2, 0.0, 3.4), gap=0.05):  # type: ignore[no-untyped-def]
    return confirm_hold(rose, lift, np.array(f, float), gap, P.min_gap, P.min_load)


def test_a_weight_hanging_from_the_lifted_hand_is_held() -> None:
    assert hold() == (True, "")  # a 0.35 kg can: 3.4 N down, read as +z in the base frame


@pytest.mark.parametrize(("kw", "why"), [
    ({"rose": 0.004}, "did not rise"),                     # the lift stalled: the load proves nothing
    ({"f": (0.05, 0.02, 0.08)}, "no load"),                # slipped out or stayed on the table
    ({"f": (0.1, 0.0, -6.0)}, "no weight"),                # the hand pressed on something (pushed upwards)
    ({"f": (6.5, 0.3, 1.0)}, "no weight"),                 # caught on something: pulled sideways
    ({"gap": 0.002}, "fingers closed"),                    # nothing between the fingers
    ({"gap": 0.002, "f": (1.28, 0.04, 1.25)}, "fingers closed"),  # tips met under a bar left on the table
])
def test_faults_that_once_read_as_held_are_not(kw, why) -> None:  # type: ignore[no-untyped-def]
    ok, reason = hold(**kw)
    assert not ok and why in reason


def test_a_light_thing_held_from_above_reads_sideways_and_is_still_held() -> None:
    # after a lift from above the simulated sensor reads 1-3 N sideways beside the weight (MSR-1)
    assert hold(f=(-2.37, 0.01, -0.39))[0]
    assert hold(f=(-3.02, 0.14, 0.49))[0]


# -- the free spot, seen past the held object -------------------------------------------------

K = CameraIntrinsics(fx=300.0, fy=300.0, cx=160.0, cy=120.0, width=320, height=240)
"""0.53 x 0.40 m of table top from 0.5 m: beyond a view's border nothing is support, so a disc
for a 7 cm thing must fit inside it."""


def _looking_down(height: float = 0.5) -> np.ndarray:
    """A camera ``height`` m over a table top at z = 0.75, its optical axis straight down."""
    T = np.eye(4)
    T[:3, :3] = np.diag([1.0, -1.0, -1.0])
    T[:3, 3] = [1.0, 0.0, 0.75 + height]
    return T


def _table_view(held: bool) -> RGBDImage:
    depth = np.full((K.height, K.width), 0.5, np.float32)  # the table top everywhere
    if held:
        depth[40:80, 50:110] = 0.12  # the held object a hand's length ahead of a wrist camera
    return RGBDImage(rgb=np.zeros((K.height, K.width, 3), np.uint8), depth=depth, intrinsics=K, pose=_looking_down())


def test_free_spot_ignores_the_held_object_in_view() -> None:
    centre, robot_xy = np.array([1.0, 0.0, 0.75]), np.array([0.2, 0.0])
    assert free_spot(_table_view(False), centre, 0.07, robot_xy) is not None
    # the held object's points (0.38 m over the table) are taken for something standing on it
    tip = np.array([1.0, 0.0, 0.75 + 0.5 - 0.12])
    blocked = free_spot(_table_view(True), centre, 0.07, robot_xy, height=0.75)
    seen = free_spot(_table_view(True), centre, 0.07, robot_xy, height=0.75, exclude=[(tip, 0.15)])
    assert seen is not None
    spot = seen[0]
    assert abs(spot[2] - 0.75) < 1e-6
    if blocked is not None:  # what it hides is unknown, never free: a spot outside its shadow
        assert math.hypot(*(blocked[0][:2] - centre[:2])) > 0.05


def test_a_free_spot_lies_inside_what_was_seen() -> None:
    # beyond the view's border nothing was seen: a spot on it (cv2's default border let the
    # erosion pass there) was 1.6 cm past a table's edge and the soap fell off (MSR-1 seed 287)
    centre, robot_xy = np.array([1.0, 0.0, 0.75]), np.array([0.2, 0.0])
    found: list[np.ndarray] = []
    spot, _ = free_spot(_table_view(False), centre, 0.07, robot_xy, spots_out=found)
    half = np.array([K.width / 2, K.height / 2]) / K.fx * 0.5  # the view's half size on the table
    r = 0.07 / 2 + 0.03
    assert found and np.allclose(found[0], spot)
    for p in found:
        assert np.all(np.abs(p[:2] - np.array([1.0, 0.0])) <= half - r + 0.011)


def test_free_spot_merges_several_views() -> None:
    centre, robot_xy = np.array([1.0, 0.0, 0.75]), np.array([0.2, 0.0])
    a = _table_view(True)
    b = dataclasses.replace(a, depth=np.full_like(a.depth, np.nan))  # a view that saw nothing
    tip = np.array([1.0, 0.0, 0.75 + 0.5 - 0.12])
    assert free_spot([a, b], centre, 0.07, robot_xy, height=0.75, exclude=[(tip, 0.15), None]) is not None


# -- the simulated hand's hold gate: a squeeze, not pads resting on a face -------------------

class _FakeClient:
    """Just what ``SimGripper._squeezed`` asks PyBullet: contacts, link and body positions."""

    def __init__(self, normal: tuple[float, float, float]) -> None:
        self.normal = normal

    def getContactPoints(self, bodyA=None, bodyB=None):  # PyBullet's names
        # (flag, A, B, linkA, linkB, posA, posB, normalOnB, distance, force): one contact per pad
        return [(0, 1, 7, link, -1, (0, 0, 0), (0, 0, 0), self.normal, 0.0, 5.0) for link in (10, 20)]

    def getLinkState(self, body, link):
        return ((0.0, -0.05 if link == 10 else 0.05, 0.8),)

    def getBasePositionAndOrientation(self, body):
        return ((0.0, 0.0, 0.78), (0.0, 0.0, 0.0, 1.0))


def _gripper(normal: tuple[float, float, float]):  # type: ignore[no-untyped-def]
    from sim.parts.gripper import SimGripper

    g = SimGripper.__new__(SimGripper)
    g.r = SimpleNamespace(body=1, pc=_FakeClient(normal), movable_bodies=lambda: [7])
    g.pads, g.fingers = [10, 20], [{10}, {20}]
    return g


def test_pads_resting_on_a_plate_from_above_do_not_hold_it() -> None:
    # the generated home's plate: both pads on its top face (vertical normals), its centre between
    # them; the hold had lifted it stuck under the open fingers and the pick said it was held
    assert _gripper((0.0, 0.0, 1.0))._squeezed() is None


def test_pads_squeezing_from_the_sides_hold() -> None:
    assert _gripper((0.0, 1.0, 0.0))._squeezed() == 7


def _measuring_hand(gap: float, closing: bool = True, moving: bool = False):  # type: ignore[no-untyped-def]
    """A simulated HSR hand whose fingers read ``gap``, told to close fully (or to open)."""
    from robots import load_robot
    from robots.hal import ActionHandle
    from sim.parts.gripper import SimGripper

    g = SimGripper.__new__(SimGripper)
    g.model = load_robot("hsr").gripper
    g.closing, g.target_angle = closing, g.model.command_range[0 if closing else 1]
    g.handle = ActionHandle("gripper")
    if not moving:
        g.handle.succeed()
    g.get_distance = lambda: gap  # type: ignore[method-assign]
    g._squeezed = lambda sides=True: (_ for _ in ()).throw(AssertionError("grasp_detected read contacts"))  # type: ignore[method-assign]
    return g


def test_grasp_detected_is_the_finger_gap_stalled_short_of_closed_not_contacts() -> None:
    # the HAL's field is what a real hand measures: the fingers stopped short of where they were
    # sent (a can: 6 cm), not a contact query (the fake throws if read) nor the object's centre
    assert _measuring_hand(0.06).grasp_detected
    assert not _measuring_hand(0.002).grasp_detected  # closed on nothing (a 2 mm pad gap)
    assert not _measuring_hand(0.06, moving=True).grasp_detected  # still closing: nothing to tell yet
    assert not _measuring_hand(0.13, closing=False).grasp_detected  # opened
