"""Task expansion of the 2016-2019 (GPSRCmdGen) command forms.

These forms often leave something out, on purpose: "Bring me the apple" does not say where the
apple is, "Follow John" not where John is, "Bring me the drinks" not which drink. The expansion
makes the missing part explicit instead of guessing: an object is searched first at the arena
locations whose default category is the object's (the vocabulary's ``category`` of a location),
and anywhere when there is none; a person's whereabouts are asked of the operator
(``ask(question=where is John)``) and the answer, ``$answer``, is where the robot goes.
"""

from __future__ import annotations

from engine.language.expand import (
    ANSWER,
    EXPANDERS,
    OPERATOR,
    Context,
    Expander,
    registrar,
    superlative,
)

PEOPLE = "$people"
PERSON = "$person"

CMDGEN: dict[str, Expander] = {}
"""Expanders of the 2016-2019 kinds; a kind missing here expands as the current kind of that name."""


expands = registrar(CMDGEN)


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
    c.add("describe", what="objects", category=a.get("category"), property=superlative(a["property"]), count=3, where=a["on"])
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
    c.add("follow", person=c.them, to=a.get("room"))
    c.place = a.get("room")


@expands("meetNameGuideNowhereIncomplete", "goBeacMeetNameGuideNowhereIncomplete")
def _meet_and_guide_nowhere(c: Context, a: dict) -> None:
    """"Meet Charlie and guide her": neither where Charlie is (unless said) nor where to: ask both."""
    if "location" in a:
        c.go(a["location"])
        c.find_person(a, a["location"])
    else:
        _ask_where(c, a["name"])
        c.find_person(a, ANSWER)
    guest = c.them
    c.add("ask", person=guest, question="where should I take you")
    c.add("guide", person=guest, to=ANSWER)
    c.place = ANSWER


@expands("deliverObjCatToPrsInRoom", "deliverObjToGestPrsInRoom")
def _deliver_to_gest_prs(c: Context, a: dict) -> None:
    _search_and_pick(c, a)
    obj = c.it
    c.go(a["room"])
    c.find_person({"gesture": a["gesture"]}, a["room"])
    c.add("give", object=obj, to=c.them)


@expands("takeObjToPlcmt")
def _take_to_plcmt(c: Context, a: dict) -> None:
    _search_and_pick(c, a)
    c.go(a["to"])
    c.add("place", object=c.it, on=a["to"])


@expands("takeLuggageToTaxi")
def _luggage_to_taxi(c: Context, a: dict) -> None:
    """"Take my suitcase to the cab": the operator's luggage, carried out to the car."""
    c.go(OPERATOR)
    c.add("find_object", object=a["object"], where=OPERATOR)
    c.add("pick", object=a["object"])
    where = _exit_place(c)
    c.go(where)
    c.add("place", object=a["object"], on="taxi")


@expands("cleanUpRoom")
def _clean_up(c: Context, a: dict) -> None:
    c.go(a["room"])
    c.add("find_object", category="misplaced", where=a["room"], count="all")
    c.add("for_each", over="$found", item="$it", do=[
        {"kind": "pick", "args": {"object": "$it"}},
        {"kind": "navigate", "args": {"to": "$default_place"}},
        {"kind": "place", "args": {"object": "$it", "on": "$default_place"}}])
    c.place = None


def _exit_place(c: Context) -> str:
    """The arena's way out: a location named exit, entrance or door, else "exit"."""
    names = [loc.name for loc in c.arena.locations] if c.arena is not None else []
    for word in ("exit", "entrance", "door"):
        for name in names:
            if word in name.lower():
                return name
    return "exit"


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


# ---- $complexman ---------------------------------------------------------------------------------

@expands("bringMeAbsPosObjFromPlcmt", "bringMeRelPosObjFromPlcmt", "bringMePropObjFromPlcmt")
def _bring_me_described(c: Context, a: dict) -> None:
    """The object is picked out by where it stands or by a property, not by its name."""
    c.go(a["from"])
    keys = ("position", "relation", "reference", "property", "category")
    c.add("find_object", **{k: a[k] for k in keys if k in a}, where=a["from"])
    c.it = "$it"
    c.add("pick", object=c.it)
    _deliver(c, {})


def _garbage_place(c: Context) -> str:
    """Where garbage goes: a bin of the arena, else out through the exit or the entrance."""
    names = [loc.name for loc in c.arena.locations] if c.arena is not None else []
    for words in (("trash", "bin", "garbage", "waste"), ("exit",), ("entrance",)):
        for name in names:
            if any(w in name.lower() for w in words):
                return name
    return "outside"


@expands("takeOutGarbage")
def _take_out_garbage(c: Context, a: dict) -> None:
    c.add("find_object", category="garbage")
    c.place = None
    c.add("pick", object="$it")
    where = _garbage_place(c)
    c.go(where)
    c.add("place", object="$it", on=where)


# ---- $followout and $partyhost ---------------------------------------------------------------------

