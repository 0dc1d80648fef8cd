"""Task expansion: clauses in, task-queue entries out, with pronouns and places resolved.

Each clause kind has one expander that appends primitive tasks (gpsr-language.md §1.2's action
column: NAV, FINDO, FINDP, PICK, PLACE, GIVE, SAY, ANSWER, FOLLOW, GUIDE, COUNT, DESCRIBE) and
updates the discourse context that later clauses read:

* ``place``: where the robot is after the clause; a goToLoc follow-up names no place, so
  "Go to the office then find a cup" searches the office.
* ``it``: the object in hand or last found. A named object stays named (``pick(object=cola)``);
  an object found by its category is the blackboard reference ``$it``.
* ``them``: the person last found; a named person stays named, a described one is ``$them``.
* "me" is the operator, who waits at the instruction point (``navigate(to=operator)``).

Counting and telling end with a return to the operator and a spoken answer, because the
question was asked there.

The task kinds and their arguments (each kind is the machine ``missions/tasks/<kind>.yaml``;
every argument is optional unless the kind makes no sense without it; ``$it``, ``$them``,
``$answer``, ``$count`` are blackboard references the earlier tasks of the sentence write):

    navigate(to)                         a location, a room, ``operator`` or ``$answer``
    find_object(object | category, where, candidates, count, position, relation, reference, property)
    pick(object)   place(object, on)   give(object, to)
    find_person(name, gesture, pose, gender, color, clothes, where)
    follow(person, to)   guide(person, to)   remember(person)
    say(info, to)   ask(person, question)   answer(person)
    count(what=objects|persons, category, object, gesture, pose, gender, color, clothes, where)
    describe(person, info) | describe(what=objects, category, property, count, where)
    open_door(door | to)   close_door(door | to)   pour(object, into)
    for_each(over, item, do)             the loop of "serve drinks to everyone": ``do`` runs per person

:data:`engine.tasks.KINDS` is the full list with every argument. Tasks are plain ``{"kind", "args"}``
dicts here; :func:`to_tasks` makes :class:`engine.tasks.Task` entries of them.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

from engine.tasks import Task

OPERATOR = "operator"
IT = "$it"
THEM = "$them"
ANSWER = "$answer"
COUNT = "$count"

Step = dict[str, Any]


@dataclass
class Context:
    """What the sentence has established so far."""

    place: str | None = None
    it: str | None = None
    them: str | None = None
    arena: Any = None  # engine.language.arena.Arena, for default locations of categories
    tasks: list[Step] = field(default_factory=list)

    def add(self, kind: str, **args: Any) -> None:
        self.tasks.append({"kind": kind, "args": {k: v for k, v in args.items() if v is not None}})

    def go(self, where: str | None) -> None:
        if where is not None and where != self.place:
            self.add("navigate", to=where)
            self.place = where

    def find_object(self, args: dict, where: str | None) -> None:
        if where == OPERATOR:  # nothing said where: search, rather than look at the operator's feet
            where = None
        obj, cat = args.get("object"), args.get("category")
        self.add("find_object", object=obj, category=None if obj else cat, where=where)
        self.it = obj or IT

    def find_person(self, args: dict, where: str | None) -> None:
        keys = ("name", "gesture", "pose", "gender", "color", "clothes", "rank", "group")
        self.add("find_person", **{k: attribute(args[k]) for k in keys if k in args}, where=where)
        self.them = args.get("name") or THEM

    def back_and_say(self, info: str) -> None:
        self.go(OPERATOR)
        self.add("say", info=info, to=OPERATOR)

    def perceive(self, info: str, person: str) -> str:
        """Learn a person's name (by asking) or see their pose/gesture (by describing)."""
        if info == "name":
            self.add("ask", person=person, question="name")
        else:
            self.add("describe", person=person, info=info)
        return ANSWER


def attribute(value: str) -> str:
    """A person attribute without the noun: "waving person" -> "waving", "persons raising their
    left arm" -> "raising their left arm"; what perception looks for, in one spelling."""
    words = [w for w in value.split() if w not in ("person", "persons")]
    return " ".join(words) or value


def _where(args: dict, *keys: str) -> str | None:
    for key in keys:
        if key in args:
            return args[key]
    return None


Expander = Callable[[Context, dict], None]
EXPANDERS: dict[str, Expander] = {}


def registrar(table: dict[str, Expander]) -> Callable[..., Callable[[Expander], Expander]]:
    """A decorator factory that files an expander under the clause kinds it handles in ``table``."""

    def expands(*kinds: str) -> Callable[[Expander], Expander]:
        def register(fn: Expander) -> Expander:
            for kind in kinds:
                table[kind] = fn
            return fn

        return register

    return expands


expands = registrar(EXPANDERS)


# ---- current generator: main commands ----------------------------------------------------------

