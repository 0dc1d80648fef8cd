"""Seeded scenes of people for the perception bench and tests: random looks, postures and gestures.

Each seed puts one to three people in the world (its own people are replaced): standing on free
floor, sitting on the couch or a chair, lying on the bed, with a random gesture (none when lying),
clothing, height, gender, age group and glasses, and then looks at each of them with the HSR's
head camera from 1.7 to 3.3 m in front (within 50 degrees of where they face), from the same room, at head height, with
a clear line of sight. The truth is the world spec of the scene (scoring only).
"""

from __future__ import annotations

import contextlib
import copy
import math
from collections.abc import Iterator
from dataclasses import dataclass

import numpy as np
import pybullet as pb
from pybullet_utils.bullet_client import BulletClient

from robots.hal import LaserScan, RGBDImage
from sim.noise import DepthNoise, RgbNoise
from sim.sensors import load_renderer, render
from sim.studio import HEAD_CAMERA, look_at
from sim.world import SimWorld, quiet_stdout
from sim.worlds.loader import World, load_world
from sim.worlds.schema import Clothing, Person

SHIRTS = ["red", "blue", "yellow", "green", "white", "black", "orange", "purple"]
TROUSERS = ["dark blue", "black", "grey", "brown"]
TYPES = ["t-shirt", "shirt", "sweater", "jacket", "dress", "coat"]
GESTURES = ["none", "waving", "raising_left_arm", "raising_right_arm", "pointing_left", "pointing_right"]
SEATS = {"couch": [(x, 8.35, -90.0) for x in (5.8, 6.3, 6.8, 7.2)], "office chair": [(1.5, 3.85, -90.0)]}
BED = ("bed", (8.9, 3.2, 180.0))


@dataclass
class PeopleFrame:
    image: RGBDImage
    scan: LaserScan | None
    truth: list[Person]  # world-file people in the scene
    target: str  # whom the camera was aimed at
    seed: int
    world: World | None = None  # the scene's world (its people in place), to stage it again with a robot


def _random_person(rng: np.random.Generator, name: str, room: str, pose, posture: str, seat: str | None) -> Person:  # type: ignore[no-untyped-def]
    age = str(rng.choice(["child", "adult", "adult", "elderly"]))
    height = float(rng.uniform(1.15, 1.42) if age == "child" else rng.uniform(1.55, 1.95))
    shirt = str(rng.choice(SHIRTS))
    trousers = str(rng.choice([t for t in TROUSERS if t != shirt]))
    return Person(name=name, room=room, pose=pose, posture=posture, seat=seat,
                  gesture="none" if posture == "lying" else str(rng.choice(GESTURES)),
                  clothing=Clothing(colour=shirt, type=str(rng.choice(TYPES)), trousers=trousers), height=height,
                  gender=str(rng.choice(["male", "female"])), age_group=age, glasses=bool(rng.random() < 0.35))


def _scene(world: World, rng: np.random.Generator, free) -> list[Person]:  # type: ignore[no-untyped-def]
    names = list(world.arena.names) or ["Alex", "Jamie", "Morgan"]
    people: list[Person] = []
    n = int(rng.integers(1, 4))
    kinds = list(rng.choice(["standing", "standing", "sitting", "lying"], size=n))
    if kinds.count("lying") > 1:
        kinds = [k if k != "lying" else "standing" for k in kinds]
        kinds[0] = "lying"
    seats = [(s, p) for s, ps in SEATS.items() for p in ps]
    rng.shuffle(seats)
    for i, kind in enumerate(kinds):
        name = names[i % len(names)]
        if kind == "sitting" and seats:
            seat, (x, y, yaw) = seats.pop()
            room = "living room" if seat == "couch" else "office"
            people.append(_random_person(rng, name, room, (x, y, yaw), "sitting", seat))
        elif kind == "lying":
            seat, (x, y, yaw) = BED
            people.append(_random_person(rng, name, "bedroom", (x + rng.uniform(-0.1, 0.1), y + rng.uniform(-0.3, 0.3), yaw), "lying", seat))
        else:
            spot = free(rng, [p.pose for p in people])
            if spot is None:
                continue
            room, x, y = spot
            r = world.geometry.floorplan.rooms[room]
            # facing into the room (people stand facing the room, not the wall), give or take 40 degrees
            to_centre = math.degrees(math.atan2((r.min[1] + r.max[1]) / 2 - y, (r.min[0] + r.max[0]) / 2 - x))
            people.append(_random_person(rng, name, room, (x, y, to_centre + float(rng.uniform(-40, 40))), "standing", None))
    # one sitting person per couch seat region at most 0.5 m apart would overlap: drop the later
    kept: list[Person] = []
    for p in people:
        if all(math.dist(p.pose[:2], q.pose[:2]) > 0.55 for q in kept):
            kept.append(p)
    return kept


