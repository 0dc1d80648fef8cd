"""Conversation skills: ``listen``, ask, answer, talk, ``name_of``, ``storage_location``; and
``follow_person`` (skills.hri.follow), registered from here as the hri entry point's skills.

The robot speaks through the HAL's ``speech.say`` and hears through ``speech.heard()`` (text: typed,
a simulated person's reply, or a recogniser plug-in). Each skill that listens waits up to
``timeout`` seconds of runner time and ends ``no_answer`` when nobody spoke, so a task machine can
ask again or report the failure aloud. Nothing here reads the simulator: a reply is whatever the
speech input heard.

``name_of`` turns a task argument - an arena word, or a model perception wrote (an object, a
person) - into the words the robot says, so one machine serves ``pick(object=cola)`` and
``pick(object=$it)``.
"""

from __future__ import annotations

from typing import Any, Literal

from pydantic import BaseModel, ConfigDict, Field

from engine.skill import FAILED, HALTED, RUNNING, SUCCEEDED, Skill
from skills.hri.knowledge import answer_question, read_reply, talk_text

NO_ANSWER = "no_answer"
NOT_UNDERSTOOD = "not_understood"


class _P(BaseModel):
    model_config = ConfigDict(extra="forbid")


def _speech(skill: Skill) -> Any:
    robot = skill.ctx.robot
    has = getattr(robot, "has", None)
    return robot.speech if robot is not None and has is not None and has("speech") else None


def name_of(value: Any) -> str:
    """The words for a value: a string as is, a model by its ``name`` or ``label``, a number as digits."""
    if value is None:
        return ""
    if isinstance(value, str):
        return value.lstrip("$")
    if isinstance(value, bool):
        return "yes" if value else "no"
    if isinstance(value, (int, float)):
        return f"{value:g}"
    for attr in ("name", "label"):
        v = getattr(value, attr, None) if not isinstance(value, dict) else value.get(attr)
        if isinstance(v, str) and v:
            return v
    if isinstance(value, (list, tuple)):
        return ", ".join(name_of(v) for v in value)
    return "the person" if hasattr(value, "gesture") else str(value)


class _Talking(Skill):
    """Say something, then (optionally) listen until a reply is heard or ``timeout`` passes."""

    listen = True

    def start(self, text: str | None) -> None:
        self._handle = None
        self._reply: str | None = None
        sp = _speech(self)
        if text:
            self.ctx.log(f"say: {text}")
            if sp is not None:
                self._handle = sp.say(text)
        self._sp = sp
        self._until = self.ctx.clock.now() + getattr(self.params, "timeout", 0.0)

    def poll(self) -> str:
        """RUNNING while speaking or waiting; SUCCEEDED with ``_reply`` set; NO_ANSWER at the timeout."""
        if self._handle is not None and not self._handle.done:
            return RUNNING
        if not self.listen:
            return SUCCEEDED
        if self._sp is not None:
            heard = self._sp.heard()
            if heard:
                self._reply = heard
                self.ctx.log(f"heard: {heard}")
                return SUCCEEDED
        return NO_ANSWER if self.ctx.clock.now() >= self._until else RUNNING

    def terminate(self, outcome: str) -> None:
        if outcome == HALTED and self._handle is not None:
            self._handle.cancel()


class ListenParams(_P):
    timeout: float = Field(10.0, gt=0, description="seconds to wait for someone to speak")


class Listen(_Talking):
    """Wait until the robot hears someone (the speech input's next utterance): ``heard``."""

    name = "listen"
    Params = ListenParams
    outcomes = (SUCCEEDED, NO_ANSWER)
    outputs = {"heard": str}

    def initialise(self) -> None:
        self.start(None)

    def update(self) -> str:
        s = self.poll()
        if s == SUCCEEDED:
            self.write("heard", self._reply)
        return s


def phrase_question(question: str, expect: str = "any") -> tuple[str, str]:
    """The question as said, and what its reply gives: the language's short forms ("name",
    "which drinks would you like") become full questions."""
    q = question.strip()
    low = q.lower().rstrip("?")
    if low in ("name", "their name", "your name", "the name", "what is your name"):
        return "What is your name?", "name"
    if "drink" in low or "would you like" in low or "snack" in low or "favourite" in low:
        return (q[:1].upper() + q[1:] + ("" if q.endswith("?") else "?")), ("object" if expect == "any" else expect)
    if low.startswith("where ") and expect == "any":  # "where is Jamie": the reply names a place
        expect = "place"
    return (q[:1].upper() + q[1:] + ("" if q.endswith(("?", ".")) else "?")), expect


