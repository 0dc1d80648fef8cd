"""The paraphrase fallback: fill the grammar's clause frames from the words it can recognise.

From 2026 the referee's command may be a language model's paraphrase ("Could you head over to
the kitchen, grab a cola and bring it back to me?"), which no closed grammar covers. When both
grammars fail, this module:

1. normalises the sentence (punctuation, contractions, politeness and filler words);
2. tags the arena's phrases (longest match, as the grammar's lexer does) and the verbs, pronouns
   and connectives of ``grammars/vocabulary.yaml``'s ``fallback`` section;
3. splits at the connectives ("and", "then", commas) and fills one or more current-generation
   clause frames per segment from its verb and the vocabulary around it;
4. scores the result: the squared share of content words it accounted for, times the share of
   segments it could fill, halved for each unknown word that looks like a misheard arena name.
   Below :data:`THRESHOLD` it refuses and says what it did recognise.

The result is marked ``"method": "fallback"`` with its confidence, so nothing is guessed silently.
"""

from __future__ import annotations

import difflib
from dataclasses import dataclass
from functools import cache
from typing import TYPE_CHECKING, Any

from engine.language.lexicon import Lexicon, closed_lists, words

if TYPE_CHECKING:  # pragma: no cover
    from engine.language.arena import Arena
    from engine.language.understand import Understanding

THRESHOLD = 0.75
"""Lowest confidence the fallback accepts."""

_ARENA_CLASSES = ("loc", "plcmt", "room", "name", "obj", "cat_sing", "cat_plur")


@dataclass
class Item:
    role: str  # verb | sep | filler | struct | operator | it | them | arena | person | talk | question | unknown
    value: str
    text: str
    classes: frozenset[str] = frozenset()
    prep: str = ""  # the preposition before an arena name ("from", "to", "on"...), if any


@cache
def _closed_table() -> tuple[dict[str, tuple[str, str]], int]:
    """Phrase -> (role, value) of the fallback's closed words; a verb reading wins over filler."""
    data = closed_lists()["fallback"]
    table: dict[str, tuple[str, str]] = {}
    for role in ("structural", "filler", "separators", "operator", "pronoun_object", "pronoun_person", "questions",
                 "people"):
        for phrase in data[role]:
            table.setdefault(phrase.lower(), (role, phrase))
    for key in ("gestures", "poses"):
        for canonical, phrases in data[key].items():
            for phrase in phrases:
                table[phrase.lower()] = (key, canonical)
    for action, phrases in data["verbs"].items():
        for phrase in phrases:
            table[phrase.lower()] = ("verb", action)
    for topic in closed_lists()["gpsr"]["talk"]:
        table[topic.lower()] = ("talk", topic)
    for info in closed_lists()["gpsr"]["pers_info"]:
        table[info.lower()] = ("info", info)
    longest = max(len(k.split()) for k in table)
    return table, longest


_ROLE = {"structural": "struct", "filler": "filler", "separators": "sep", "operator": "operator",
         "pronoun_object": "it", "pronoun_person": "them", "verb": "verb", "gestures": "person",
         "poses": "person", "talk": "talk", "questions": "question", "people": "people", "info": "info"}


def tag(sentence: str, lexicon: Lexicon) -> list[Item]:
    """Items of ``sentence``: the longest phrase first, an arena name over a closed word."""
    closed, closed_max = _closed_table()
    ws = [w for w, _ in words(sentence)]
    items: list[Item] = []
    i = 0
    longest = max(lexicon.max_words, closed_max)
    while i < len(ws):
        hit: Item | None = None
        for length in range(min(longest, len(ws) - i), 0, -1):
            key = " ".join(ws[i:i + length])
            arena = [t for t in lexicon.phrases.get(key, ()) if t in lexicon.signatures]
            classes = frozenset(c for t in arena for c in lexicon.signatures[t] if c in _ARENA_CLASSES)
            if classes and (key not in closed or length > 1):
                hit = Item("arena", key, key, classes)
            elif key in closed:
                role, value = closed[key]
                hit = Item(_ROLE[role], value, key)
            if hit:
                i += length
                break
        if hit is None:
            hit = Item("unknown", ws[i], ws[i])
            i += 1
        items.append(hit)
    return items


