"""``follow_person``: walk behind a person, keeping them in view, and say so when they are lost.

The robot tracks one person with its own camera: every ``period`` seconds it captures, detects
the people in view (perception's detector, posed by the localiser's belief) and keeps the one
nearest to where the track predicts (gated, and with the appearance signature of the person
followed), so a second person passing by or sitting near does not take over.
The head keeps the tracked person in view while the base drives (per-body-part concurrency, as in
the paper); a robot without a head faces them with the base. The base drives, with the planner
and its obstacle avoidance, to a point ``gap`` metres short of the person, re-targeted whenever
they have moved on. The skill ends:

- ``succeeded`` when the person, in view, has stood still for ``arrive_still`` seconds with the
  robot behind them (they reached where they were going; a person out of view is not "still");
- ``lost`` when nobody matching the track was seen for ``lost_after`` seconds (the machine says
  so and searches);
- ``not_found`` when there is nobody to follow at the start.

Nothing here reads the simulator: the person is whatever the camera saw.
"""

from __future__ import annotations

import math
from typing import Any

from pydantic import BaseModel, ConfigDict, Field

from engine.skill import HALTED, RUNNING, SUCCEEDED, Skill

LOST = "lost"
NOT_FOUND = "not_found"
SAME_PERSON = 0.35  # appearance signature distance under which a sighting is the person followed (reid's threshold)


class FollowParams(BaseModel):
    model_config = ConfigDict(extra="forbid", arbitrary_types_allowed=True)
    person: Any = Field(None, description="who to follow (a Person perception wrote; default perception.person, else the nearest seen)")
    gap: float = Field(1.0, ge=0.5, le=3.0, description="metres to keep behind the person")
    period: float = Field(0.5, gt=0.0, le=5.0, description="seconds between camera captures")
    gate: float = Field(1.5, gt=0.0, le=5.0, description="metres a person may move between two sightings 0 s apart and still be "
                                                         "the one followed (plus 1 m per second between sightings)")
    lost_after: float = Field(8.0, gt=0.0, le=60.0, description="seconds without a sighting before the person counts as lost")
    arrive_still: float = Field(4.0, gt=0.0, le=60.0, description="seconds the person stands still before the walk counts as over")
    timeout: float = Field(300.0, gt=0.0, description="seconds of runner time at most")


