"""Fixtures of the command-language tests: the two arenas and their front ends (built once)."""

from __future__ import annotations

import sys
from pathlib import Path

import pytest

from engine.language import front_end, load_arena

HERE = Path(__file__).resolve().parent
ROOT = HERE.parents[1]
APARTMENT = ROOT / "sim" / "worlds" / "apartment.yaml"
EINDHOVEN = ROOT / "missions" / "arenas" / "eindhoven2024.yaml"
DATA = HERE / "data"
sys.path.insert(0, str(HERE))  # sentence_gen


@pytest.fixture(scope="session")
def apartment():
    return front_end(APARTMENT)


@pytest.fixture(scope="session")
def eindhoven():
    return front_end(EINDHOVEN)


@pytest.fixture(scope="session")
def clash():
    """A small arena built to clash: 'white shirt' object, 'orange' fruit, a name that is a place."""
    return front_end(DATA / "clash.yaml")


@pytest.fixture(scope="session")
def arenas():
    return {"apartment": load_arena(APARTMENT, world=True), "eindhoven2024": load_arena(EINDHOVEN)}
