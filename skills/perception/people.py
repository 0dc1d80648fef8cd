"""People from one RGB-D frame (and the lidar's leg clusters): where, posture, gesture, looks.

The method, in the order it runs:

1. **Heads.** Skin-coloured pixels (HSV) grouped into blobs; a blob as wide as a head (11-34 cm
   at its depth) and not thin like a bare forearm is a head, its top part the head proper; the head centre is the mean of its
   surface points pushed back along the viewing ray by two thirds of the radius (the mean depth of
   a sphere's visible half).
2. **The body.** The image is cut into parts along depth steps and colour (chromaticity) edges;
   a part belongs to the person when nearly all of it lies inside a body-sized envelope around the
   head and it touches the head through a chain of parts that touch (a couch or a wall reaches far
   outside the envelope, so it is left out even where the person leans on it).
3. **Frame of the body.** Forward is where the face is (skin in front of hair), refined by the
   torso's shoulder line (the horizontal principal axis of the torso points); left is up x forward.
4. **Posture.** Lying when the head is below 0.8 m; otherwise sitting when the body below seat
   height (0.42 m) reaches more than 21 cm from the head's vertical (shins in front of a seat),
   standing when it stays under it (legs).
5. **Gesture** from the arm points in the body frame, at the body's scale: an arm whose top is far
   above the shoulder and near the head's side is raised; one above the shoulder but held out
   sideways with the forearm up is waving; one held out at shoulder height far to the side is
   pointing (left and right are the person's own).
6. **Looks** in the command language's words: shirt colour (median torso colour, nearest named
   colour by chromaticity and lightness), clothing (sleeves: skin or cloth on the forearms; legs in
   the shirt's colour: a coat or a dress; a white collar: a shirt; an open front: a jacket; else a
   sweater), height (top of the head when standing, else from the head's size), age group (child
   under 1.45 m, elderly with grey hair), gender (hair down to the shoulders), glasses (a dark band
   across the face, only judged when the face is seen).

The appearance signature (shirt and trouser chromaticity and lightness, height) recognises
someone met before (:mod:`skills.perception.reid`). Nothing here reads the world file or the
simulator: only the image, its depth, the camera pose and intrinsics.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import cv2
import numpy as np

from robots.hal import LaserScan, RGBDImage
from skills.perception.colours import colour_name
from skills.perception.models import Person

HEAD_WIDTH = (0.11, 0.34)
SMALL_HEAD_WIDTH = 0.08  # a round skin blob this wide is a head too (a child's, half under hair)
LYING_HEAD_Z = 0.8
CHILD_HEIGHT = 1.45
DARK_LEVEL = 45
"""A pixel without depth whose brightest channel is under this (of 255) is a dark surface the
structured light could not see (black clothes, shoes, glasses), not a hole in the scene."""


@dataclass
class _Frame:
    """The frame's cloud in ``map`` (H x W x 3, nan where no depth), colours and masks."""

    xyz: np.ndarray
    rgb: np.ndarray
    hsv: np.ndarray
    valid: np.ndarray
    cam: np.ndarray  # camera centre in map
    fx: float
    z: np.ndarray | None = None  # depth along the optical axis (nan where none)
    rays: np.ndarray | None = None  # H x W x 3: map-frame offset per metre of depth (R @ [u', v', 1])
    dark: np.ndarray | None = None  # no depth on a dark surface: the pattern was absorbed


@dataclass
class PersonParts:
    """What the body analysis found, kept for tests and debugging."""

    head: np.ndarray
    radius: float
    mask: np.ndarray
    forward: np.ndarray
    features: dict = field(default_factory=dict)


def _cloud(image: RGBDImage) -> _Frame:
    K = image.intrinsics
    h, w = image.depth.shape
    z = image.depth.astype(np.float32)
    valid = np.isfinite(z) & (z > 0.15) & (z < 6.0)
    u = (np.arange(w, dtype=np.float32) - np.float32(K.cx)) / np.float32(K.fx)
    v = (np.arange(h, dtype=np.float32) - np.float32(K.cy)) / np.float32(K.fy)
    zz = np.where(valid, z, np.nan)
    pc = np.stack([u[None, :] * zz, v[:, None] * zz, zz], axis=-1)
    R, t = image.pose[:3, :3].astype(np.float32), image.pose[:3, 3].astype(np.float32)
    xyz = pc @ R.T + t
    hsv = cv2.cvtColor(image.rgb, cv2.COLOR_RGB2HSV)
    rays = np.stack(np.broadcast_arrays(u[None, :], v[:, None], np.float32(1.0)), axis=-1) @ R.T
    dark = ~valid & (cv2.max(cv2.max(image.rgb[..., 0], image.rgb[..., 1]), image.rgb[..., 2]) < DARK_LEVEL)
    return _Frame(xyz, image.rgb, hsv, valid, image.pose[:3, 3].astype(float), float(K.fx), zz, rays, dark)