@expands("followNameOutThenGuideBack", "followNameOutThenGoRoom")
def _follow_out(c: Context, a: dict) -> None:
    c.go(a["location"])
    c.find_person(a, a["location"])
    c.add("follow", person=c.them)
    c.place = None
    if "room" in a:
        c.go(a["room"])
    else:
        c.add("guide", person=c.them, to=a["location"])
        c.place = a["location"]


@expands("meetNameAtDoorIntroduceToPeople")
def _introduce_to_people(c: Context, a: dict) -> None:
    where = a.get("location") or _exit_place(c)  # "at the front door": the arena's entrance
    c.go(where)
    c.find_person({"name": a["name"]}, where)
    guest = c.them
    c.add("guide", person=guest, to=a["room"])
    c.place = a["room"]
    c.add("say", info=f"introduce {guest}", to=a.get("group", "everyone"))


@expands("meetNameAtBeacAskToLeave")
def _ask_to_leave(c: Context, a: dict) -> None:
    c.go(a["location"])
    c.find_person(a, a["location"])
    c.add("say", info="ask to leave", to=c.them)


@expands("meetNameAtBeacIntroduceToName")
def _introduce_to_name(c: Context, a: dict) -> None:
    c.go(a["location"])
    c.find_person({"name": a["name"]}, a["location"])
    guest = c.them
    c.add("guide", person=guest, to=a["at"])
    c.place = a["at"]
    c.find_person({"name": a["to"]}, a["at"])
    c.add("say", info=f"introduce {guest}", to=a["to"])


@expands("serveDrinksSnacksToPeople")
def _serve(c: Context, a: dict) -> None:
    """Serving everyone is a loop, not one task: find all the people there, then for each of them
    ask what they would like, fetch it from where that category is kept and hand it over."""
    c.go(a.get("room"))  # no room said: the people around the robot
    group = a.get("group") if a.get("group") not in ("people", "everyone") else None
    c.add("find_person", count="all", where=a.get("room"), group=group)
    what = a.get("category") or a.get("object")
    if c.arena is not None:  # "a drink" or "drinks": the question names the category one way
        what = {k.singular: k.plural for k in c.arena.categories}.get(what, what)
    places = _default_places(c, a)
    body = Context(place=None, arena=c.arena)
    body.add("navigate", to=PERSON)
    body.add("ask", person=PERSON, question=f"which {what} would you like")
    body.add("find_object", object=ANSWER, candidates=places or None)
    body.add("pick", object="$it")
    body.add("navigate", to=PERSON)
    body.add("give", object="$it", to=PERSON)
    c.add("for_each", over=PEOPLE, item=PERSON, do=body.tasks)
    c.place = None


# ---- what people type, and the 2019 EGPSR actions --------------------------------------------------

@expands("findName")
def _find_name(c: Context, a: dict) -> None:
    """"find Alex" where the robot is; nowhere in particular, it asks the operator where Alex is."""
    if c.place not in (None, OPERATOR, ANSWER):
        c.find_person(a, c.place)
    else:
        _ask_where(c, a["name"])
        c.find_person(a, ANSWER)


@expands("findObjAtDefault")
def _find_at_default(c: Context, a: dict) -> None:
    """"the apple" with no place said: search where its category is kept (or anywhere)."""
    places = _default_places(c, a)
    if len(places) == 1:
        c.go(places[0])
        c.find_object(a, places[0])
        return
    c.add("find_object", object=a.get("object"), category=None if "object" in a else a.get("category"),
          candidates=places or None)
    c.it = a.get("object") or "$it"
    c.place = None


@expands("deliverObjToNameIncomplete")
def _deliver_to_name_incomplete(c: Context, a: dict) -> None:
    _deliver(c, {"name": a["name"]})


@expands("talkInfoToMe")
def _talk_info_to_me(c: Context, a: dict) -> None:
    c.back_and_say(a["talk"])


def _door(c: Context, a: dict, kind: str) -> None:
    door = a.get("door")
    if door is not None and c.arena is not None and door in {loc.name for loc in c.arena.locations}:
        c.go(door)
    c.add(kind, door=door, to=a.get("to"))


@expands("openDoor")
def _open_door(c: Context, a: dict) -> None:
    _door(c, a, "open_door")


@expands("closeDoor")
def _close_door(c: Context, a: dict) -> None:
    _door(c, a, "close_door")


@expands("pourInContainer")
def _pour(c: Context, a: dict) -> None:
    _search_and_pick(c, a)
    what = c.it
    container = a["container"]
    places = _default_places(c, {"object": container})
    c.add("find_object", object=container, candidates=places or None)
    c.place = None
    c.add("pour", object=what, into=container)


@expands("describePrsAtBeac")
def _describe_person(c: Context, a: dict) -> None:
    c.go(a["location"])
    c.find_person(a, a["location"])
    person = c.them
    c.add("describe", person=person, info="appearance")
    if "to" in a:
        c.go(a["to"])
        c.find_person({}, a["to"])
        c.add("say", info=ANSWER, to=c.them)
    else:
        c.back_and_say(ANSWER)


@expands("describeObjOnPlcmt")
def _describe_objects(c: Context, a: dict) -> None:
    c.go(a["on"])
    c.add("describe", what="objects", where=a["on"])
    c.back_and_say(ANSWER)
