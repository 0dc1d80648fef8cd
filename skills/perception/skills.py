"""Perception skills: ``detect_objects``, ``find_object``, ``count_objects``, ``describe_objects``,
``detect_surfaces``, ``detect_handles``.

Each reads the robot's own RGB-D camera through the HAL (HSR: the head camera; MSR-1: the wrist
camera), locates what it sees in ``map`` from the pose the robot believes, writes typed
blackboard outputs (the pydantic models of :mod:`skills.perception.models`) and updates the
robot's object memory (:mod:`skills.perception.scene`). Detectors are chosen by name
(``detector: default | yolo | oracle``). ``find_object`` is the only one that moves: it drives to
a location's approach pose with the ``navigate`` skill, looks around (the HSR pans and tilts its
head; the MSR-1 turns its base, its wrist camera looking forward in the arm's neutral pose) and
moves on to the next viewpoint; halting it stops the base and the search.
"""

from __future__ import annotations

import math
from functools import cache
from pathlib import Path
from typing import Any, Literal

import numpy as np
import yaml
from pydantic import BaseModel, ConfigDict, Field

from engine.errors import HomebotError, NotAvailable
from engine.skill import FAILED, HALTED, RUNNING, SUCCEEDED, Skill
from skills.perception.models import Detection, Handle, ObjectPose, Surface
from skills.perception.scene import Scene, scene_for

NOT_FOUND = "not_found"


class _Params(BaseModel):
    model_config = ConfigDict(extra="forbid")
    detector: str = Field("default", description="detector back end: default, yolo, oracle (tests) or a plug-in")
    refine: Literal["icp", "pca"] = Field("icp", description="icp: fit the class's model; pca: centroid + PCA only (3.1.3)")
    min_score: float = Field(0.3, ge=0.0, le=1.0, description="detections below this score are ignored")


# ------------------------------------------------------------------------------------ arena data
@cache
def _arena(path: str) -> dict[str, Any]:
    data = yaml.safe_load(Path(path).read_text()) or {}
    return data if isinstance(data, dict) else {}


def arena_locations(world_path: Any) -> list[dict[str, Any]]:
    if world_path is None:
        return []
    return [loc for loc in _arena(str(world_path)).get("locations", []) or [] if isinstance(loc, dict)]


def category_of(word: str, scene: Scene, world_path: Any) -> tuple[str | None, str | None]:
    """(label, category) for an object name or a category word (singular or plural)."""
    if word in scene.library:
        return word, scene.library[word].category
    for c in (_arena(str(world_path)).get("categories", []) if world_path else []) or []:
        if isinstance(c, dict) and word in (c.get("singular"), c.get("plural")):
            return None, c.get("plural")
    cats = {c.category for c in scene.library.values()}
    if word in cats:
        return None, word
    return word, None


def _matches(p: ObjectPose, label: str | None, category: str | None) -> bool:
    return (label is not None and p.label == label) or (label is None and category is not None and p.category == category)


def _robot(skill: Skill, *parts: str) -> Any:
    robot = skill.ctx.robot
    if robot is None:
        raise NotAvailable("perception needs a robot with an RGB-D camera", hint="run on the sim backend")
    for p in parts:
        robot.part(p)
    return robot


def _dump(models: list[BaseModel]) -> list[BaseModel]:
    """A list of the models (the trace writes each with ``model_dump``)."""
    return list(models)


def _look(skill: Skill) -> tuple[Any, Any] | None:
    """The robot's perception scene after one frame seen with the skill's detector and settings,
    or None (the skill's message set) when the detector cannot be loaded."""
    robot = _robot(skill, "camera")
    scene = scene_for(robot, skill.ctx.world_path)
    try:
        det = scene.detector(skill.params.detector, where=skill.ctx.path)
    except HomebotError as exc:
        skill.outcome_msg = exc.render()
        return None
    p = skill.params
    return scene, scene.perceive(robot, det, p.refine, p.min_score, p.location)


# ------------------------------------------------------------------------------------ detect
class DetectObjectsParams(_Params):
    what: str | None = Field(None, description="only this object or category (default: everything known)")
    location: str | None = Field(None, description="the location being looked at (recorded in the object memory)")


