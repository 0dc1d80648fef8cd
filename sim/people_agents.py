"""Simulated people who take part: they hear the robot, answer, follow, walk and take things.

Each person of the world becomes a :class:`PersonAgent`. The robot's words reach them through the
simulated speech part (``SimSpeech.listeners``); the person the robot addresses (within
``EARSHOT`` m, the one it faces before the one merely nearest) replies, and the reply comes back to the robot as text through ``speech.heard()``
after a short delay - the robot never reads an agent. What they do:

- say their name when asked ("What is your name?" -> "My name is Alex.");
- say what they would like ("Which drink would you like?" -> "I would like a cola.");
- ask a quiz question of the generator when invited ("Please ask me your question.");
- walk behind the robot when it says "follow me", keeping ~1 m and stopping when it stops;
- walk to a room (through the doorways) when the robot says it will follow them "to the <room>"
  (to a room next to theirs when it only says "please walk ahead");
- take an object held out to them ("Please take it"): once the hand opens, the object nearest
  their hand goes into it and moves with them;
- say what they want done when asked ("What can I do for you?" -> their ``request``, set by the
  episode for a person raising a hand in EGPSR) and which bag to carry ("Which bag ...?").

The episode (the referee, :mod:`sim.referee`) sets what they want, their question and their
gesture; everything they do is kinematic (their bodies are moved, not simulated).
"""

from __future__ import annotations

import math
import random
import re
from collections import deque
from dataclasses import dataclass, field
from typing import Any

EARSHOT = 3.0
REPLY_DELAY = 1.0
WALK_SPEED = 0.5


def quiz_questions() -> list[str]:
    """The generator's quiz questions (the data file the robot's ``answer`` skill also reads)."""
    from importlib import resources

    import yaml

    text = resources.files("skills.hri").joinpath("data/questions.yaml").read_text()
    return [q["q"] for q in yaml.safe_load(text)["questions"]]


@dataclass
class PersonAgent:
    """One person's state in the conversation and in the house."""

    name: str
    wants: str = "cola"
    question: str = "What is the capital of Canada?"
    mode: str = "idle"  # idle | guided | walking | waiting (asked to wait mid-route: the route is kept)
    route: list[tuple[float, float]] = field(default_factory=list)
    offered_at: float | None = None
    holding: str | None = None
    asked: list[str] = field(default_factory=list)
    said: list[str] = field(default_factory=list)
    request: str | None = None  # what they ask the robot to do (EGPSR), when the episode gives one
    walked_to: str | None = None  # the room they walked to when the robot said it would follow them