class AskParams(_P):
    question: str = Field(description="what to ask, as said")
    expect: Literal["any", "name", "object", "place", "yes_no"] = Field(
        "any", description="what the reply should give: a name, an object someone wants, a place ('at the desk'), yes/no, "
                           "or the whole reply")
    words: list[str] = Field(default_factory=list, description="words the reply is expected to contain (arena names)")
    timeout: float = Field(12.0, gt=0, description="seconds to wait for the reply")


class Ask(_Talking):
    """Ask a question aloud and keep the reply's answer as ``answer`` (and the words as ``heard``)."""

    name = "ask"
    Params = AskParams
    outcomes = (SUCCEEDED, NO_ANSWER)
    outputs = {"answer": str, "heard": str}

    def initialise(self) -> None:
        self._question, self._expect = phrase_question(self.params.question, self.params.expect)
        self.start(self._question)

    def update(self) -> str:
        s = self.poll()
        if s == SUCCEEDED:
            reply = self._reply or ""
            if self._expect == "yes_no":
                ans = "yes" if any(w in reply.lower().split() for w in ("yes", "sure", "ok", "yeah")) else "no"
            else:
                ans = read_reply(reply, self._expect, self.params.words)
            self.write("answer", ans)
            self.write("heard", reply)
            self.outcome_msg = f"answer: {ans}"
        return s


class AnswerParams(_P):
    prompt: str = Field("Please ask me your question.", description="said first, to invite the question")
    timeout: float = Field(15.0, gt=0, description="seconds to wait for the question")


class AnswerQuestion(_Talking):
    """Invite a question, listen, and answer it from the quiz or the talk topics."""

    name = "answer"
    Params = AnswerParams
    outcomes = (SUCCEEDED, NO_ANSWER, NOT_UNDERSTOOD)
    outputs = {"heard": str, "answer": str}

    def initialise(self) -> None:
        self.start(self.params.prompt)
        self._answering = False

    def update(self) -> str:
        if self._answering:
            if self._handle is not None and not self._handle.done:
                return RUNNING
            return SUCCEEDED
        s = self.poll()
        if s != SUCCEEDED:
            return s
        question = self._reply or ""
        self.write("heard", question)
        reply = answer_question(question)
        if reply is None:
            self.outcome_msg = f"no answer known to {question!r}"
            return NOT_UNDERSTOOD
        self.write("answer", reply)
        self._answering = True
        self.ctx.log(f"say: {reply}")
        self._handle = self._sp.say(reply) if self._sp is not None else None
        return RUNNING


class TalkParams(_P):
    info: Any = Field(description="a talk topic (the time, a joke ...), a value to report ($count, $answer) or text")
    prefix: str = Field("", description="said before it, e.g. 'The answer is'")


class Talk(_Talking):
    """Say a talk topic's answer (the time, the day, about itself), or report a value found before."""

    name = "talk"
    Params = TalkParams
    outcomes = (SUCCEEDED, FAILED)
    listen = False
    outputs = {"said": str}

    def initialise(self) -> None:
        info = self.params.info
        if isinstance(info, bool) or not isinstance(info, (int, float)):
            words = name_of(info)
            text = talk_text(words) if isinstance(info, str) else None
            text = text or (f"{self.params.prefix} {words}." if self.params.prefix else f"{words[:1].upper()}{words[1:]}.")
        else:
            text = f"{self.params.prefix or 'I counted'} {name_of(info)}."
        self.write("said", text)
        self.start(text)

    def update(self) -> str:
        return self.poll()


class NameOfParams(_P):
    value: Any = Field(description="an arena word or a model (object, person) perception wrote")


class NameOf(Skill):
    """The words for a task argument (``cola`` for ``cola`` and for a found cola): ``name``."""

    name = "name_of"
    Params = NameOfParams
    outputs = {"name": str}

    def update(self) -> str:
        n = name_of(self.params.value)
        if not n:
            self.outcome_msg = "nothing to name (the value is empty: was it found?)"
            return FAILED
        self.write("name", n)
        return SUCCEEDED


CLOSED_KINDS = {"refrigerator", "drawer_cabinet"}  # furniture with a door or drawers to open before placing