class DetectObjects(Skill):
    """Detect the known objects in one RGB-D frame and locate each in ``map`` (per-object cloud + pose)."""

    name = "detect_objects"
    Params = DetectObjectsParams
    outcomes = (SUCCEEDED, NOT_FOUND, FAILED)
    requires = ("camera",)
    outputs = {"objects": list, "detections": list, "object": ObjectPose}

    def update(self) -> str:
        seen = _look(self)
        if seen is None:
            return FAILED
        scene, frame = seen
        label, category = category_of(self.params.what, scene, self.ctx.world_path) if self.params.what else (None, None)
        objs = [o for o in frame.objects if self.params.what is None or _matches(o, label, category)]
        self.write("detections", _dump(frame.detections))
        self.write("objects", _dump(objs))
        if not objs:
            self.outcome_msg = f"no {self.params.what or 'known object'} in view ({len(frame.detections)} detections)"
            return NOT_FOUND
        self.write("object", objs[0])
        self.ctx.log(f"detect_objects: {', '.join(o.label for o in objs)}")
        return SUCCEEDED


# ------------------------------------------------------------------------------------ find
GAZE = ((0.0, 0.75), (-0.35, 0.75), (0.35, 0.75), (0.0, 0.4), (0.0, 1.15))
"""(lateral offset, height) of the points looked at, 0.8 m ahead of an approach pose."""


class FindObjectParams(_Params):
    what: str = Field(description="an object name (cola) or a category (drink, drinks)")
    location: str | None = Field(None, description="search this location first")
    room: str | None = Field(None, description="search the placement locations of this room")
    navigate: bool = Field(True, description="drive to each location's approach pose (false: look from here only)")
    max_locations: int = Field(6, ge=1, description="give up after this many locations")
    max_views: int = Field(5, ge=1, le=5, description="camera views per location (head or base turns)")
    timeout: float = Field(240.0, gt=0, description="seconds of runner time")


