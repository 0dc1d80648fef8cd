"""Fixtures of the simulation tests: backends on the small ``lab`` world, closed after each test."""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np
import pytest

from sim.backend import SimBackend


@pytest.fixture
def make_backend():
    """``make_backend(robot="hsr", world="lab", seed=0)``: a fresh backend, closed at teardown."""
    made: list[SimBackend] = []

    def make(robot: str = "hsr", world: str = "lab", seed: int = 0, **kw) -> SimBackend:
        b = SimBackend(robot, world=world, seed=seed, echo=None, **kw)
        made.append(b)
        return b

    yield make
    for b in made:
        b.close()


@pytest.fixture(scope="module")
def lab_hsr():
    """One HSR in the lab shared by a module's read-only sensor tests."""
    b = SimBackend("hsr", world="lab", echo=None)
    yield b
    b.close()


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


@pytest.fixture
def ticks() -> Callable:
    return run


def yaw_error(a: float, b: float) -> float:
    return abs((a - b + math.pi) % (2 * math.pi) - math.pi)


def link_pos(robot, name: str) -> np.ndarray:  # type: ignore[no-untyped-def]
    return robot.frame_pose(name)[:3, 3]