def people_frames(world_name: str = "apartment", seeds: list[int] | range = range(3), noise: bool = True,
                  egl: bool = True) -> Iterator[PeopleFrame]:
    """One frame per person of each seed's scene, the camera aimed at that person."""
    base = load_world(world_name)
    empty = copy.copy(base)
    empty.objects = []
    geo0 = base.geometry.model_copy(deep=True)
    geo0.people = []
    empty.geometry = geo0
    with quiet_stdout():
        pc0 = BulletClient(connection_mode=pb.DIRECT)
        house = SimWorld.build(empty, pc0, with_people=False)

    def clear(x: float, y: float, radius: float = 0.45) -> bool:
        starts, ends = [], []
        for a in np.linspace(0, 2 * math.pi, 12, endpoint=False):
            for rr in (0.0, radius / 2, radius):
                starts.append((x + rr * math.cos(a), y + rr * math.sin(a), 2.2))
                ends.append((x + rr * math.cos(a), y + rr * math.sin(a), 0.03))
        return all(h[0] < 0 or h[0] == house.house for h in pc0.rayTestBatch(starts, ends))

    def free(rng: np.random.Generator, taken) -> tuple[str, float, float] | None:  # type: ignore[no-untyped-def]
        rooms = list(base.geometry.floorplan.rooms.items())
        for _ in range(60):
            room, r = rooms[int(rng.integers(len(rooms)))]
            x, y = rng.uniform(r.min[0] + 0.5, r.max[0] - 0.5), rng.uniform(r.min[1] + 0.5, r.max[1] - 0.5)
            if clear(x, y) and all(math.dist((x, y), t[:2]) > 0.9 for t in taken):
                return room, float(x), float(y)
        return None

    try:
        for seed in seeds:
            rng = np.random.default_rng(50_000 + seed)
            world = copy.copy(load_world(world_name, seed=seed))
            geo = world.geometry.model_copy(deep=True)
            geo.people = _scene(world, rng, free)
            world.geometry = geo
            with quiet_stdout():
                pc = BulletClient(connection_mode=pb.DIRECT)
                renderer, _ = load_renderer(pc, prefer_egl=egl)
                sim = SimWorld.build(world, pc, with_people=True)
            try:
                sim.animate(float(rng.uniform(0, 2)))
                for person in geo.people:
                    body = sim.people[person.name].body
                    for _try in range(4):  # the person must really be in the picture, not behind a door
                        T = _aim(pc, sim, person, rng)
                        if T is None:
                            break
                        rgb, depth, seg = render(pc, T, HEAD_CAMERA, 0.1, 10.0, renderer, True)
                        if int(((seg & ((1 << 24) - 1)) == body).sum()) >= 2500:
                            break
                        T = None
                    if T is None:
                        continue
                    if noise:
                        depth = DepthNoise().apply(depth, rgb, HEAD_CAMERA.fx, (0.2, 5.0), rng)
                        rgb = RgbNoise().apply(rgb, rng)
                    yield PeopleFrame(RGBDImage(rgb, depth, HEAD_CAMERA, T, 0.0, "head_rgbd_sensor_link"), None,
                                      list(geo.people), person.name, seed, world)
            finally:
                sim.close()
                with contextlib.suppress(Exception), quiet_stdout():
                    pc.disconnect()
    finally:
        house.close()
        with contextlib.suppress(Exception), quiet_stdout():
            pc0.disconnect()


