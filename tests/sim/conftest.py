"""Fixtures of the simulation tests: backends on the small ``lab`` world, closed after each test."""

from __future__ import annotations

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
