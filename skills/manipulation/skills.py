"""The manipulation skills mission files name: ``approach``, ``pick``, ``place``, ``hand_over``,
``open_door`` here; ``take_from_person``, ``close_door``, ``open_drawer``, ``close_drawer``,
``open_fridge``, ``close_fridge`` in :mod:`skills.manipulation.whole_body`.

Each is an :class:`engine.async_skill.AsyncSkill`: straight-line code that gives the tick back at
every wait, so it runs across many ticks (RUNNING) and never blocks one. Halted, a skill stops the
base and holds the arm where it is (``finally`` blocks), and the hand keeps what it holds unless
the skill says otherwise. Outcomes are the ones a machine branches on: ``not_reachable`` (no base
pose lets the arm reach), ``grasp_failed`` (the hand measured no object after the retries),
``not_found`` (the object is no longer where it was seen), ``not_available`` (the robot lacks the
part, e.g. suction on the MSR-1), ``door_stuck``/``drawer_stuck`` (the F/T sensor never felt the
latch give or the stop), ``no_pull``, ``nothing_given``.

Inputs are perception's typed models (``skills.perception.models``) on the blackboard: ``object``
(ObjectPose) and optionally ``surface`` (Surface); each skill re-measures close up with the
robot's own camera (``skills.manipulation.sensing``) before it touches anything.
"""

from __future__ import annotations

from typing import Any, Literal

from pydantic import BaseModel, ConfigDict, Field

from engine.async_skill import AsyncSkill
from engine.skill import FAILED, SUCCEEDED
from robots.hal import Pose2D
from skills.manipulation.approach import (
    approach_yaw,
    fit_grip,
    grip_and_base,
    plan_approach,
    reachable_from,
)
from skills.manipulation.body import Body
from skills.manipulation.grasp import execute, release, retreat, stow
from skills.manipulation.motions import MOTIONS, grip_for, select_motion
from skills.manipulation.sensing import look_and_measure
from skills.perception.models import ObjectPose, Person, Surface


class _P(BaseModel):
    model_config = ConfigDict(extra="forbid")


class ManipulationSkill(AsyncSkill):
    """Shared cleanup: a halted manipulation skill stops the base and holds the arm."""

    def body(self) -> Body:
        if not hasattr(self, "_body"):
            self._body = Body(self)
        return self._body

    def fail(self, outcome: str, reason: str) -> str:
        self.outcome_msg = reason
        self.ctx.log(f"{self.name}: {outcome}: {reason}")
        return outcome

    def located(self, lookup: Any, name: Any, what: str) -> Any:
        """``lookup(world_path, name)``: where the world file puts a door or the refrigerator (the
        robot's semantic map), or None after failing with the reason (no world file, no such one)."""
        if self.ctx.world_path is None:
            self.fail(FAILED, f"no world file: {what} is unknown")
            return None
        try:
            return lookup(self.ctx.world_path, name)
        except KeyError as exc:
            self.fail(FAILED, str(exc.args[0]))
            return None

    def terminate(self, outcome: str) -> None:
        super().terminate(outcome)
        if outcome == "halted" and self.ctx.robot is not None:
            self.body().stop()


class ApproachParams(_P):
    motion: Literal["auto", *MOTIONS] = Field("auto", description="the arm motion to approach for (auto: the paper's rules)")  # type: ignore[valid-type]
    access: Literal["any", "top", "side"] = Field("any", description="top: only from above (inside a drawer)")


class Approach(ManipulationSkill):
    """4.1: face the object and drive to where the chosen arm motion is short (``object`` input)."""

    name = "approach"
    Params = ApproachParams
    outcomes = (SUCCEEDED, "not_reachable", "blocked", FAILED)
    inputs = {"object": ObjectPose}
    requires = ("base", "arm")

    async def run(self) -> str:
        body = self.body()
        obj: ObjectPose = self.read("object")
        surf: Surface | None = self.read("surface")
        motion = self.params.motion if self.params.motion != "auto" else select_motion(obj, body.p, self.params.access)
        grip, goal = grip_and_base(body, obj, surf, motion)
        if goal is None:
            return self.fail("not_reachable", f"no base pose reaches {obj.label} for {motion}")
        r = await body.base_to(goal)
        if r != "done":
            return self.fail("blocked", f"the base did not reach the approach pose ({r})")
        return SUCCEEDED


