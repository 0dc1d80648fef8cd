"""The default detector's size check on synthetic depth: a spoon, fork and knife (homebot's utensil
shape: a handle and a head, one steel colour, 17/18/20 cm long) lying on a flat basin floor are
measured from a depth image the way the head camera sees into the sink, each is told from the
other two, and the decoding gives a place the network scored as "some cutlery" to the class the
depth says, with the utensil's own pixels as its box. No renderer, no torch: rays against planes."""

from __future__ import annotations

import math

import numpy as np
import pytest

from robots.hal import CameraIntrinsics, RGBDImage
from skills.perception.detectors.centernet import decode_centernet, decode_checked
from skills.perception.detectors.sizecheck import (
    bare_surface,
    likelihood,
    measure,
    profile_likelihood,
    reweigh,
    usable,
)

K = CameraIntrinsics.from_fov(640, 480, 1.047)
FLOOR = 0.72  # the sink basin's floor height (m)
UTENSILS = {"spoon": (0.17, 0.035, 0.012), "fork": (0.18, 0.03, 0.012), "knife": (0.20, 0.02, 0.012)}
SIZES = np.array([[0.17, 0.035, 0.006], [0.18, 0.03, 0.006], [0.2, 0.02, 0.006], [0.15, 0.06, 0.2]])  # + crisps
NAMES = ["spoon", "fork", "knife", "crisps"]


def _look_at(eye: np.ndarray, target: np.ndarray) -> np.ndarray:
    z = (target - eye) / np.linalg.norm(target - eye)
    x = np.cross(z, [0.0, 0.0, 1.0])
    x /= np.linalg.norm(x)
    T = np.eye(4)
    T[:3, 0], T[:3, 1], T[:3, 2], T[:3, 3] = x, np.cross(z, x), z, eye
    return T


def _scene(label: str, yaw: float, centre=(0.0, 0.0), noise: float = 0.0008, seed: int = 0,
           seen: tuple[float, float] = (-1.0, 1.0)) -> RGBDImage:
    """Depth of one utensil (sim/objects.py's parts: handle 0.7 L x 0.6 W, head 0.3 L x W, half the
    bounding box tall) on the floor, from 1.33 m high and 0.55 m back, looking down at it; ``seen``:
    the stretch along it (m from its middle, the head towards +) that the sink's rim leaves in view."""
    L, W, H = UTENSILS[label]
    h = H / 2
    eye = np.array([centre[0] - 0.55, centre[1], 1.33])
    T = _look_at(eye, np.array([centre[0], centre[1], FLOOR]))
    v, u = np.mgrid[0:480, 0:640].astype(float)
    rays = np.stack([(u - K.cx) / K.fx, (v - K.cy) / K.fy, np.ones_like(u)], -1) @ T[:3, :3].T  # map frame, z = 1 optical
    depth = (FLOOR - eye[2]) / rays[..., 2]  # optical depth to the floor
    t_top = (FLOOR + h - eye[2]) / rays[..., 2]
    px, py = eye[0] + t_top * rays[..., 0] - centre[0], eye[1] + t_top * rays[..., 1] - centre[1]
    a = math.cos(yaw) * px + math.sin(yaw) * py  # along the utensil
    b = -math.sin(yaw) * px + math.cos(yaw) * py
    head = 0.3 * L
    on = ((a >= -L / 2) & (a < L / 2 - head) & (np.abs(b) <= 0.3 * W)) | ((a >= L / 2 - head) & (a <= L / 2) & (np.abs(b) <= W / 2))
    on &= (a >= seen[0]) & (a <= seen[1])
    depth = np.where(on, t_top, depth).astype(np.float32)
    depth += np.random.default_rng(seed).normal(0, noise, depth.shape).astype(np.float32)
    return RGBDImage(np.full((480, 640, 3), 128, np.uint8), depth, K, T), on


def _box(mask: np.ndarray) -> tuple[float, float, float, float]:
    ys, xs = np.nonzero(mask)
    return float(xs.min()), float(ys.min()), float(xs.max() + 1), float(ys.max() + 1)


@pytest.mark.parametrize("label", list(UTENSILS))
@pytest.mark.parametrize("yaw", [0.4, 1.9])
def test_a_utensil_is_measured_and_told_from_the_other_two(label: str, yaw: float) -> None:
    image, on = _scene(label, yaw, seed=int(10 * yaw))
    truth = _box(on)
    m = measure(image, truth)
    L, W, H = UTENSILS[label]
    assert m is not None
    assert m.height == pytest.approx(H / 2, abs=0.004)
    assert m.length == pytest.approx(L, abs=0.01) and m.width == pytest.approx(W, abs=0.005)
    assert np.allclose(m.box, truth, atol=3)  # the measured pixels are the utensil's
    likes = [likelihood(m, tuple(g)) for g in SIZES]
    assert NAMES[int(np.argmax(likes))] == label
    assert likes[3] < 1e-3  # a 20 cm tall box is ruled out by the height alone


