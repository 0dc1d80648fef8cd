"""Composite detector training images from studio cut-outs and empty-room views (YOLO format).

Each image is one view of an empty room (:class:`sim.studio.RoomCamera`) with one to seven
library objects pasted in. Most are stood on a surface in view: a point on the surface is
projected into the image, the cut-out whose studio elevation is nearest the viewing ray's is
scaled by (studio depth / depth of the point), so it has the size the robot would see, and its
bottom centre is put on that pixel; pixels where the room is nearer than the object (a shelf
side, a fridge wall) hide it, and nearer objects hide farther ones. The rest are pasted anywhere
at a random plausible distance, so the detector does not learn that things only exist on tables.
Light is jittered per cut-out (gain, tint) and per image (gain, contrast, gamma, noise, blur),
because the renderer's light is fixed. A box is the tight box of the object's *visible* pixels;
objects less than a third visible are left out.

Output (what ultralytics and most YOLO tools read)::

    DIR/data.yaml                      # path, train, val, nc, names (+ homebot's build settings)
    DIR/images/{train,val}/NNNNNN.jpg  # 640 x 480
    DIR/labels/{train,val}/NNNNNN.txt  # class cx cy w h, normalised to [0, 1]
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

import cv2
import numpy as np
import yaml

from engine.errors import HomebotError
from sim.studio import CutOut, RoomView

MIN_VISIBLE = 0.35
MIN_BOX_PIXELS = 24


@dataclass
class Pasted:
    label: int
    mask: np.ndarray  # visible pixels of this object, full image size (bool)
    pixels: int  # pixels it had before anything hid it


@dataclass
class CutOutBank:
    """Cut-outs per class, sorted by elevation so the nearest views of a ray are found fast."""

    by_class: list[list[CutOut]] = field(default_factory=list)

    def nearest(self, cls: int, elevation: float, rng: np.random.Generator, k: int = 4) -> CutOut:
        views = self.by_class[cls]
        order = np.argsort([abs(c.elevation - elevation) for c in views])[:k]
        return views[int(rng.choice(order))]


def _project(K, T: np.ndarray, p: np.ndarray) -> tuple[float, float, float]:  # type: ignore[no-untyped-def]
    q = np.linalg.inv(T) @ np.append(p, 1.0)
    if q[2] <= 0.05:
        return -1.0, -1.0, -1.0
    return K.fx * q[0] / q[2] + K.cx, K.fy * q[1] / q[2] + K.cy, float(q[2])


def _light(rgb: np.ndarray, rng: np.random.Generator, strength: float = 1.0) -> np.ndarray:
    gain = rng.uniform(1 - 0.2 * strength, 1 + 0.2 * strength)
    tint = rng.uniform(1 - 0.04 * strength, 1 + 0.04 * strength, 3)
    return np.clip(rgb.astype(np.float32) * gain * tint, 0, 255)


def composite(view: RoomView, K, bank: CutOutBank, rng: np.random.Generator, max_objects: int = 7,  # type: ignore[no-untyped-def]
              focus: list[int] | None = None) -> tuple[np.ndarray, list[tuple[int, float, float, float, float]]]:
    """One training image from ``view``: (rgb uint8, boxes as (class, x0, y0, x1, y1) pixels).

    ``focus`` (class indices) makes a hard-example image: three to seven objects, half of them of the
    focus classes, and most stood 5-16 cm from one placed before on the same surface, so they hide
    one another as the world's arrangements do (a pair of bottles on the side table, one behind the
    other; bottles behind the coffee table's fruit), which independent placements almost never did.
    """
    h, w = view.rgb.shape[:2]
    img = view.rgb.astype(np.float32)
    bg_depth = np.nan_to_num(view.depth, nan=100.0)
    n = int(rng.integers(3 if focus else 1, max_objects + 1))
    cam = view.pose[:3, 3]
    plans = []  # (depth, cls, cutout, u, v, scale)
    stood: list[tuple[int, float, float]] = []  # (surface index, dx, dy) of the objects stood on a surface so far
    for _ in range(n):
        cls = int(rng.choice(focus)) if focus and rng.random() < 0.5 else int(rng.integers(len(bank.by_class)))
        placed = False
        if view.surfaces and rng.random() < (0.9 if focus else 0.75):
            for _try in range(12):
                if focus and stood and rng.random() < 0.75:  # beside or behind one already there
                    si, px, py = stood[int(rng.integers(len(stood)))]
                    _name, c, yaw, half = view.surfaces[si]
                    a, r = rng.uniform(0, 2 * math.pi), rng.uniform(0.05, 0.16)
                    dx = float(np.clip(px + r * math.cos(a), -half[0], half[0]))
                    dy = float(np.clip(py + r * math.sin(a), -half[1], half[1]))
                else:
                    si = int(rng.integers(len(view.surfaces)))
                    _name, c, yaw, half = view.surfaces[si]
                    dx, dy = rng.uniform(-half[0], half[0]), rng.uniform(-half[1], half[1])
                p = c + np.array([math.cos(yaw) * dx - math.sin(yaw) * dy, math.sin(yaw) * dx + math.cos(yaw) * dy, 0.0])
                u, v, z = _project(K, view.pose, p)
                if not (8 <= u < w - 8 and 8 <= v < h - 2) or z > 4.0:
                    continue
                if abs(bg_depth[int(v), int(u)] - z) > 0.04:  # the surface point is hidden or not the top
                    continue
                ray = p - cam
                el = math.atan2(-ray[2], math.hypot(ray[0], ray[1]))
                cut = bank.nearest(cls, el, rng)
                plans.append((z, cls, cut, u, v, cut.depth / z * rng.uniform(0.95, 1.05), True))
                stood.append((si, float(dx), float(dy)))
                placed = True
                break
        if not placed:
            cut = bank.by_class[cls][int(rng.integers(len(bank.by_class[cls])))]
            z = rng.uniform(0.5, 3.0)
            plans.append((z, cls, cut, rng.uniform(0, w), rng.uniform(0, h), cut.depth / z, False))
    plans.sort(key=lambda t: -t[0])  # far first: nearer objects are pasted over them
    pasted: list[Pasted] = []
    for z, cls, cut, u, v, s, z_test in plans:
        ch, cw = cut.rgba.shape[:2]
        nw, nh = max(2, int(round(cw * s))), max(2, int(round(ch * s)))
        if nw > 2 * w or nh > 2 * h:
            continue
        rgba = cv2.resize(cut.rgba, (nw, nh), interpolation=cv2.INTER_AREA if s < 1 else cv2.INTER_LINEAR)
        x0 = int(round(u - cut.anchor[0] * s))
        y0 = int(round(v - cut.anchor[1] * s))
        ix0, iy0, ix1, iy1 = max(0, x0), max(0, y0), min(w, x0 + nw), min(h, y0 + nh)
        if ix1 - ix0 < 2 or iy1 - iy0 < 2:
            continue
        crop = rgba[iy0 - y0:iy1 - y0, ix0 - x0:ix1 - x0]
        alpha = crop[..., 3] > 127
        full_pixels = int((rgba[..., 3] > 127).sum())
        if z_test:  # the room hides what stands behind it
            alpha &= bg_depth[iy0:iy1, ix0:ix1] > z - 0.03
        region = img[iy0:iy1, ix0:ix1]
        region[alpha] = _light(crop[..., :3], rng)[alpha]
        m = np.zeros((h, w), bool)
        m[iy0:iy1, ix0:ix1] = alpha
        for other in pasted:
            other.mask &= ~m
        pasted.append(Pasted(cls, m, full_pixels))
    boxes = []
    for p in pasted:
        ys, xs = np.nonzero(p.mask)
        if len(xs) < MIN_BOX_PIXELS or len(xs) < MIN_VISIBLE * p.pixels:
            continue
        boxes.append((p.label, float(xs.min()), float(ys.min()), float(xs.max() + 1), float(ys.max() + 1)))
    img = _image_jitter(img, rng)
    if rng.random() < 0.5:
        img = img[:, ::-1]
        boxes = [(c, w - x1, y0, w - x0, y1) for c, x0, y0, x1, y1 in boxes]
    return np.ascontiguousarray(img), boxes


def _image_jitter(img: np.ndarray, rng: np.random.Generator) -> np.ndarray:
    img = _light(img, rng, 0.8)
    mean = img.mean()
    img = (img - mean) * rng.uniform(0.85, 1.15) + mean
    img = 255.0 * (np.clip(img, 0, 255) / 255.0) ** rng.uniform(0.85, 1.15)
    if rng.random() < 0.3:
        img = cv2.GaussianBlur(img, (3, 3), rng.uniform(0.3, 1.0))
    img = img + rng.normal(0, rng.uniform(0, 4), img.shape).astype(np.float32)
    return np.clip(img, 0, 255).astype(np.uint8)


def class_geometry(model) -> list[float]:  # type: ignore[no-untyped-def]
    """An object model's footprint (length >= width) and height as built (``sim/objects.py``), in metres:
    what the default detector's size check compares its depth measurements with (a utensil's parts
    are half its bounding box tall; a banana is a lying capsule)."""
    sx, sy, sz = model.size
    if model.shape == "utensil":
        sz = sz / 2
    elif model.shape == "capsule" and sx >= sz:
        sy = sz = min(sy, sz)
    elif model.shape in ("cylinder", "plate", "sphere"):
        sy = sx
        if model.shape == "sphere":
            sz = sx
    return [round(float(max(sx, sy)), 4), round(float(min(sx, sy)), 4), round(float(sz), 4)]


def class_profile(model) -> list[list[float]] | None:  # type: ignore[no-untyped-def]
    """A utensil's parts along its length as built (``sim/objects.py``): ``[[handle length, handle
    width], [head length, head width]]`` in metres (the size check reads a half-hidden spoon's width
    slice by slice); None for every other shape."""
    if model.shape != "utensil":
        return None
    sx, sy, _ = model.size
    head = 0.3 * sx
    return [[round(float(sx - head), 4), round(float(0.6 * sy), 4)], [round(float(head), 4), round(float(sy), 4)]]


def size_siblings(library: dict) -> list[list[str]]:  # type: ignore[type-arg]
    """Groups of library classes of one shape and one colour (spoon, fork and knife): only their
    size tells them apart, which the default detector measures in the depth image."""
    groups: dict[tuple, list[str]] = {}
    for name, m in library.items():
        groups.setdefault((m.shape if m.shape != "card" else "box", str(m.colour)), []).append(name)
    return [g for g in groups.values() if len(g) > 1]


def build_dataset(world_name: str, out: Path, images: int = 3000, seed: int = 0, views_per_model: int = 72,
                  backgrounds: int | None = None, val_share: float = 0.1, egl: bool = True,
                  progress: Callable[[str, int, int], None] | None = None, focus: list[str] | None = None) -> dict:
    """Render, composite and write the data set; returns what was written (for the CLI's summary).

    ``progress(stage, done, total)`` is called as work proceeds (the CLI draws rich bars with it).
    ``focus`` names classes to build hard examples of (:func:`composite`): a fine-tune's extra data.
    """
    from sim.studio import RoomCamera, Studio
    from sim.worlds.loader import load_world

    world = load_world(world_name, seed=seed)
    names = list(world.library)
    unknown = sorted(set(focus or ()) - set(names))
    if unknown:
        raise HomebotError(f"--focus: {', '.join(unknown)} not in the object library", hint=", ".join(names))
    focus_ids = [names.index(n) for n in focus] if focus else None
    rng = np.random.default_rng(seed)
    report = progress or (lambda stage, done, total: None)
    out = Path(out)
    for sub in ("images/train", "images/val", "labels/train", "labels/val"):
        (out / sub).mkdir(parents=True, exist_ok=True)

    studio = Studio(world.library, egl=egl)
    bank = CutOutBank()
    try:
        total = len(names) * views_per_model
        for i, label in enumerate(names):
            bank.by_class.append(list(studio.views(label, views_per_model, rng)))
            report("studio", (i + 1) * views_per_model, total)
    finally:
        studio.close()

    n_bg = backgrounds or max(1, min(images, 400))
    rooms = RoomCamera(world, egl=egl)
    views: list[RoomView] = []
    try:
        for v in rooms.views(n_bg, rng):
            views.append(v)
            report("rooms", len(views), n_bg)
    finally:
        rooms.close()

    n_val = int(round(images * val_share)) if images >= 10 else 0
    counts = [0] * len(names)
    for i in range(images):
        split = "val" if i >= images - n_val else "train"
        view = views[int(rng.integers(len(views)))]
        rgb, boxes = composite(view, rooms.K, bank, rng, focus=focus_ids)
        stem = f"{i:06d}"
        cv2.imwrite(str(out / "images" / split / f"{stem}.jpg"), cv2.cvtColor(rgb, cv2.COLOR_RGB2BGR), [cv2.IMWRITE_JPEG_QUALITY, 92])
        h, w = rgb.shape[:2]
        with open(out / "labels" / split / f"{stem}.txt", "w") as f:
            for c, x0, y0, x1, y1 in boxes:
                f.write(f"{c} {(x0 + x1) / 2 / w:.6f} {(y0 + y1) / 2 / h:.6f} {(x1 - x0) / w:.6f} {(y1 - y0) / h:.6f}\n")
                counts[c] += 1
        report("composite", i + 1, images)
    meta = {
        "path": str(out.resolve()), "train": "images/train", "val": "images/val",
        "nc": len(names), "names": names,
        "sizes": {n: class_geometry(world.library[n]) for n in names},
        "siblings": size_siblings(world.library),
        "profiles": {n: p for n in names if (p := class_profile(world.library[n])) is not None},
        "homebot": {"world": world_name, "seed": seed, "images": images, "views_per_model": views_per_model, "focus": focus or [],
                    "backgrounds": len(views), "renderer": rooms.renderer_name,
                    "camera": {"width": rooms.K.width, "height": rooms.K.height, "fx": rooms.K.fx}},
    }
    (out / "data.yaml").write_text(yaml.safe_dump(meta, sort_keys=False, allow_unicode=True))
    return {"images": images, "val": n_val, "boxes": sum(counts), "per_class": dict(zip(names, counts, strict=True)),
            "backgrounds": len(views), "cutouts": sum(len(b) for b in bank.by_class)}