class FindObject(Skill):
    """Search for an object: memory first, then the category's default location, then the room.

    At each location: drive to its approach pose, look (pan/tilt the head, or turn the MSR-1's
    base), detect; success as soon as the object is seen, its pose on the blackboard."""

    name = "find_object"
    Params = FindObjectParams
    outcomes = (SUCCEEDED, NOT_FOUND, FAILED)
    requires = ("camera", "base")
    outputs = {"object": ObjectPose, "objects": list, "searched": list}

    def initialise(self) -> None:
        self._nav: Skill | None = None
        self._plan: list[str | None] = []
        self._gaze: list[tuple[float, float]] = []
        self._motion: Any = None
        self._searched: list[str] = []
        self._loc: str | None = None
        self._t0 = self.ctx.clock.now()
        self._error: str | None = None
        try:
            robot = _robot(self, "camera", "base")
            self._scene = scene_for(robot, self.ctx.world_path)
            self._det = self._scene.detector(self.params.detector, where=self.ctx.path)
            self._label, self._category = category_of(self.params.what, self._scene, self.ctx.world_path)
            self._plan = self.search_plan()
        except HomebotError as exc:
            self._error = exc.render()

    def search_plan(self) -> list[str | None]:
        """Locations in the order the search visits them (None: where the robot stands)."""
        if not self.params.navigate:
            return [self.params.location]
        locs = arena_locations(self.ctx.world_path)
        order: list[str] = []

        def add(name: str | None) -> None:
            if name and name not in order:
                order.append(name)

        add(self.params.location)
        for e in self._scene.memory.where(self._label, None if self._label else self._category):
            add(e.location)
        cat = self._category
        for loc in locs:  # a room said ("the plate in the hallway"): its own placements only, not the kitchen's
            if cat and loc.get("category") == cat and (self.params.room is None or loc.get("room") == self.params.room):
                add(loc.get("name"))
        room = self.params.room or next((loc.get("room") for loc in locs if loc.get("name") == self.params.location), None)
        for loc in locs:
            if loc.get("placement") and (room is None or loc.get("room") == room):
                add(loc.get("name"))
        return list(order[: self.params.max_locations])

    def _next_location(self) -> str:
        if not self._plan:
            self.outcome_msg = f"{self.params.what} not found (searched: {', '.join(self._searched) or 'here'})"
            self.write("searched", self._searched)
            return NOT_FOUND
        self._loc = self._plan.pop(0)
        views = list(GAZE) if self.ctx.robot.has("head") else [(0.0, 0.0), (0.0, 0.5), (0.0, -1.0)]
        self._gaze = views[: self.params.max_views]
        if self._loc is not None and self.params.navigate:
            from skills.navigation.skills import Navigate, NavigateParams

            self._nav = Navigate(NavigateParams(to=self._loc), self.ctx)
            self._nav.initialise()
        return RUNNING

    def _look(self, gaze: tuple[float, float]) -> Any:
        robot = self.ctx.robot
        p = robot.base.pose
        if robot.has("head"):
            dx, h = gaze
            c, s = math.cos(p.yaw), math.sin(p.yaw)
            target = [p.x + 0.8 * c - dx * s, p.y + 0.8 * s + dx * c, h]
            return robot.head.look_at(target)
        if robot.has("arm") and gaze == (0.0, 0.0):
            return robot.arm.move_to_neutral()
        return robot.base.go_rel(0.0, 0.0, gaze[1])

    def update(self) -> str:
        if self._error is not None:
            self.outcome_msg = self._error
            return FAILED
        if self.ctx.clock.now() - self._t0 > self.params.timeout:
            self.outcome_msg = f"gave up after {self.params.timeout:.0f} s"
            return NOT_FOUND
        if self._nav is not None:
            out = self._nav.update()
            if out == RUNNING:
                return RUNNING
            self._nav.terminate(out)
            self._nav = None
            if out != SUCCEEDED:
                self.ctx.log(f"find_object: could not reach {self._loc} ({out}); next location")
                self._gaze = []
            else:
                self._searched.append(str(self._loc))
        if self._motion is not None:
            if not self._motion.done:
                return RUNNING
            self._motion = None
            frame = self._scene.perceive(self.ctx.robot, self._det, self.params.refine, self.params.min_score, self._loc)
            hits = [o for o in frame.objects if _matches(o, self._label, self._category)]
            if hits:
                self.write("object", hits[0])
                self.write("objects", _dump(hits))
                self.write("searched", self._searched or ([self._loc] if self._loc else []))
                self.ctx.log(f"find_object: {hits[0].label} at {np.round(hits[0].position, 2).tolist()}")
                return SUCCEEDED
        if self._gaze:
            self._motion = self._look(self._gaze.pop(0))
            return RUNNING
        return self._next_location()

    def terminate(self, outcome: str) -> None:
        if self._nav is not None:
            self._nav.terminate(HALTED)
            self._nav = None
        if outcome == HALTED and self._motion is not None:
            self._motion.cancel()
            robot = self.ctx.robot
            if robot is not None and robot.has("base"):
                robot.base.stop()


# ------------------------------------------------------------------------------------ count
class CountObjectsParams(_Params):
    what: str = Field(description="an object name or a category")
    location: str | None = Field(None, description="count only what memory places on this location")


class CountObjects(Skill):
    """How many of an object or category are in view now (and remembered on ``location``)."""

    name = "count_objects"
    Params = CountObjectsParams
    outcomes = (SUCCEEDED, FAILED)
    requires = ("camera",)
    outputs = {"count": int, "objects": list}

    def update(self) -> str:
        seen = _look(self)
        if seen is None:
            return FAILED
        scene, _ = seen
        label, category = category_of(self.params.what, scene, self.ctx.world_path)
        entries = scene.memory.at(self.params.location) if self.params.location else scene.memory.entries
        seen = [e.pose for e in entries if _matches(e.pose, label, category)]
        if not self.params.location and scene.last is not None:
            seen = [o for o in scene.last.objects if _matches(o, label, category)]
        self.write("count", len(seen))
        self.write("objects", _dump(seen))
        self.ctx.log(f"count_objects: {len(seen)} {self.params.what}")
        return SUCCEEDED


# ------------------------------------------------------------------------------------ describe
Superlative = Literal["biggest", "smallest", "heaviest", "lightest", "thinnest", "left most", "right most"]
Relation = Literal["on top of", "above", "below", "behind", "next to", "at the left of", "at the right of", "in front of"]


