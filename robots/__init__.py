"""Robots: the HAL (:mod:`robots.hal`) and the platform-dependent parts of each robot.

``load_robot(name)`` returns a :class:`robots.description.RobotDescription` (parameters from
``robots/<name>/<name>.yaml``, the generated URDF, FK and analytic IK, sensor mounts). Robots are
found through the ``homebot.robots`` entry-point group, so a new robot is a plug-in.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from robots.description import RobotDescription


def load_robot(name: str) -> "RobotDescription":
    """The description of the robot registered as ``name`` (``hsr``, ``msr1``).

    Unknown names raise :class:`engine.errors.NotAvailable` with a did-you-mean hint; a bad
    parameter file raises :class:`engine.errors.SourceErrors` naming file, line, column and key.
    """
    from engine.registry import robot_loader

    return robot_loader(name)()


__all__ = ["load_robot"]
