"""Placeholder replaced below."""
from __future__ import annotations
import math
import numpy as np


def xyz_rpy_matrix(xyz, rpy) -> np.ndarray:
    """The 4x4 transform of a URDF origin: translation ``xyz``, then fixed-axis roll-pitch-yaw
    (R = Rz(yaw) Ry(pitch) Rx(roll), the URDF convention)."""
    r, p, y = rpy
    cr, sr, cp, sp, cy, sy = math.cos(r), math.sin(r), math.cos(p), math.sin(p), math.cos(y), math.sin(y)
    T = np.eye(4)
    T[:3, :3] = [
        [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
        [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
        [-sp, cp * sr, cp * cr],
    ]
    T[:3, 3] = xyz
    return T