@expands("goToLoc")
def _go_to_loc(c: Context, a: dict) -> None:
    c.go(_where(a, "location", "room"))


@expands("takeObjFromPlcmt")
def _take_obj_from_plcmt(c: Context, a: dict) -> None:
    c.go(a["from"])
    c.find_object(a, a["from"])
    c.add("pick", object=c.it)


@expands("findPrsInRoom", "meetPrsAtBeac")
def _find_prs_in_room(c: Context, a: dict) -> None:
    c.go(a["room"])
    c.find_person(a, a["room"])


@expands("greetClothDscInRm", "greetNameInRm")
def _greet_in_room(c: Context, a: dict) -> None:
    _find_prs_in_room(c, a)
    c.add("say", info="greeting", to=c.them)


@expands("findObjInRoom")
def _find_obj_in_room(c: Context, a: dict) -> None:
    c.go(a["room"])
    c.find_object(a, a["room"])


@expands("countObjOnPlcmt")
def _count_obj_on_plcmt(c: Context, a: dict) -> None:
    c.go(a["on"])
    c.add("count", what="objects", category=a.get("category"), object=a.get("object"), where=a["on"])
    c.back_and_say(COUNT)


@expands("countPrsInRoom", "countClothPrsInRoom")
def _count_prs_in_room(c: Context, a: dict) -> None:
    c.go(a["room"])
    keys = ("gesture", "pose", "gender", "color", "clothes")
    c.add("count", what="persons", **{k: attribute(a[k]) for k in keys if k in a}, where=a["room"])
    c.back_and_say(COUNT)


@expands("tellPrsInfoInLoc")
def _tell_prs_info_in_loc(c: Context, a: dict) -> None:
    where = _where(a, "location", "room")
    c.go(where)
    c.find_person({k: a[k] for k in ("gesture", "pose", "gender") if k in a}, where)
    c.back_and_say(c.perceive(a["info"], c.them or THEM))


@expands("tellPrsInfoAtLocToPrsAtLoc")
def _tell_prs_info_at_loc_to_prs_at_loc(c: Context, a: dict) -> None:
    c.go(a["location"])
    c.find_person({}, a["location"])
    answer = c.perceive(a["info"], THEM)
    c.go(a["to"])
    c.find_person({}, a["to"])
    c.add("say", info=answer, to=THEM)


SUPERLATIVE = {"largest": "biggest"}
"""The generator's words the describe skill knows by another ("the largest object": biggest; a
describe task with 'largest' was refused by describe_objects, eval seed 438)."""


def superlative(word: str | None) -> str | None:
    return SUPERLATIVE.get(word, word) if word is not None else None


@expands("tellObjPropOnPlcmt", "tellCatPropOnPlcmt")
def _tell_obj_prop_on_plcmt(c: Context, a: dict) -> None:
    c.go(a["on"])
    c.add("describe", what="objects", category=a.get("category"), property=superlative(a["property"]), where=a["on"])
    c.back_and_say(ANSWER)


@expands("talkInfoToGestPrsInRoom")
def _talk_info_to_gest_prs_in_room(c: Context, a: dict) -> None:
    c.go(a["room"])
    c.find_person(a, a["room"])
    c.add("say", info=a["talk"], to=c.them)


@expands("answerToGestPrsInRoom")
def _answer_to_gest_prs_in_room(c: Context, a: dict) -> None:
    c.go(a["room"])
    c.find_person(a, a["room"])
    c.add("answer", person=c.them)


@expands("followNameFromBeacToRoom")
def _follow_name_from_beac_to_room(c: Context, a: dict) -> None:
    c.go(a["from"])
    c.find_person(a, a["from"])
    c.add("follow", person=c.them, to=a["to"])
    c.place = a["to"]


@expands("followPrsAtLoc")
def _follow_prs_at_loc(c: Context, a: dict) -> None:
    where = _where(a, "location", "room")
    c.go(where)
    c.find_person(a, where)
    c.add("follow", person=c.them)
    c.place = None  # wherever they lead


@expands("guideNameFromBeacToBeac", "guidePrsFromBeacToBeac", "guideClothPrsFromBeacToBeac")
def _guide_from_beac_to_beac(c: Context, a: dict) -> None:
    c.go(a["from"])
    c.find_person(a, a["from"])
    c.add("guide", person=c.them, to=a["to"])
    c.place = a["to"]


@expands("bringMeObjFromPlcmt")
def _bring_me_obj_from_plcmt(c: Context, a: dict) -> None:
    _take_obj_from_plcmt(c, a)
    _deliver_obj_to_me(c, a)


@expands("meetNameAtLocThenFindInRm")
def _meet_name_at_loc_then_find_in_rm(c: Context, a: dict) -> None:
    c.go(a["location"])
    c.find_person(a, a["location"])
    c.add("remember", person=c.them)
    c.go(a["room"])
    c.find_person(a, a["room"])