class PickParams(_P):
    motion: Literal["auto", *MOTIONS] = Field("auto", description="which of the six arm motions; auto: 4.3's rules")  # type: ignore[valid-type]
    attempts: int = Field(3, ge=1, le=6, description="grasp attempts, each after re-perceiving the object")
    access: Literal["any", "top", "side"] = Field("any", description="top: only from above (inside a drawer)")


class Pick(ManipulationSkill):
    """Approach, grasp with a parameterised arm motion, confirm by finger gap and wrist load,
    retry after re-perceiving; lift and carry. Writes ``held`` (the object's label)."""

    name = "pick"
    Params = PickParams
    outcomes = (SUCCEEDED, "not_reachable", "grasp_failed", "not_found", "not_available", FAILED)
    inputs = {"object": ObjectPose}
    outputs = {"held": str, "held_grasp": dict}
    requires = ("base", "arm", "gripper", "wrist_ft")

    async def run(self) -> str:
        body = self.body()
        robot = self.ctx.robot
        obj: ObjectPose = self.read("object")
        surf: Surface | None = self.read("surface")
        label = obj.label
        reasons: list[str] = []
        # perception's pose (detect_objects) is the hint: its cloud's extent is no height to choose a
        # motion by (a mug read 2.7 cm tall went to high_vertical, not_reachable), so measure close
        # up from here first (sensing.measure_object around it) and choose on that
        if self.params.motion == "auto":
            await stow(self, body)
            first = await look_and_measure(self, body, obj.position, label)
            if first is not None:
                obj, surf = first[0], first[1] if first[1] is not None else surf
        for attempt in range(self.params.attempts):
            motion = self.params.motion if self.params.motion != "auto" else select_motion(obj, body.p, self.params.access)
            if motion == "suction" and not robot.has("suction"):
                return self.fail("not_available", f"{label} needs the suction pickup and the {robot.name} has no suction")
            grip, goal = grip_and_base(body, obj, surf, motion)
            if goal is None:
                return self.fail("not_reachable", f"no base pose lets the arm reach {label} with {motion}")
            if not reachable_from(body, grip, body.base_pose()) or attempt > 0 or _far(body, goal):
                await stow(self, body)
                r = await body.base_to(goal)
                if r != "done":
                    return self.fail("not_reachable", f"the base could not reach the approach pose ({r})")
            # re-perceive close up: the approach brought the camera nearer than perception was
            await stow(self, body)
            seen = await look_and_measure(self, body, obj.position, label)
            if seen is None:
                if attempt == 0:
                    seen = (obj, surf)
                else:
                    return self.fail("not_found", f"{label} is no longer where it was seen")
            obj, surf_new = seen
            surf = surf_new if surf_new is not None else surf
            motion = self.params.motion if self.params.motion != "auto" else select_motion(obj, body.p, self.params.access)
            yaw = body.base_pose().yaw if surf is None or surf.approach_yaw is None else approach_yaw(body, obj, surf)
            fitted = fit_grip(body, grip_for(motion, obj, yaw, body.p), body.base_pose())
            if fitted is None:
                grip, goal = grip_and_base(body, obj, surf, motion)
                if goal is None:
                    return self.fail("not_reachable", f"no base pose lets the arm reach {label} with {motion}")
                if await body.base_to(goal) != "done":
                    return self.fail("not_reachable", "the base could not reach the approach pose")
                fitted = fit_grip(body, grip, body.base_pose()) or grip
            grip = fitted
            self.ctx.log(f"pick: attempt {attempt + 1}: {motion} at {[round(v, 3) for v in obj.position]}")
            res = await execute(self, body, grip)
            if res.ok:
                support = obj.support_height if obj.support_height is not None else obj.position[2] - obj.extent[2] / 2
                tip_z = res.tip_z if res.tip_z is not None else float(grip.tip[2])  # where it closed, not aimed
                held = {"motion": motion, "tip_above_bottom": float(tip_z - support),
                        "footprint": float(max(obj.extent[0], obj.extent[1])), "height": float(obj.extent[2])}
                await retreat(self, body, grip)
                if motion != "suction" and body.gap() < body.p.min_gap:
                    reasons.append("the object slipped out while carrying")
                    continue
                self.write("held", label)
                self.write("held_grasp", held)
                return SUCCEEDED
            reasons.append(res.reason)
            self.ctx.log(f"pick: attempt {attempt + 1} failed: {res.reason}")
            await body.base_rel(-0.1, timeout=6.0)
        return self.fail("grasp_failed", f"{label}: {'; '.join(reasons)}")