class FollowPerson(Skill):
    """Follow a person with the base while the head keeps them in view; `lost` when out of sight."""

    name = "follow_person"
    Params = FollowParams
    outcomes = (SUCCEEDED, LOST, NOT_FOUND)
    requires = ("camera", "base", "lidar")
    outputs = {"perception.person": Any, "follow.distance": float}

    def initialise(self) -> None:
        from skills.perception.people import PeopleDetector

        self._detector = PeopleDetector()
        now = self.ctx.clock.now()
        self._t0 = now
        self._next_look = now
        start = self.params.person if self.params.person is not None else self.read("perception.person")
        pos = getattr(start, "position", None)
        self._track: tuple[float, float] | None = (float(pos[0]), float(pos[1])) if pos is not None else None
        self._person = start
        self._seen_at = now
        self._anchor = self._track
        self._anchor_t = now
        self._nav: Skill | None = None
        self._goal: tuple[float, float] | None = None
        self._head = None
        self._vel = (0.0, 0.0)  # the person's walking velocity (m/s), from successive sightings
        self._rejected = 0  # sightings the appearance check took for someone else (said when lost)

    # -- sensing -------------------------------------------------------------------------
    def _look(self) -> None:
        from skills.perception.people_skills import look

        people = look(self.ctx.robot, self._detector)
        if not people:
            return
        if self._track is None:  # nobody given: the nearest person in view
            rp = self.ctx.robot.base.pose
            best = min(people, key=lambda p: math.hypot(p.position[0] - rp.x, p.position[1] - rp.y))
        else:
            sig = list(getattr(self._person, "signature", None) or [])
            if sig:  # not someone who looks different (a person sitting nearby when the one followed left view)
                from skills.perception.reid import signature_distance

                # a sighting without an appearance (seen in part, or far off) is them only close to
                # where they should be: the widening gate took one 6 m off in the kitchen (eval seed 432)
                px0, py0 = self.predicted()
                near = min(3.0, self.params.gate + 0.5 * (self.ctx.clock.now() - self._seen_at))
                kept = [p for p in people if (p.signature and signature_distance(sig, p.signature) <= SAME_PERSON)
                        or (not p.signature and math.hypot(p.position[0] - px0, p.position[1] - py0) <= near)]
                self._rejected += len(people) - len(kept)
                people = kept
                if not people:
                    return
            px, py = self.predicted()
            best = min(people, key=lambda p: math.hypot(p.position[0] - px, p.position[1] - py))
            # the gate widens with the time since the last sighting (a person walks up to ~1 m/s)
            gate = self.params.gate + 1.0 * (self.ctx.clock.now() - self._seen_at)
            if math.hypot(best.position[0] - px, best.position[1] - py) > gate:
                return  # someone else: not the person followed
        now = self.ctx.clock.now()
        new = (float(best.position[0]), float(best.position[1]))
        if self._track is not None and now - self._seen_at > 1e-6:
            dt = now - self._seen_at
            v = ((new[0] - self._track[0]) / dt, (new[1] - self._track[1]) / dt)
            speed = math.hypot(*v)
            if speed > 1.5:  # a jump of the estimate, not a walk
                v = (v[0] * 1.5 / speed, v[1] * 1.5 / speed)
            self._vel = (0.5 * self._vel[0] + 0.5 * v[0], 0.5 * self._vel[1] + 0.5 * v[1])
        self._track = new
        self._person = best
        self._seen_at = now
        self.write("perception.person", best)
        if self._anchor is None or math.dist(self._anchor, self._track) > 0.3:
            self._anchor, self._anchor_t = self._track, now

    def predicted(self) -> tuple[float, float]:
        """Where the person is now if they walked on as last seen (constant velocity, at most 3 s
        ahead): out of view behind a door frame or a corner, they are looked for and driven
        after where they went, not where they were last (a walking person was lost at doorways)."""
        tx, ty = self._track  # type: ignore[misc]
        ahead = min(self.ctx.clock.now() - self._seen_at, 3.0)
        return tx + self._vel[0] * ahead, ty + self._vel[1] * ahead

    def _keep_in_view(self) -> None:
        robot = self.ctx.robot
        if self._track is None or not robot.has("head"):
            return
        if self._head is None or self._head.done:
            px, py = self.predicted()
            self._head = robot.head.look_at([px, py, 1.2])

    # -- driving -------------------------------------------------------------------------
    def _drive(self) -> float:
        from skills.navigation.skills import Navigate, NavigateParams

        p = self.ctx.robot.base.pose
        tx, ty = self.predicted()
        dist = math.hypot(tx - p.x, ty - p.y)
        if dist <= self.params.gap + 0.25:
            self._stop_nav()
            return dist
        yaw = math.atan2(ty - p.y, tx - p.x)
        goal = (tx - self.params.gap * math.cos(yaw), ty - self.params.gap * math.sin(yaw))
        if self._nav is None or self._goal is None or math.dist(goal, self._goal) > 0.5:
            self._stop_nav()
            self._nav = Navigate(NavigateParams(pose=[goal[0], goal[1], math.degrees(yaw)]), self.ctx)
            self._nav.initialise()
            self._goal = goal
        out = self._nav.update()
        if out == "goal_occupied":
            # 1 m short of a person by a doorway is often in the wall or its margin: the nearest
            # reachable free point the planner names will do (eval seed 432: 13 tries in the wall)
            from skills.navigation.skills import _nearest_free_point

            near = _nearest_free_point(getattr(self._nav, "outcome_msg", "") or "")
            self._nav.terminate(out)
            self._nav = None
            if near is not None and math.dist(near, goal) < 1.0:
                self._nav = Navigate(NavigateParams(pose=[near[0], near[1], math.degrees(yaw)]), self.ctx)
                self._nav.initialise()  # self._goal stays the goal wanted: no new plan until they move on
            else:
                self._goal = None
            return dist
        if out != RUNNING:  # arrived, or the goal was not reachable now: try again at the next sighting
            self._nav.terminate(out)
            self._nav, self._goal = None, None
        return dist

    def _stop_nav(self) -> None:
        if self._nav is not None:
            self._nav.terminate(HALTED)
            self._nav, self._goal = None, None

    def update(self) -> str:
        now = self.ctx.clock.now()
        if now >= self._next_look:
            self._next_look = now + self.params.period
            self._look()
        if self._track is None:
            if now - self._t0 > self.params.lost_after:
                self.outcome_msg = "nobody in view to follow"
                return NOT_FOUND
            return RUNNING
        self._keep_in_view()
        if now - self._seen_at > self.params.lost_after:
            self._stop_nav()
            self.outcome_msg = f"lost sight of the person {now - self._seen_at:.0f} s ago near ({self._track[0]:.1f}, {self._track[1]:.1f})"
            self.ctx.log(f"follow_person: {self.outcome_msg}; {self._rejected} sighting(s) taken for someone else")
            return LOST
        dist = self._drive()
        self.write("follow.distance", round(dist, 2))
        seen_now = now - self._seen_at <= 2 * self.params.period + 0.1  # still for real, not just out of view
        if seen_now and now - self._anchor_t > self.params.arrive_still and dist < self.params.gap + 0.8:
            self._stop_nav()
            return SUCCEEDED
        if now - self._t0 > self.params.timeout:
            self._stop_nav()
            self.outcome_msg = f"still following after {self.params.timeout:.0f} s"
            return LOST
        return RUNNING

    def terminate(self, outcome: str) -> None:
        self._stop_nav()
        if self._head is not None and not self._head.done and outcome == HALTED:
            self._head.cancel()


