"""The refrigerator sweep from beyond the free edge (no simulator): in the apartment kitchen
the wall 0.18 m from the hinge stops the held turn at ~40 deg and the cabinet's front leaves no
room for the MSR-1 inside the door's arc, so the hand reaches round the free edge; where it
starts and the turn about the hinge keep the footprint clear of the wall, the cabinet and the
leaf, with the hand inside the leaf's inner face."""

from __future__ import annotations

import math

import numpy as np

from sim.worlds import world_path
from skills.manipulation.fridge import about_hinge, fridge_frame
from skills.manipulation.whole_body import _rot, hook_pose

FRAME = fridge_frame(world_path("apartment"), "refrigerator")
RADIUS = 0.336 + 0.015 + 0.02  # the MSR-1's footprint and the margins kept
ANG, TARGET = math.radians(40.0), math.radians(72.0)


def kitchen(ang: float) -> np.ndarray:
    """What the lidar sees: the west wall, the cabinet's front beside the hinge, the open leaf."""
    wall = np.column_stack([np.full(150, 0.05), np.linspace(5.5, 9.0, 150)])
    cab = np.column_stack([np.linspace(0.25, 0.95, 40), np.full(40, 8.25)])
    u = _rot(FRAME.along, FRAME.opening_sign() * ang)
    leaf = FRAME.hinge + np.linspace(0.0, FRAME.width, 40)[:, None] * u
    return np.vstack([wall, cab, leaf])


def test_the_kitchen_leaf_at_40_deg_is_swept_from_beyond_its_free_edge() -> None:
    obstacles = kitchen(ANG)
    got = hook_pose(FRAME, FRAME.hinge, ANG, TARGET, 0.0, RADIUS, obstacles, lambda x: True)
    assert got is not None
    x_t, stand = got
    sign = FRAME.opening_sign()
    u = _rot(FRAME.along, sign * ANG)
    n_in = _rot(-FRAME.normal, sign * ANG)
    f = np.array([math.cos(stand.yaw), math.sin(stand.yaw)])
    assert f @ -u > 0.999  # facing the hinge along the leaf
    base = np.array([stand.x, stand.y]) + 0.22 * f
    tip = base + x_t * f
    rel = tip - FRAME.hinge
    assert 0.3 < rel @ u < FRAME.width  # on the leaf, short of its free edge
    assert 0.0 < rel @ n_in < 0.1  # just inside its inner face
    assert (np.array([stand.x, stand.y]) - FRAME.hinge) @ u > FRAME.width + 0.1  # the hand starts beyond the edge
    for k in range(9):  # the whole turn about the hinge stays clear of the wall and the cabinet
        q = about_hinge(FRAME.hinge, type(stand)(float(base[0]), float(base[1]), stand.yaw), sign * (TARGET - ANG) * k / 8)
        assert np.min(np.hypot(*(obstacles - np.array([q.x, q.y])).T)) > RADIUS


def test_no_pose_when_the_arm_reaches_nowhere_or_a_wall_blocks_the_turn() -> None:
    assert hook_pose(FRAME, FRAME.hinge, ANG, TARGET, 0.0, RADIUS, kitchen(ANG), lambda x: False) is None
    # a wall across the room side 0.9 m in front of the hinge: the turn about the hinge hits it
    near = np.column_stack([np.linspace(-1.0, 3.0, 200), np.full(200, FRAME.hinge[1] - 0.9)])
    assert hook_pose(FRAME, FRAME.hinge, ANG, TARGET, 0.0, RADIUS, np.vstack([kitchen(ANG), near]), lambda x: True) is None


def test_the_leaf_angle_is_the_leaf_not_the_wall_beside_the_hinge(monkeypatch) -> None:  # type: ignore[no-untyped-def]
    from skills.manipulation import fridge

    sign = FRAME.opening_sign()
    u = _rot(FRAME.along, sign * math.radians(74.0))
    out = _rot(FRAME.normal, sign * math.radians(74.0))  # the outer face's side
    r, z = np.meshgrid(np.linspace(0.05, 0.74, 40), np.linspace(0.45, 1.35, 20))
    leaf = FRAME.hinge + r.ravel()[:, None] * u + fridge.DOOR_T * out
    wy, wz = np.meshgrid(np.linspace(FRAME.hinge[1] - 0.7, FRAME.hinge[1], 60), np.linspace(0.45, 1.35, 20))
    wall = np.column_stack([np.full(wy.size, 0.05), wy.ravel()])
    pts = np.vstack([np.column_stack([leaf, z.ravel()]), np.column_stack([wall, wz.ravel()])])
    monkeypatch.setattr(fridge, "cloud", lambda image, centre, radius: pts)
    got = fridge.leaf_angle(None, FRAME)
    assert got is not None and abs(math.degrees(got) - 74.0) < 2.0  # a plain median read 105


def _kitchen_cloud(leaf_deg: float | None, leaf_rows: int = 20, wall_cols: int = 200) -> np.ndarray:
    """Depth points about the kitchen's hinge: the wall 0.175 m beyond it (dense), and the leaf's
    outer face at ``leaf_deg`` (``leaf_rows`` rows of points: 2 is a leaf seen edge-on)."""
    from skills.manipulation import fridge

    wy, wz = np.meshgrid(np.linspace(FRAME.hinge[1] - 0.7, FRAME.hinge[1], wall_cols), np.linspace(0.45, 1.35, 20))
    pts = [np.column_stack([np.full(wy.size, 0.05), wy.ravel(), wz.ravel()])]
    if leaf_deg is not None:
        sign = FRAME.opening_sign()
        u, out = _rot(FRAME.along, sign * math.radians(leaf_deg)), _rot(FRAME.normal, sign * math.radians(leaf_deg))
        r, z = np.meshgrid(np.linspace(0.05, 0.74, 40), np.linspace(0.45, 1.35, leaf_rows))
        xy = FRAME.hinge + r.ravel()[:, None] * u + fridge.DOOR_T * out
        pts.append(np.column_stack([xy, z.ravel()]))
    return np.vstack(pts)


def test_a_shut_door_beside_the_wall_reads_no_leaf_and_an_edge_on_leaf_is_found(monkeypatch) -> None:  # type: ignore[no-untyped-def]
    """close_fridge's measurement (``strict``): after the kitchen's sweep the camera looks along
    the leaf from beyond its free edge (few points) beside the dense wall; the leaf's bearing is
    the one with points at every radius, not the wall's (the densest bearing read 104 deg for a
    leaf at 75, and the shut door 107-111 deg open)."""
    from skills.manipulation import fridge

    for leaf, rows, want in ((None, 0, None), (78.0, 2, 78.0), (40.0, 20, 40.0)):
        pts = _kitchen_cloud(leaf, rows)
        monkeypatch.setattr(fridge, "cloud", lambda image, centre, radius, pts=pts: pts)
        got = fridge.leaf_angle(None, FRAME, strict=True)  # close_fridge's
        if want is None:
            assert got is None, math.degrees(got)
        else:
            assert got is not None and abs(math.degrees(got) - want) < 2.0, got