def _far(body: Body, goal) -> bool:  # type: ignore[no-untyped-def]
    import math

    b = body.base_pose()
    return math.hypot(goal.x - b.x, goal.y - b.y) > 0.03 or abs(math.remainder(goal.yaw - b.yaw, 2 * math.pi)) > 0.03


class PlaceParams(_P):
    on: str | None = Field(None, description="a placement location of the world (the robot stands at its approach pose)")
    at: tuple[float, float, float] | None = Field(None, description="or: this spot (map xyz) instead of a free one")
    access: Literal["any", "top"] = Field("any", description="top: release from above (into a drawer)")


class Place(ManipulationSkill):
    """Put the held object down at a free spot of the support in front (height map), of the
    ``surface`` perception gave, or at ``at``; release and retreat."""

    name = "place"
    Params = PlaceParams
    outcomes = (SUCCEEDED, "not_holding", "no_free_spot", "not_reachable", FAILED)
    requires = ("base", "arm", "gripper", "wrist_ft")

    async def run(self) -> str:
        import math

        import numpy as np

        from skills.manipulation.body import to_map
        from skills.manipulation.place import free_spot, front_point, near_edge
        from skills.manipulation.sensing import aim

        body = self.body()
        robot = self.ctx.robot
        held = self.read("held_grasp") or {"motion": "high_horizontal", "tip_above_bottom": 0.06, "footprint": 0.08, "height": 0.12}
        suction = held["motion"] == "suction"
        if suction and not (robot.has("suction") and robot.suction.holding):
            return self.fail("not_holding", "the suction holds nothing")
        if not suction and body.gap() < body.p.min_gap:
            return self.fail("not_holding", "the hand is empty (fingers closed)")
        if self.params.on is not None and self.ctx.world_path is not None:
            from engine.world_file import places

            try:
                ax, ay, ayaw = places(self.ctx.world_path).approach(self.params.on)
            except Exception as exc:  # noqa: BLE001 - an unknown name is the user's to fix
                return self.fail(FAILED, str(exc))
            from robots.hal import Pose2D

            b = body.base_pose()
            if math.hypot(ax - b.x, ay - b.y) > 0.05:
                if await body.base_to(Pose2D(ax, ay, ayaw)) != "done":
                    return self.fail("not_reachable", f"the base did not reach {self.params.on}")
        surf = self.read("surface")
        b = body.base_pose()
        centre = np.array(surf.centre, float) + np.array([0, 0, 0.0]) if surf is not None else front_point(b)
        from skills.manipulation.place import line_in, place_plans

        motion = held["motion"]
        if self.params.access == "top" and motion not in ("high_vertical", "low_vertical", "suction"):
            motion = "high_vertical"
        plans: list = []
        if self.params.at is not None:
            spot = np.array(self.params.at, float)
            plans = place_plans(body, [spot], held, motion, surf, square=False)
        else:
            # a wrist camera (no head) sees the held object a hand's length ahead, in the same part
            # of every image, hiding the support behind it: views aimed beside the first (left,
            # right) see there past it, and the object's own points are dropped (a ball around the
            # finger tips). A further view only when the ones so far show no free spot the arm
            # reaches (turning the wrist half a turn about the optical axis instead shook a 0.5 kg box
            # loose; a carton of juice held from the side hides all but strips 10 cm wide)
            images, balls = [], []
            look = centre if surf is not None else front_point(b, 0.8, 0.7 if not robot.has("head") else 0.5)
            side = np.array([-math.sin(b.yaw), math.cos(b.yaw), 0.0])
            found = None
            for off in ((0.0,) if robot.has("head") else (0.0, 0.25, -0.25, 0.12, -0.12, 0.37, -0.37)):
                await aim(self, look + off * side, body)
                await self.sleep(0.2)
                images.append(robot.camera.capture())
                balls.append((to_map(body.base_pose(), body.tip()), float(held["height"] + held["footprint"] / 2 + 0.04)))
                spots: list[np.ndarray] = []
                f = free_spot(images, centre if surf is not None else front_point(b, 0.8, 0.7), held["footprint"],
                              np.array([b.x, b.y]), height=surf.height if surf is not None else None, exclude=balls,
                              spots_out=spots)
                if f is None:
                    continue
                found, here = f, surf
                if surf is None:  # the edge the base keeps clear of, square to the robot's heading at the look
                    edge = near_edge(images, front_point(b, 0.8, 0.7), float(f[0][2]), np.array([b.x, b.y]), b.yaw, exclude=balls)
                    if edge is not None:
                        here = Surface(kind="table", height=float(f[0][2]), centre=[float(v) for v in f[0]],
                                       approach_yaw=float(b.yaw), edge_point=[float(v) for v in edge])
                new = place_plans(body, spots, held, motion, here, square=here is not surf)
                if new and (not plans or new[0].slack >= plans[0].slack):
                    plans = new
                if plans and plans[0].slack > 0.0:  # more views (the wrist turning) shake a heavy thing loose
                    break
            if found is None:
                return self.fail("no_free_spot", "no free spot on the support in view")
            if not suction and body.gap() < body.p.min_gap:
                return self.fail("not_holding", "the object slipped out of the hand while the camera looked for a spot")
            spot = found[0]
        goal = None
        if plans:
            spot, ghost, grip, goal = plans[0].spot, plans[0].ghost, plans[0].grip, plans[0].base
        if goal is None:
            return self.fail("not_reachable", f"no base pose reaches the spot {np.round(spot, 2).tolist()}")
        if await body.base_to(goal) != "done":
            return self.fail("not_reachable", "the base did not reach the place pose")
        if not (reachable_from(body, grip, body.base_pose()) and line_in(body, grip, body.base_pose())):
            # stopped within its 1 cm of a narrow reach's goal, outside it: the last bit by odometry
            await body.base_odom_path([goal], timeout=6.0, tol=0.004)
        if not suction and body.gap() < body.p.min_gap:
            return self.fail("not_holding", "the object slipped out of the hand on the way to the spot")
        self.ctx.log(f"place: {motion} release at {[round(float(v), 3) for v in spot]}")
        res = await release(self, body, grip)
        if not res.ok:
            return self.fail(FAILED, res.reason)
        self.write("held", "")
        # confirmed by a look, not by the hand having opened: something stands on the support at
        # the spot (a box put on a table's edge fell to the floor, and place said succeeded)
        seen = await look_and_measure(self, body, ghost.position, "placed")
        if seen is None or abs(float(seen[0].support_height or 0.0) - float(spot[2])) > 0.03 \
                or math.hypot(seen[0].position[0] - spot[0], seen[0].position[1] - spot[1]) > 0.1:
            where = "nothing" if seen is None else f"{seen[0].label} at {np.round(seen[0].position, 2).tolist()}"
            return self.fail(FAILED, f"after the release the camera sees {where} on the support at the spot "
                                     f"{np.round(spot, 2).tolist()}: the object is not where it was put")
        del to_map
        return SUCCEEDED


