"""Navigation skills: ``navigate`` (to a named location or a pose) and ``go_to_room``.

Both are tick-driven wrappers around :class:`skills.navigation.navigator.Navigator`: the first
tick plans, every tick reads the robot's pose estimate (from the robot's own localisation
service, which runs across tasks), follows the path and commands the base; halting stops the
base. ``localise`` asks the robot's localiser for a global localisation (the pose is unknown) and
turns on the spot until it has converged. The map is a ROS ``map_server`` file: the ``map``
parameter, else the map the robot localises in (``robot.map_path``), else the world's map (:func:`robots.localisation.world_map_path`: ``HOMEBOT_MAP``,
else ``~/.cache/homebot/maps/<world>.yaml``, else the map shipped in
``skills/navigation/maps/<world>.yaml``, both made by ``homebot map build``). Locations and rooms
come from the world file the backend loaded (``ctx.world_path``): each location's explicit
approach pose, each room's rectangle.
"""

from __future__ import annotations

import math
from collections import OrderedDict
from pathlib import Path
from typing import Any, Literal

import numpy as np
from pydantic import BaseModel, ConfigDict, Field, model_validator

from engine.errors import HomebotError
from engine.registry import unknown_name_hint
from engine.skill import FAILED, HALTED, RUNNING, SUCCEEDED, Skill
from robots.hal import Pose2D
from robots.localisation.maps import SHIPPED_MAPS, world_map_path
from skills.navigation.navigator import Navigator

OUTCOMES = (SUCCEEDED, "no_valid_path", "goal_occupied", "timeout", "localisation_lost", "blocked", FAILED)
_PLANNERS: OrderedDict = OrderedDict()
__all__ = ["SHIPPED_MAPS", "GoToRoom", "Localise", "Navigate", "default_map_path", "map_for", "room_goal"]


def default_map_path(world_path: Path | None) -> Path | None:
    """The world's map (the one the robot localises in, unless the backend was given another)."""
    return world_map_path(world_path)


def map_for(param: str | None, robot: Any, world_path: Path | None) -> Path | None:
    """The map to plan on: the skill's ``map`` parameter, else the map the robot localises in
    (``robot.map_path``: an evaluation's staged copy of a world has no map of its own, and a plan
    on another map than the localiser's would not line up), else the world's map."""
    if param:
        return Path(param)
    own = getattr(robot, "map_path", None)
    if isinstance(own, (str, Path)):
        return Path(own)
    return default_map_path(world_path)


def _with_doors(grid, planner, robot, min_gap: float):  # type: ignore[no-untyped-def]
    """The planner, looking at the map's doors first when the map has a doors file
    (skills/navigation/doors.py); one door layer per loaded map, so what the lidar saw of a door
    carries from one task to the next."""
    from skills.navigation.doors import DoorAwarePlanner, DoorLayer

    meta = grid.meta if isinstance(getattr(grid, "meta", None), dict) else {}
    if "door_layer" not in meta:
        meta["door_layer"] = DoorLayer.for_grid(grid, min_gap)
    layer = meta["door_layer"]
    return DoorAwarePlanner(planner, layer, robot) if layer is not None and robot.has("lidar") else planner


def _planner_for(map_path: Path, radius: float, vmax: float, amax: float, mode: str):
    """Planners are cached per map file version: their precomputation outlives one skill run."""
    from skills.navigation.mapio import load_map
    from skills.navigation.planner import NavPlanner

    key = (str(map_path.resolve()), map_path.stat().st_mtime, radius, vmax, amax, mode)
    if key in _PLANNERS:
        _PLANNERS.move_to_end(key)
        return _PLANNERS[key]
    grid = load_map(map_path)
    planner = NavPlanner(grid, radius, vmax, amax, mode=mode)
    _PLANNERS[key] = (grid, planner)
    while len(_PLANNERS) > 4:
        _PLANNERS.popitem(last=False)
    return grid, planner


class _NavParams(BaseModel):
    model_config = ConfigDict(extra="forbid")
    mode: Literal["visibility", "exact"] = Field("visibility", description="planner mode")
    timeout: float = Field(180.0, gt=0, description="seconds of runner time before giving up")
    map: str | None = Field(None, description="map .yaml (ROS map_server); default: HOMEBOT_MAP or the world's cached map")
    relocalise: bool = Field(True, description="when the localiser loses the robot, turn on the spot until it "
                                               "finds it again (up to 30 s) instead of ending with localisation_lost")


class NavigateParams(_NavParams):
    to: str | None = Field(None, description="a location of the world (its approach pose), a room (its most open "
                                             "spot), or 'operator' (the instruction point, where the robot started)")
    pose: list[float] | None = Field(None, min_length=3, max_length=3, description="[x, y, yaw_deg] in the map frame")

    @model_validator(mode="after")
    def _one_goal(self) -> "NavigateParams":
        if (self.to is None) == (self.pose is None):
            raise ValueError("give exactly one of 'to' (a location) or 'pose' ([x, y, yaw_deg])")
        return self