def _canon(lexicon: Lexicon, klass: str, key: str) -> str:
    return lexicon.canonical.get((klass, key), key)


_PREPS = {"from", "to", "on", "onto", "into", "in", "at", "inside"}


def _segments(items: list[Item]) -> list[list[Item]]:
    """Split at the connectives; each arena name keeps the preposition said before it."""
    segs: list[list[Item]] = [[]]
    prep = ""
    for it in items:
        if it.role == "sep":
            if segs[-1]:
                segs.append([])
            prep = ""
        elif it.role == "struct":
            if it.value in _PREPS:
                prep = it.value
        elif it.role != "filler":
            if it.role == "arena":
                it.prep = prep
                prep = ""
            segs[-1].append(it)
    # "go and find Morgan": a bare "go" before another clause only says the robot will move
    return [s for k, s in enumerate(segs) if s and not (k + 1 < len(segs) and _bare_go(s))]


def _bare_go(seg: list[Item]) -> bool:
    return all(i.role in ("verb", "operator") for i in seg) and [i.value for i in seg if i.role == "verb"] == ["go"]


@dataclass
class _Segment:
    """One clause's worth of words, sorted by what they are."""

    verb: str | None
    things: list[Item]
    places: list[Item]
    names: list[Item]
    people: list[Item]
    talk: list[Item]
    question: bool
    to_me: bool
    them: bool
    info: list[Item]
    crowd: bool  # "people", "everyone": counting or addressing all persons

    @classmethod
    def of(cls, seg: list[Item]) -> _Segment:
        def arena(*classes: str, exclude: tuple[str, ...] = ()) -> list[Item]:
            return [i for i in seg if i.role == "arena" and i.classes & set(classes) and not i.classes & set(exclude)]

        verbs = [i.value for i in seg if i.role == "verb"]
        return cls(
            verb=verbs[0] if verbs else None,
            things=arena("obj", "cat_sing", "cat_plur"),
            places=arena("loc", "room"),
            names=arena("name", exclude=("loc", "room")),
            people=[i for i in seg if i.role == "person"],
            talk=[i for i in seg if i.role == "talk"],
            question=any(i.role == "question" for i in seg),
            to_me=any(i.role == "operator" for i in seg),
            them=any(i.role == "them" for i in seg),
            info=[i for i in seg if i.role == "info"],
            crowd=any(i.role == "people" for i in seg),
        )


_REPORTS = {"countObjOnPlcmt", "countPrsInRoom", "countClothPrsInRoom", "tellPrsInfoInLoc", "tellObjPropOnPlcmt",
            "tellCatPropOnPlcmt"}


