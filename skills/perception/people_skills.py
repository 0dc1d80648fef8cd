"""People skills: ``detect_people``, ``find_person``, ``count_people``, ``describe_person``, ``remember_person_name``.

They see through the robot's main camera (HSR: head RGB-D; MSR-1: wrist RGB-D), place people in
``map`` with the pose the robot believes (localiser x forward kinematics, never the capture's own
pose, which in simulation is the renderer's truth), and write pydantic :class:`Person` models.
Every person word of both command generations is accepted and normalised (``waving person``,
``person raising their left arm``, ``lying down``, ``man``, ``girl``, ``t shirt``, ``gray``...);
``height: tallest|smallest`` orders the people seen. A name is known only once the person said it
(``remember_person_name``, after the conversation skill heard it); people met before are
recognised by their appearance signature (:mod:`skills.perception.reid`).

``find_person`` searches from where the robot stands: it looks straight ahead, then pans the head
(HSR) or turns the base on the spot (robots without a head) through ``views`` headings; a mission
goes to the room first (``go_to_room``) and then calls it.
"""

from __future__ import annotations

import math
from typing import Any, Literal

from pydantic import BaseModel, ConfigDict, Field, field_validator

from engine.skill import FAILED, HALTED, RUNNING, SUCCEEDED, Skill
from skills.perception.colours import same_colour_word
from skills.perception.models import Person
from skills.perception.people import PeopleDetector
from skills.perception.reid import PeopleMemory

MEMORY_KEY = "perception.people_memory"

GESTURE_WORDS = {
    "waving": ["waving", "waving person", "waves", "waving at you", "person waving"],
    "raising_left_arm": ["raising_left_arm", "person raising their left arm", "raising their left arm", "raising the left arm",
                         "left arm raised", "raising left arm"],
    "raising_right_arm": ["raising_right_arm", "person raising their right arm", "raising their right arm", "raising the right arm",
                          "right arm raised", "raising right arm"],
    "pointing_left": ["pointing_left", "person pointing to the left", "pointing to the left", "pointing left"],
    "pointing_right": ["pointing_right", "person pointing to the right", "pointing to the right", "pointing right"],
}
POSE_WORDS = {"standing": ["standing", "standing person", "standing up"], "sitting": ["sitting", "sitting person", "seated", "sitting down"],
              "lying": ["lying", "lying person", "lying down"]}
GENDER_WORDS = {"male": ["male", "man", "men", "gentleman", "guy", "male person", "boy", "boys"],
                "female": ["female", "woman", "women", "lady", "female person", "girl", "girls", "ladies"]}
CHILD_WORDS = {"boy", "boys", "girl", "girls"}
CLOTHES_WORDS = {"t shirt": ["t shirt", "t-shirt", "tshirt", "t shirts", "t-shirts"], "shirt": ["shirt", "shirts"],
                 "blouse": ["blouse", "blouses"], "sweater": ["sweater", "sweaters"], "coat": ["coat", "coats"],
                 "jacket": ["jacket", "jackets"], "dress": ["dress", "dresses"]}
AGE_WORDS = {"child": ["child", "children", "kid", "kids"], "adult": ["adult", "adults"],
             "elderly": ["elderly", "old", "elder", "elderly person", "senior"]}


def _canon(word: str | None, table: dict[str, list[str]], what: str) -> str | None:
    if word is None:
        return None
    w = " ".join(word.strip().lower().replace("_", " ").split())
    for key, words in table.items():
        if w == key.replace("_", " ") or w in words:
            return key
    known = sorted({x for ws in table.values() for x in ws})
    raise ValueError(f"unknown {what} {word!r}; say one of: {', '.join(known)}")


