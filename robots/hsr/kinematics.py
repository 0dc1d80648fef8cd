"""The HSR arm chain: eq. (1) and (3)-(8) of the paper, generalised to the real offsets
of ``hsrb_description`` (shoulder 0.141 m forward and 0.078 m left, arm roll 0.005 m off axis,
palm 0.012 m off axis with a pi flip). Shared machinery in :mod:`robots.kinematics`."""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np

from engine.errors import HomebotError
from robots.kinematics import LIMIT_EPS, TWO_PI, ArmKinematics, _ry, _rz, _wrap_near, chain_origin, xyz_rpy_matrix

if TYPE_CHECKING:
    from robots.description import RobotDescription


class HSRKinematics(ArmKinematics):
    """The HSR's RPRRRR chain (base yaw, lift, arm flex, arm roll, wrist flex, wrist roll).

    Derivation of the position part (eq. (4)-(6) generalised). The wrist centre in the base
    frame is ``Rz(t1) [u, sy, h + l1 - ax sin t2 + d cos t2]`` with
    ``u = sx + ax cos t2 + d sin t2``. Its horizontal distance r gives ``u = ±sqrt(r^2 - sy^2)``
    and ``t1 = atan2(Y, X) - atan2(sy, u)`` (eq. (4) less the lateral offset's angle); then
    ``ax cos t2 + d sin t2 = u - sx`` is ``rho sin(t2 + alpha) = u - sx`` with
    ``rho = hypot(ax, d)``, ``alpha = atan2(ax, d)``: two t2 (eq. (5)/(6)), and l1 follows.
    With sx = sy = ax = h = 0 these are the paper's equations term by term.
    """

    def __init__(self, desc: "RobotDescription") -> None:
        super().__init__(desc, arm_axes=("z", "y", "z", "y", "z"))
        lift, flex, roll, wflex, wroll = desc.arm_joint_names
        lx, ly, lz = chain_origin(desc, lift, "xyz", "the lift rides straight up")
        fx, fy, fz = chain_origin(desc, flex, "xyz", "shoulder offset")
        ax, _, d = chain_origin(desc, roll, "xz", "arm roll offset along the arm")
        chain_origin(desc, wflex, "", "the wrist axes intersect")
        chain_origin(desc, wroll, "", "the wrist axes intersect")
        if desc.joints[lift].type != "prismatic":
            raise HomebotError(f"{desc.source}: {lift!r} must be prismatic for the hsr chain")
        self.sx, self.sy, self.h = lx + fx, ly + fy, lz + fz
        self.ax, self.d = ax, d
        self.rho = math.hypot(ax, d)
        self.alpha = math.atan2(ax, d)
        self.arm_plane_offset = self.sy
        self.max_reach = self.sx + self.rho

    @classmethod
    def from_parameters(cls, d_arm: float, d_wrist: float, sx: float = 0.0, sy: float = 0.0, h: float = 0.0,
                        ax: float = 0.0, palm_x: float = 0.0, palm_yaw: float = 0.0,
                        base: "RobotDescription | None" = None) -> "HSRKinematics":
        """A chain with the given constants (for the zero-offset reduction to the paper's eq.)."""
        from robots import load_robot

        desc = base or load_robot("hsr")
        k = cls.__new__(cls)
        ArmKinematics.__init__(k, desc, arm_axes=("z", "y", "z", "y", "z"))
        k.sx, k.sy, k.h, k.ax, k.d = sx, sy, h, ax, d_arm
        k.rho, k.alpha = math.hypot(ax, d_arm), math.atan2(ax, d_arm)
        k.arm_plane_offset, k.max_reach = sy, sx + k.rho
        k._set_palm(xyz_rpy_matrix((palm_x, 0.0, d_wrist), (0.0, 0.0, palm_yaw)))
        return k

    def _arm_fk(self, th: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        t1, l1, t2 = th[:, 0], th[:, 1], th[:, 2]
        c1, s1, c2, s2 = np.cos(t1), np.sin(t1), np.cos(t2), np.sin(t2)
        u = self.sx + self.ax * c2 + self.d * s2
        z = self.h + l1 - self.ax * s2 + self.d * c2
        p = np.stack([c1 * u - s1 * self.sy, s1 * u + c1 * self.sy, z], -1)
        return _rz(t1) @ _ry(t2), p

    def _arm_branches(self, X: float, Y: float, Z: float, sth: list[float]) -> list[tuple[float, float, float, float]]:
        sy, sx, rho, alpha = self.sy, self.sx, self.rho, self.alpha
        r2 = X * X + Y * Y
        u2 = r2 - sy * sy
        if u2 < -1e-12:
            return []
        u0 = math.sqrt(max(u2, 0.0))
        phi = math.atan2(Y, X)
        tlo2, thi2, tlo1, thi1 = self._tlo[2], self._thi[2], self._tlo[1], self._thi[1]
        out = []
        for u in ((u0, -u0) if u0 > 1e-12 else (u0,)):
            if r2 < 1e-24:  # wrist centre on the yaw axis (needs sy = 0): keep the seed's yaw
                t1 = sth[0]
            else:
                t1 = phi - math.atan2(sy, u)
            w = (u - sx) / rho
            if w > 1.0 + 1e-12 or w < -1.0 - 1e-12:
                continue
            a = math.asin(min(max(w, -1.0), 1.0))
            for t2 in ((a - alpha, math.pi - a - alpha) if abs(abs(a) - math.pi / 2) > 1e-12 else (a - alpha,)):
                t2w = _wrap_near(t2, sth[2], tlo2, thi2)
                if t2w is None:
                    continue
                l1 = Z - self.h + self.ax * math.sin(t2w) - self.d * math.cos(t2w)
                if l1 < tlo1 - LIMIT_EPS or l1 > thi1 + LIMIT_EPS:
                    continue
                out.append((t1, l1, t2w, t2w))
        return out

    def _arm_branches_np(self, X, Y, Z, sth):
        N = len(X)
        sy, sx, rho, alpha = self.sy, self.sx, self.rho, self.alpha
        r2 = X * X + Y * Y
        u2 = r2 - sy * sy
        reach = u2 >= -1e-12
        u0 = np.sqrt(np.maximum(u2, 0.0))
        phi = np.arctan2(Y, X)
        u = np.stack([u0, -u0], 1)  # (N, 2)
        t1 = phi[:, None] - np.arctan2(sy, u)
        t1 = np.where(r2[:, None] < 1e-24, sth[:, :1], t1)
        w = (u - sx) / rho
        wok = (w <= 1.0 + 1e-12) & (w >= -1.0 - 1e-12)
        a = np.arcsin(np.clip(w, -1.0, 1.0))
        t2 = np.stack([a - alpha, math.pi - a - alpha], 2)  # (N, 2, 2)
        t2 = t2 - TWO_PI * np.round(t2 / TWO_PI)
        l1 = Z[:, None, None] - self.h + self.ax * np.sin(t2) - self.d * np.cos(t2)
        ok = np.broadcast_to((reach[:, None] & wok)[:, :, None], (N, 2, 2)).copy()
        ok[:, 1, :] &= u0[:, None] > 1e-12  # u = -0 duplicates u = +0
        t1b = np.broadcast_to(t1[:, :, None], (N, 2, 2))
        th = np.stack([t1b, l1, t2, t2], -1).reshape(N, 4, 4)
        return th, ok.reshape(N, 4)
