"""The hsr robot: parameters in `hsr.yaml`, loaded and validated as a RobotDescription."""

from __future__ import annotations

from functools import cache
from pathlib import Path

from robots.description import RobotDescription, load_description

PARAMETERS = Path(__file__).with_name("hsr.yaml")


@cache
def load() -> RobotDescription:
    """The hsr description (entry point `homebot.robots: hsr`); parsed once per process."""
    return load_description(PARAMETERS)