# sim.dataset.class_profile: (handle length, width), (head length, width)
PARTS = {n: [(0.7 * L, 0.6 * W), (0.3 * L, W)] for n, (L, W, _) in UTENSILS.items()}


@pytest.mark.parametrize("label", list(UTENSILS))
@pytest.mark.parametrize("part", ["handle", "head"])
def test_a_half_hidden_utensil_is_told_by_its_width_profile(label: str, part: str) -> None:
    """The sink's rim hides one end: only 11 cm of the handle in view, or the head and 4 cm of the
    handle. The overall size no longer tells (a spoon's handle is as wide as a knife's head); the
    width slice by slice does, and how long each width goes on (a knife's head is 6 cm long)."""
    L = UTENSILS[label][0]
    head_start = L / 2 - 0.3 * L
    seen = (head_start - 0.115, head_start - 0.005) if part == "handle" else (head_start - 0.04, 1.0)
    image, on = _scene(label, 1.1, seed=7, seen=seen)
    m = measure(image, _box(on))
    assert m is not None and len(m.profile) >= 5
    likes = {n: likelihood(m, tuple(SIZES[NAMES.index(n)]), PARTS[n]) for n in UTENSILS}
    assert max(likes, key=likes.get) == label, likes
    assert sorted(likes.values())[-2] < 0.5 * likes[label]


def test_a_profile_wider_than_every_part_or_longer_than_a_head_is_unlikely() -> None:
    spoon, knife = PARTS["spoon"], PARTS["knife"]
    handle = (0.0,) + (0.92 * 0.021,) * 10 + (0.0,)  # ten slices as wide as a spoon's handle (+ the two end slices)
    assert profile_likelihood(handle, spoon) > 0.9
    assert profile_likelihood(handle, knife) < 0.1 * profile_likelihood(handle, spoon)  # a knife's head is 6 cm long
    assert profile_likelihood((0.0, 0.01, 0.0), spoon) == 1.0  # too short to say anything


def test_decoding_gives_a_place_scored_as_some_cutlery_to_the_class_the_depth_says() -> None:
    image, on = _scene("knife", 0.8, seed=3)
    x0, y0, x1, y1 = _box(on)
    maps = np.zeros((len(NAMES) + 4, 60, 80), np.float32)
    cy, cx = int((y0 + y1) / 2 / 8), int((x0 + x1) / 2 / 8)  # stride 4 on the half-size frame: 8 px
    maps[0, cy, cx], maps[1, cy, cx], maps[2, cy, cx] = 0.30, 0.35, 0.05  # the network's guess: a fork, maybe a spoon
    maps[4, cy, cx], maps[5, cy, cx] = math.log(4.0), math.log(4.0)  # a loose 32 x 32 px box
    plain = decode_centernet(maps, NAMES, 4, 0.2, scale=(2.0, 2.0))
    assert plain[0][0] == "fork"
    checked = decode_checked(maps, NAMES, SIZES, image, 4, 0.2, scale=(2.0, 2.0), siblings=[np.array([0, 1, 2])])
    label, score, box = checked[0]
    assert label == "knife"
    assert score == pytest.approx(1 - 0.70 * 0.65 * 0.95, abs=0.01)  # the chance it is one of the three
    assert np.allclose(box, (x0, y0, x1, y1), atol=3)
    assert all(s < 0.2 * score for lab, s, _ in checked[1:] if lab in ("spoon", "fork"))


def test_equal_likelihoods_keep_the_network_scores_and_a_ruled_out_class_hands_on_its_score() -> None:
    heat = np.array([0.5, 0.2, 0.1, 0.0])
    same = reweigh(heat, np.ones(4))
    assert same is not None and np.allclose(same, heat, atol=0.01)
    banana_or_crisps = np.array([0.28, 0.44, 0.02])  # banana, crisps, lemon
    out = reweigh(banana_or_crisps, np.array([0.9, 1e-4, 0.05]))
    assert out is not None and out[0] == pytest.approx(0.44) and out[1] < 0.01
    assert reweigh(heat, np.full(4, 1e-6)) is None  # nothing fits: no information


def test_without_depth_or_pose_the_check_stands_aside() -> None:
    image, _ = _scene("fork", 0.3)
    assert usable(image)
    assert not usable(RGBDImage(image.rgb, np.full((480, 640), np.nan, np.float32), K, image.pose))
    assert not usable(RGBDImage(image.rgb, image.depth, K, np.eye(4)))  # a bare PNG's pose