class StorageLocationParams(_P):
    value: Any = Field(description="an object name, or a model perception wrote (its label)")


class StorageLocation(Skill):
    """Where an object belongs: the location the world's arena gives its category (``location``).

    Tidying tasks (Tidy Up Here, EGPSR, Storing Groceries) put an object at its category's default
    location; this reads the arena's semantic annotations (``locations[].category``), the same
    file the command language parses with - never the simulator."""

    name = "storage_location"
    Params = StorageLocationParams
    outcomes = (SUCCEEDED, "unknown", FAILED)
    outputs = {"location": str, "category": str}

    def update(self) -> str:
        import yaml

        word = name_of(self.params.value)
        wp = self.ctx.world_path
        if not word or wp is None:
            self.outcome_msg = "no object named" if not word else "no arena loaded (no world file)"
            return FAILED
        from pathlib import Path

        arena = yaml.safe_load(Path(wp).read_text(encoding="utf-8")) or {}
        cat = next((o.get("category") for o in arena.get("objects", []) if o.get("name") == word), None)
        for c in arena.get("categories", []) or []:
            if word in (c.get("singular"), c.get("plural")):
                cat = c.get("plural")
        closed = {f.get("name") for f in arena.get("furniture", []) or [] if f.get("kind") in CLOSED_KINDS}
        spots = [x["name"] for x in arena.get("locations", []) if cat and x.get("category") == cat and x.get("placement")]
        spots.sort(key=lambda n: n in closed)  # one that needs no door opened first
        loc = spots[0] if spots else None
        if loc is None:
            self.outcome_msg = f"the arena gives no location for {word!r} (category {cat})"
            return "unknown"
        self.write("location", loc)
        self.write("category", cat)
        return SUCCEEDED


SHUT_KINDS = {"refrigerator"}
"""Placements behind a door a skill can open (``open_fridge`` / ``close_fridge``): a pick, a look
or a count there opens the door first and closes it after."""


class ShutPlacementParams(_P):
    location: Any = Field(None, description="a location name (or null: nothing to open)")


class ShutPlacement(Skill):
    """Whether a placement stands behind a door to open before the robot can see or reach into
    it: ``shut`` for a refrigerator of the world file's furniture (its ``kind``), ``room`` for a
    room of the arena (searched placement by placement), ``open`` for anything else, no location
    or no world file. It reads the arena's annotation, as ``storage_location`` does - never the
    simulator - so it says what the door is, not whether it stands open now: the task machines
    keep that (``opened``) from their own open and close."""

    name = "shut_placement"
    Params = ShutPlacementParams
    outcomes = ("shut", "open", "room")
    success_outcomes = ("shut", "open", "room")  # an answer either way (a behaviour tree's condition)

    def update(self) -> str:
        word = name_of(self.params.location)
        wp = self.ctx.world_path
        if not word or wp is None:
            return "open"
        import yaml
        from pathlib import Path

        arena = yaml.safe_load(Path(wp).read_text(encoding="utf-8")) or {}
        if word in (arena.get("rooms") or []):
            return "room"
        kinds = {f.get("name"): f.get("kind") for f in arena.get("furniture", []) or []}
        return "shut" if kinds.get(word) in SHUT_KINDS else "open"


class LeftOpen(Skill):
    """The placement an earlier task opened and left open for this one (the queue's ``opened``,
    written by ``find_object``'s machine after ``open_fridge``): ``open`` writing it to ``door``,
    else ``none``. A skill rather than a condition: a condition on a key no task wrote yet is an
    error, and a ``pick`` may run with no ``find_object`` before it."""

    name = "left_open"
    outcomes = ("open", "none")
    success_outcomes = ("open", "none")
    outputs = {"door": str}

    def update(self) -> str:
        door = name_of(self.ctx.blackboard.get("opened", None))
        if not door:
            return "none"
        self.write("door", door)
        return "open"


from skills.hri.follow import FollowPerson as _FollowPerson
from skills.hri.follow import GoToPerson as _GoToPerson


class FollowPerson(_FollowPerson):
    """Follow a person with the base while the head keeps them in view; `lost` when out of sight."""


class GoToPerson(_GoToPerson):
    """Drive to a metre in front of a person seen before, facing them (to talk or hand over)."""


from skills.hri.count import CountPeopleAround as _CountPeopleAround


class CountPeopleAround(_CountPeopleAround):
    """Count the matching people all around the robot, each once, in the room named."""
