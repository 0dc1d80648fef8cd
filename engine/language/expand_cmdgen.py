"""Task expansion of the 2016-2019 (GPSRCmdGen) command forms.

These forms often leave something out, on purpose: "Bring me the apple" does not say where the
apple is, "Follow John" not where John is, "Bring me the drinks" not which drink. The expansion
makes the missing part explicit instead of guessing: an object is searched first at the arena
locations whose default category is the object's (the vocabulary's ``category`` of a location),
and anywhere when there is none; a person's whereabouts are asked of the operator
(``ask(question=where is John)``) and the answer, ``$answer``, is where the robot goes.
"""

from __future__ import annotations

from collections.abc import Callable

from engine.language.expand import ANSWER, EXPANDERS, OPERATOR, Context, Expander

CMDGEN: dict[str, Expander] = {}
"""Expanders of the 2016-2019 kinds; a kind missing here expands as the current kind of that name."""


def expands(*kinds: str) -> Callable[[Expander], Expander]:
    def register(fn: Expander) -> Expander:
        for kind in kinds:
            CMDGEN[kind] = fn
        return fn

    return register


def _default_places(c: Context, a: dict) -> list[str]:
    arena = c.arena
    if arena is None:
        return []
    cat = a.get("category")
    if "object" in a:
        cat = arena.category_of.get(a["object"])
    if cat is None:
        return []
    names = {cat}
    for k in arena.categories:
        if cat in (k.singular, k.plural):
            names = {k.singular, k.plural}
    return [loc.name for loc in arena.locations if loc.category in names]


def _search_and_pick(c: Context, a: dict, where: str | None = None) -> None:
    """Find an object (searching its category's default places when no place is given), pick it."""
    if where is None:
        places = _default_places(c, a)
        if len(places) == 1:
            where = places[0]
        elif places:
            c.add("find_object", object=a.get("object"), category=None if "object" in a else a.get("category"),
                  candidates=places)
            c.it = a.get("object") or "$it"
            c.place = None  # wherever it was found
            c.add("pick", object=c.it)
            return
    c.go(where)
    c.find_object(a, where)
    c.add("pick", object=c.it)


def _ask_where(c: Context, name: str) -> None:
    c.go(OPERATOR)
    c.add("ask", person=OPERATOR, question=f"where is {name}")
    c.go(ANSWER)


def _deliver(c: Context, a: dict) -> None:
    obj = c.it
    if "name" in a:
        where = a.get("at")
        if where is None:
            _ask_where(c, a["name"])
        else:
            c.go(where)
        c.find_person({"name": a["name"]}, c.place)
        c.add("give", object=obj, to=a["name"])
    else:
        c.go(OPERATOR)
        c.add("give", object=obj, to=OPERATOR)


@expands("talkToGestPrsInRoom", "findPrsInRoomAndTalk", "goRoomFindPrsAndTalk")
def _find_and_talk(c: Context, a: dict) -> None:
    c.go(a["room"])
    c.find_person(a, a["room"])
    if "talk" in a:
        c.add("say", info=a["talk"], to=c.them)
    else:
        c.add("answer", person=c.them)


# Forms that mean what a current kind means.
CMDGEN["tellPrsInfoAtBeac"] = CMDGEN["tellPrsInfoInRoom"] = EXPANDERS["tellPrsInfoInLoc"]
CMDGEN["countGenderInRoom"] = EXPANDERS["countPrsInRoom"]
CMDGEN["countCatOnPlcmt"] = EXPANDERS["countObjOnPlcmt"]
CMDGEN["tellPropObjOnPlcmt"] = CMDGEN["tellPropCatOnPlcmt"] = EXPANDERS["tellObjPropOnPlcmt"]


@expands("findObjInRoom", "findObjCatInRoom", "findCatInRoom")
def _find_in_room(c: Context, a: dict) -> None:
    c.go(a["room"])
    c.find_object(a, a["room"])


@expands("findThreeCatInRoom")
def _find_three_in_room(c: Context, a: dict) -> None:
    c.go(a["room"])
    c.add("find_object", category=a["category"], count=3, where=a["room"])


@expands("tellThreePropObjOnPlcmt")
def _tell_three_prop(c: Context, a: dict) -> None:
    c.go(a["on"])
    c.add("describe", what="objects", category=a.get("category"), property=a["property"], count=3, where=a["on"])
    c.back_and_say(ANSWER)


@expands("takeObjAndPlace", "placeObjOnPlcmt")
def _take_and_place(c: Context, a: dict) -> None:
    _search_and_pick(c, a)
    c.go(a["on"])
    c.add("place", object=c.it, on=a["on"])


@expands("takeObjFromPlcmtAndPlace")
def _take_from_and_place(c: Context, a: dict) -> None:
    _search_and_pick(c, a, a["from"])
    c.go(a["on"])
    c.add("place", object=c.it, on=a["on"])


@expands("takeObjFromRoomToPlcmt")
def _take_from_room_to(c: Context, a: dict) -> None:
    _search_and_pick(c, a, a["from"])
    c.go(a["to"])
    c.add("place", object=c.it, on=a["to"])


@expands("bringMeObj", "bringMeObjCatIncomplete")
def _bring_me(c: Context, a: dict) -> None:
    _search_and_pick(c, a)
    _deliver(c, {})


@expands("takeObjFromPlcmtAndDeliver")
def _take_from_and_deliver(c: Context, a: dict) -> None:
    _search_and_pick(c, a, a["from"])
    _deliver(c, a)


@expands("deliverObjToSomeone", "deliverObjCatToSomeoneIncomplete")
def _deliver_to_someone(c: Context, a: dict) -> None:
    _search_and_pick(c, a)
    _deliver(c, a)


@expands("goPlcmtFindObjAndDeliver")
def _go_find_deliver(c: Context, a: dict) -> None:
    _search_and_pick(c, a, a["location"])
    _deliver(c, a)


@expands("goPlcmtFindObjAndPlace")
def _go_find_place(c: Context, a: dict) -> None:
    _search_and_pick(c, a, a["location"])
    c.go(a["on"])
    c.add("place", object=c.it, on=a["on"])


@expands("meetNameAtBeacAndFollow", "goBeacMeetNameAndFollow")
def _meet_and_follow(c: Context, a: dict) -> None:
    c.go(a["location"])
    c.find_person(a, a["location"])
    c.add("follow", person=c.them)
    c.place = None


@expands("meetNameAtBeacAndGuide", "goBeacMeetNameAndGuide", "guideNameToBeacYouFindAt")
def _meet_and_guide(c: Context, a: dict) -> None:
    c.go(a["location"])
    c.find_person(a, a["location"])
    c.add("guide", person=c.them, to=a["to"])
    c.place = a["to"]


@expands("meetNameAtBeacGuideToTaxi")
def _guide_to_taxi(c: Context, a: dict) -> None:
    _meet_and_guide(c, {**a, "to": "taxi"})


@expands("followNameIncomplete")
def _follow_incomplete(c: Context, a: dict) -> None:
    _ask_where(c, a["name"])
    c.find_person(a, ANSWER)
    c.add("follow", person=c.them)
    c.place = None


@expands("guideNameToBeacIncomplete", "meetNameGuideIncomplete")
def _guide_incomplete(c: Context, a: dict) -> None:
    _ask_where(c, a["name"])
    c.find_person(a, ANSWER)
    c.add("guide", person=c.them, to=a["to"])
    c.place = a["to"]
