"""The msr1 robot: parameters in `msr1.yaml`, loaded and validated as a RobotDescription."""

from __future__ import annotations

from functools import cache
from pathlib import Path

from robots.description import RobotDescription, load_description

PARAMETERS = Path(__file__).with_name("msr1.yaml")


@cache
def load() -> RobotDescription:
    """The msr1 description (entry point `homebot.robots: msr1`); parsed once per process."""
    return load_description(PARAMETERS)