def _aim(pc, sim: SimWorld, person: Person, rng: np.random.Generator) -> np.ndarray | None:  # type: ignore[no-untyped-def]
    """A head-camera pose in front of ``person`` with a clear view of the head (None if none found)."""
    body = sim.people[person.name].body
    x, y, yaw = person.pose[0], person.pose[1], math.radians(person.pose[2])
    lying = person.posture == "lying"
    head = np.array([x, y, 0.0])
    if lying:  # the head lies towards -x of the person frame rotated: +x of the world for yaw 180
        head[:2] += 0.465 * person.height * np.array([-math.cos(yaw), -math.sin(yaw)])
    for _ in range(80):
        if lying:
            a = yaw + math.pi / 2 * rng.choice([-1, 1]) + rng.uniform(-0.5, 0.5)
            d = rng.uniform(1.2, 2.2)
            centre = np.array([x, y])
        else:  # far enough that the whole body, a raised arm included, is in the picture
            a = yaw + rng.uniform(-math.radians(50), math.radians(50))
            d = rng.uniform(2.3, 3.3) if person.posture == "standing" else rng.uniform(1.7, 2.8)
            centre = np.array([x, y])
        eye = np.array([centre[0] + d * math.cos(a), centre[1] + d * math.sin(a), rng.uniform(1.0, 1.25)])
        if lying:
            target = np.array([centre[0], centre[1], 0.7])
        else:
            target = np.array([x, y, 0.55 * person.height + (0.45 if person.posture == "sitting" else 0.0) * 0.5])
        # head visible: a ray from the eye to a few points of the upper body hits the person first
        top = np.array([head[0], head[1], 0.7]) if lying else np.array([x, y, 0.9 * person.height if person.posture == "standing" else 1.0])
        hits = pc.rayTestBatch([eye.tolist()] * 2, [top.tolist(), target.tolist()])
        around = [(eye + 0.3 * np.array([math.cos(b), math.sin(b), 0.0])).tolist() for b in np.linspace(0, 2 * math.pi, 8, endpoint=False)]
        clear = all(h[0] < 0 for h in pc.rayTestBatch([eye.tolist()] * 8, around))
        if lying:
            probes = [np.array([head[0], head[1], 0.75])]
        else:  # the head, both arms' reach (raised or held out) and the feet: nothing may stand between
            side = np.array([-math.sin(yaw), math.cos(yaw), 0.0])
            top = person.height if person.posture == "standing" else 0.55 + 0.53 * person.height
            shoulder = top - 0.3
            probes = [np.array([x, y, top - 0.1]), np.array([x, y, 0.1]) + 0.0 * side]
            probes += [np.array([x, y, shoulder]) + s * 0.45 * side for s in (1, -1)]
            probes += [np.array([x, y, top + 0.3]) + s * 0.3 * side for s in (1, -1)]
        seen = pc.rayTestBatch([eye.tolist()] * len(probes), [q.tolist() for q in probes])
        unblocked = all(h[0] < 0 or h[0] == body for h in seen)
        same_room = _room_of(sim, eye) == person.room
        if clear and unblocked and same_room and all(h[0] == body for h in hits) and _inside_room(sim, eye):
            T = look_at(eye, target + rng.normal(0, 0.05, 3))
            span = [np.array([x, y, 0.05]), np.array([x, y, person.height + 0.5 if not lying else 0.9]), np.array([head[0], head[1], 0.7])]
            if all(_in_view(T, p) for p in span):
                return T
    return None


def _inside_room(sim: SimWorld, eye: np.ndarray) -> bool:
    for r in sim.world.geometry.floorplan.rooms.values():
        if r.min[0] + 0.2 < eye[0] < r.max[0] - 0.2 and r.min[1] + 0.2 < eye[1] < r.max[1] - 0.2:
            hit = sim.pc.rayTest([eye[0], eye[1], 2.3], [eye[0], eye[1], 0.05])[0]
            return hit[0] < 0 or hit[0] == sim.house
    return False


def _in_view(T: np.ndarray, p: np.ndarray, margin: int = 12) -> bool:
    q = np.linalg.inv(T) @ np.append(p, 1.0)
    if q[2] <= 0.1:
        return False
    K = HEAD_CAMERA
    u, v = K.fx * q[0] / q[2] + K.cx, K.fy * q[1] / q[2] + K.cy
    return margin <= u < K.width - margin and margin <= v < K.height - margin


def _room_of(sim: SimWorld, p: np.ndarray) -> str | None:
    for name, r in sim.world.geometry.floorplan.rooms.items():
        if r.min[0] < p[0] < r.max[0] and r.min[1] < p[1] < r.max[1]:
            return name
    return None