class _Frames:
    """Clause frames filled segment by segment, remembering what the robot holds and has found."""

    def __init__(self, lexicon: Lexicon, arena: Arena) -> None:
        self.lex = lexicon
        self.arena = arena
        self.clauses: list[dict[str, Any]] = []
        self.holding = False
        self.person = False
        self.here: str | None = None

    def add(self, kind: str, **args: str) -> None:
        self.clauses.append({"kind": kind, "args": args})

    def canon(self, item: Item, *prefer: str) -> str:
        for klass in prefer:
            if klass in item.classes:
                return _canon(self.lex, klass, item.value)
        return item.value

    def go(self, item: Item) -> None:
        klass = "loc" if "loc" in item.classes else "room"
        name = self.canon(item, klass)
        if name != self.here:
            self.add("goToLoc", **{"location" if klass == "loc" else "room": name})
            self.here = name

    def thing_arg(self, item: Item) -> dict[str, str]:
        if "obj" in item.classes:
            return {"object": self.canon(item, "obj")}
        return {"category": self.canon(item, "cat_sing", "cat_plur")}

    def default_place(self, item: Item) -> str | None:
        """The one location whose default category is the thing's, if there is exactly one."""
        cat = self.arena.category_of.get(self.canon(item, "obj")) if "obj" in item.classes else self.canon(
            item, "cat_plur", "cat_sing")
        names = {cat} | {c.singular for c in self.arena.categories if c.plural == cat} | {
            c.plural for c in self.arena.categories if c.singular == cat}
        places = [loc.name for loc in self.arena.locations if loc.category in names]
        return places[0] if len(places) == 1 else None

    def fetch(self, s: _Segment) -> bool:
        """Go where the thing is (said, or its category's one default place), find it, take it.

        Without a thing, "it" is what the robot holds or has just found (then it takes it)."""
        if not s.things:
            if not self.holding and self.clauses and self.clauses[-1]["kind"] == "findObj":
                self.add("takeObj")
                self.holding = True
            return self.holding
        thing = s.things[0]
        sources = [p for p in s.places if p.prep not in ("to", "onto", "into")]
        if s.verb == "deliver" and s.names:  # "bring the apple to Morgan in the office"
            sources = [p for p in sources if p.prep == "from"]
        if sources:
            s.places.remove(sources[0])
            self.go(sources[0])
        else:
            where = self.default_place(thing)
            if where is not None:
                self.add("goToLoc", location=where)
                self.here = where
        self.add("findObj", **self.thing_arg(thing))
        self.add("takeObj")
        self.holding = True
        return True

    def find_person(self, s: _Segment) -> bool:
        if s.places and (s.names or s.people):
            self.go(s.places.pop(0))
        if s.names:
            self.add("meetName", name=self.canon(s.names[0], "name"))
        elif s.people:
            key = "pose" if s.people[0].value.split()[0] in ("sitting", "standing", "lying") else "gesture"
            self.add("findPrs", **{key: s.people[0].value})
        elif not (self.person or s.them):
            return False
        self.person = True
        return True

    def place_arg(self, item: Item) -> dict[str, str]:
        if "loc" in item.classes:
            return {"location": self.canon(item, "loc")}
        return {"room": self.canon(item, "room")}

    def to_place(self, item: Item) -> str:
        return self.canon(item, "loc", "room")

    def fill(self, seg: list[Item]) -> bool:
        """Fill the frames of one segment; False when its words make no clause."""
        s = _Segment.of(seg)
        verb = s.verb
        if verb is None:
            return False
        if verb in ("take", "deliver") and (s.names or s.people) and not s.things and not self.holding:
            verb = "guide"  # "take Alex to the kitchen", "bring Alex to the kitchen"
        if verb in ("take", "deliver", "place") and not self.fetch(s):
            return False
        frame = getattr(self, f"frame_{verb}", None)
        return bool(frame and frame(s))

    # -- one frame per verb ------------------------------------------------------------------
    def frame_go(self, s: _Segment) -> bool:
        if not s.places:
            return False
        self.go(s.places[-1])
        return True

    def frame_find(self, s: _Segment) -> bool:
        if not s.things:  # "find Jamie in the bedroom"
            return self.frame_meet(s)
        if s.places:
            self.go(s.places.pop(0))
        self.add("findObj", **self.thing_arg(s.things[0]))
        return True

    def frame_take(self, s: _Segment) -> bool:
        dest = [p for p in s.places if "plcmt" in p.classes]
        if dest:  # "take the mug from the table to the desk"
            self.add("placeObjOnPlcmt", on=self.canon(dest[-1], "plcmt"))
            self.holding = False
        elif s.to_me:  # "fetch me an apple"
            self.add("deliverObjToMe")
            self.holding = False
        return True

    def frame_deliver(self, s: _Segment) -> bool:
        if not s.names and any(p.prep in ("to", "into") and "plcmt" not in p.classes for p in s.places):
            return False  # "bring a banana to the living room": no clause puts a thing in a room
        if s.names and s.places:
            self.add("deliverObjToNameAtBeac", name=self.canon(s.names[0], "name"),
                     room=self.canon(s.places[-1], "room", "loc"))
        elif s.places and "plcmt" in s.places[-1].classes and not s.to_me:
            self.add("placeObjOnPlcmt", on=self.canon(s.places[-1], "plcmt"))
        else:
            self.add("deliverObjToMe")
        self.holding = False
        return True

    def frame_place(self, s: _Segment) -> bool:
        dest = [p for p in s.places if "plcmt" in p.classes]
        if not dest:
            return False
        self.add("placeObjOnPlcmt", on=self.canon(dest[-1], "plcmt"))
        self.holding = False
        return True

    def frame_greet(self, s: _Segment) -> bool:
        if not (s.names and s.places):
            return False
        self.add("greetNameInRm", name=self.canon(s.names[0], "name"), room=self.to_place(s.places[0]))
        self.person = True
        return True

    def frame_meet(self, s: _Segment) -> bool:
        return self.find_person(s)

    def frame_follow(self, s: _Segment) -> bool:
        if not self.find_person(s):
            return False
        if s.places:
            self.add("followPrsToRoom", to=self.to_place(s.places[-1]))
        else:
            self.add("followPrs")
        return True

    def frame_guide(self, s: _Segment) -> bool:
        if not self.find_person(s) or not s.places:
            return False
        self.add("guidePrsToBeacon", to=self.to_place(s.places[-1]))
        return True

    def frame_tell(self, s: _Segment) -> bool:
        if s.to_me and not s.talk and self.clauses and self.clauses[-1]["kind"] in _REPORTS:
            return True  # "... and tell me": counting and describing report back anyway
        if s.to_me and s.info and s.places:  # "tell me the name of the person at the couch"
            self.add("tellPrsInfoInLoc", info=s.info[0].value, **self.place_arg(s.places[-1]))
            return True
        if (s.names or s.people or s.places) and not self.find_person(s):
            return False
        if not s.talk or not (self.person or s.them):
            return False
        self.add("talkInfo", talk=s.talk[0].value)
        return True

    def frame_answer(self, s: _Segment) -> bool:
        if (s.names or s.people or s.places) and not self.find_person(s):
            return False
        if not (self.person or s.question):
            return False
        self.add("answerQuestion", question="question")
        return True

    def frame_count(self, s: _Segment) -> bool:
        return self.count(s)

    def count(self, s: _Segment) -> bool:
        rooms = [p for p in s.places if "room" in p.classes]
        if (s.crowd or s.people) and rooms:  # "how many people are in the kitchen"
            args = {}
            if s.people:
                value = s.people[0].value
                key = "pose" if value.split()[0] in ("sitting", "standing", "lying") else "gesture"
                args[key] = value.replace("person", "persons")
            self.add("countPrsInRoom", **args, room=self.canon(rooms[-1], "room"))
            return True
        plcmt = [p for p in s.places if "plcmt" in p.classes]
        if s.things and plcmt:
            thing = s.things[0]
            key = "category" if thing.classes & {"cat_plur", "cat_sing"} else "object"
            value = self.canon(thing, "cat_plur", "cat_sing") if key == "category" else self.canon(thing, "obj")
            self.add("countObjOnPlcmt", **{key: value, "on": self.canon(plcmt[-1], "plcmt")})
            return True
        return False