def superlative(objs: list[ObjectPose], which: str, library: dict, robot_pose: Any) -> ObjectPose | None:
    """The object that is ``which`` among ``objs``: size and weight from the library's known
    properties of its class (measured extents for unknown objects), left/right from the robot's view."""
    if not objs:
        return None

    def prop(o: ObjectPose, what: str) -> float:
        cls = library.get(o.label)
        if what in ("volume",):
            return cls.volume if cls else float(np.prod(np.maximum(o.extent, 1e-3)))
        if what == "mass":
            return cls.mass if cls else math.nan
        if what == "thickness":
            return cls.thickness if cls else float(min(o.extent))
        raise ValueError(what)

    c, s = math.cos(robot_pose.yaw), math.sin(robot_pose.yaw)
    left = lambda o: -s * (o.position[0] - robot_pose.x) + c * (o.position[1] - robot_pose.y)  # noqa: E731
    key = {"biggest": lambda o: -prop(o, "volume"), "smallest": lambda o: prop(o, "volume"),
           "heaviest": lambda o: -prop(o, "mass"), "lightest": lambda o: prop(o, "mass"),
           "thinnest": lambda o: prop(o, "thickness"), "left most": lambda o: -left(o), "right most": left}[which]
    vals = [o for o in objs if not math.isnan(key(o))]
    return min(vals, key=key) if vals else None


def related(objs: list[ObjectPose], relation: str, ref: ObjectPose, robot_pose: Any) -> list[ObjectPose]:
    """Objects in ``relation`` to ``ref`` (seen from the robot: left, right, behind, in front)."""
    c, s = math.cos(robot_pose.yaw), math.sin(robot_pose.yaw)
    r = np.array(ref.position)
    out = []
    for o in objs:
        if o is ref or (o.label == ref.label and np.allclose(o.position, ref.position)):
            continue
        p = np.array(o.position)
        d = p - r
        fwd, lat = c * d[0] + s * d[1], -s * d[0] + c * d[1]
        horiz = math.hypot(d[0], d[1])
        rx = 0.5 * max(ref.extent[0], ref.extent[1], 0.05)
        ok = {
            "on top of": d[2] > 0.02 and horiz < rx + 0.03,
            "above": d[2] > 0.05,
            "below": d[2] < -0.05,
            "behind": fwd > 0.05 and abs(lat) < 0.25,
            "in front of": fwd < -0.05 and abs(lat) < 0.25,
            "next to": horiz < 0.3 and abs(d[2]) < 0.1,
            "at the left of": lat > 0.03 and abs(fwd) < 0.3,
            "at the right of": lat < -0.03 and abs(fwd) < 0.3,
        }[relation]
        if ok:
            out.append(o)
    return sorted(out, key=lambda o: float(np.linalg.norm(np.array(o.position) - r)))


class DescribeObjectsParams(_Params):
    what: str | None = Field(None, description="restrict to an object name or a category (default: all)")
    superlative: Superlative | None = Field(None, description="biggest, smallest, heaviest, lightest, thinnest, left most, right most")
    relation: Relation | None = Field(None, description="objects in this relation to 'reference'")
    reference: str | None = Field(None, description="the object the relation is about (an object name)")
    location: str | None = Field(None, description="describe what memory has on this location (default: what is in view)")


class DescribeObjects(Skill):
    """Answer "the heaviest drink", "the object at the left of the cola": one object (or a list) and a sentence."""

    name = "describe_objects"
    Params = DescribeObjectsParams
    outcomes = (SUCCEEDED, NOT_FOUND, FAILED)
    requires = ("camera",)
    outputs = {"object": ObjectPose, "objects": list, "answer": str}

    def update(self) -> str:
        seen = _look(self)
        if seen is None:
            return FAILED
        scene, frame = seen
        pool = [e.pose for e in scene.memory.at(self.params.location)] if self.params.location else list(frame.objects)
        everything = list(pool)
        if self.params.what:
            label, category = category_of(self.params.what, scene, self.ctx.world_path)
            pool = [o for o in pool if _matches(o, label, category)]
        pose = self.ctx.robot.base.pose
        result: list[ObjectPose] = pool
        if self.params.relation:
            ref = next((o for o in everything if o.label == self.params.reference), None)
            if ref is None:
                self.outcome_msg = f"the reference {self.params.reference!r} is not in view"
                return NOT_FOUND
            result = related(pool, self.params.relation, ref, pose)
        if self.params.superlative:
            best = superlative(result, self.params.superlative, scene.library, pose)
            result = [best] if best is not None else []
        self.write("objects", _dump(result))
        if not result:
            self.outcome_msg = "nothing matches"
            self.write("answer", "I see nothing that matches")
            return NOT_FOUND
        self.write("object", result[0])
        names = [o.label if o.label != "unknown" else "an unknown object" for o in result]
        phrase = " ".join(filter(None, ["the", self.params.superlative, self.params.what or "object"]))
        if self.params.relation:
            phrase += f" {self.params.relation} the {self.params.reference}"
        answer = f"{phrase} is the {names[0]}" if len(names) == 1 else f"{phrase}: {', '.join(names)}"
        self.write("answer", answer[0].upper() + answer[1:])
        return SUCCEEDED