class _NavSkill(Skill):
    outcomes = OUTCOMES
    success_outcomes = (SUCCEEDED,)
    requires = ("base", "lidar")
    outputs = {"navigation.pose": list}

    def initialise(self) -> None:
        self._nav: Navigator | None = None
        self._room: tuple[float, float, float, float] | None = None  # the room's box when the goal is a room's spot
        self._started = False
        self._failed: str | None = None
        robot = self.ctx.robot
        try:
            if robot is None:
                raise HomebotError("navigation needs a robot", hint="run on the sim backend")
            for part in self.requires:
                if not robot.has(part):
                    robot.part(part)  # raises NotAvailable with the robot's reason
            from skills.navigation.limits import BaseLimits

            desc = getattr(robot, "description", None)
            limits = (BaseLimits.from_description(desc) if desc is not None and hasattr(desc, "footprint_radius")
                      else BaseLimits.for_robot(robot.name))
            world = getattr(self.ctx, "world_path", None)
            map_path = map_for(self.params.map, robot, world)
            if map_path is None or not map_path.is_file():
                raise HomebotError(f"no map for navigation (looked for {map_path})",
                                   hint=f"build one: homebot map build --world {Path(world).stem if world else 'NAME'} "
                                        f"--out {map_path or 'FILE.yaml'}", reference="nav-no-map")
            grid, planner = _planner_for(map_path, limits.radius + 0.02, limits.max_linear_speed,
                                         limits.max_linear_acceleration, self.params.mode)
            self._goal = self.goal(world, grid, planner)
            planner = _with_doors(grid, planner, robot, 2 * limits.radius)
            self._nav = Navigator(robot, grid, limits, planner=planner, timeout=self.params.timeout,
                                  relocalise=self.params.relocalise)
        except HomebotError as exc:
            self._failed = exc.render()

    def goal(self, world, grid, planner) -> tuple[float, float, float]:
        raise NotImplementedError

    def update(self) -> str:
        if self._failed is not None:
            self.outcome_msg = self._failed
            self.ctx.log(f"navigation: {self._failed}")
            return FAILED
        now = self.ctx.clock.now()
        nav = self._nav
        assert nav is not None
        out = nav.start(self._goal, now) if not self._started else nav.tick(now)
        if out == "goal_occupied" and not self._started and self._room is not None:
            # any free spot of a room will do: a person or a chair the lidar sees on the room's most
            # open spot moves the goal to the nearest reachable free point inside the room
            near = _nearest_free_point(nav.stats.message or "")
            x0, y0, x1, y1 = self._room
            if near is not None and x0 < near[0] < x1 and y0 < near[1] < y1 and math.dist(near, self._goal[:2]) < 1.5:
                self.ctx.log(f"navigation: the room's spot is occupied; going to ({near[0]:.2f}, {near[1]:.2f}) instead")
                self._goal = (near[0], near[1], self._goal[2])
                out = nav.start(self._goal, now)
        self._started = True
        if out != RUNNING:
            self.outcome_msg = nav.stats.message
            if nav.stats.message:
                self.ctx.log(f"navigation {out}: {nav.stats.message}")
            p = self.ctx.robot.base.pose
            self.write("navigation.pose", [p.x, p.y, math.degrees(p.yaw)])
        return out

    def terminate(self, outcome: str) -> None:
        if outcome == HALTED and self._nav is not None:
            self._nav.halt()


class Navigate(_NavSkill):
    """Drive to a named location's approach pose (in front of the furniture, facing it) or to a pose."""

    name = "navigate"
    Params = NavigateParams

    def goal(self, world, grid, planner) -> tuple[float, float, float]:
        if self.params.pose is not None:
            x, y, yaw = self.params.pose
            return float(x), float(y), math.radians(float(yaw))
        if world is None:
            raise HomebotError(f"cannot find location {self.params.to!r}: the backend loaded no world",
                               hint="give pose: [x, y, yaw_deg] instead, or run on the sim backend")
        from skills.navigation.world_data import places

        P = places(world)
        to = self.params.to
        if to in P.rooms and to not in P.approaches:
            self._room = P.room(to)
            return room_goal(to, P.room(to), grid, planner)
        if to == OPERATOR and to not in P.approaches:
            if P.start is None:
                raise HomebotError("cannot go to the operator: the world has no robot_start (the instruction point)",
                                   hint="add robot_start: [x, y, yaw_deg] to the world file")
            return P.start
        if to not in P.approaches:
            known = set(P.approaches) | set(P.rooms) | {OPERATOR}
            raise HomebotError(f"unknown location or room {to!r}", hint=unknown_name_hint(str(to), known, "places"),
                               reference="nav-unknown-location")
        return P.approach(to)


