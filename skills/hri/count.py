"""``count_people_around``: how many people in a room match, looked for all around the robot.

``count_people`` (perception) counts who is in one camera view; a room's people stand beside and
behind the robot too (the referee's "how many waving persons are in the living room" counts the
whole room). This skill turns the head (HSR) or the base (MSR-1) through ``views`` headings as
``find_person`` does, keeps every sighting, and counts each person once: two sightings are the same
person when the appearance memory gave them one track id or they stand within ``same_within`` m.
With ``room`` set, only people whose position lies in that room's rectangle of the world file
(a semantic annotation, like a location's approach pose) count, so someone seen through a
doorway is not counted. A person seen only from afar, or at the edge of a view, who does not match
gets a second look straight at them (the head aimed at their chest; the MSR-1 turns its base): 3 m
away a raised arm is a few pixels wide, and from the 8 headings a waving man read "none" where one
look aimed at him read "waving" (eval, count of waving persons). Nothing here reads the simulator.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

from pydantic import Field

from engine.skill import HALTED, RUNNING, SUCCEEDED
from skills.perception.models import Person
from skills.perception.people_skills import FindPerson, FindPersonParams, _memory, look


class CountAroundParams(FindPersonParams):
    room: str | None = Field(None, description="count only people standing in this room of the world file (default: anywhere seen)")
    same_within: float = Field(0.5, gt=0.0, le=2.0, description="metres within which two sightings are one person")
    second_looks: int = Field(4, ge=0, le=8, description="at most this many people who did not match get a look aimed at them")


def room_rect(world_path: Any, room: str | None) -> tuple[float, float, float, float] | None:
    """(xmin, ymin, xmax, ymax) of a room from the world file, or None when there is no such room."""
    if not room or world_path is None:
        return None
    import yaml

    data = yaml.safe_load(Path(world_path).read_text(encoding="utf-8")) or {}
    r = (data.get("floorplan") or {}).get("rooms", {}).get(room)
    if not isinstance(r, dict) or "min" not in r:
        return None
    return float(r["min"][0]), float(r["min"][1]), float(r["max"][0]), float(r["max"][1])


def distinct(people: list[Person], same_within: float) -> list[list[Person]]:
    """The sightings grouped per person: one group per track id the appearance memory gave, or
    per place (sightings within ``same_within`` m of one of the group's)."""
    groups: list[list[Person]] = []
    for p in people:
        g = next((g for g in groups if any((p.track_id is not None and p.track_id == q.track_id)
                                           or math.dist(p.position[:2], q.position[:2]) <= same_within for q in g)), None)
        if g is None:
            groups.append([p])
        else:
            g.append(p)
    return groups


class CountPeopleAround(FindPerson):
    """Count the matching people all around (every heading looked at): ``perception.count``."""

    name = "count_people_around"
    Params = CountAroundParams
    outcomes = (SUCCEEDED,)
    outputs = {"perception.people": list, "perception.count": int}

    def initialise(self) -> None:
        super().initialise()
        self._rect = room_rect(self.ctx.world_path, self.params.room)
        self._targets: list[tuple[float, float]] | None = None  # second looks still to take (None: not planned yet)
        self._aimed: Any = None  # the motion of the look under way
        self._aimed_at: tuple[float, float] | None = None
        self._verdict: dict[tuple[float, float], Person] = {}  # a person looked at again -> that look's reading

    def _groups(self) -> list[list[Person]]:
        groups = distinct(self._seen, self.params.same_within)
        if self._rect is not None:  # where the person was seen last
            x0, y0, x1, y1 = self._rect
            groups = [g for g in groups if x0 <= g[-1].position[0] <= x1 and y0 <= g[-1].position[1] <= y1]
        return groups

    def _plan_second_looks(self) -> list[tuple[float, float]]:
        """Where the people who did not match stand (farthest first), when a closer, centred look
        could read them otherwise: nobody is looked at twice when nothing but the name was asked."""
        memory = _memory(self)
        robot = self.ctx.robot
        here = robot.base.pose if robot.has("base") else None
        out = []
        for g in self._groups():
            if any(self.params.matches(p, memory) for p in g):
                continue
            x, y = float(g[-1].position[0]), float(g[-1].position[1])
            far = here is None or math.hypot(x - here.x, y - here.y) > 1.5
            if far:
                out.append((x, y))
        if here is not None:
            out.sort(key=lambda q: -math.hypot(q[0] - here.x, q[1] - here.y))
        return out[: self.params.second_looks]

    def _aim(self, x: float, y: float) -> Any:
        robot = self.ctx.robot
        if robot.has("head"):
            return robot.head.look_at([x, y, 1.1])
        p = robot.base.pose
        return robot.base.go_rel(0.0, 0.0, math.remainder(math.atan2(y - p.y, x - p.x) - p.yaw, 2 * math.pi))

    def _second_looks_done(self) -> bool:
        """One aimed look per planned person, their sightings added to ``_seen``; False while looking."""
        if self._targets is None:
            self._targets = self._plan_second_looks()
            if self._targets:
                self.ctx.log(f"count_people_around: a second look at {len(self._targets)} who did not match")
        if self._aimed is not None:
            if not self._aimed.done and self.ctx.clock.now() - self._t < 6.0:
                return False
            if self.ctx.clock.now() - self._t < self.params.settle:
                return False
            self._aimed = None
            # the sighting of the person aimed at decides for them; the look's other sightings are
            # left out (seen from here at a shifted place, one could pass for a second person)
            tx, ty = self._aimed_at  # type: ignore[misc]
            near = [p for p in look(self.ctx.robot, self._detector) if math.hypot(p.position[0] - tx, p.position[1] - ty) <= 1.0]
            if near:
                best = min(near, key=lambda p: math.hypot(p.position[0] - tx, p.position[1] - ty))
                self._verdict[(tx, ty)] = _memory(self).observe(best)
        if self._targets:
            self._aimed_at = self._targets.pop(0)
            self._aimed = self._aim(*self._aimed_at)
            self._t = self.ctx.clock.now()
            return False
        return True

    def terminate(self, outcome: str) -> None:
        if self._aimed is not None and not getattr(self._aimed, "done", True) and outcome == HALTED:
            self._aimed.cancel()
        super().terminate(outcome)

    def update(self) -> str:
        if self._targets is None and (not self._looked() or self._turned_to_next()):
            return RUNNING
        if not self._second_looks_done():
            return RUNNING
        memory = _memory(self)
        groups = self._groups()
        # a person counts when one sighting of them matches (a gesture read wrongly from one side
        # is not a second person, nor a reason to miss them); one looked at again, by that look
        found = []
        for g in groups:
            again = self._verdict.get((float(g[-1].position[0]), float(g[-1].position[1])))
            ok = [again] if again is not None and self.params.matches(again, memory) else \
                [p for p in g if again is None and self.params.matches(p, memory)]
            if ok:
                found.append(ok[0])
        self.write("perception.people", found)
        self.write("perception.count", len(found))
        self.outcome_msg = f"{len(found)} of {len(groups)} people seen match"
        return SUCCEEDED
