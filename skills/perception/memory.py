"""Object memory: a semantic map of what was seen where and when (the robot's, in ``map``).

Each entry is the last :class:`ObjectPose` of one object, the location it was seen on (the
nearest location of the world file whose approach pose faces it) and when. Seeing the same
label again within ``match_radius`` of an entry updates it (the object stays one entry): within
``fuse_radius`` the object has not moved and the views are fused (the entry's position is the
mean of up to ``max_fused`` views, so each view's noise and the localiser's error at each
standpoint average out); further away it was moved and the new pose replaces the old; seeing a
location's surface again *without* an object that memory put there removes that entry (it was
moved or taken), so "find the cola" never walks to where the cola used to be. ``find_object``
asks :meth:`ObjectMemory.where` first.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from skills.perception.models import ObjectPose


@dataclass
class Memory:
    pose: ObjectPose
    location: str | None
    first_seen: float
    last_seen: float
    times_seen: int = 1
    fused: int = 1  # views averaged into the position since it last moved


@dataclass
class ObjectMemory:
    match_radius: float = 0.15
    fuse_radius: float = 0.04
    max_fused: int = 8
    entries: list[Memory] = field(default_factory=list)

    def update(self, poses: list[ObjectPose], stamp: float, location: str | None = None,
               viewed: tuple[np.ndarray, np.ndarray, float] | None = None) -> None:
        """Merge one view's poses. ``viewed`` = (camera origin, unit viewing axis, half-angle):
        entries inside that cone and nearer than 3 m that were not seen again are forgotten."""
        matched: set[int] = set()
        for p in poses:
            pos = np.array(p.position)
            best, best_d = None, self.match_radius
            for i, e in enumerate(self.entries):
                if e.pose.label != p.label or i in matched:
                    continue
                d = float(np.linalg.norm(np.array(e.pose.position) - pos))
                if d < best_d:
                    best, best_d = i, d
            if best is None:
                self.entries.append(Memory(p, location, stamp, stamp))
                matched.add(len(self.entries) - 1)
            else:
                e = self.entries[best]
                if best_d < self.fuse_radius:
                    n = min(e.fused, self.max_fused - 1)
                    mean = (n * np.array(e.pose.position) + pos) / (n + 1)
                    p = p.model_copy(update={"position": [float(v) for v in mean]})
                    e.fused = n + 1
                else:
                    e.fused = 1
                e.pose, e.last_seen, e.times_seen = p, stamp, e.times_seen + 1
                e.location = location or e.location
                matched.add(best)
        if viewed is not None:
            origin, axis, half = viewed
            keep = []
            for i, e in enumerate(self.entries):
                if i not in matched and e.last_seen < stamp:
                    v = np.array(e.pose.position) - origin
                    dist = float(np.linalg.norm(v))
                    if 0.2 < dist < 3.0 and float(v @ axis) / dist > math.cos(half):
                        continue  # in full view and not there any more
                keep.append(e)
            self.entries = keep

    def where(self, label: str | None = None, category: str | None = None) -> list[Memory]:
        """Entries of a label (or a category), most recently seen first."""
        out = [e for e in self.entries if (label is None or e.pose.label == label) and (category is None or e.pose.category == category)]
        return sorted(out, key=lambda e: -e.last_seen)

    def at(self, location: str) -> list[Memory]:
        return [e for e in self.entries if e.location == location]

    def as_list(self) -> list[dict]:
        return [{"label": e.pose.label, "position": e.pose.position, "location": e.location, "last_seen": e.last_seen,
                 "times_seen": e.times_seen, "fused": e.fused} for e in self.entries]