class GoToPersonParams(BaseModel):
    model_config = ConfigDict(extra="forbid", arbitrary_types_allowed=True)
    person: Any = Field(None, description="the person to go to (default perception.person)")
    gap: float = Field(1.0, ge=0.5, le=3.0, description="metres to stop short of them, facing them")


class GoToPerson(Skill):
    """Drive to ``gap`` metres in front of a person seen before, facing them (to talk or hand over)."""

    name = "go_to_person"
    Params = GoToPersonParams
    outcomes = (SUCCEEDED, NOT_FOUND, "blocked", "failed")
    requires = ("base", "lidar")

    def initialise(self) -> None:
        from skills.navigation.skills import Navigate, NavigateParams

        person = self.params.person if self.params.person is not None else self.read("perception.person")
        pos = getattr(person, "position", None)
        self._nav: Skill | None = None
        if pos is None:
            return
        p = self.ctx.robot.base.pose
        yaw = math.atan2(pos[1] - p.y, pos[0] - p.x)
        if math.hypot(pos[0] - p.x, pos[1] - p.y) <= self.params.gap + 0.3:
            self._nav = None
            self._close = True
            return
        goal = [pos[0] - self.params.gap * math.cos(yaw), pos[1] - self.params.gap * math.sin(yaw), math.degrees(yaw)]
        self._nav = Navigate(NavigateParams(pose=goal), self.ctx)
        self._nav.initialise()

    def update(self) -> str:
        if self._nav is None:
            if getattr(self, "_close", False):
                return SUCCEEDED
            self.outcome_msg = "no person to go to: find_person first"
            return NOT_FOUND
        out = self._nav.update()
        if out == RUNNING:
            return RUNNING
        self._nav.terminate(out)
        self._nav = None
        self._close = out == SUCCEEDED
        if out == SUCCEEDED:
            return SUCCEEDED
        self.outcome_msg = f"could not reach the person ({out})"
        return "blocked" if out == "blocked" else "failed"

    def terminate(self, outcome: str) -> None:
        if self._nav is not None:
            self._nav.terminate(HALTED)
            self._nav = None