class DoorParams(_P):
    door: str = Field(description="the doorway's name in the world file, e.g. 'bedroom door'")
    drive_through: bool = Field(True, description="after opening, drive through into the room it opens into")


class OpenDoor(ManipulationSkill):
    """4.4.1: turn the lever by moving the closed finger tips in an arc about its pivot, feel the
    latch give by pushing, push the leaf open with the body and drive through."""

    name = "open_door"
    Params = DoorParams
    outcomes = (SUCCEEDED, "door_stuck", "not_found", "not_reachable", "blocked", FAILED)
    requires = ("base", "arm", "gripper", "wrist_ft", "camera")

    async def run(self) -> str:
        import math

        import numpy as np

        from skills.manipulation.body import R_HORIZONTAL, rz, to_base
        from skills.manipulation.doors import (
            PUSH_N,
            arc,
            door_frame,
            find_lever,
            stand_pose,
        )
        from skills.manipulation.grasp import stage
        from skills.manipulation.motions import Grip
        from skills.manipulation.sensing import aim

        frame = self.located(door_frame, self.params.door, "the doorway")
        if frame is None:
            return FAILED
        body = self.body()
        robot = self.ctx.robot
        off = float(getattr(body.kin, "arm_plane_offset", 0.0))
        n3 = np.append(frame.normal, 0.0)
        yaw = math.atan2(n3[1], n3[0])
        await stow(self, body)
        if await body.base_to(stand_pose(frame, frame.expected_lever(), 0.8, off)) != "done":
            return self.fail("blocked", "the base did not reach the door")
        body.freeze()  # from here the door motions are one short whole-body motion: odometry-carried
        hint = frame.expected_lever()
        await aim(self, hint, body)
        await self.sleep(0.2)
        lever = find_lever(body.local_image(robot.camera.capture()), frame)
        if lever is None:
            return self.fail("not_found", f"no lever handle seen on {frame.name}")
        pivot, end = lever
        along = np.append(frame.along, 0.0)
        contact = end + 0.03 * along + np.array([0.0, 0.0, 0.012])
        self.ctx.log(f"open_door: lever pivot {np.round(pivot, 3).tolist()}, free end {np.round(end, 3).tolist()}")
        R = rz(yaw) @ R_HORIZONTAL
        grip = Grip("door", R, contact + np.array([0.0, 0.0, 0.02]), -0.10 * n3, np.array([0.0, 0.0, -0.07]))
        from skills.perception.models import Surface

        edge = Surface(height=float(contact[2]), centre=contact.tolist(), edge_point=contact.tolist())
        goal = plan_approach(body, grip, yaw, edge)
        if goal is None:
            return self.fail("not_reachable", "no base pose reaches the lever")
        if await body.base_to(goal) != "done":
            return self.fail("blocked", "the base did not reach the lever")
        await body.wait(robot.gripper.command(body.desc.gripper.command_range[0]), 3.0)
        r = await stage(body, grip)
        if r != "done":
            return self.fail("not_reachable", f"the hand cannot reach the lever ({r})")

        def palm(tip):  # type: ignore[no-untyped-def]
            b = body.base_pose()
            c, s = math.cos(b.yaw), math.sin(b.yaw)
            Rb = np.array([[c, s, 0.0], [-s, c, 0.0], [0.0, 0.0, 1.0]]) @ R
            return body.palm_for_tip(Rb, to_base(b, tip))

        if await body.line(palm(grip.tip), speed=0.08) != "done":
            return self.fail("not_reachable", "the hand cannot reach above the lever")
        await self.sleep(0.3)
        body.zero_ft()
        r = await body.line(palm(contact - np.array([0.0, 0.0, 0.04])), speed=0.03,
                            guard=lambda: float(np.linalg.norm(body.force())) > 3.0)
        if r != "guard":
            await self._back(body)
            return self.fail("not_found", "the finger tips found no lever where it was seen")
        from skills.manipulation.body import to_map

        tip_now = to_map(body.base_pose(), body.tip())
        pts = arc(pivot, tip_now, n3, math.radians(body.p.lever_arc_deg), 18)
        b = body.base_pose()
        c, s = math.cos(b.yaw), math.sin(b.yaw)
        Rb = np.array([[c, s, 0.0], [-s, c, 0.0], [0.0, 0.0, 1.0]]) @ R
        Ts = np.array([body.palm_for_tip(Rb, to_base(b, p)) for p in pts])
        r = await body.move_path_whole_body(Ts, [0.12] * len(Ts))
        if r not in ("done", "stalled"):
            await self._back(body)
            return self.fail("not_reachable", f"the arc about the lever pivot failed ({r})")
        await self.sleep(0.2)
        frozen = body.frozen  # the push phase moves by odometry: the swinging leaf confuses the localiser
        body.zero_ft()
        r = await body.shift(0.06 * to_base_dir(body, n3), speed=0.05, guard=lambda: float(np.linalg.norm(body.force())) > PUSH_N)
        if r == "guard":
            await self._back(body)
            return self.fail("door_stuck", f"{frame.name} does not give when pushed with the lever down (latched or locked)")
        self.ctx.log("open_door: the latch gave; pushing the leaf open")
        # push on with the base a little while the hand keeps the lever down, then let go
        await body.base_rel(0.10, timeout=6.0)
        await self._back(body)
        await stow(self, body)
        # the body pushes the leaf open: its front on the leaf's push side, the base follows the
        # circle about the hinge from 15 to 85 degrees, then drives into the room
        from robots.hal import normalize_angle

        radius = float(body.desc.footprint_radius) + 0.03
        rho = min(0.65, frame.width - radius)
        poses = []
        if radius > 0.3:  # too wide to walk round the free edge: push through on the centre line
            c0, c1 = frame.centre - (radius + 0.15) * frame.normal, frame.centre + 0.2 * frame.normal
            sweep = [Pose2D(float(c[0]), float(c[1]), yaw) for c in (c0, c1)]
        else:
            sweep = []
        for th in np.radians(np.arange(15.0, 80.0, 7.0)) if not sweep else []:
            u = math.cos(th) * frame.along + math.sin(th) * frame.normal
            m = math.sin(th) * frame.along - math.cos(th) * frame.normal
            c = frame.hinge + rho * u + radius * m
            poses.append(Pose2D(float(c[0]), float(c[1]), normalize_angle(math.atan2(-m[1], -m[0]))))
        poses = sweep or poses
        r = await body.base_odom_path(poses, 30.0, frozen=frozen)
        if r != "done":  # the last metres of the sweep may rub the open leaf: driving through tells
            self.ctx.log(f"open_door: the sweep ended early ({r})")
        if r == "collision" and poses.index(min(poses, key=lambda p: math.hypot(p.x - body.base_pose().x, p.y - body.base_pose().y))) < 3:
            return self.fail("door_stuck", f"the base could not push {frame.name} open ({r})")
        if self.params.drive_through:
            inside = frame.centre + 1.0 * frame.normal
            r = await body.base_odom_path([Pose2D(float(inside[0]), float(inside[1]), yaw)], timeout=25.0, frozen=frozen)
            if r != "done":
                return self.fail("blocked", f"the base could not drive through {frame.name} ({r})")
        return SUCCEEDED

    async def _back(self, body: Body) -> None:
        import numpy as np

        T = body.ee()
        T[:3, 3] += np.array([-0.08, 0.0, 0.06])
        await body.line(T, speed=0.1)


