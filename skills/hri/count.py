"""``count_people_around``: how many people in a room match, looked for all around the robot.

``count_people`` (perception) counts who is in one camera view; a room's people stand beside and
behind the robot too (the referee's "how many waving persons are in the living room" counts the
whole room). This skill turns the head (HSR) or the base (MSR-1) through ``views`` headings as
``find_person`` does, keeps every sighting, and counts each person once: two sightings are the same
person when the appearance memory gave them one track id or they stand within ``same_within`` m.
With ``room`` set, only people whose position lies in that room's rectangle of the world file
(a semantic annotation, like a location's approach pose) count, so someone seen through a
doorway is not counted. Nothing here reads the simulator.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

from pydantic import Field

from engine.skill import RUNNING, SUCCEEDED
from skills.perception.models import Person
from skills.perception.people_skills import FindPerson, FindPersonParams, _memory


class CountAroundParams(FindPersonParams):
    room: str | None = Field(None, description="count only people standing in this room of the world file (default: anywhere seen)")
    same_within: float = Field(0.5, gt=0.0, le=2.0, description="metres within which two sightings are one person")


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

    def update(self) -> str:
        if not self._looked() or self._turned_to_next():
            return RUNNING
        memory = _memory(self)
        groups = distinct(self._seen, self.params.same_within)
        if self._rect is not None:  # where the person was seen last
            x0, y0, x1, y1 = self._rect
            groups = [g for g in groups if x0 <= g[-1].position[0] <= x1 and y0 <= g[-1].position[1] <= y1]
        # a person counts when one sighting of them matches (a gesture read wrongly from one side
        # is not a second person, nor a reason to miss them)
        found = [next(p for p in g if self.params.matches(p, memory)) for g in groups
                 if any(self.params.matches(p, memory) for p in g)]
        self.write("perception.people", found)
        self.write("perception.count", len(found))
        self.outcome_msg = f"{len(found)} of {len(groups)} people seen match"
        return SUCCEEDED
