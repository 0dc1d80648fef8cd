"""The paraphrase fallback: fill the grammar's clause frames from the words it can recognise.

From 2026 the referee's command may be a language model's paraphrase ("Could you head over to
the kitchen, grab a cola and bring it back to me?"), which no closed grammar covers. When both
grammars fail, this module:

1. normalises the sentence (punctuation, contractions, politeness and filler words);
2. tags the arena's phrases (longest match, as the grammar's lexer does) and the verbs, pronouns
   and connectives of ``grammars/vocabulary.yaml``'s ``fallback`` section;
3. splits at the connectives ("and", "then", commas) and fills one or more current-generation
   clause frames per segment from its verb and the vocabulary around it;
4. scores the result: the share of content words it accounted for, times the share of segments
   it could fill. Below :data:`THRESHOLD` it refuses and says what it did recognise.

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
    role: str  # verb | sep | filler | struct | operator | it | them | arena | unknown
    value: str
    text: str
    classes: frozenset[str] = frozenset()


@cache
def _closed_table() -> tuple[dict[str, tuple[str, str]], int]:
    data = closed_lists()["fallback"]
    table: dict[str, tuple[str, str]] = {}
    for role in ("structural", "filler", "separators", "operator", "pronoun_object", "pronoun_person"):
        for phrase in data[role]:
            table.setdefault(phrase.lower(), (role, phrase))
    for action, phrases in data["verbs"].items():
        for phrase in phrases:
            table[phrase.lower()] = ("verb", action)  # a verb wins over a filler reading
    longest = max(len(k.split()) for k in table)
    return table, longest


_ROLE = {"structural": "struct", "filler": "filler", "separators": "sep", "operator": "operator",
         "pronoun_object": "it", "pronoun_person": "them", "verb": "verb"}


def tag(sentence: str, lexicon: Lexicon) -> list[Item]:
    """Items of ``sentence``: arena phrases first (longest match), then the closed roles."""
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


def _segments(items: list[Item]) -> list[list[Item]]:
    segs: list[list[Item]] = [[]]
    for it in items:
        if it.role == "sep":
            if segs[-1]:
                segs.append([])
        elif it.role not in ("filler", "struct"):
            segs[-1].append(it)
    return [s for s in segs if s]


class _Frames:
    """Clause frames filled segment by segment, with what the robot holds and has found."""

    def __init__(self, lexicon: Lexicon) -> None:
        self.lex = lexicon
        self.clauses: list[dict[str, Any]] = []
        self.holding = False
        self.person = False

    def add(self, kind: str, **args: str) -> None:
        self.clauses.append({"kind": kind, "args": args})

    def place_arg(self, item: Item) -> dict[str, str]:
        if "loc" in item.classes:
            return {"location": _canon(self.lex, "loc", item.value)}
        return {"room": _canon(self.lex, "room", item.value)}

    def thing_arg(self, item: Item) -> dict[str, str]:
        if "obj" in item.classes:
            return {"object": _canon(self.lex, "obj", item.value)}
        klass = "cat_sing" if "cat_sing" in item.classes else "cat_plur"
        return {"category": _canon(self.lex, klass, item.value)}

    def fill(self, seg: list[Item]) -> bool:
        verbs = [i for i in seg if i.role == "verb"]
        things = [i for i in seg if i.role == "arena" and i.classes & {"obj", "cat_sing", "cat_plur"}]
        places = [i for i in seg if i.role == "arena" and i.classes & {"loc", "room"}]
        names = [i for i in seg if i.role == "arena" and "name" in i.classes and not i.classes & {"loc", "room"}]
        to_me = any(i.role == "operator" for i in seg)
        if not verbs:
            return False
        verb = verbs[0].value
        if verb == "take" and names and not things:
            verb = "guide"
        if verb == "go":
            if not places:
                return False
            self.add("goToLoc", **self.place_arg(places[-1]))
            return True
        if verb in ("find", "take", "deliver", "place") and things:
            thing = things[0]
            if places and verb != "place" or (verb == "place" and len(places) > 1):
                self.add("goToLoc", **self.place_arg(places[0]))
                places = places[1:]
            self.add("findObj", **self.thing_arg(thing))
            if verb == "find":
                return True
            self.add("takeObj")
            self.holding = True
        if verb == "take":
            if not self.holding:
                self.add("takeObj")
                self.holding = True
            if to_me:  # "fetch me an apple"
                self.add("deliverObjToMe")
                self.holding = False
            return True
        if verb == "deliver":
            if not self.holding:
                self.add("takeObj")
                self.holding = True
            if names and places:
                self.add("deliverObjToNameAtBeac", name=_canon(self.lex, "name", names[0].value),
                         room=_canon(self.lex, "room", places[-1].value))
            elif places and "plcmt" in places[-1].classes and not to_me:
                self.add("placeObjOnPlcmt", on=_canon(self.lex, "plcmt", places[-1].value))
            else:
                self.add("deliverObjToMe")
            self.holding = False
            return True
        if verb == "place":
            dest = [p for p in places if "plcmt" in p.classes]
            if not dest:
                return False
            if not self.holding:
                self.add("takeObj")
            self.add("placeObjOnPlcmt", on=_canon(self.lex, "plcmt", dest[-1].value))
            self.holding = False
            return True
        if verb in ("meet", "follow", "guide", "find") and (names or self.person or any(i.role == "them" for i in seg)):
            if names:
                if places and verb in ("meet", "find"):
                    self.add("goToLoc", **self.place_arg(places[0]))
                    places = places[1:]
                self.add("meetName", name=_canon(self.lex, "name", names[0].value))
                self.person = True
            if verb == "follow":
                if places:
                    self.add("followPrsToRoom", to=_canon(self.lex, "loc" if "loc" in places[-1].classes else "room",
                                                          places[-1].value))
                else:
                    self.add("followPrs")
            elif verb == "guide":
                if not places:
                    return False
                self.add("guidePrsToBeacon", to=_canon(self.lex, "loc" if "loc" in places[-1].classes else "room",
                                                       places[-1].value))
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
    frames = _Frames(lexicon)
    filled = sum(1 for s in segs if frames.fill(s))
    if not content or not segs or not frames.clauses:
        confidence = 0.0
    else:
        confidence = len(known) / len(content) * filled / len(segs)
        # An unknown word that looks like an arena name ("tabel") is a misheard name, not filler:
        # filling the frame without it would guess a different place or object.
        misheard = [i for i in content if i.role == "unknown" and _looks_like_vocabulary(i.value, lexicon)]
        confidence = round(confidence * 0.5 ** len(misheard), 2)
    if confidence >= THRESHOLD:
        return Understanding(sentence, True, "fallback", None, frames.clauses, [], confidence=confidence)
    result = Understanding(sentence, False, confidence=confidence, recognised=recognised)
    return result
