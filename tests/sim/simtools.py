"""Helpers of the simulation tests (a module with its own name: ``conftest`` is ambiguous on sys.path)."""

from __future__ import annotations

import math

import numpy as np

from sim.backend import SimBackend


def run(backend: SimBackend, handle, limit: float = 30.0):  # type: ignore[no-untyped-def]
    """Tick at 20 Hz until ``handle`` is done or ``limit`` simulated seconds pass; return it."""
    for _ in range(int(limit / 0.05)):
        if handle.done:
            break
        backend.step(0.05)
    return handle


def settle(backend: SimBackend, seconds: float = 0.5) -> None:
    for _ in range(int(seconds / 0.05)):
        backend.step(0.05)


def yaw_error(a: float, b: float) -> float:
    return abs((a - b + math.pi) % (2 * math.pi) - math.pi)


def link_pos(robot, name: str) -> np.ndarray:  # type: ignore[no-untyped-def]
    return robot.frame_pose(name)[:3, 3]