# ---- current generator: follow-ups ------------------------------------------------------------

@expands("findObj")
def _find_obj(c: Context, a: dict) -> None:
    c.find_object(a, c.place)


@expands("findPrs", "meetName")
def _find_prs(c: Context, a: dict) -> None:
    c.find_person(a, c.place)


@expands("takeObj")
def _take_obj(c: Context, a: dict) -> None:
    c.add("pick", object=c.it or IT)


@expands("placeObjOnPlcmt")
def _place_obj_on_plcmt(c: Context, a: dict) -> None:
    c.go(a["on"])
    c.add("place", object=c.it or IT, on=a["on"])


@expands("deliverObjToMe")
def _deliver_obj_to_me(c: Context, a: dict) -> None:
    c.go(OPERATOR)
    c.add("give", object=c.it or IT, to=OPERATOR)


@expands("deliverObjToPrsInRoom", "deliverObjToNameAtBeac")
def _deliver_obj_to_prs_in_room(c: Context, a: dict) -> None:
    obj = c.it or IT
    c.go(a["room"])
    c.find_person(a, a["room"])
    c.add("give", object=obj, to=c.them)
    c.it = obj


@expands("talkInfo")
def _talk_info(c: Context, a: dict) -> None:
    c.add("say", info=a["talk"], to=c.them or THEM)


@expands("answerQuestion")
def _answer_question(c: Context, a: dict) -> None:
    c.add("answer", person=c.them or THEM)


@expands("followPrs")
def _follow_prs(c: Context, a: dict) -> None:
    c.add("follow", person=c.them or THEM)
    c.place = None


@expands("followPrsToRoom")
def _follow_prs_to_room(c: Context, a: dict) -> None:
    c.add("follow", person=c.them or THEM, to=a["to"])
    c.place = a["to"]


@expands("guidePrsToBeacon")
def _guide_prs_to_beacon(c: Context, a: dict) -> None:
    c.add("guide", person=c.them or THEM, to=a["to"])
    c.place = a["to"]


_MERGED: dict[str, Expander] = {}
_FALLBACK: dict[str, Expander] = {}


def _cmdgen_table() -> dict[str, Expander]:
    if not _MERGED:
        from engine.language.expand_cmdgen import CMDGEN

        _MERGED.update(EXPANDERS)
        _MERGED.update(CMDGEN)
    return _MERGED


_EGPSR: dict[str, Expander] = {}


def _egpsr_table() -> dict[str, Expander]:
    """EGPSR: the fallback's table (current kinds win their names) and the EGPSR expanders."""
    if not _EGPSR:
        from engine.language.expand_egpsr import EGPSR

        _EGPSR.update(_fallback_table())
        _EGPSR.update(EGPSR)
    return _EGPSR


def _fallback_table() -> dict[str, Expander]:
    """The fallback fills current-generation frames, plus the 2016-2019 kinds no current kind
    shares a name with (a 2019 ``placeObjOnPlcmt`` names its object; the current one means "it")."""
    if not _FALLBACK:
        from engine.language.expand_cmdgen import CMDGEN

        _FALLBACK.update({k: v for k, v in CMDGEN.items() if k not in EXPANDERS})
        _FALLBACK.update(EXPANDERS)
    return _FALLBACK


def expand(clauses: list[dict], arena: Any = None, grammar: str = "gpsr", start: str | None = None) -> list[Step]:
    """Tasks for ``clauses`` of one sentence parsed by ``grammar``, starting at ``start``.

    The robot starts where the operator gave the command (``operator``) unless told otherwise.
    """
    return expand_from(clauses, arena, grammar, start)[0]


def expand_from(clauses: list[dict], arena: Any = None, grammar: str = "gpsr",
                start: str | None = None) -> tuple[list[Step], str | None]:
    """:func:`expand`, and where the robot is at the end (None: wherever a person led it), so
    that the next command of a multi-command turn starts from there."""
    table = (EXPANDERS if grammar == "gpsr" else _fallback_table() if grammar == "fallback"
             else _egpsr_table() if grammar == "egpsr" else _cmdgen_table())
    c = Context(place=start if start is not None else OPERATOR, arena=arena)
    for clause in clauses:
        fn = table.get(clause["kind"])
        if fn is None:
            raise KeyError(f"no task expansion for clause kind {clause['kind']!r}")
        fn(c, clause["args"])
    return c.tasks, c.place


def to_tasks(steps: list[Step], origin: str = "") -> list[Task]:
    """Typed task-queue entries (ids assigned by the task model)."""
    trusted = Task.trusted  # the steps are the expanders' own dicts: nothing to validate again
    return [trusted(s["kind"], s["args"], origin) for s in steps]