class PersonQuery(BaseModel):
    """Who is wanted: every given attribute must match (words of either command generation)."""

    model_config = ConfigDict(extra="forbid")
    name: str | None = Field(None, description="a name the person said before (recognised by appearance)")
    pose: str | None = Field(None, description="standing, sitting, lying (or 'sitting person', 'lying down' ...)")
    gesture: str | None = Field(None, description="waving, raising their left/right arm, pointing to the left/right")
    colour: str | None = Field(None, description="shirt colour: blue, yellow, black, white, red, orange, gray ...")
    clothing: str | None = Field(None, description="t shirt, shirt, blouse, sweater, coat, jacket")
    gender: str | None = Field(None, description="man, woman, boy, girl, male person, female person")
    age_group: str | None = Field(None, description="child, adult, elderly")
    glasses: bool | None = Field(None, description="wears glasses")
    height: Literal["tallest", "smallest", "shortest"] | None = Field(None, description="the tallest or smallest person seen")

    @field_validator("pose")
    @classmethod
    def _pose(cls, v: str | None) -> str | None:
        return _canon(v, POSE_WORDS, "pose")

    @field_validator("gesture")
    @classmethod
    def _gesture(cls, v: str | None) -> str | None:
        return _canon(v, GESTURE_WORDS, "gesture")

    @field_validator("clothing")
    @classmethod
    def _clothing(cls, v: str | None) -> str | None:
        return _canon(v, CLOTHES_WORDS, "clothing")

    @field_validator("age_group")
    @classmethod
    def _age(cls, v: str | None) -> str | None:
        return _canon(v, AGE_WORDS, "age group")

    @field_validator("gender")
    @classmethod
    def _gender(cls, v: str | None) -> str | None:
        if v is None:
            return None
        _canon(v, GENDER_WORDS, "gender")
        return " ".join(v.strip().lower().split())

    def gender_key(self) -> tuple[str | None, str | None]:
        """(gender, implied age group): 'boy' is a male child."""
        if self.gender is None:
            return None, None
        return _canon(self.gender, GENDER_WORDS, "gender"), ("child" if self.gender in CHILD_WORDS else None)

    def matches(self, p: Person, memory: PeopleMemory | None = None) -> bool:
        if self.name is not None:
            known = memory.match(p) if memory is not None else None
            if p.name != self.name and (known is None or known.name != self.name):
                return False
        if self.pose and p.pose != self.pose:
            return False
        if self.gesture and p.gesture != self.gesture:
            return False
        if self.colour and not same_colour_word(p.shirt_colour, self.colour):
            return False
        if self.clothing and p.clothing != self.clothing:
            return False
        g, age = self.gender_key()
        if g and p.gender != g:
            return False
        if (self.age_group or age) and p.age_group != (self.age_group or age):
            return False
        return not (self.glasses is not None and p.glasses is not self.glasses)

    def select(self, people: list[Person], memory: PeopleMemory | None = None) -> list[Person]:
        """The matching people, ordered by the height word when there is one (best first)."""
        found = [p for p in people if self.matches(p, memory)]
        if self.height is not None:
            found.sort(key=lambda p: -(p.height or 0.0) if self.height == "tallest" else (p.height or 0.0))
            found = found[:1]
        return found


def _memory(skill: Skill) -> PeopleMemory:
    m = skill.read(MEMORY_KEY)
    if not isinstance(m, PeopleMemory):
        m = PeopleMemory()
        skill.write(MEMORY_KEY, m)
    return m


def look(robot: Any, detector: PeopleDetector) -> list[Person]:
    """One capture of the main camera, posed by the robot's belief, into people in ``map``."""
    from dataclasses import replace

    from skills.perception.cloud import camera_pose

    image = robot.camera.capture()
    try:
        T = camera_pose(robot, image)
        image = replace(image, pose=T)
    except Exception:  # noqa: BLE001 - a robot without a description: use the capture's pose
        pass
    scan = robot.lidar.scan() if robot.has("lidar") else None
    return detector.detect(image, scan)


class _PeopleParams(PersonQuery):
    settle: float = Field(0.4, ge=0.0, le=5.0, description="seconds to let the camera come to rest before a capture")


class DetectPeople(Skill):
    """Every person in the camera's view now, with posture, gesture and looks, in ``map``."""

    name = "detect_people"
    Params = _PeopleParams
    outcomes = (SUCCEEDED, "none_found")
    requires = ("camera",)
    outputs = {"perception.people": list, "perception.person": Person}

    def initialise(self) -> None:
        self._t0 = self.ctx.clock.now()
        self._detector = PeopleDetector()

    def update(self) -> str:
        if self.ctx.clock.now() - self._t0 < self.params.settle:
            return RUNNING
        memory = _memory(self)
        seen = [memory.observe(p) for p in look(self.ctx.robot, self._detector)]
        people = self.params.select(seen, memory)
        self.write("perception.people", people)
        if not people:
            self.outcome_msg = "no person in view" + (" that matches" if seen else "")
            return "none_found"
        self.write("perception.person", people[0])
        return SUCCEEDED