# ------------------------------------------------------------------------------------ furniture
class DetectSurfacesParams(BaseModel):
    model_config = ConfigDict(extra="forbid")
    frames: int = Field(3, ge=1, le=30, description="frames of the stream to track planes over")
    unknown: bool = Field(True, description="also report the unknown objects standing on the nearest surface (3.2)")


class DetectSurfaces(Skill):
    """Tables, counters and shelves in view (tracked planes over a few frames); unknown objects on the nearest."""

    name = "detect_surfaces"
    Params = DetectSurfacesParams
    outcomes = (SUCCEEDED, NOT_FOUND)
    requires = ("camera",)
    outputs = {"surfaces": list, "surface": Surface, "unknown_objects": list}

    def initialise(self) -> None:
        self._n = 0

    def update(self) -> str:
        from skills.perception.cloud import camera_pose, cloud_in_map
        from skills.perception.furniture import surfaces
        from skills.perception.unknown import unknown_objects

        robot = _robot(self, "camera")
        scene = scene_for(robot, self.ctx.world_path)
        img = robot.camera.capture()
        T = camera_pose(robot, img)
        pts, _ = cloud_in_map(img, T, stride=4, max_depth=4.0)
        scene.tracker.update(pts, img.stamp)
        self._n += 1
        if self._n < self.params.frames:
            return RUNNING
        p = robot.base.pose
        found = [s for s in surfaces(scene.tracker, np.array([p.x, p.y]), img.stamp) if s.kind != "floor"]
        found.sort(key=lambda s: math.hypot(s.centre[0] - p.x, s.centre[1] - p.y))
        self.write("surfaces", _dump(found))
        if not found:
            self.outcome_msg = "no surface in view"
            return NOT_FOUND
        self.write("surface", found[0])
        if self.params.unknown:
            full, _ = cloud_in_map(img, T, stride=1, max_depth=2.5)
            s0 = found[0]
            xy = np.array([c[:2] for c in s0.corners])
            lo, hi = xy.min(axis=0) - 0.02, xy.max(axis=0) + 0.02
            on = np.all((full[:, :2] >= lo) & (full[:, :2] <= hi), axis=1)
            self.write("unknown_objects", _dump(unknown_objects(full[on], s0.height, img.stamp)))
        return SUCCEEDED


class DetectHandlesParams(BaseModel):
    model_config = ConfigDict(extra="forbid")
    max_range: float = Field(2.0, gt=0.2, le=5.0, description="ignore points further than this (m)")


class DetectHandles(Skill):
    """Handles on the primary vertical surface in view: door lever, drawer handles, refrigerator handle."""

    name = "detect_handles"
    Params = DetectHandlesParams
    outcomes = (SUCCEEDED, NOT_FOUND)
    requires = ("camera",)
    outputs = {"handles": list, "handle": Handle}

    def update(self) -> str:
        from skills.perception.cloud import camera_pose, cloud_in_map
        from skills.perception.furniture import find_handles

        robot = _robot(self, "camera")
        img = robot.camera.capture()
        T = camera_pose(robot, img)
        pts, _ = cloud_in_map(img, T, stride=3, max_depth=self.params.max_range)
        hs = find_handles(pts, T[:3, 3], stamp=img.stamp)
        self.write("handles", _dump(hs))
        if not hs:
            self.outcome_msg = "no handle on the surface in view"
            return NOT_FOUND
        self.write("handle", hs[0])
        return SUCCEEDED


__all__ = ["CountObjects", "DescribeObjects", "DetectHandles", "DetectObjects", "DetectSurfaces", "FindObject",
           "Detection", "Handle", "ObjectPose", "Surface"]