class PeopleAgents:
    """The agents of a :class:`sim.backend.SimBackend`'s people; ``step(t)`` once per tick."""

    def __init__(self, backend: Any, seed: int = 0) -> None:
        self.b = backend
        rng = random.Random(seed)
        drinks = ["cola", "juice", "milk", "water", "tea"]
        qs = quiz_questions()
        self.agents: dict[str, PersonAgent] = {
            n: PersonAgent(n, wants=rng.choice(drinks), question=rng.choice(qs)) for n in backend.world.people}
        self._rng = random.Random(seed + 7)
        # what the operator (the referee, standing at the robot's start) answers: a question's words
        # -> the reply ("where is jamie" -> "Jamie is at the desk."), set by the episode's staging
        self.operator: dict[str, str] = {}
        self._last_robot: tuple[float, float] | None = None
        self._still = 0.0
        backend.robot.speech.listeners.append(self.hear)

    # -- truth the agents act on (they are part of the simulator) -------------------------------
    def position(self, name: str) -> tuple[float, float, float]:
        pbp = self.b.world.people[name]
        (x, y, _z), orn = self.b.pc.getBasePositionAndOrientation(pbp.body)
        yaw = self.b.pc.getEulerFromQuaternion(orn)[2]
        return x, y, yaw

    def _robot_xy(self) -> tuple[float, float]:
        p = self.b.oracle.robot_pose()
        return p.x, p.y

    def nearest(self) -> str | None:
        """The person the robot addresses: within earshot, the one it faces (its camera's heading:
        base yaw plus head pan) before the one merely nearest - a person lying on the bed beside
        the one the robot drove up to answered "what is your name?" for them (eval seed 401)."""
        pose = self.b.oracle.robot_pose()
        rx, ry = pose.x, pose.y
        head = getattr(self.b.robot, "head", None)
        try:
            gaze = pose.yaw + (float(head.pan) if head is not None else 0.0)
        except Exception:  # noqa: BLE001 - a robot without a readable head looks along its base
            gaze = pose.yaw
        best, score = None, math.inf
        for n in self.agents:
            x, y, _ = self.position(n)
            d = math.hypot(x - rx, y - ry)
            if d >= EARSHOT:
                continue
            off = abs(math.remainder(math.atan2(y - ry, x - rx) - gaze, 2 * math.pi))
            s = d + 2.0 * off  # 1 rad off the gaze counts as 2 m further away
            if s < score:
                best, score = n, s
        return best

    def _move(self, name: str, x: float, y: float, yaw: float) -> None:
        from sim.people import base_height

        pbp = self.b.world.people[name]
        pbp.walker.points = []  # an agent that moves on its own leaves its scripted path
        z = base_height(pbp.spec, pbp.seat)
        self.b.pc.resetBasePositionAndOrientation(pbp.body, (x, y, z), self.b.world._person_orn(pbp.spec, yaw))

    # -- hearing ------------------------------------------------------------------------------
    def say(self, agent: PersonAgent, text: str, delay: float = REPLY_DELAY) -> None:
        agent.said.append(text)
        self.b.robot.speech.hear(text, delay)

    def hear(self, t_end: float, text: str) -> None:
        """The robot said ``text`` (it ends at ``t_end``): the operator answers what the episode
        gave them to answer, when the robot asks it by them; else the nearest person reacts."""
        low = text.lower()
        if self.operator:
            sx, sy = self.b.spec.geometry.robot_start[:2]
            rx, ry = self._robot_xy()
            reply = next((r for q, r in self.operator.items() if q in low), None)
            if reply is not None and math.hypot(rx - sx, ry - sy) < EARSHOT:
                self.b.robot.speech.hear(reply, max(0.0, t_end - self.b.time) + REPLY_DELAY)
                return
        name = self.nearest()
        if name is None:
            return
        a = self.agents[name]
        a.asked.append(text)
        low = text.lower()
        delay = max(0.0, t_end - self.b.time) + REPLY_DELAY
        if "your name" in low:
            self.say(a, f"My name is {a.name}.", delay)
        elif "what can i do for you" in low:
            self.say(a, f"Please {a.request}." if a.request else "Nothing, thank you.", delay)
        elif "which bag" in low:
            self.say(a, f"I want the {a.wants}.", delay)
        elif "would you like" in low or "drink" in low and "?" in low:
            self.say(a, f"I would like a {a.wants}.", delay)
        elif "question" in low and ("ask" in low or "please" in low):
            self.say(a, a.question, delay)
        elif "follow me" in low:
            a.mode = "guided"
        elif "wait for me" in low and a.mode == "walking":  # the follower lost them: they stop where they are
            a.mode = "waiting"
        elif "go on" in low and a.mode == "waiting":  # it sees them again: on along the same route
            a.mode = "walking" if a.route else "idle"
        elif "follow you" in low:
            m = re.search(r"to the ([a-z ]+?)[.!]?$", low)
            said = m.group(1) if m else None
            room = said if said in self.b.spec.geometry.floorplan.rooms else None
            place = next((f for f in self.b.spec.geometry.furniture if f.name == said and f.approach is not None), None)
            if room is None and place is not None:  # "walk to the entrance": its room, then by the place
                room = place.room
            if room is None:  # "please walk ahead": they go where they were going, a room next to theirs
                room = self._next_room(name)
            if room is not None:
                a.route = self.route_to(name, room)
                if place is not None and a.route:
                    # stop 0.8 m behind the place's approach pose (away from the piece): the robot can still stand on it
                    ax, ay, ayaw = place.approach
                    a.route[-1] = (ax - 0.8 * math.cos(math.radians(ayaw)), ay - 0.8 * math.sin(math.radians(ayaw)))
                a.mode = "walking"
                a.walked_to = room
        elif "take it" in low or "here is" in low:
            a.offered_at = self.b.time

    # -- moving ------------------------------------------------------------------------------
    def room_of(self, x: float, y: float) -> str | None:
        for room, r in self.b.spec.geometry.floorplan.rooms.items():
            if r.min[0] <= x <= r.max[0] and r.min[1] <= y <= r.max[1]:
                return room
        return None

    def _next_room(self, name: str) -> str | None:
        """A room through a doorway of the person's room (seeded), where they walk when no room was said."""
        fp = self.b.spec.geometry.floorplan
        x, y, _ = self.position(name)
        here = self.room_of(x, y)
        nxt = sorted({(d.between[1] if d.between[0] == here else d.between[0]) for d in fp.doorways if here in d.between} - {here, None})
        nxt = [r for r in nxt if r in fp.rooms]
        return self._rng.choice(nxt) if nxt else None

    def route_to(self, name: str, room: str) -> list[tuple[float, float]]:
        """Waypoints through the doorways (breadth first over the rooms) to the room's centre."""
        fp = self.b.spec.geometry.floorplan
        x, y, _ = self.position(name)
        start = self.room_of(x, y)
        prev: dict[str, tuple[str, tuple[float, float]] | None] = {start: None} if start else {}
        todo = deque([start] if start else [])
        while todo:
            r = todo.popleft()
            for d in fp.doorways:
                if r in d.between:
                    other = d.between[1] if d.between[0] == r else d.between[0]
                    if other not in prev and other in fp.rooms:
                        prev[other] = (r, (float(d.center[0]), float(d.center[1])))
                        todo.append(other)
        if room not in prev:
            return []
        pts: list[tuple[float, float]] = []
        cur = room
        while prev.get(cur) is not None:
            r, c = prev[cur]  # type: ignore[misc]
            pts.append(c)
            cur = r
        return [*reversed(pts), self.free_spot(room)]

    def free_spot(self, room: str) -> tuple[float, float]:
        """Where a person walking into ``room`` stops: the free point nearest its centre, 0.5 m
        clear of the furniture and 0.4 m of the walls (the living room's centre is the coffee
        table: a person walked into it, and a follower 1 m short of them was 'inside an obstacle'
        on every try, eval seed 432)."""
        import numpy as np

        from sim.worlds.layout import footprint, point_polygon_distance

        rect = self.b.spec.geometry.floorplan.rooms[room]
        cx, cy = (rect.min[0] + rect.max[0]) / 2, (rect.min[1] + rect.max[1]) / 2
        polys = [footprint(f) for f in self.b.spec.geometry.furniture if f.size[2] >= 0.05]
        xs = np.arange(rect.min[0] + 0.4, rect.max[0] - 0.4 + 1e-9, 0.1)
        ys = np.arange(rect.min[1] + 0.4, rect.max[1] - 0.4 + 1e-9, 0.1)
        for x, y in sorted(((float(x), float(y)) for x in xs for y in ys), key=lambda q: math.hypot(q[0] - cx, q[1] - cy)):
            if all(point_polygon_distance(np.array([x, y]), poly) > 0.5 for poly in polys):
                return round(x, 2), round(y, 2)
        return cx, cy

    def step(self, t: float, dt: float) -> None:
        """Move the people one tick: guided ones behind the robot, walking ones along their route."""
        rx, ry = self._robot_xy()
        for name, a in self.agents.items():
            if a.mode == "guided":
                x, y, _ = self.position(name)
                d = math.hypot(rx - x, ry - y)
                if d > 1.2:  # keep about a metre behind; stop when the robot stops
                    step = min(WALK_SPEED * 1.4 * dt, d - 1.0)
                    yaw = math.atan2(ry - y, rx - x)
                    self._move(name, x + step * math.cos(yaw), y + step * math.sin(yaw), yaw)
            elif a.mode == "walking" and a.route:
                x, y, _ = self.position(name)
                tx, ty = a.route[0]
                d = math.hypot(tx - x, ty - y)
                if d < 0.05:
                    a.route.pop(0)
                    if not a.route:
                        a.mode = "idle"
                    continue
                step = min(WALK_SPEED * dt, d)
                yaw = math.atan2(ty - y, tx - x)
                self._move(name, x + step * math.cos(yaw), y + step * math.sin(yaw), yaw)
            if a.offered_at is not None and a.holding is None and t - a.offered_at < 15.0:
                self._try_take(name, a)
            if a.holding is not None:
                x, y, yaw = self.position(name)
                bid = self.b.world.objects[a.holding]
                self.b.pc.resetBasePositionAndOrientation(bid, (x + 0.3 * math.cos(yaw), y + 0.3 * math.sin(yaw), 1.0),
                                                          (0, 0, 0, 1))
                self.b.pc.resetBaseVelocity(bid, (0, 0, 0), (0, 0, 0))

    def _try_take(self, name: str, a: PersonAgent) -> None:
        gripper = getattr(self.b.robot, "gripper", None)
        if gripper is None or self.b.oracle.held_object() is not None:
            return  # the hand still holds it: the person waits for it to open
        x, y, _ = self.position(name)
        best, dist = None, 1.5
        for obj, bid in self.b.world.objects.items():
            (ox, oy, oz), _ = self.b.pc.getBasePositionAndOrientation(bid)
            d = math.hypot(ox - x, oy - y)
            if oz > 0.3 and d < dist and self._near_robot_hand(ox, oy, oz):
                best, dist = obj, d
        if best is not None:
            a.holding = best
            a.offered_at = None

    def _near_robot_hand(self, ox: float, oy: float, oz: float) -> bool:
        rx, ry = self._robot_xy()
        return math.hypot(ox - rx, oy - ry) < 1.2
