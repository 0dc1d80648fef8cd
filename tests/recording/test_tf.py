"""``/tf``'s per-joint transforms (plain-float arithmetic, for speed) against the URDF's own
composition: origin @ (rotation about the axis by q | translation along it by q)."""

from __future__ import annotations

import math

import numpy as np
import pytest

pytest.importorskip("foxglove")

from scipy.spatial.transform import Rotation

from robots import load_robot
from robots.recording import _JointTf


@pytest.mark.parametrize("robot", ["hsr", "msr1"])
def test_joint_transforms_match_the_urdf_composition(robot: str) -> None:
    desc = load_robot(robot)
    planar = set(desc.planar_joint_names)
    joints = [j for j in desc.data.joints if j.name not in planar]
    kinds = {j.type for j in joints}
    assert "revolute" in kinds and "fixed" in kinds  # both paths are exercised
    rng = np.random.default_rng(12)
    for j in joints:
        origin = desc.joint_origin(j.name)
        tf = _JointTf.of(j, origin)
        axis = np.asarray(j.axis if j.axis is not None else (0, 0, 1), dtype=float)
        for v in rng.uniform(-2.5, 2.5, 4):
            motion = np.eye(4)
            if j.type in ("revolute", "continuous"):
                motion[:3, :3] = Rotation.from_rotvec(axis / np.linalg.norm(axis) * v).as_matrix()
            elif j.type == "prismatic":
                motion[:3, 3] = axis * v
            else:
                v = 0.0
            want = origin @ motion
            if tf.fixed is not None:  # built once from these floats
                p, q = tf.p, tf.q
            else:
                p, q = tf.at(float(v))
            assert np.allclose(p, want[:3, 3], atol=1e-12), j.name
            assert math.isclose(float(np.linalg.norm(q)), 1.0, abs_tol=1e-12)
            assert np.allclose(Rotation.from_quat(q).as_matrix(), want[:3, :3], atol=1e-12), j.name