class GoToRoomParams(_NavParams):
    room: str = Field(description="a room of the world")


class GoToRoom(_NavSkill):
    """Drive into a room: to its most open reachable spot (largest clearance inside the room's
    rectangle), facing the room's centre."""

    name = "go_to_room"
    Params = GoToRoomParams

    def goal(self, world, grid, planner) -> tuple[float, float, float]:
        if world is None:
            raise HomebotError(f"cannot find room {self.params.room!r}: the backend loaded no world",
                               hint="run on the sim backend")
        from skills.navigation.world_data import places

        self._room = places(world).room(self.params.room)
        return room_goal(self.params.room, self._room, grid, planner)


OPERATOR = "operator"
"""The person who gave the command: "me" in a GPSR sentence, waiting at the instruction point."""


def _nearest_free_point(message: str) -> tuple[float, float] | None:
    """The point a goal_occupied error's hint names (robots.localisation.grid.OccupancyGrid.cell)."""
    import re

    m = re.search(r"nearest reachable free point is \((-?[0-9.]+), (-?[0-9.]+)\)", message)
    return (float(m.group(1)), float(m.group(2))) if m else None


def room_goal(name: str, box: tuple[float, float, float, float], grid, planner) -> tuple[float, float, float]:
    """The most open reachable spot of a room (largest clearance inside its rectangle), facing its centre."""
    x0, y0, x1, y1 = box
    rows, cols = np.mgrid[0 : grid.shape[0], 0 : grid.shape[1]]
    wx, wy = grid.cell_to_world(rows, cols)
    inside = (wx > x0) & (wx < x1) & (wy > y0) & (wy < y1) & planner.costmap.traversable
    if not inside.any():
        raise HomebotError(f"no reachable free space mapped in room {name!r}",
                           hint="is its door closed? rebuild the map with the door open")
    clear = np.where(inside, planner.costmap.clearance, -1.0)
    r, c = np.unravel_index(int(np.argmax(clear)), clear.shape)
    gx, gy = grid.cell_to_world(int(r), int(c))
    cx, cy = 0.5 * (x0 + x1), 0.5 * (y0 + y1)
    yaw = math.atan2(cy - gy, cx - gx) if math.hypot(cx - gx, cy - gy) > 0.2 else 0.0
    return gx, gy, yaw


class LocaliseParams(BaseModel):
    model_config = ConfigDict(extra="forbid")
    pose: list[float] | None = Field(None, min_length=3, max_length=3,
                                     description="[x, y, yaw_deg]: set this initial pose; omitted: the pose is "
                                                 "unknown, search the whole map")
    std_xy: float = Field(0.1, gt=0, description="doubt of the given pose (m)")
    std_yaw_deg: float = Field(10.0, gt=0, description="doubt of the given heading (degrees)")
    timeout: float = Field(30.0, gt=0, description="seconds of runner time to converge")
    turn_speed: float = Field(0.6, gt=0, le=1.5, description="rad/s while turning on the spot")


class Localise(Skill):
    """Tell the robot where it is (``pose``) or that it does not know (a global localisation over
    the free space), then turn on the spot until its localiser tracks again."""

    name = "localise"
    Params = LocaliseParams
    outcomes = (SUCCEEDED, "localisation_lost")
    success_outcomes = (SUCCEEDED,)
    requires = ("base", "lidar")
    outputs = {"navigation.pose": list}

    def initialise(self) -> None:
        base = self.ctx.robot.base
        p = self.params
        if p.pose is not None:
            x, y, yaw = p.pose
            base.set_initial_pose(Pose2D(float(x), float(y), math.radians(float(yaw))), p.std_xy,
                                  math.radians(p.std_yaw_deg))
        else:
            base.global_localisation()
        self._t0 = self.ctx.clock.now()

    def update(self) -> str:
        base = self.ctx.robot.base
        st = base.localisation
        if st.ok:
            base.command_velocity(0.0, 0.0, 0.0)
            self.write("navigation.pose", [st.pose.x, st.pose.y, math.degrees(st.pose.yaw)])
            return SUCCEEDED
        if self.ctx.clock.now() - self._t0 > self.params.timeout:
            base.stop()
            self.outcome_msg = (f"not localised after {self.params.timeout:.0f} s (scans {st.consistency:.0%} "
                                f"consistent with the map, spread {st.std_xy:.2f} m)")
            return "localisation_lost"
        base.command_velocity(0.0, 0.0, self.params.turn_speed)
        return RUNNING

    def terminate(self, outcome: str) -> None:
        if outcome == HALTED:
            self.ctx.robot.base.stop()