class CountPeople(DetectPeople):
    """How many people in view match (pose, gesture, colour, clothing, gender ...): ``perception.count``."""

    name = "count_people"
    outcomes = (SUCCEEDED,)
    outputs = {"perception.people": list, "perception.count": int}

    def update(self) -> str:
        if self.ctx.clock.now() - self._t0 < self.params.settle:
            return RUNNING
        memory = _memory(self)
        people = self.params.select([memory.observe(p) for p in look(self.ctx.robot, self._detector)], memory)
        self.write("perception.people", people)
        self.write("perception.count", len(people))
        return SUCCEEDED


class FindPersonParams(_PeopleParams):
    views: int = Field(8, ge=1, le=12, description="headings to look from (straight ahead first, then left and right, "
                                                   "outwards; 8 x 45 degrees look all around)")
    step_deg: float = Field(45.0, gt=0.0, le=180.0, description="degrees between headings")


class FindPerson(Skill):
    """Look for a person matching every given attribute: straight ahead, then left and right
    through ``views`` headings, all around by default (someone behind the robot is found too);
    stops at the first match. A heading the head can pan to is looked at with the head; one
    beyond the head's joint limits (or on a robot without a head) by turning the base. For
    ``height`` (tallest, smallest) every heading is looked at and the extreme one chosen."""

    name = "find_person"
    Params = FindPersonParams
    outcomes = (SUCCEEDED, "not_found")
    requires = ("camera",)
    outputs = {"perception.person": Person, "perception.people": list}

    def initialise(self) -> None:
        p = self.params
        steps = [s * k * math.radians(p.step_deg) for k in range(1, p.views) for s in (1, -1)]
        # one heading per direction: +180 and -180 are the same look
        headings = [0.0]
        for h in steps:
            if all(abs(math.remainder(h - g, 2 * math.pi)) > 1e-6 for g in headings) and abs(h) <= math.pi + 1e-9:
                headings.append(h)
        self._headings = headings[: p.views]
        self._i = 0
        self._seen: list[Person] = []
        self._detector = PeopleDetector()
        self._handle = None
        self._t = self.ctx.clock.now()
        robot = self.ctx.robot
        self._use_head = robot.has("head")
        self._yaw0 = robot.base.pose.yaw if robot.has("base") else 0.0
        self._pan0 = float(robot.head.pan) if self._use_head else 0.0
        self._point(0.0)

    def _pan_for(self, heading: float) -> float | None:
        """The head pan that looks along ``heading`` (from the start) with the base where it
        started, within the pan joint's limits (either way round), or None."""
        robot = self.ctx.robot
        lo, hi = -math.pi, math.pi
        head = getattr(robot.description, "head", None) if hasattr(robot, "description") else None
        if head is not None:
            lo, hi = robot.description.joint_limits.get(head.pan_joint, (lo, hi))
        for pan in (self._pan0 + heading, self._pan0 + heading - 2 * math.pi, self._pan0 + heading + 2 * math.pi):
            if lo + 0.02 <= pan <= hi - 0.02:
                return pan
        return None

    def _point(self, heading: float) -> None:
        robot = self.ctx.robot
        turned = math.remainder(robot.base.pose.yaw - self._yaw0, 2 * math.pi) if robot.has("base") else 0.0
        pan = self._pan_for(heading - turned) if self._use_head else None
        if pan is not None:
            self._handle = robot.head.move_to(pan, float(robot.head.tilt))
        elif robot.has("base"):
            # beyond the head's reach (or no head): the base turns, the head looks straight ahead
            if self._use_head:
                robot.head.move_to(self._pan0, float(robot.head.tilt))
            self._handle = robot.base.go_rel(0.0, 0.0, math.remainder(heading - turned, 2 * math.pi))
        self._t = self.ctx.clock.now()

    def _looked(self) -> bool:
        """One look from the current heading once the head or base has got there and settled
        (its sightings added to ``_seen``); False while still turning or settling."""
        h = self._handle
        if h is not None and not h.done and self.ctx.clock.now() - self._t < 6.0:
            return False
        if self.ctx.clock.now() - self._t < self.params.settle:
            return False
        memory = _memory(self)
        self._seen += [memory.observe(p) for p in look(self.ctx.robot, self._detector)]
        return True

    def _turned_to_next(self) -> bool:
        """Start turning to the next heading; False when every heading has been looked from."""
        self._i += 1
        if self._i < len(self._headings):
            self._point(self._headings[self._i])
            return True
        return False

    def update(self) -> str:
        if not self._looked():
            return RUNNING
        memory = _memory(self)
        if self.params.height is None:
            found = self.params.select(self._seen, memory)
            if found:
                self.write("perception.person", found[0])
                self.write("perception.people", found)
                return SUCCEEDED
        if self._turned_to_next():
            return RUNNING
        found = self.params.select(_unique(self._seen), memory)
        self.write("perception.people", found)
        if found:
            self.write("perception.person", found[0])
            return SUCCEEDED
        self.outcome_msg = f"no matching person among {len(_unique(self._seen))} seen from {len(self._headings)} headings"
        return "not_found"

    def terminate(self, outcome: str) -> None:
        if outcome == HALTED and self._handle is not None and not self._handle.done:
            self._handle.cancel()