def to_base_dir(body: Body, v_map):  # type: ignore[no-untyped-def]
    import math

    import numpy as np

    b = body.base_pose()
    c, s = math.cos(b.yaw), math.sin(b.yaw)
    return np.array([c * v_map[0] + s * v_map[1], -s * v_map[0] + c * v_map[1], v_map[2]])


# open_drawer, close_drawer, open_fridge, close_fridge, close_door and take_from_person live in
# skills/manipulation/whole_body.py


class HandOverParams(_P):
    timeout: float = Field(20.0, gt=0.0, description="seconds to wait for the person's pull")
    pull: float = Field(2.5, gt=0.0, description="wrist force change (N) that means the person pulls")


class HandOver(ManipulationSkill):
    """Hold the object out at the chest height of the person the camera sees, facing them, and
    let go when the wrist feels the person pull (4.3: the motions are used for handing over too).
    Where they stand and how tall they are come from the people detector
    (:mod:`skills.manipulation.person_view`); a ``person`` input (``find_person``'s) is only where
    to look first. ``not_found``: the camera saw nobody."""

    name = "hand_over"
    Params = HandOverParams
    outcomes = (SUCCEEDED, "no_pull", "not_holding", "not_found", "not_reachable", FAILED)
    inputs = {"person": Person}
    outputs = {"held": str}
    requires = ("base", "arm", "gripper", "wrist_ft")

    async def run(self) -> str:
        import numpy as np

        from skills.manipulation.body import R_HORIZONTAL, pose
        from skills.manipulation.person_view import approach_person, hold_out_pose

        body = self.body()
        if body.gap() < body.p.min_gap:
            return self.fail("not_holding", "the hand is empty (fingers closed)")
        person, outcome, why = await approach_person(self, body, self.read("person"))  # 0.9 m away, facing them
        if person is None:
            return self.fail(outcome, why)
        if body.gap() < body.p.min_gap:  # lost on the way (or taken before it was held out)
            return self.fail("not_holding", "the hand is empty after the approach (fingers closed)")
        T = hold_out_pose(body, R_HORIZONTAL, person, (0.5, 0.45, 0.4, 0.35, 0.3))
        if T is None or await body.to_pose(T) not in ("done", "stalled"):
            return self.fail("not_reachable", "the hand cannot reach out at chest height")
        await self.sleep(0.5)
        body.zero_ft()
        self.ctx.log("hand_over: holding it out, waiting for a pull")
        pulled = await self.until(lambda: float(np.linalg.norm(body.force())) > self.params.pull, timeout=self.params.timeout)
        if not pulled:
            return self.fail("no_pull", f"nobody took it within {self.params.timeout:.0f} s (still holding)")
        await body.open_hand()
        await self.sleep(0.5)
        T2 = body.ee()
        await body.line(pose(T2[:3, :3], T2[:3, 3] - np.array([0.1, 0.0, 0.0])), speed=0.1)
        await stow(self, body)
        self.write("held", "")
        return SUCCEEDED
