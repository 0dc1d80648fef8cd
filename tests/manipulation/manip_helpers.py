"""Helpers of the manipulation tests: backends, a depth-only perception stand-in, running a skill.

The stand-in measures an object from the robot's own depth image around where the world file put
it (``measure_object``, the same close-up measurement the skills use), so manipulation runs on
measured poses; the oracle is read only to judge the world state afterwards.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from engine.blackboard import Blackboard
from engine.clock import SimClock
from engine.node import SkillNode
from engine.runner import Runner
from sim.backend import SimBackend
from skills.manipulation.sensing import cloud, measure_object


def start_pose(b: SimBackend, name: str) -> np.ndarray:
    """Where the world file placed ``name`` (bottom centre), as the expected spot to look at."""
    o = next(p for p in b.spec.objects if p.name == name)
    return np.array([o.x, o.y, o.z + o.model.size[2] / 2])


def look(b: SimBackend, point: np.ndarray) -> Any:
    """Aim the camera at ``point`` and capture (head; the MSR-1's wrist camera through its arm)."""
    r = b.robot
    if r.has("head"):
        h = r.head.look_at(point.tolist())
    else:
        from types import SimpleNamespace

        from skills.manipulation.body import Body
        from skills.manipulation.sensing import wrist_view

        body = Body(SimpleNamespace(ctx=SimpleNamespace(robot=r)))
        T = wrist_view(body, point)
        assert T is not None, "the wrist camera cannot see the point"
        h = r.arm.move_to_joint_positions(dict(zip(body.names, map(float, body.solve(T)[1:]))))
    for _ in range(200):
        if h.done:
            break
        b.step(0.05)
    for _ in range(4):
        b.step(0.05)
    return r.camera.capture()


def perceive(b: SimBackend, name: str, hint: np.ndarray | None = None):  # type: ignore[no-untyped-def]
    """(ObjectPose, Surface) of ``name`` measured from depth around its expected spot."""
    hint = start_pose(b, name) if hint is None else hint
    img = look(b, hint)
    got = measure_object(img, hint, viewer=np.asarray(img.pose, float)[:3, 3], label=name)
    assert got is not None, f"the depth stand-in saw nothing at {hint}"
    return got


def run_skill(b: SimBackend, skill: str, params: dict | None = None, inputs: dict | None = None,
              max_time: float = 120.0, hooks: tuple = (), logs: list[str] | None = None) -> tuple[str, Runner, list[str]]:
    """Run one skill on the backend through the engine; (outcome, runner, log lines)."""
    bb = Blackboard()
    for k, v in (inputs or {}).items():
        bb.set(k, v)
    logs = [] if logs is None else logs
    r = Runner(SkillNode(skill, params or {}), backend=b, clock=SimClock(0.05), blackboard=bb, max_time=max_time,
               log=lambda path, msg: logs.append(msg), hooks=list(hooks))
    res = r.run()
    return res.outcome, r, logs


def held_by_gripper(b: SimBackend, name: str) -> bool:
    """Truth: the object is near the finger tips."""
    r = b.robot
    tips = sum(r.frame_pose(n)[:3, 3] for n in r.description.gripper.tip_links) / 2
    return float(np.linalg.norm(b.oracle.object_pose(name)[:3, 3] - tips)) < 0.08


def move_object(b: SimBackend, name: str, xyz, yaw: float = 0.0) -> None:  # type: ignore[no-untyped-def]
    import pybullet as pb

    bid = b.world.objects[name]
    b.pc.resetBasePositionAndOrientation(bid, list(xyz), pb.getQuaternionFromEuler([0, 0, yaw]))
    b.pc.resetBaseVelocity(bid, [0, 0, 0], [0, 0, 0])


__all__ = ["SimBackend", "cloud", "held_by_gripper", "inject", "look", "math", "move_object", "perceive", "run_skill", "start_pose"]


def inject(b: SimBackend, fault: str, **kw: Any) -> None:
    """A named fault in the simulated world (tests only):

    * ``door_locked`` (``door=``): the leaf's latch never releases, whatever the lever does;
    * ``drawer_stuck`` (``drawer=``): the drawer's slide holds against 500 N;
    * ``fridge_held`` (``fridge=``, ``deg=``): a stage hand holds the refrigerator's door open at
      ``deg`` (a 5000 N m hinge motor; the seal's controller stays off outside its zone);
    * ``object_moved`` (``name=``, ``by=(dx, dy)``): the object is shifted on its support;
    * ``grasp_slips`` (``name=``, ``mass=``): the object gets heavier than the hand can hold;
    * ``person_gives`` (``name=``): the person puts the object into the robot's open palm-up hand;
    * ``person_takes`` (``name=``, ``pull=(dx, dy, dz)``): the person's hand grips the held object
      where it is (a fixed constraint, at most ``force`` N) and pulls it by ``pull``.
    """
    import pybullet as pb

    if fault == "door_locked":
        d = b.world.doors[kw["door"]]
        d.latch_angle = math.inf
    elif fault == "drawer_stuck":
        d = b.world.drawers[kw["drawer"]]
        b.pc.setJointMotorControl2(d.body, d.joint, pb.VELOCITY_CONTROL, targetVelocity=0.0, force=500.0)
    elif fault == "fridge_held":
        d = b.world.fridge_doors[kw.get("fridge", "refrigerator")]
        b.pc.resetJointState(d.body, d.joint, math.radians(float(kw.get("deg", 70.0))), 0.0)
        d._in_zone = False  # the seal switches its motor only on crossing its zone: it stays off
        b.pc.setJointMotorControl2(d.body, d.joint, pb.VELOCITY_CONTROL, targetVelocity=0.0, force=5000.0)
    elif fault == "object_moved":
        bid = b.world.objects[kw["name"]]
        p, q = b.pc.getBasePositionAndOrientation(bid)
        dx, dy = kw.get("by", (0.04, 0.0))
        b.pc.resetBasePositionAndOrientation(bid, (p[0] + dx, p[1] + dy, p[2]), q)
    elif fault == "pull":  # a person pulling the held object down and away: its weight grows
        bid = b.world.objects[kw["name"]]
        b.pc.changeDynamics(bid, -1, mass=b.pc.getDynamicsInfo(bid, -1)[0] + float(kw.get("kg", 0.6)))
    elif fault == "grasp_slips":
        b.pc.changeDynamics(b.world.objects[kw["name"]], -1, mass=float(kw.get("mass", 5.0)))
    elif fault == "person_gives":  # the person puts the object into the robot's open hand (palm up)
        T = b.robot.frame_pose(b.robot.description.ee_link)
        p = T[:3, 3] + float(kw.get("depth", 0.03)) * T[:3, 2]
        bid = b.world.objects[kw["name"]]
        b.pc.resetBasePositionAndOrientation(bid, p.tolist(), pb.getQuaternionFromEuler([0, 0, 0]))
        b.pc.resetBaseVelocity(bid, [0, 0, 0], [0, 0, 0])
    elif fault == "person_takes":  # the person's hand closes on the held object and pulls it away
        bid = b.world.objects[kw["name"]]
        p, q = b.pc.getBasePositionAndOrientation(bid)
        dx, dy, dz = kw.get("pull", (0.0, 0.0, 0.0))
        # the person's hand: a massless body without shape, gripping the object where it is
        hand = b.pc.createMultiBody(baseMass=0.0, baseCollisionShapeIndex=-1, basePosition=[p[0] + dx, p[1] + dy, p[2] + dz])
        cid = b.pc.createConstraint(hand, -1, bid, -1, pb.JOINT_FIXED, [0, 0, 0], [0, 0, 0], [0, 0, 0], childFrameOrientation=q)
        b.pc.changeConstraint(cid, maxForce=float(kw.get("force", 40.0)))
        return cid  # type: ignore[return-value]
    else:
        raise ValueError(f"unknown fault {fault!r}")
