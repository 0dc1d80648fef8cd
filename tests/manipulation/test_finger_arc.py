"""The HSR hand's finger ends move along the palm axis as it closes; a grasp from above rides that
arc (``grasp.close_riding``). ``grasp.finger_reach`` must be the FK of the finger joints of the
robot file: the proximal joint at q, the distal at the mimic rule -q - 0.087, the finger tip frame
on the distal link. No simulator."""

from __future__ import annotations

import types
from pathlib import Path

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from robots.description import load_description
from skills.manipulation.grasp import finger_reach

ROOT = Path(__file__).resolve().parents[2]


def _tip_in_palm(desc, q: float) -> np.ndarray:  # type: ignore[no-untyped-def]
    """The left finger tip frame's origin in the palm frame by the joint tree, at motor angle q."""
    values = {m.joint: m.multiplier * q + m.offset for m in desc.mimic if m.leader == desc.gripper.motor_joint}
    joints = {j.name: j for j in desc.data.joints}
    T = np.eye(4)
    for name in ("hand_l_proximal_joint", "hand_l_distal_joint", "hand_l_finger_tip_frame_joint"):
        j = joints[name]
        T = T @ desc.joint_origin(name)
        if j.type == "revolute":
            M = np.eye(4)
            M[:3, :3] = Rotation.from_rotvec(np.asarray(j.axis, float) * values[name]).as_matrix()
            T = T @ M
    return T[:3, 3]


@pytest.mark.parametrize(("q_open", "q_shut"), [(0.57, 0.33), (0.41, 0.03), (1.2, 0.0), (0.3, -0.2)])
def test_finger_reach_is_the_fk_of_the_finger_joints(q_open: float, q_shut: float) -> None:
    desc = load_description(str(ROOT / "robots" / "hsr" / "hsr.yaml"))
    body = types.SimpleNamespace(desc=desc)
    drop_fk = _tip_in_palm(desc, q_shut)[2] - _tip_in_palm(desc, q_open)[2]  # along the palm's z, toward the fingers
    drop = finger_reach(body, q_shut) - finger_reach(body, q_open)  # type: ignore[arg-type]
    assert drop == pytest.approx(drop_fk, abs=1e-9)
    if q_shut >= 0.0:
        assert drop > 0.0  # closing from open, the finger ends reach further out: down, from above
