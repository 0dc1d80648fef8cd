"""The size check: the depth image says how big a detected thing is, the object library how big each class is.

An RGB detector cannot tell things apart that look alike at the camera's resolution and differ in
size: homebot's spoon, fork and knife are the same steel shape 17, 18 and 20 cm long with 35, 30
and 20 mm wide heads (the learned detector took most of them for one another), and a banana lying
on a table is a yellow rounded bar like the 20 cm tall crisps box (taken for it 14 times in 20).
The head camera is an RGB-D camera, so each candidate box is measured (after the paper's 3.1.2,
which crops the depth image with the box too): the box's depth pixels go to the ``map`` frame
(gravity is ``z``), the support is the lowest horizontal level well represented in the bottom of
the box, the object is the connected part of the pixels standing above it (cut at depth jumps) that
covers the box's centre, and its height above the support and, for flat things (the whole top in
view), the length and width of its footprint (PCA) are compared with each class's geometry. The
detector's class scores at the box's cell are then re-weighted by that likelihood: the score of
classes the measurement rules out goes to the ones it allows, in proportion to the detector's own
scores, so it only chooses among what the network already saw there. Nothing changes without a
measurement (no depth, no pose, no support in view, nothing above it).

The measured component's tight pixel box also replaces a flat object's detected box: thin things
lying down are where a stride-4 box regression is loosest, and their pixels are exactly the ones
standing a few millimetres off the support.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import cv2
import numpy as np

from robots.hal import RGBDImage

MIN_ABOVE = 0.004  # m: a pixel this far above the support belongs to something standing on it (depth noise ~1 mm at 0.8 m)
FLAT = 0.03  # m: a thing this flat is boxed by its measured pixels (its box the loosest the network makes)
LOW = 0.05  # m: things up to this tall show their whole footprint from the head camera's height
LENGTH_BIAS, WIDTH_BIAS = 0.985, 0.92  # measured / true footprint (percentile extents; edge pixels within 4 mm lost)
BIN = 0.01  # m: a flat thing's width profile is measured in slices this long


@dataclass(frozen=True)
class Measurement:
    """What the depth image says about the thing in a box (metres; ``box`` in pixels)."""

    height: float
    length: float
    width: float
    box: tuple[float, float, float, float]
    points: int
    profile: tuple[float, ...] = ()
    """A flat thing's width (m) in each :data:`BIN` along its length, end to end: where a utensil's
    head is (wider) and where its handle (narrower)."""


def usable(image: RGBDImage) -> bool:
    """A capture with depth and a camera pose in a gravity-aligned frame (not the identity of a bare PNG)."""
    d = image.depth
    return (d is not None and d.shape == image.rgb.shape[:2] and image.pose is not None
            and not np.allclose(image.pose, np.eye(4)) and bool(np.isfinite(d[::16, ::16]).any()))


def measure(image: RGBDImage, box: tuple[float, float, float, float], margin: float = 0.2,
            max_points: int = 6000) -> Measurement | None:
    """Height above the support, footprint length and width, and the tight box of the object in ``box``.

    A flat thing whose measured part reaches the edge of the region looked at (a box the network
    put on one end of a knife) is measured again over its whole extent."""
    m, cut = _measure(image, box, margin, max_points)
    if m is not None and cut and m.height > FLAT:
        # what stands there reaches past the region looked at: a box standing against the wall behind
        # a counter (its side face runs into the wall without a depth jump), or something bigger.
        # Only what stands over the support counts then: nothing beyond its far edge.
        m, cut = _measure(image, box, margin, max_points, over_support=True)
        if m is None or cut:
            return None
    if m is not None and cut and m.height <= FLAT:
        x0, y0, x1, y1 = m.box
        pad = 0.5 * max(x1 - x0, y1 - y0) + 8
        again, _ = _measure(image, (x0 - pad, y0 - pad, x1 + pad, y1 + pad), 0.0, 2 * max_points, centre=m.box, cover=0.0)
        if again is not None and again.height <= FLAT:
            return again
    return m


def _measure(image: RGBDImage, box: tuple[float, float, float, float], margin: float, max_points: int,
             centre: tuple[float, float, float, float] | None = None, cover: float = 0.08,
             over_support: bool = False) -> tuple[Measurement | None, bool]:
    depth, K, T = image.depth, image.intrinsics, image.pose
    H, W = depth.shape
    x0, y0, x1, y1 = box
    bw, bh = x1 - x0, y1 - y0
    if bw < 2 or bh < 2:
        return None, False
    ex0, ey0 = int(max(0, x0 - margin * bw)), int(max(0, y0 - margin * bh))
    ex1, ey1 = int(min(W, math.ceil(x1 + margin * bw))), int(min(H, math.ceil(y1 + margin * bh)))
    step = max(1, math.ceil(math.sqrt((ex1 - ex0) * (ey1 - ey0) / max_points)))
    z = depth[ey0:ey1:step, ex0:ex1:step]
    gh, gw = z.shape
    if gh < 3 or gw < 3:
        return None, False
    us = (ex0 + step * np.arange(gw, dtype=np.float32))[None, :]
    vs = (ey0 + step * np.arange(gh, dtype=np.float32))[:, None]
    ok = np.isfinite(z) & (z > 0)
    if ok.sum() < 30:
        return None, False
    zz = np.where(ok, z, 0.0).astype(np.float32)
    R, t = T[:3, :3], T[:3, 3]
    # height in the map frame of every pixel: row 2 of R applied to the optical-frame point
    xc, yc = (us - K.cx) / K.fx * zz, (vs - K.cy) / K.fy * zz
    hz = R[2, 0] * xc + R[2, 1] * yc + R[2, 2] * zz + t[2]
    mid = ok[int(0.25 * gh):max(int(0.25 * gh) + 1, int(0.75 * gh)), int(0.25 * gw):max(int(0.25 * gw) + 1, int(0.75 * gw))]
    middle = hz[int(0.25 * gh):max(int(0.25 * gh) + 1, int(0.75 * gh)), int(0.25 * gw):max(int(0.25 * gw) + 1, int(0.75 * gw))][mid]
    support = _support(hz[ok], float(np.median(middle)) if len(middle) else float(np.median(hz[ok])))
    if support is None:
        return None, False
    above = ok & (hz > support + MIN_ABOVE) & (hz < support + 0.6)
    if over_support:
        # horizontal distance from the camera along its heading; the support's far edge (a counter's
        # back, against the wall) bounds what can stand on it
        fx, fy = R[0, 2], R[1, 2]
        norm = math.hypot(fx, fy)
        if norm < 0.1:
            return None, False  # looking straight down: no far edge to speak of
        ahead = ((R[0, 0] * fx + R[1, 0] * fy) * xc + (R[0, 1] * fx + R[1, 1] * fy) * yc
                 + (R[0, 2] * fx + R[1, 2] * fy) * zz) / norm
        side = ((R[0, 0] * fy - R[1, 0] * fx) * xc + (R[0, 1] * fy - R[1, 1] * fx) * yc
                + (R[0, 2] * fy - R[1, 2] * fx) * zz) / norm
        level = ok & (np.abs(hz - support) < 0.006)
        if level.sum() < 15:
            return None, False
        hs, ha = _far_edge(side[level], ahead[level])
        above &= ahead < np.interp(side, hs, ha) - 0.01
    # cut the mask where the depth jumps (a shelf's edge, the sink's rim in front of the basin)
    jump = 0.01 + 0.01 * zz
    edge = np.zeros_like(above)
    edge[:, :-1] |= np.abs(np.diff(zz, axis=1)) > jump[:, :-1]
    edge[:-1, :] |= np.abs(np.diff(zz, axis=0)) > jump[:-1, :]
    mask = (above & ~edge).astype(np.uint8)
    if step == 1:  # close one-pixel gaps (a knife's 6 mm handle is 4 pixels wide at 0.8 m, its depth noisy)
        mask = cv2.morphologyEx(mask, cv2.MORPH_CLOSE, np.ones((3, 3), np.uint8)) & (ok & ~edge).astype(np.uint8)
    n, labels = cv2.connectedComponents(mask, connectivity=8)
    if n <= 1:
        return None, False
    # the component covering most of the box's central part (or of ``centre``) is the object
    if centre is None:
        cx0, cy0, cx1, cy1 = x0 + 0.25 * bw, y0 + 0.25 * bh, x1 - 0.25 * bw, y1 - 0.25 * bh
    else:
        cx0, cy0, cx1, cy1 = centre
    cu0, cu1 = int((cx0 - ex0) / step), int(math.ceil((cx1 - ex0) / step))
    cv0, cv1 = int((cy0 - ey0) / step), int(math.ceil((cy1 - ey0) / step))
    centre = labels[max(0, cv0):max(cv0 + 1, cv1), max(0, cu0):max(cu0 + 1, cu1)]
    counts = np.bincount(centre.ravel(), minlength=n)
    counts[0] = 0
    k = int(np.argmax(counts))
    if counts[k] < 4:
        return None, False
    comp = labels == k
    if comp.sum() < 8 or comp.sum() * step * step < cover * bw * bh:
        return None, False  # a speck, not the thing the box is on (a postcard is below MIN_ABOVE)
    hv = hz[comp]
    height = float(np.percentile(hv, 97) - support)
    px = R[0, 0] * xc + R[0, 1] * yc + R[0, 2] * zz
    py = R[1, 0] * xc + R[1, 1] * yc + R[1, 2] * zz
    xy = np.stack([px[comp], py[comp]], 1)
    xy -= xy.mean(0)
    _, vec = np.linalg.eigh(np.cov(xy.T) + 1e-12 * np.eye(2))
    a, b = xy @ vec[:, 1], xy @ vec[:, 0]
    a1, a99 = np.percentile(a, (1, 99))
    b2, b98 = np.percentile(b, (2, 98))
    length, width = float(a99 - a1), float(b98 - b2)
    profile: tuple[float, ...] = ()
    if height <= FLAT:
        k = np.floor((a - a1) / BIN).astype(np.int64)
        keep = (a >= a1) & (a <= a99)
        prof = []
        for i in range(int(k[keep].max(initial=-1)) + 1):
            bi = b[keep & (k == i)]
            prof.append(float(np.percentile(bi, 95) - np.percentile(bi, 5)) if len(bi) >= 6 else float("nan"))
        profile = tuple(prof)
    rows, cols = np.nonzero(comp)
    tight = (float(ex0 + step * cols.min()), float(ey0 + step * rows.min()),
             float(min(W, ex0 + step * (cols.max() + 1))), float(min(H, ey0 + step * (rows.max() + 1))))
    cut = bool(rows.min() == 0 and ey0 > 0 or cols.min() == 0 and ex0 > 0
               or rows.max() == gh - 1 and ey1 < H or cols.max() == gw - 1 and ex1 < W)
    return Measurement(height, length, width, tight, int(comp.sum()), profile), cut


def bare_surface(image: RGBDImage, box: tuple[float, float, float, float], max_points: int = 1500) -> bool:
    """True when the box shows no thing, only a bare surface: the depth of its middle is one plane
    (a counter top, a wall), and that plane runs on past a side of the box without a depth jump.

    The sink's white counter top beside its basin carries a bright specular highlight the network
    takes for a milk carton (scores 0.3-0.4, about ten times in 200 frames), and the measurement,
    finding nothing standing above the support, says nothing. A thing standing there ends in a
    depth jump at its sides (a sponge's flat top drops 4 cm to the table), and a bottle is curved;
    only the surface itself is flat and goes on. Asked only of standing classes (a postcard is
    part of the table's plane to the depth camera)."""
    depth, K, T = image.depth, image.intrinsics, image.pose
    H, W = depth.shape
    x0, y0, x1, y1 = box
    bw, bh = x1 - x0, y1 - y0
    v0, v1 = int(max(0, y0 + 0.25 * bh)), int(min(H, y1 - 0.25 * bh))
    if bw < 6 or v1 - v0 < 3:
        return False
    step = max(1, math.ceil(math.sqrt(1.6 * bw * (v1 - v0) / max_points)))

    def points(u0: float, u1: float) -> np.ndarray:
        a, b = int(max(0, u0)), int(min(W, u1))
        if b - a < 2:
            return np.zeros((0, 3))
        z = depth[v0:v1:step, a:b:step]
        vs, us = np.mgrid[v0:v1:step, a:b:step]
        ok = np.isfinite(z) & (z > 0)
        zz = z[ok]
        q = np.stack([(us[ok] - K.cx) / K.fx * zz, (vs[ok] - K.cy) / K.fy * zz, zz], 1)
        return q @ T[:3, :3].T + T[:3, 3]

    inner = points(x0 + 0.2 * bw, x1 - 0.2 * bw)
    if len(inner) < 20:
        return False
    c = inner.mean(0)
    n = np.linalg.svd(inner - c, full_matrices=False)[2][2]
    if float(np.median(np.abs((inner - c) @ n))) > 0.004:
        return False  # not a plane: something with a shape of its own
    sides = [q for q in (points(x0 - 0.3 * bw, x0 - 0.05 * bw), points(x1 + 0.05 * bw, x1 + 0.3 * bw)) if len(q) >= 10]
    return any(float(np.mean(np.abs((q - c) @ n) < 0.015)) > 0.8 for q in sides)


def _far_edge(side: np.ndarray, ahead: np.ndarray, slot: float = 0.02) -> tuple[np.ndarray, np.ndarray]:
    """The support's far edge across the view, as the vertices ``(side, ahead)`` (camera-heading
    coordinates, m) of the upper hull of the farthest support point in each 2 cm slot: a straight back
    edge seen at a slant stays straight, and the slots where the object hides the support's back
    (their farthest point is in front of it) fall under the hull that spans them."""
    k = np.floor((side - side.min()) / slot).astype(np.int64)
    order = np.lexsort((ahead, k))
    last = np.append(np.nonzero(np.diff(k[order]))[0], len(order) - 1)
    hull: list[tuple[float, float]] = []
    for p in zip(side[order][last].tolist(), ahead[order][last].tolist(), strict=True):
        while len(hull) >= 2 and ((hull[-1][0] - hull[-2][0]) * (p[1] - hull[-2][1])
                                  - (hull[-1][1] - hull[-2][1]) * (p[0] - hull[-2][0])) >= 0:
            hull.pop()
        hull.append(p)
    h = np.array(hull)
    return h[:, 0], h[:, 1]


def _support(heights: np.ndarray, middle: float) -> float | None:
    """The surface the thing stands on: of the height levels (1 cm bins) holding a sixth of the pixels
    around and in the box, the lowest one up to 25 cm below ``middle`` (the median height of the
    box's central part) -- not the rim of a sink in front of its basin, not the floor seen past a
    table's edge, nor the top of the thing itself."""
    if len(heights) < 15:
        return None
    lo = float(heights.min())
    bins = np.floor((heights - lo) / 0.01).astype(np.int64)
    counts = np.bincount(bins)
    pair = counts + np.append(counts[1:], 0)  # a level straddling two bins
    for i in np.nonzero(pair >= len(heights) / 6)[0]:
        level = _lowest_level(heights[(bins == i) | (bins == i + 1)])
        if middle - 0.25 <= level <= middle + 0.005:
            return level
    return None


def _lowest_level(h: np.ndarray) -> float:
    """The lowest dense 2 mm level of heights within 2 cm: a spoon lying in the basin fills most of a
    box and stands 6-8 mm off the floor, in the same 2 cm as the floor, so their median is the
    spoon's top, not what it lies on."""
    lo = float(h.min())
    fine = np.floor((h - lo) / 0.002).astype(np.int64)
    counts = np.bincount(fine)
    dense = np.nonzero(counts >= max(3, 0.15 * len(h)))[0]
    if not len(dense):
        return float(np.median(h))
    j = int(dense[0])
    return float(np.median(h[(fine >= j - 1) & (fine <= j + 1)]))


def likelihood(m: Measurement, size: tuple[float, float, float], parts: list[tuple[float, float]] | None = None) -> float:
    """How well a measurement fits a class of footprint ``size[0] x size[1]`` (length >= width) and
    height ``size[2]``. Height always; the footprint only for low things, whose whole top is in view.
    Each is one-sided: part of a thing can be hidden (the rim of the sink covers a knife's end, the
    top of a bottle leaves the image), so a measure may fall short of the model's far more easily
    than exceed it."""
    length, width, height = size
    like = _side(m.height - height, 0.005 + 0.06 * height, 0.006 + 0.15 * height)
    if m.height <= LOW:  # the whole of a low thing is in view: no class is smaller than what is seen of it
        diagonal = math.hypot(length, width)
        like *= _side(m.length - 1.1 * diagonal, 0.005 + 0.05 * diagonal, math.inf)
    if height <= LOW and m.height <= LOW:
        like *= _side(m.length - LENGTH_BIAS * length, 0.002 + 0.005 * length, 0.01 + 0.3 * length)
        # a long thin thing seen whole (its full length) is as wide as it is; seen in part, it may be
        # narrower (the rim hides a corner); a squat thing seen in part (a plate half behind a bowl,
        # its near rim below the 4 mm cut) can look far narrower than it is
        thin = length >= 3 * width
        whole = thin and m.length >= 0.9 * LENGTH_BIAS * length
        below = 0.001 + 0.03 * width if whole else (0.004 + 0.1 * width if thin else 0.004 + 0.3 * width)
        like *= _side(m.width - WIDTH_BIAS * width, 0.001 + 0.02 * width, below)
        if parts and m.profile:
            like *= profile_likelihood(m.profile, parts)
    return max(like, 1e-9)


PROFILE_SIGMA = 0.0015  # m: a slice's measured width scatters about 1 mm (depth edges at 0.8 m, 1.4 mm pixels)


def profile_likelihood(profile: tuple[float, ...], parts: list[tuple[float, float]]) -> float:
    """How well a flat thing's width profile (:attr:`Measurement.profile`) fits a class made of
    ``parts`` along its length (``(length, width)``: a utensil's handle and head). Spoon, fork and
    knife share one shape in three sizes: handles 21, 18 and 12 mm wide, heads 35, 30 and 20 mm, so
    even a utensil the sink's rim half hides shows which it is: every slice seen must be as wide as
    one of the class's parts, and no part can be seen longer than it is. The end slices (cut short)
    are left out; a slice is capped at three sigmas (one across the step from handle to head)."""
    w = np.array([x for x in profile[1:-1] if math.isfinite(x)])
    if len(w) < 3:
        return 1.0
    targets = WIDTH_BIAS * np.array([p[1] for p in parts])
    r = np.abs(w[:, None] - targets[None, :])
    nearest = np.argmin(r, axis=1)
    cost = float(np.mean(np.minimum((r.min(axis=1) / PROFILE_SIGMA) ** 2, 9.0)))
    for j, (length, _) in enumerate(parts):
        over = max(0.0, float(np.sum(nearest == j)) * BIN - length - BIN)
        cost += (over / 0.01) ** 2
    return math.exp(-0.5 * PROFILE_EFFECTIVE * cost)


PROFILE_EFFECTIVE = 4.0
"""Independent slices a profile is worth: neighbouring slices share their depth noise and edges."""


def _side(d: float, above: float, below: float) -> float:
    """A Gaussian with one width above zero and another below (``inf``: no penalty on that side)."""
    sigma = above if d > 0 else below
    return 1.0 if math.isinf(sigma) else math.exp(-0.5 * (d / sigma) ** 2)


PRIOR = 0.01
"""Share of the best score of its size siblings a class gets before the measurement is weighed in:
a class the network barely scored (a knife whose end the sink's rim hides, taken for a fork) can
still win where the depth rules its siblings out; a class without siblings only wins where the
network saw it."""


def reweigh(heat: np.ndarray, likes: np.ndarray, groups: list[np.ndarray] = ()) -> np.ndarray | None:
    """Class scores at one place given the size likelihoods. The place's score (how sure the network
    is that something is there) goes to the most probable class given the measurement (the
    network's scores as the prior, the measurement as the likelihood), the other classes keep their
    posterior's share of it: with every likelihood equal the scores are the network's own.

    The place's score is the network's best class score, or, when the winner has size siblings
    (``groups``: classes of one shape and colour, which only size tells apart), the chance that it
    is any of them: a network that cannot tell a spoon from a fork gives each a third, and the
    measurement says which. None when nothing fits (no information)."""
    best = float(heat.max())
    if best <= 0 or float(likes.max()) < 1e-3:
        return None
    prior = heat.astype(float).copy()
    for g in groups:
        prior[g] += PRIOR * float(heat[g].max())
    post = prior * likes
    winner = int(np.argmax(post))
    for g in groups:
        if winner in g:
            best = max(best, 1.0 - float(np.prod(1.0 - heat[g])))
    return best * post / float(post[winner])