def _half(image: RGBDImage) -> RGBDImage:
    """Every second pixel of every second row, with the intrinsics to match."""
    from robots.hal import CameraIntrinsics

    K = image.intrinsics
    k = CameraIntrinsics(K.fx / 2, K.fy / 2, (K.cx - 0.5) / 2, (K.cy - 0.5) / 2, K.width // 2, K.height // 2)
    return RGBDImage(np.ascontiguousarray(image.rgb[::2, ::2]), np.ascontiguousarray(image.depth[::2, ::2]), k, image.pose,
                     image.stamp, image.frame_id)


def skin_mask(hsv: np.ndarray) -> np.ndarray:
    """Skin tone: hue 8-40 degrees, saturation 0.22-0.55, not dark."""
    hh, s, v = hsv[..., 0], hsv[..., 1], hsv[..., 2]
    return (hh >= 4) & (hh <= 20) & (s >= 55) & (s <= 140) & (v >= 70)


def _parts(f: _Frame) -> np.ndarray:
    """Connected parts of the image separated by depth steps and colour edges (0 = edge/no depth)."""
    rgb = cv2.blur(f.rgb, (3, 3)).astype(np.float32)  # the camera's colour noise would cut dark parts up
    total = rgb.sum(axis=-1) + 30.0
    chroma = rgb[..., :2] / total[..., None]
    light = total / 3.0
    z = np.where(f.valid, np.linalg.norm(f.xyz - f.cam, axis=-1), np.nan)
    edge = ~f.valid
    for axis in (0, 1):
        dz = np.abs(np.diff(z, axis=axis))
        dc = np.abs(np.diff(chroma, axis=axis)).max(axis=-1)
        dl = np.abs(np.diff(light, axis=axis)) / (np.minimum(light[:-1] if axis == 0 else light[:, :-1],
                                                             light[1:] if axis == 0 else light[:, 1:]) + 10.0)
        zc = z[:-1] if axis == 0 else z[:, :-1]
        step = ~(dz < 0.02 + 0.03 * np.nan_to_num(zc, nan=0.0)) | (dc > 0.03) | (dl > 0.35)
        if axis == 0:
            edge[:-1] |= step
        else:
            edge[:, :-1] |= step
    n, labels = cv2.connectedComponents((~edge).astype(np.uint8), connectivity=4)
    return labels


def _adjacency(labels: np.ndarray, f: _Frame, reach: float = 4.0) -> set[tuple[int, int]]:
    """Pairs of parts that touch across an edge band at nearly the same range.

    Edge pixels take the label (and range) of the nearest part pixel within ``reach`` pixels
    (a labelled distance transform), so parts separated by a blurred colour edge a few pixels wide
    still meet; two parts touch where neighbouring pixels carry them at ranges within 12 cm.
    """
    rng = np.where(f.valid, np.linalg.norm(f.xyz - f.cam, axis=-1), np.nan).astype(np.float32)
    edge = (labels == 0).astype(np.uint8)
    dist, nearest = cv2.distanceTransformWithLabels(edge, cv2.DIST_L2, 3, labelType=cv2.DIST_LABEL_PIXEL)
    part_pixels = labels != 0
    lut_label = np.concatenate([[0], labels[part_pixels]])
    lut_range = np.concatenate([[np.nan], rng[part_pixels]]).astype(np.float32)
    filled = np.where(dist <= reach, lut_label[nearest], 0)
    z = np.where(dist <= reach, lut_range[nearest], np.nan)
    pairs: set[tuple[int, int]] = set()
    for a, b, za, zb in ((filled[:, :-1], filled[:, 1:], z[:, :-1], z[:, 1:]), (filled[:-1], filled[1:], z[:-1], z[1:])):
        ok = (a > 0) & (b > 0) & (a != b) & (np.abs(za - zb) < 0.12)
        if ok.any():
            for p, q in np.unique(np.stack([a[ok], b[ok]], axis=1), axis=0):
                pairs.add((int(p), int(q)))
                pairs.add((int(q), int(p)))
    return pairs


def find_heads(f: _Frame, min_pixels: int = 40) -> list[tuple[np.ndarray, float, np.ndarray]]:
    """(centre in map, radius, blob mask) of each head-sized skin blob, highest first."""
    skin = skin_mask(f.hsv) & f.valid
    n, lab, stats, _ = cv2.connectedComponentsWithStats(skin.astype(np.uint8), connectivity=8)
    heads = []
    for k in range(1, n):
        x, y, w, h, area = stats[k]
        if area < min_pixels:
            continue
        blob = lab == k
        pts = f.xyz[blob]
        rng = np.linalg.norm(pts - f.cam, axis=1)
        d = float(np.median(rng))
        width = w * d / f.fx
        if not (SMALL_HEAD_WIDTH <= width <= HEAD_WIDTH[1]):
            continue
        # a bare forearm is as long as a head is wide, but thin: the blob's second principal
        # extent (4 sigma) must be a head's, not an arm's. A child's head seen from the side
        # (lying, hair over half of it) is narrower than that, but round, where an arm is long
        q = pts - pts.mean(axis=0)
        ev = np.linalg.eigvalsh(q.T @ q / max(len(q), 1))
        second, first = 4.0 * math.sqrt(max(ev[1], 0.0)), 4.0 * math.sqrt(max(ev[2], 0.0))
        if second < 0.1 and not (second >= 0.07 and first < 1.6 * second):
            continue
        if width < HEAD_WIDTH[0] and first >= 1.6 * second:
            continue
        r = width / 2
        rows = np.arange(y, min(y + int(w * 1.0) + 1, y + h))  # the round top: one width of rows
        head = blob.copy()
        head[y + len(rows):] = False
        hp = f.xyz[head]
        if len(hp) < min_pixels // 2 or np.ptp(hp[:, 2]) < 0.5 * r:
            continue
        c = hp.mean(axis=0)
        ray = c - f.cam
        ray /= np.linalg.norm(ray)
        centre = c + ray * (2.0 / 3.0) * r
        if centre[2] < 0.3:
            continue
        heads.append((centre, r, blob))
    heads.sort(key=lambda t: -t[0][2])
    merged: list[tuple[np.ndarray, float, np.ndarray]] = []
    for h in heads:
        if all(np.linalg.norm(h[0] - m[0]) > 0.3 for m in merged):
            merged.append(h)
    return merged


class PeopleDetector:
    """People in RGB-D frames: ``detect(image, scan=None) -> list[Person]`` (positions in ``map``)."""

    def __init__(self, min_head_pixels: int = 40, camera: str = "head_rgbd") -> None:
        self.min_head_pixels = min_head_pixels
        self.camera = camera
        self.last_parts: list[PersonParts] = []
        self.last_frame: _Frame | None = None

    def detect(self, image: RGBDImage, scan: LaserScan | None = None) -> list[Person]:
        f = _cloud(_half(image))  # 320 x 240 is plenty for bodies and 4x cheaper
        self.last_frame = f
        heads = find_heads(f, max(8, self.min_head_pixels // 4))
        self.last_parts = []
        if not heads:
            return []
        labels = _parts(f)
        adjacency = _adjacency(labels, f)
        legs = leg_clusters(scan) if scan is not None else []
        people = []
        taken = np.zeros(f.valid.shape, bool)
        holes = cv2.connectedComponents(f.dark.astype(np.uint8), connectivity=8) if f.dark is not None and f.dark.any() else None
        for centre, r, blob in heads:
            if taken[blob].mean() > 0.5:  # skin on a body already found (a bare arm): not another person
                continue
            others = [c for c, _, _ in heads if c is not centre]
            parts = self._body(f, labels, adjacency, centre, r, blob, holes, others)
            taken |= parts.mask
            person = self._describe(f, parts, image.stamp)
            if legs and person.pose == "standing":
                near = [p for p in legs if math.dist(p, person.position[:2]) < 0.35]
                if near:
                    lx, ly = np.mean(near, axis=0)
                    person.position = [0.5 * (person.position[0] + lx), 0.5 * (person.position[1] + ly), person.position[2]]
            self.last_parts.append(parts)
            people.append(person)
        return people

    # -- the body ------------------------------------------------------------------------
    def _body(self, f: _Frame, labels: np.ndarray, adjacency: set, centre: np.ndarray, r: float, blob: np.ndarray,
              holes: tuple[int, np.ndarray] | None = None, others: list[np.ndarray] | None = None) -> PersonParts:
        h0 = float(np.clip(2 * r / 0.13, 1.0, 2.1))
        lying = centre[2] < LYING_HEAD_Z
        floor = centre[2] - 0.105
        if lying:
            mattress = _support_under(f, centre)
            if mattress is not None:
                # just above the mattress measured here (its top is 10-15 cm under the head's
                # centre): a fixed offset from the head cut the lower half of a torso's side away
                floor = float(np.clip(mattress + 0.012, centre[2] - 0.2, centre[2] - 0.06))

        def envelope(xyz: np.ndarray, dark: bool = False) -> np.ndarray:
            if lying:
                # the body lies on the mattress: keep above it, and a lying body is no thicker than
                # the torso (a headboard or a wall reaches higher); a dark part is no mattress, and
                # its stand-in depth (the head's) drops its side lower
                return (np.linalg.norm(xyz - centre, axis=-1) < 1.05 * h0) & (xyz[..., 2] < centre[2] + 0.16) & \
                       (xyz[..., 2] > (centre[2] - 0.25 if dark else floor))
            dxy = np.hypot(xyz[..., 0] - centre[0], xyz[..., 1] - centre[1])
            return (dxy < 0.55 * h0) & (xyz[..., 2] < centre[2] + 0.3 * h0) & (xyz[..., 2] > 0.03)

        share = 0.7 if lying else 0.85
        inside = envelope(f.xyz) & f.valid
        n = int(labels.max()) + 1
        total = np.bincount(labels.ravel(), minlength=n)
        within = np.bincount(labels.ravel(), weights=inside.ravel().astype(float), minlength=n)
        good = (within >= share * total) & (total >= 8)
        good[0] = False
        if others:
            # side by side on a couch, one person's envelope holds the next one: a part whose centre
            # is much nearer another head than this one's is that person's
            w = f.valid.ravel().astype(float)
            cnt = np.maximum(np.bincount(labels.ravel(), weights=w, minlength=n), 1.0)
            cx = np.bincount(labels.ravel(), weights=np.where(f.valid, f.xyz[..., 0], 0.0).ravel(), minlength=n) / cnt
            cy = np.bincount(labels.ravel(), weights=np.where(f.valid, f.xyz[..., 1], 0.0).ravel(), minlength=n) / cnt
            own = np.hypot(cx - centre[0], cy - centre[1])
            for o in others:
                good &= ~(np.hypot(cx - o[0], cy - o[1]) < 0.7 * own)
        seeds = set(np.unique(labels[blob]).tolist()) - {0}
        if lying:
            # a head resting on the mattress can share its part (the shadowed skin fades into the
            # sheet without a colour step): the parts touching the skin blob itself are its
            # neighbours too, not only those touching the (mattress-sized) part it is in
            ring = (cv2.dilate(blob.astype(np.uint8), np.ones((5, 5), np.uint8)) > 0) & ~blob
            seeds |= set(np.unique(labels[ring]).tolist()) - {0}
        # grow from the head's parts through touching parts that lie inside the envelope
        # a seed part that is not inside (the head touching a pillow of its colour) is not taken
        # whole: the skin blob stands for it, and growth still starts from it
        keep = {s for s in seeds if good[s]}
        nbrs: dict[int, list[int]] = {}
        for a, b in adjacency:
            nbrs.setdefault(a, []).append(b)

        def grow(frontier: list[int]) -> None:
            while frontier:
                a = frontier.pop()
                for b in nbrs.get(a, ()):
                    if b not in keep and b not in seeds and good[b]:
                        keep.add(b)
                        frontier.append(b)

        grow(list(seeds))
        mask = np.isin(labels, list(keep)) | blob
        mask &= f.valid
        if lying and int(mask.sum()) < 3 * int(blob.sum()):
            # nothing but the head: a shirt the colour of the sheet is one part with the bed. The
            # part touching the head is taken where it lies inside the (thin) lying envelope, and
            # what touches that is grown from as before (the trousers, the legs)
            near = {b for a in (seeds | keep) for b in nbrs.get(a, ())} | seeds
            # ... but not a headboard or a wall: those rise above a lying body
            above = np.bincount(labels.ravel(), weights=((f.xyz[..., 2] > centre[2] + 0.2) & f.valid).ravel().astype(float),
                                minlength=n)
            partial = [b for b in near if b not in keep and total[b] >= 8 and within[b] >= 0.25 * total[b]
                       and above[b] < 0.05 * total[b]]
            if partial:
                mask |= np.isin(labels, partial) & inside
                keep.update(partial)
                grow(list(partial))
                mask |= np.isin(labels, [k for k in keep if k not in partial]) & f.valid
        filled = 0
        if holes is not None and holes[0] > 1:
            mask, filled = self._dark_parts(f, labels, good, keep, seeds, grow, mask, holes, envelope, share)
        if not lying:
            mask = self._bridge(f, labels, good, keep, seeds, grow, mask)
        return PersonParts(centre, r, mask, np.zeros(3), {"h0": round(h0, 2), "mask_px": int(mask.sum()), "dark_px": filled})

    @staticmethod
    def _bridge(f: _Frame, labels: np.ndarray, good: np.ndarray, keep: set, seeds: set, grow, mask: np.ndarray,  # type: ignore[no-untyped-def]
                gap: int = 4, reach: float = 0.15) -> np.ndarray:
        """Parts inside the envelope that come within ``gap`` pixels and ``reach`` metres of the body
        without touching it: a raised arm far away is a few pixels wide and its join to the
        shoulder all edge pixels, so no chain of touching parts reaches it."""
        from scipy.spatial import cKDTree

        k = np.ones((2 * gap + 1, 2 * gap + 1), np.uint8)
        ring = (cv2.dilate(mask.astype(np.uint8), k) > 0) & ~mask
        cand = [int(p) for p in np.unique(labels[ring]) if p != 0 and good[p] and p not in keep and p not in seeds]
        if not cand:
            return mask
        body = f.xyz[mask & f.valid]
        if len(body) < 10:
            return mask
        tree = cKDTree(body[:: max(1, len(body) // 3000)])
        took = []
        for p in cand:
            near = ring & (labels == p)
            d, _ = tree.query(f.xyz[near], distance_upper_bound=reach)
            if np.isfinite(d).any():
                took.append(p)
        if not took:
            return mask
        keep.update(took)
        grow(took)
        return mask | (np.isin(labels, list(keep)) & f.valid)

    @staticmethod
    def _dark_parts(f: _Frame, labels: np.ndarray, good: np.ndarray, keep: set, seeds: set, grow, mask: np.ndarray,  # type: ignore[no-untyped-def]
                    holes: tuple[int, np.ndarray], envelope, share: float) -> tuple[np.ndarray, int]:
        """Black clothes return no depth: dark depth holes touching the body become body parts.

        A hole touching the body is given the depth of the nearest body pixel (a shirt or a pair of
        trousers is about as far as the skin and cloth around it), its points are made from that
        depth, and it is taken when its points lie inside the body's envelope, as a part with depth
        is; parts with depth touching a taken hole are grown from as before (a black shirt joins
        the head to the trousers). Taken pixels get their stand-in depth in the frame's cloud.
        """
        n_h, hole_lab = holes
        done: set[int] = set()
        filled = 0
        k5, k3 = np.ones((5, 5), np.uint8), np.ones((3, 3), np.uint8)
        for it in range(3):
            # two pixels of slack from the body grown with depth (the hole's rim may be an edge
            # pixel), one from a hole taken before (a stand's foot beside a dark shoe stays out)
            ring = cv2.dilate(mask.astype(np.uint8), k5 if it == 0 else k3) > 0
            cand = set(np.unique(hole_lab[ring]).tolist()) - {0} - done
            if not cand:
                break
            done |= cand
            sel = np.isin(hole_lab, list(cand))
            src = (~mask).astype(np.uint8)
            _, nearest = cv2.distanceTransformWithLabels(src, cv2.DIST_L2, 3, labelType=cv2.DIST_LABEL_PIXEL)
            lut = np.concatenate([[np.nan], f.z[mask]]).astype(np.float32)
            z = lut[nearest[sel]]
            xyz = f.cam.astype(np.float32) + f.rays[sel] * z[:, None]
            ok = envelope(xyz, True) & np.isfinite(z)
            lab = hole_lab[sel]
            tot = np.bincount(lab, minlength=n_h)
            inn = np.bincount(lab, weights=ok.astype(float), minlength=n_h)
            take = (inn >= share * np.maximum(tot, 1)) & (tot >= 8)
            # what lies on the floor is not taken (a dark mat, a stand's foot; the shoes go with them)
            taken = take[lab] & ok & (xyz[:, 2] > 0.08)
            if not taken.any():
                break
            idx = np.flatnonzero(sel.ravel())[taken]
            f.xyz.reshape(-1, 3)[idx] = xyz[taken]
            f.z.ravel()[idx] = z[taken]
            f.valid.ravel()[idx] = True
            new = np.zeros_like(mask)
            new.ravel()[idx] = True
            filled += int(taken.sum())
            mask |= new
            # parts with depth that the taken holes touch: grown from as the head's parts are
            touch = cv2.dilate(new.astype(np.uint8), k3) > 0
            more = [int(p) for p in np.unique(labels[touch]) if p != 0 and good[p] and p not in keep and p not in seeds]
            keep.update(more)
            grow(more)
            mask |= np.isin(labels, list(keep)) & f.valid
        return mask, filled

    def _describe(self, f: _Frame, parts: PersonParts, stamp: float) -> Person:
        c, r = parts.head, parts.radius
        pts = f.xyz[parts.mask]
        rgb = f.rgb[parts.mask].astype(float)
        hsv = f.hsv[parts.mask]
        skin = skin_mask(hsv[None])[0]
        h_head = float(np.clip(2 * r / 0.13, 1.0, 2.1))
        to_cam = f.cam - c
        to_cam[2] = 0
        to_cam /= max(np.linalg.norm(to_cam), 1e-6)
        feats: dict = {}
        # head region: skin in front of hair gives the face's direction
        head_sel = np.linalg.norm(pts - c, axis=1) < 1.3 * r
        face_pts, hair_pts = pts[head_sel & skin], pts[head_sel & ~skin]
        forward = to_cam.copy()
        face_seen = len(face_pts) >= 15
        if face_seen and len(hair_pts) >= 10:
            d = face_pts.mean(axis=0) - hair_pts.mean(axis=0)
            d[2] = 0
            if np.linalg.norm(d) > 0.004:
                forward = d / np.linalg.norm(d)
        elif not face_seen:
            forward = -to_cam
        lying = c[2] < LYING_HEAD_Z
        rel = pts - c
        if not lying:
            shoulder = c[2] - r - 0.12
            torso = (pts[:, 2] < shoulder - 0.05) & (pts[:, 2] > shoulder - 0.35) & (np.hypot(rel[:, 0], rel[:, 1]) < 0.3)
            if torso.sum() > 30:
                q = rel[torso][:, :2]
                q = q - q.mean(axis=0)
                _, sv, vt = np.linalg.svd(q, full_matrices=False)
                across = vt[0]
                perp = np.array([-across[1], across[0], 0.0])
                if np.dot(perp, forward) < 0:
                    perp = -perp
                feats["shoulder_line"] = round(float(sv[0] / max(sv[1], 1e-9)), 2)
                if sv[0] > 2.5 * sv[1]:
                    # a clear shoulder line is the surer axis (an arm raised beside the head puts
                    # sleeve among the hair and turns the face's estimate); the face or, when it is
                    # seen, the camera's side says which way along it
                    if face_seen and abs(np.dot(perp, to_cam)) > 0.3:
                        perp = perp if np.dot(perp, to_cam) > 0 else -perp
                    forward = perp
                elif abs(np.dot(perp, forward)) > 0.5:  # agree within 60 degrees, else keep the face's
                    forward = perp
        left = np.array([-forward[1], forward[0], 0.0])
        parts.forward = forward
        lat = rel @ left
        fwd = rel @ forward
        horiz = np.hypot(rel[:, 0], rel[:, 1])
        top = float(pts[head_sel, 2].max()) if head_sel.any() else c[2] + r
        # posture and scale
        body_axis: np.ndarray | None = None  # lying: from the head towards the feet (xy)
        if lying:
            pose = "lying"
            q = rel[:, :2]
            far = q[horiz > 2 * r]
            if len(far) >= 20:
                # the body's long axis (PCA), pointing from the head to the body; when the body's
                # points spread across as much as along (a headboard grown with the head, on both
                # sides of it), the way to their centre: the body lies on one side only
                mean = far.mean(axis=0)
                _, sv, vt = np.linalg.svd(far - mean, full_matrices=False)
                axis = vt[0] if np.dot(vt[0], mean) > 0 else -vt[0]
                if sv[0] < 2.0 * sv[1] or abs(np.dot(axis, mean)) < 0.5 * np.linalg.norm(mean):
                    axis = mean
            else:
                # too little of the body: the head says it. Lying, the face looks up and the hair
                # is on the crown, so skin-minus-hair (``forward``, with the neck) points to the feet
                axis = forward[:2] if face_seen else (far.mean(axis=0) if len(far) else -forward[:2])
            axis = axis / max(np.linalg.norm(axis), 1e-6)
            body_axis = axis
            proj = q @ axis
            length = float(proj.max() + r) if len(proj) else 0.0
            height = float(np.clip(length if length > 0.95 else h_head, 1.0, 2.1))
            pelvis = c[:2] + axis * 0.465 * height
            position = [float(pelvis[0]), float(pelvis[1]), float(c[2] - 0.02)]
            gesture = "none"
        else:
            hip = c[2] - 0.465 * h_head
            # below seat height (0.42 m) a standing person is two legs under the head and a seated
            # one two shins a thigh's length in front of it; hanging hands stay above that height
            lower = (pts[:, 2] < 0.42) & (pts[:, 2] > 0.05)
            stand_in = f.dark[parts.mask] if f.dark is not None else np.zeros(len(pts), bool)
            real = lower & ~stand_in
            # seated shins are a thigh's length out (0.35 m or more in the dev scenes, children
            # included); standing legs stay within 0.15 m, or 0.3 m on stand-in depth
            limit = 0.25
            if real.sum() >= 25:
                reach = float(np.percentile(horiz[real], 80))
            else:
                # dark trousers have no depth: their stand-in depth (the nearest body pixel's, often
                # the torso's front) puts standing legs a little further out, hence the wider limit
                reach = float(np.percentile(horiz[lower], 80)) if lower.sum() >= 25 else None
                limit = 0.32
            feats["reach_real"] = bool(real.sum() >= 25)
            feats["lower_reach"] = reach
            if reach is None:
                sitting = (top + 0.02) / h_head < 0.8
            else:
                sitting = reach > limit
            pose = "sitting" if sitting else "standing"
            height = float(np.clip(top + 0.02, 1.0, 2.1)) if pose == "standing" else h_head
            k = height / 1.7
            shoulder = c[2] - r - 0.12 * k
            gesture = self._gesture(pts, lat, shoulder, r, k, feats)
            head_xy = c[:2] - 0.01 * forward[:2]
            position = [float(head_xy[0]), float(head_xy[1]), float(hip if pose == "standing" else hip)]
        k = height / 1.7
        shoulder = c[2] - r - 0.12 * k
        # looks
        shirt_sel = (~skin) & (np.abs(lat) < 0.12 * k) & (pts[:, 2] < shoulder - 0.05) & (pts[:, 2] > shoulder - 0.3 * k)
        if lying:
            shirt_sel = (~skin) & (horiz > 1.5 * r) & (horiz < 0.45 * height) & (np.abs(pts[:, 2] - c[2]) < 0.25)
        shirt = np.median(rgb[shirt_sel], axis=0) if shirt_sel.sum() >= 10 else None
        shirt_colour = colour_name(shirt) if shirt is not None else None
        clothing = None
        legs = None
        if shirt is not None and not lying:
            clothing, legs = self._clothing(pts, rgb, skin, lat, fwd, shoulder, c, k, height, pose, shirt, feats)
        elif shirt is not None and body_axis is not None:
            # lying on the back is standing turned over: the distance from the head along the body
            # is the height below it, across the body is the side, up is the front
            along = rel[:, :2] @ body_axis
            across = rel[:, :2] @ np.array([-body_axis[1], body_axis[0]])
            upright = pts.copy()
            upright[:, 2] = c[2] - along
            clothing, legs = self._clothing(upright, rgb, skin, across, rel[:, 2], shoulder, c, k, height, "standing", shirt, feats)
        hair_top = (~skin) & head_sel & (pts[:, 2] > c[2] + 0.3 * r)
        grey_hair = None
        if hair_top.sum() >= 8:
            hs = hsv[hair_top].astype(float)
            grey_hair = bool(np.median(hs[:, 1]) < 60 and np.median(hs[:, 2]) > 110)
        long_hair_sel = (~skin) & (pts[:, 2] > shoulder + 0.09 * k) & (pts[:, 2] < c[2] - 0.4 * r) & \
                        (np.abs(lat) > 0.05 * k) & (np.abs(lat) < 0.15 * k) & (fwd < 0.05)
        if hair_top.sum() >= 8 and long_hair_sel.any():
            hair_rgb = np.median(rgb[hair_top], axis=0)
            near = np.linalg.norm(rgb[long_hair_sel] - hair_rgb, axis=1) < 45
            long_hair = int(near.sum()) >= 12
        else:
            long_hair = False
        feats["long_hair_px"] = int(long_hair_sel.sum())
        glasses = None
        if face_seen and not lying and np.dot(forward, to_cam) > 0.6:
            band = head_sel & (pts[:, 2] > c[2] - 0.05 * r) & (pts[:, 2] < c[2] + 0.45 * r) & (np.abs(lat) < 0.7 * r) & (fwd > 0)
            if band.sum() >= 20:
                dark = hsv[band][:, 2] < 60
                glasses = bool(dark.mean() > 0.06)
                feats["glasses_dark"] = float(dark.mean())
        age = "child" if height < CHILD_HEIGHT else ("elderly" if grey_hair else "adult")
        signature = _signature(shirt, legs, height)
        parts.features.update(feats)
        return Person(position=position, pose=pose, gesture=gesture, shirt_colour=shirt_colour, clothing=clothing,
                      gender="female" if long_hair else "male", age_group=age, height=round(height, 3), glasses=glasses,
                      signature=signature, stamp=stamp)

    @staticmethod
    def _gesture(pts: np.ndarray, lat: np.ndarray, shoulder: float, r: float, k: float, feats: dict) -> str:
        z = pts[:, 2]
        best: tuple[float, str] | None = None
        for side, word in ((1.0, "left"), (-1.0, "right")):
            s_lat = side * lat
            up = (z > shoulder + 0.1 * k) & (s_lat > r + 0.02)
            if up.sum() >= 8:
                zs = z[up]
                i = int(np.argmax(zs))
                rise = float(zs[i] - shoulder)
                out = float(s_lat[up][i])
                feats[f"{word}_rise"], feats[f"{word}_out"] = rise, out
                if rise > 0.3 * k:
                    # a raised arm goes up (rise in body scale) and hardly out from the shoulder
                    # joint (~0.19 m off the middle at any height: a child's arm is shorter, its
                    # shoulders not much narrower); a waving one is bent out to the side
                    score = rise / k - 0.25 * (out - 0.19) / rise
                    g = f"raising_{word}_arm" if score > 0.435 else "waving"
                    if best is None or rise > best[0]:
                        best = (rise, g)
        if best is not None:
            return best[1]
        for side, word in ((1.0, "left"), (-1.0, "right")):
            s_lat = side * lat
            level = (np.abs(z - shoulder) < 0.15 * k) & (s_lat > 0.3 * k)
            if level.sum() >= 8:
                reach = float(np.percentile(s_lat[level], 95))
                feats[f"{word}_reach"] = reach
                if reach > 0.42 * k:  # an arm held out level reaches past 0.5 of the body scale; hanging or bent ones under 0.35
                    return f"pointing_{word}"
        return "none"

    @staticmethod
    def _clothing(pts, rgb, skin, lat, fwd, shoulder, c, k, height, pose, shirt, feats):  # type: ignore[no-untyped-def]
        z = pts[:, 2]
        upper_arm = 0.186 * height
        fore = (np.abs(lat) > 0.165 * k) & (z < shoulder - upper_arm - 0.03) & (z > shoulder - upper_arm - 0.146 * height)
        short_sleeves = None
        if fore.sum() >= 10:
            short_sleeves = bool(skin[fore].mean() > 0.3)
            feats["forearm_skin"] = float(skin[fore].mean())
        hip = c[2] - 0.465 * height
        if pose == "standing":
            leg_sel = (z < hip - 0.05 * height) & (z > hip - 0.2 * height) & (np.abs(lat) < 0.16 * k)
        else:
            leg_sel = (z > hip - 0.05) & (z < hip + 0.12) & (fwd > 0.15 * k) & (fwd < 0.4 * k) & (np.abs(lat) < 0.16 * k)
        legs = np.median(rgb[leg_sel & ~skin], axis=0) if (leg_sel & ~skin).sum() >= 10 else None
        legs_like_shirt = legs is not None and _same_colour(legs, shirt)
        white = (rgb.min(axis=1) > 150) & (rgb.max(axis=1) - rgb.min(axis=1) < 40)
        # a shirt's white collar and the top of its placket, at the front of the neck's base
        collar_sel = (z > shoulder - 0.02 * k) & (z < shoulder + 0.09 * k) & (np.abs(lat) < 0.07 * k) & (fwd > 0) & ~skin
        strip_sel = (z < shoulder - 0.08 * k) & (z > shoulder - 0.3 * k) & (np.abs(lat) < 0.03 * k) & (fwd > 0)
        collar = collar_sel.sum() >= 6 and white[collar_sel].mean() > 0.2
        strip = strip_sel.sum() >= 10 and white[strip_sel].mean() > 0.4
        shirt_white = bool(shirt.min() > 150 and shirt.max() - shirt.min() < 40)
        feats.update(collar=bool(collar), strip=bool(strip), legs_like_shirt=bool(legs_like_shirt))
        if short_sleeves is None:
            return None, legs
        if short_sleeves:
            return ("dress" if legs_like_shirt else "t shirt"), legs
        if legs_like_shirt:
            return "coat", legs
        if strip and not shirt_white:
            return "jacket", legs
        if collar and not shirt_white:
            return "shirt", legs
        return "sweater", legs


def _chroma(c: np.ndarray) -> np.ndarray:
    c = np.asarray(c, float)
    return c[:2] / (c.sum() + 30.0)


def _same_colour(a: np.ndarray, b: np.ndarray) -> bool:
    la, lb = float(np.mean(a)) + 10, float(np.mean(b)) + 10
    return bool(np.abs(_chroma(a) - _chroma(b)).max() < 0.035 and 0.6 < la / lb < 1.6)


def _signature(shirt: np.ndarray | None, legs: np.ndarray | None, height: float) -> list[float]:
    """Appearance vector: shirt chroma (2) and lightness, trouser chroma (2) and lightness, height."""
    out: list[float] = []
    for c in (shirt, legs):
        if c is None:
            out += [0.333, 0.333, 0.5]
        else:
            ch = _chroma(c)
            out += [float(ch[0]), float(ch[1]), float(np.mean(c) / 255.0)]
    return [round(v, 4) for v in out] + [round(float(height), 3)]


def _support_under(f: _Frame, centre: np.ndarray, radius: float = 1.0) -> float | None:
    """Height of the surface a lying head rests on: the densest 1 cm layer of the points within
    ``radius`` around it and 4-35 cm below its centre (the mattress top has more points than the
    body's flat faces, which lie higher), or None when too little is seen."""
    x, y, z = f.xyz[..., 0], f.xyz[..., 1], f.xyz[..., 2]
    with np.errstate(invalid="ignore"):
        sel = f.valid & (np.hypot(x - centre[0], y - centre[1]) < radius) & (z < centre[2] - 0.04) & (z > centre[2] - 0.35)
    zs = z[sel]
    if len(zs) < 200:
        return None
    lo = centre[2] - 0.35
    hist = np.bincount(((zs - lo) / 0.01).astype(np.int64), minlength=32)
    win = hist + np.concatenate([[0], hist[:-1]]) + np.concatenate([hist[1:], [0]])
    i = int(np.argmax(win))
    near = np.abs(zs - (lo + (i + 0.5) * 0.01)) < 0.015
    return float(np.median(zs[near]))


def leg_clusters(scan: LaserScan, gap: float = 0.08, min_width: float = 0.04, max_width: float = 0.25,
                 pair_distance: float = 0.45) -> list[tuple[float, float]]:
    """Centres (map x, y) of leg pairs in a laser scan (Arras et al.'s leg detector, geometric part):
    break the scan where consecutive points are more than ``gap`` apart, keep segments as wide as a
    leg, and pair legs closer than ``pair_distance`` (their midpoint is the person)."""
    r = np.asarray(scan.ranges, float)
    a = scan.angles
    ok = np.isfinite(r) & (r > scan.range_min) & (r < min(scan.range_max, 6.0))
    if not ok.any():
        return []
    r = np.where(ok, r, 0.0)  # no return (inf, nan) would turn the whole product NaN-warning; masked below
    pts = np.column_stack([r * np.cos(a), r * np.sin(a), np.zeros_like(r), np.ones_like(r)])
    world = (pts @ scan.pose.T)[:, :2]
    segs: list[list[int]] = []
    cur: list[int] = []
    for i in np.nonzero(ok)[0]:
        if cur and (i != cur[-1] + 1 or np.linalg.norm(world[i] - world[cur[-1]]) > gap):
            segs.append(cur)
            cur = []
        cur.append(int(i))
    if cur:
        segs.append(cur)
    legs = []
    for s in segs:
        if len(s) < 3:
            continue
        width = float(np.linalg.norm(world[s[0]] - world[s[-1]]))
        if min_width <= width <= max_width:
            legs.append(world[s].mean(axis=0))
    used: set[int] = set()
    out = []
    for i, p in enumerate(legs):
        if i in used:
            continue
        j = min((j for j in range(len(legs)) if j != i and j not in used), key=lambda j: np.linalg.norm(legs[j] - p), default=None)
        if j is not None and np.linalg.norm(legs[j] - p) < pair_distance:
            used |= {i, j}
            m = (p + legs[j]) / 2
            out.append((float(m[0]), float(m[1])))
    return out
