"""What the robot knows to say: the generator's quiz, its talk topics, and how to read a reply.

The quiz (``data/questions.yaml``, copied from GPSRCmdGen's Questions.xml) is matched by word
overlap, so a question heard with small differences ("whats" for "what's") still finds its
answer. Talk topics are the current generator's (``grammars/vocabulary.yaml``: the time, what day
is today, a joke ...). Replies are read with the patterns people use ("my name is Alex", "I would
like a cola"), against the words the caller expects when it has them.
"""

from __future__ import annotations

import datetime as _dt
import re
from functools import cache
from pathlib import Path

import yaml

ROBOT_NAME = "homebot"
TEAM = {"name": "Tech United Eindhoven", "country": "the Netherlands",
        "affiliation": "Eindhoven University of Technology"}
JOKE = "Why did the robot go on holiday? It needed to recharge its batteries."


def _words(text: str) -> list[str]:
    return re.findall(r"[a-z0-9]+", text.lower().replace("'", ""))


@cache
def quiz() -> list[tuple[str, str]]:
    """(question, answer) pairs of the generator's quiz."""
    data = yaml.safe_load((Path(__file__).parent / "data" / "questions.yaml").read_text())
    return [(q["q"], q["a"]) for q in data["questions"]]


def answer_question(question: str) -> str | None:
    """The quiz answer whose question shares most words with ``question`` (None below 60 %)."""
    heard = set(_words(question))
    if not heard:
        return None
    best, score = None, 0.0
    for q, a in quiz():
        qw = set(_words(q))
        s = len(heard & qw) / max(len(heard | qw), 1)
        if s > score:
            best, score = a, s
    return best if score >= 0.6 else talk_text(question)


def talk_text(topic: str, when: _dt.datetime | None = None) -> str | None:
    """What to say for a talk topic of either generation, or None for an unknown topic."""
    now = when or _dt.datetime.now()
    t = " ".join(_words(topic))
    if "tomorrow" in t:
        return f"Tomorrow is {(now + _dt.timedelta(days=1)):%A, %B} {(now + _dt.timedelta(days=1)).day}."
    if "time" in t:
        return f"It is {now:%H:%M}."
    if "day of the week" in t:
        return f"Today is {now:%A}."
    if "day of the month" in t:
        return f"Today is the {now.day} of {now:%B}."
    if "day" in t or "date" in t:
        return f"Today is {now:%A, %B} {now.day}."
    if "greeting" in t or t in ("hello", "hi"):  # "greet Jordan", "introduce yourself to Jordan" (it said "Greeting.": eval seed 512)
        return f"Hello, I am {ROBOT_NAME}, a service robot. Nice to meet you."
    if "yourself" in t or "your name" in t:
        return f"I am {ROBOT_NAME}, a service robot. I help people at home."
    if "affiliation" in t:
        return f"My team is from {TEAM['affiliation']}."
    if "country" in t:
        return f"My team comes from {TEAM['country']}."
    if "team" in t:
        return f"My team is {TEAM['name']}."
    if "joke" in t:
        return JOKE
    return None


_PLACE = re.compile(r"\b(?:at|in|on|by|near|beside) the ([A-Za-z][A-Za-z ]*?)[.!]*$", re.IGNORECASE)
_NAME = re.compile(r"\b(?:my name is|i am|i'm|call me|it is|this is)\s+([A-Za-z][A-Za-z-]*)", re.IGNORECASE)
_WANT = re.compile(r"\b(?:i would like|i'd like|i want|i'll have|bring me|give me|my favou?rite drink is|please)\s+"
                   r"(?:a |an |the |some )?([a-z][a-z ]*?)[.!]?$", re.IGNORECASE)


def read_reply(reply: str, expect: str = "any", words: list[str] | None = None) -> str:
    """The part of ``reply`` that answers: a name, a wanted object, or the whole reply.

    ``words`` (the arena's names or objects) win when one is in the reply: "Alex" in "hi, I'm
    Alex!"; otherwise the patterns ("my name is X", "I would like a X") give it.
    """
    low = reply.lower()
    for w in sorted(words or [], key=len, reverse=True):
        if re.search(rf"\b{re.escape(w.lower())}\b", low):
            return w
    if expect == "name":
        m = _NAME.search(reply)
        if m:
            return m.group(1).capitalize()
    if expect == "object":
        m = _WANT.search(reply.strip())
        if m:
            return m.group(1).strip()
    if expect == "place":  # "Jamie is at the desk." -> desk
        m = _PLACE.search(reply.strip())
        if m:
            return m.group(1).strip()
    return reply.strip().rstrip(".!")
