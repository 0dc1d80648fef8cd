"""The MSR-1 arm chain: eq. (2) and (9)-(11) of the paper (shoulder on the yaw axis).
Shared machinery in :mod:`robots.kinematics`."""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np

from robots.kinematics import PI, TWO_PI, ArmKinematics, _ry, _rz, _wrap_near, chain_origin

if TYPE_CHECKING:
    from robots.description import RobotDescription


class MSR1Kinematics(ArmKinematics):
    """The MSR-1's RRRRRR chain (virtual base yaw, shoulder pitch, elbow pitch, wrist roll,
    wrist pitch, hand roll). The shoulder sits on the yaw axis at height h, as eq. (2) assumes.

    Eq. (9) is the elbow-up branch; the elbow-down branch negates t3 and adds the same shoulder
    correction instead of subtracting it; the "reach behind" branch turns the yaw by pi and
    negates the horizontal distance.
    """

    def __init__(self, desc: "RobotDescription") -> None:
        super().__init__(desc, arm_axes=("y", "y", "z", "y", "z"))
        sh, el, wr, wp, hr = desc.arm_joint_names
        self.h = chain_origin(desc, sh, "z", "the shoulder is on the yaw axis, eq. (2)")[2]
        self.dl = chain_origin(desc, el, "z", "d_LARM along the arm")[2]
        self.du = chain_origin(desc, wr, "z", "d_UARM along the arm")[2]
        chain_origin(desc, wp, "", "the wrist axes intersect")
        chain_origin(desc, hr, "", "the wrist axes intersect")
        self.arm_plane_offset = 0.0
        self.max_reach = self.dl + self.du

    def _arm_fk(self, th: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        t1, t2, t3 = th[:, 0], th[:, 1], th[:, 2]
        x = self.dl * np.sin(t2) + self.du * np.sin(t2 + t3)
        z = self.h + self.dl * np.cos(t2) + self.du * np.cos(t2 + t3)
        p = np.stack([np.cos(t1) * x, np.sin(t1) * x, z], -1)
        return _rz(t1) @ _ry(t2 + t3), p

    def _arm_branches(self, X: float, Y: float, Z: float, sth: list[float]) -> list[tuple[float, float, float, float]]:
        dl, du = self.dl, self.du
        z = Z - self.h
        r = math.hypot(X, Y)
        if r < 1e-12:
            yaws = ((sth[0], 0.0),)
        else:
            phi = math.atan2(Y, X)
            yaws = ((phi, r), (phi + math.pi, -r))
        D2 = r * r + z * z
        c3 = (D2 - dl * dl - du * du) / (2.0 * dl * du)
        if c3 > 1.0 + 1e-12 or c3 < -1.0 - 1e-12:
            return []
        e = math.acos(min(max(c3, -1.0), 1.0))
        s1, s2 = sth[1], sth[2]
        lo1, hi1, lo2, hi2 = self._tlo[1], self._thi[1], self._tlo[2], self._thi[2]
        out = []
        for t1, rho in yaws:
            beta = math.atan2(rho, z)
            for t3 in ((e, -e) if e > 1e-12 else (e,)):
                t2 = beta - math.atan2(du * math.sin(t3), dl + du * math.cos(t3))
                t2w = t2 if (-PI <= t2 - s1 <= PI and lo1 <= t2 <= hi1) else _wrap_near(t2, s1, lo1, hi1)
                if t2w is None:
                    continue
                t3w = t3 if (-PI <= t3 - s2 <= PI and lo2 <= t3 <= hi2) else _wrap_near(t3, s2, lo2, hi2)
                if t3w is None:
                    continue
                out.append((t1, t2w, t3w, t2w + t3w))
        return out

    def _arm_branches_np(self, X, Y, Z, sth):
        N = len(X)
        dl, du = self.dl, self.du
        z = Z - self.h
        r = np.hypot(X, Y)
        phi = np.where(r < 1e-12, sth[:, 0], np.arctan2(Y, X))
        t1 = np.stack([phi, phi + math.pi], 1)  # (N, 2)
        rho = np.stack([r, -r], 1)
        c3 = (r * r + z * z - dl * dl - du * du) / (2.0 * dl * du)
        reach = (c3 <= 1.0 + 1e-12) & (c3 >= -1.0 - 1e-12)
        e = np.arccos(np.clip(c3, -1.0, 1.0))
        t3 = np.stack([e, -e], 1)  # (N, 2)
        beta = np.arctan2(rho, z[:, None])  # (N, 2)
        t2 = beta[:, :, None] - np.arctan2(du * np.sin(t3), dl + du * np.cos(t3))[:, None, :]  # (N, yaw, elbow)
        t2 = t2 - TWO_PI * np.round(t2 / TWO_PI)
        t3b = np.broadcast_to(t3[:, None, :], (N, 2, 2))
        ok = np.broadcast_to(reach[:, None, None], (N, 2, 2)).copy()
        ok[:, 1, :] &= (r > 1e-12)[:, None]
        ok[:, :, 1] &= (e > 1e-12)[:, None]
        t1b = np.broadcast_to(t1[:, :, None], (N, 2, 2))
        th = np.stack([t1b, t2, t3b, t2 + t3b], -1).reshape(N, 4, 4)
        return th, ok.reshape(N, 4)