def _unique(people: list[Person], radius: float = 0.4) -> list[Person]:
    """One entry per place (the same person seen from two headings)."""
    out: list[Person] = []
    for p in people:
        if all(math.dist(p.position[:2], q.position[:2]) > radius for q in out):
            out.append(p)
    return out


class DescribeParams(BaseModel):
    model_config = ConfigDict(extra="forbid")
    person: Person | None = Field(None, description="who to describe (default: perception.person)")


def describe(p: Person) -> str:
    """A sentence in the command language's words: 'a woman in a red t shirt, standing, waving, ...'."""
    who = {"male": {"child": "boy"}, "female": {"child": "girl"}}.get(p.gender or "", {}).get(p.age_group or "", None)
    if who is None:
        who = {"male": "man", "female": "woman"}.get(p.gender or "", "person")
        if p.age_group == "elderly":
            who = "elderly " + who
    art = "an" if who[0] in "aeiou" else "a"
    parts = [f"{art} {who}" + (f" called {p.name}" if p.name else "")]
    if p.shirt_colour or p.clothing:
        parts[0] += " in a " + " ".join(x for x in (p.shirt_colour, p.clothing or "top") if x)
    parts.append(p.pose)
    if p.gesture != "none":
        parts.append(p.gesture.replace("_", " ").replace("raising left", "raising their left").replace("raising right", "raising their right")
                     .replace("pointing left", "pointing to the left").replace("pointing right", "pointing to the right"))
    if p.height:
        parts.append(f"about {p.height:.2f} m tall")
    if p.glasses:
        parts.append("wearing glasses")
    return ", ".join(parts)


class DescribePerson(Skill):
    """Put what was seen of a person into words (``perception.description``) for a report."""

    name = "describe_person"
    Params = DescribeParams
    outcomes = (SUCCEEDED, FAILED)
    inputs = {"perception.person": Person}
    outputs = {"perception.description": str}

    def update(self) -> str:
        p = self.params.person or self.read("perception.person")
        if p is None:
            self.outcome_msg = "no person to describe: run detect_people or find_person first"
            return FAILED
        if isinstance(p, dict):
            p = Person.model_validate(p)
        self.write("perception.description", describe(p))
        return SUCCEEDED


class RememberParams(BaseModel):
    model_config = ConfigDict(extra="forbid")
    name: str = Field(min_length=1, description="the name the person said")


class RememberPersonName(Skill):
    """The person in ``perception.person`` said their name: remember it with their appearance."""

    name = "remember_person_name"
    Params = RememberParams
    outcomes = (SUCCEEDED, FAILED)
    inputs = {"perception.person": Person}
    outputs = {"perception.person": Person}

    def update(self) -> str:
        p = self.read("perception.person")
        if p is None:
            self.outcome_msg = "no person met yet: run detect_people or find_person first"
            return FAILED
        self.write("perception.person", _memory(self).remember_name(p, self.params.name))
        return SUCCEEDED