def _box_at_wall() -> tuple[RGBDImage, np.ndarray]:
    """A 5 x 15 x 20 cm box on a counter top 0.90 m high, 1 cm in front of the wall at its back."""
    top, wall = 0.90, 0.60  # counter top height; the wall's x (the counter's back edge)
    lo, hi = np.array([wall - 0.06, -0.075, top]), np.array([wall - 0.01, 0.075, top + 0.20])  # 5 x 15 x 20 cm
    eye = np.array([-0.15, -0.25, 1.02])
    T = _look_at(eye, np.array([wall - 0.03, 0.0, top + 0.08]))
    v, u = np.mgrid[0:480, 0:640].astype(float)
    d = np.stack([(u - K.cx) / K.fx, (v - K.cy) / K.fy, np.ones_like(u)], -1) @ T[:3, :3].T
    with np.errstate(divide="ignore", invalid="ignore"):
        t_wall = np.where(d[..., 0] > 0, (wall - eye[0]) / d[..., 0], np.inf)
        t_top = np.where(d[..., 2] < 0, (top - eye[2]) / d[..., 2], np.inf)
        t_top = np.where(eye[0] + t_top * d[..., 0] <= wall, t_top, np.inf)
        t0, t1 = (lo - eye) / d, (hi - eye) / d
        near, far = np.minimum(t0, t1).max(-1), np.maximum(t0, t1).min(-1)
    t_box = np.where((near <= far) & (near > 0), near, np.inf)
    depth = np.minimum(np.minimum(t_wall, t_top), t_box).astype(np.float32)  # optical z: the ray's z component is 1
    depth += np.random.default_rng(5).normal(0, 0.0008, depth.shape).astype(np.float32)
    on = np.isfinite(t_box) & (t_box <= np.minimum(t_wall, t_top))
    return RGBDImage(np.full((480, 640, 3), 128, np.uint8), depth, K, T), on


def test_a_box_standing_against_the_wall_behind_a_counter_is_measured_over_the_counter_only() -> None:
    """A 20 cm tall box 1 cm in front of the wall at a counter's back: its side face runs into the
    wall without a depth jump, so what stands above the counter reaches past the region looked at;
    only what stands over the counter (nearer than its far edge) is the box."""
    image, on = _box_at_wall()
    m = measure(image, _box(on))
    assert m is not None
    assert m.height == pytest.approx(0.20, abs=0.01)
    assert m.length < 0.17  # the box's own faces, not the wall beside it


def test_a_plate_seen_in_part_is_still_a_plate_and_not_the_bowl_beside_it() -> None:
    """A plate half behind a bowl (measured on seed 149's kitchen table: 2.3 cm tall, 21.6 x 11.2 cm
    of footprint): a squat thing seen in part looks narrower than it is, a long thin one does not."""
    from skills.perception.detectors.sizecheck import Measurement

    m = Measurement(height=0.023, length=0.216, width=0.112, box=(0, 0, 70, 35), points=900)
    plate, bowl = likelihood(m, (0.24, 0.24, 0.02)), likelihood(m, (0.16, 0.16, 0.06))
    assert plate > 5 * bowl
    knife_piece = Measurement(height=0.006, length=0.08, width=0.008, box=(0, 0, 30, 10), points=200)
    assert likelihood(knife_piece, (0.2, 0.02, 0.006)) < 0.1  # a utensil's stretch keeps its width


def test_a_spoon_filling_its_box_is_measured_from_the_floor_it_lies_on() -> None:
    """The network's box inside a spoon's head and handle (seed 168's sink): the spoon, 6 mm off the
    basin's floor, is most of what the box holds; the support is still the floor, not its top."""
    image, on = _scene("spoon", 1.4, seed=11, seen=(0.02, 1.0))  # its head, the handle under the rim
    x0, y0, x1, y1 = _box(on)
    inner = (x0 + 0.1 * (x1 - x0), y0 + 0.1 * (y1 - y0), x1 - 0.1 * (x1 - x0), y1 - 0.1 * (y1 - y0))
    m = measure(image, inner)  # with the median of the floor's 2 cm as the support: no measurement
    assert m is not None and m.height == pytest.approx(0.006, abs=0.003)


def test_a_standing_class_boxed_on_a_bare_surface_is_dropped() -> None:
    """The sink's white counter top shows a specular highlight the network took for a milk carton:
    the depth there is one plane running on past the box, so nothing stands there. A box standing
    against a wall (flat face, no jump into the wall at its side) is still a thing."""
    floor, _ = _scene("fork", 0.3, seed=2)  # the basin floor; the fork in the image's middle
    bare = (40.0, 330.0, 90.0, 400.0)
    assert bare_surface(floor, bare)
    image, on = _box_at_wall()
    assert not bare_surface(image, _box(on))
    maps = np.zeros((len(NAMES) + 4, 60, 80), np.float32)
    cy, cx = int((bare[1] + bare[3]) / 2 / 8), int((bare[0] + bare[2]) / 2 / 8)
    maps[3, cy, cx] = 0.4  # "crisps" on the bare floor
    maps[4, cy, cx], maps[5, cy, cx] = math.log(50 / 8), math.log(70 / 8)
    assert decode_centernet(maps, NAMES, 4, 0.2, scale=(2.0, 2.0))
    assert decode_checked(maps, NAMES, SIZES, floor, 4, 0.2, scale=(2.0, 2.0)) == []