def _looks_like_vocabulary(word: str, lexicon: Lexicon) -> bool:
    vocab = {w for klass in _ARENA_CLASSES for p in lexicon.class_phrases.get(klass, []) for w in p.lower().split()}
    return bool(difflib.get_close_matches(word, sorted(vocab), n=1, cutoff=0.75))


def understand(sentence: str, arena: Arena, lexicon: Lexicon) -> Understanding:
    """Clauses for a paraphrase, or a refusal listing what was recognised."""
    from engine.language.understand import Understanding

    items = tag(sentence, lexicon)
    recognised = [{"text": i.text, "as": ("verb " + i.value) if i.role == "verb" else
                   " or ".join(sorted(i.classes))} for i in items if i.role in ("verb", "arena")]
    content = [i for i in items if i.role not in ("filler", "struct", "sep")]
    known = [i for i in content if i.role != "unknown"]
    segs = _segments(items)
    frames = _Frames(lexicon, arena)
    filled = sum(1 for s in segs if frames.fill(s))
    if not content or not segs or not frames.clauses:
        confidence = 0.0
    else:
        # Squared: one unknown content word in five (0.8) is already below the threshold.
        confidence = (len(known) / len(content)) ** 2 * filled / len(segs)
        # An unknown word that looks like an arena name ("tabel") is a misheard name, not filler:
        # filling the frame without it would guess a different place or object.
        misheard = [i for i in content if i.role == "unknown" and _looks_like_vocabulary(i.value, lexicon)]
        confidence = round(confidence * 0.5 ** len(misheard), 2)
    if confidence >= THRESHOLD:
        return Understanding(sentence, True, "fallback", None, frames.clauses, [], confidence=confidence)
    result = Understanding(sentence, False, confidence=confidence, recognised=recognised)
    return result
