"""Conversation: the quiz and talk topics, reading replies, and the ask/answer skills over a speech
input that hears a scripted person (the HAL's ``speech.heard()``), on the runner's clock."""

from __future__ import annotations

import datetime as dt

from engine.node import SkillNode
from engine.testing import tick
from skills.hri.knowledge import answer_question, quiz, read_reply, talk_text
from skills.hri.skills import AnswerQuestion, Ask, name_of, phrase_question


class Handle:
    done = True
    succeeded = True

    def cancel(self) -> None: ...


class Speech:
    """Speech part of a fake robot: records what is said; replies once after the robot spoke."""

    def __init__(self, reply: str | None) -> None:
        self.said: list[str] = []
        self.reply = reply

    def say(self, text: str) -> Handle:
        self.said.append(text)
        return Handle()

    def heard(self) -> str | None:
        r, self.reply = (self.reply, None) if self.said else (None, self.reply)
        return r


class Robot:
    def __init__(self, reply: str | None) -> None:
        self.speech = Speech(reply)

    def has(self, part: str) -> bool:
        return part == "speech"


class Backend:
    def __init__(self, reply: str | None) -> None:
        self.robot = Robot(reply)
        self.world_path = None

    def step(self, dt: float) -> None: ...

    def close(self) -> None: ...


def test_every_quiz_question_gets_its_own_answer() -> None:
    assert len(quiz()) == 50
    assert all(answer_question(q) == a for q, a in quiz())
    assert answer_question("whats the longest street in the world") == quiz()[2][1]


def test_talk_topics_of_both_generations() -> None:
    day = dt.datetime(2026, 12, 17, 9, 5)
    assert talk_text("the time", day) == "It is 09:05."
    assert talk_text("what day is tomorrow", day) == "Tomorrow is Friday, December 18."
    assert talk_text("the day of the week", day) == "Today is Thursday."
    assert talk_text("your teams name", day).startswith("My team is")
    assert talk_text("greeting", day).startswith("Hello, I am")  # greet / introduce yourself to a person
    assert talk_text("a joke", day) and talk_text("no such topic", day) is None


def test_replies_are_read_for_what_was_asked() -> None:
    assert read_reply("Hi! My name is Robin.", "name") == "Robin"
    assert read_reply("I would like a cola, please.", "object", ["cola", "iced tea"]) == "cola"
    assert read_reply("I would like an iced tea.", "object") == "iced tea"
    assert phrase_question("name") == ("What is your name?", "name")
    assert phrase_question("which drinks would you like")[1] == "object"
    assert name_of(3) == "3" and name_of("$it") == "it" and name_of({"label": "cola"}) == "cola"


def test_ask_keeps_the_answer_from_the_speech_input() -> None:
    node = SkillNode(Ask, {"question": "name"})
    statuses = tick(node, 5, backend=Backend("My name is Sam."))
    assert statuses[-1] == "succeeded"
    assert node.rt.blackboard.get("answer") == "Sam"


def test_ask_ends_no_answer_when_nobody_speaks() -> None:
    node = SkillNode(Ask, {"question": "name", "timeout": 1.0})
    assert tick(node, 40, backend=Backend(None))[-1] == "no_answer"


def test_answer_says_the_quiz_answer() -> None:
    q, a = quiz()[5]
    backend = Backend(q)
    node = SkillNode(AnswerQuestion, {})
    assert tick(node, 5, backend=backend)[-1] == "succeeded"
    assert backend.robot.speech.said == ["Please ask me your question.", a]


def test_count_people_around_counts_each_person_once_across_headings() -> None:
    """The same person seen from two headings (one track id, or a few cm apart) is one person; a
    gesture read from one side only still counts them once."""
    from skills.hri.count import distinct
    from skills.perception.models import Person

    seen = [Person(position=[1.0, 1.0, 1.0], track_id=0, gesture="waving"),
            Person(position=[1.3, 1.1, 1.0], track_id=0),             # walked on, same track
            Person(position=[3.0, 1.0, 1.0], track_id=None),
            Person(position=[3.2, 1.1, 1.0], track_id=None),          # the same place
            Person(position=[5.0, 1.0, 1.0], track_id=2)]
    groups = distinct(seen, 0.5)
    assert [len(g) for g in groups] == [2, 2, 1]


def test_count_people_around_takes_a_second_look_at_who_did_not_match(monkeypatch) -> None:  # type: ignore[no-untyped-def]
    """From the 8 headings a waving man 3 m away read 'none'; one look aimed at him read 'waving'
    (eval, count of waving persons): a person who does not match, seen from afar, is looked at again."""
    from types import SimpleNamespace

    import skills.perception.people_skills as ps
    from skills.hri import count
    from skills.hri.count import CountPeopleAround
    from skills.perception.models import Person

    aimed: list[list[float]] = []

    class Head:
        pan, tilt = 0.0, 0.0

        def move_to(self, pan: float, tilt: float) -> Handle:
            return Handle()

        def look_at(self, target: list[float]) -> Handle:
            aimed.append(list(target))
            return Handle()

    class Body:
        head = Head()
        base = SimpleNamespace(pose=SimpleNamespace(x=0.0, y=0.0, yaw=0.0))
        description = None

        def has(self, part: str) -> bool:
            return part in ("head", "base", "camera")

    class B:
        robot = Body()
        world_path = None

        def step(self, dt: float) -> None: ...

        def close(self) -> None: ...

    far = [Person(position=[3.0, 0.2, 1.0], gesture="none")]  # every heading: the gesture not read
    monkeypatch.setattr(ps, "look", lambda robot, det: list(far) if not aimed else [])
    monkeypatch.setattr(count, "look", lambda robot, det: [Person(position=[3.05, 0.2, 1.0], gesture="waving"),
                                                           Person(position=[4.2, 1.5, 1.0], gesture="waving")])  # not aimed at
    node = SkillNode(CountPeopleAround, {"gesture": "waving", "views": 2})
    statuses = tick(node, 400, backend=B())
    assert statuses[-1] == "succeeded"
    assert len(aimed) == 1 and aimed[0][:2] == [3.0, 0.2]
    assert node.rt.blackboard.get("perception.count") == 1  # the second look's reading of him counts, only his
