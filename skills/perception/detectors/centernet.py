"""Run homebot's CenterNet export with OpenCV's DNN module and decode its maps with numpy.

No torch at run time: ``cv2.dnn.readNetFromONNX`` loads the file shipped in the package, one
forward pass gives the class heatmaps and the box regressions on the stride-8 grid, a 3x3 max
filter (``cv2.dilate``) keeps the local peaks, and each peak above ``score_threshold`` becomes a
box. With a depth image and a camera pose, each place's class scores are then re-weighed by the
size check (:mod:`.sizecheck`: the measured height and footprint against the model YAML's
``sizes``), which tells apart what looks alike and differs in size (spoon, fork and knife). One
thread by default: the robot's other stages share the core, and the speed figure of the
perception bench is per core.
"""

from __future__ import annotations

from pathlib import Path

import cv2
import numpy as np
import yaml

from engine.errors import NotAvailable
from robots.hal import RGBDImage
from skills.perception.detectors.sizecheck import FLAT, bare_surface, likelihood, measure, reweigh, usable
from skills.perception.models import Detection


def _peaks(heat: np.ndarray, score_threshold: float, top_k: int) -> tuple[np.ndarray, ...]:
    """Local maxima (3x3) of each class heatmap at or above the threshold, best first, and the 3x3
    maxima themselves (each class's best score next to any cell)."""
    local = np.empty_like(heat)
    kernel = np.ones((3, 3), np.uint8)
    for k in range(len(heat)):
        local[k] = cv2.dilate(heat[k], kernel)
    cls, ys, xs = np.nonzero((heat >= local) & (heat >= score_threshold))
    scores = heat[cls, ys, xs]
    order = np.argsort(-scores)[:top_k]
    return cls[order], ys[order], xs[order], scores[order], local


def _box(maps: np.ndarray, c: int, y: int, x: int, stride: int, scale: tuple[float, float]) -> tuple[float, float, float, float]:
    w, h = np.exp(maps[c, y, x]) * stride, np.exp(maps[c + 1, y, x]) * stride
    cx, cy = (x + maps[c + 2, y, x]) * stride, (y + maps[c + 3, y, x]) * stride
    sx, sy = scale
    return (float((cx - w / 2) * sx), float((cy - h / 2) * sy), float((cx + w / 2) * sx), float((cy + h / 2) * sy))


def decode_centernet(maps: np.ndarray, names: list[str], stride: int, score_threshold: float, top_k: int = 50,
                     scale: tuple[float, float] = (1.0, 1.0)) -> list[tuple[str, float, tuple[float, float, float, float]]]:
    """(label, score, box) from one ``(C + 4, H, W)`` output: peaks of the heatmaps, best first."""
    c = len(names)
    cls, ys, xs, scores, _ = _peaks(maps[:c], score_threshold, top_k)
    return [(names[k], float(s), _box(maps, c, y, x, stride, scale)) for k, y, x, s in zip(cls, ys, xs, scores, strict=True)]


def decode_checked(maps: np.ndarray, names: list[str], sizes: np.ndarray, image: RGBDImage, stride: int,
                   score_threshold: float, top_k: int = 50, scale: tuple[float, float] = (1.0, 1.0),
                   max_measured: int = 24, siblings: list[np.ndarray] = (),
                   profiles: list[list[tuple[float, float]] | None] | None = None) -> list[tuple[str, float, tuple[float, float, float, float]]]:
    """:func:`decode_centernet` with the size check (:mod:`.sizecheck`): at each place a class peaks,
    the depth image's measurement of the box re-weighs every class's score by how well it fits that
    class's geometry (``sizes``: C x 3, footprint length, width and height; ``siblings``: index arrays
    of classes only size tells apart; ``profiles``: per class, the ``(length, width)`` of its parts
    along its length, or None), a flat object's box becomes its measured pixels, and per-class
    NMS (IoU 0.5) merges what neighbouring cells found."""
    c = len(names)
    cls, ys, xs, scores, local = _peaks(maps[:c], score_threshold, top_k)
    found: list[tuple[int, float, tuple[float, float, float, float]]] = []
    done: set[tuple[int, int]] = set()
    for k, y, x, s in zip(cls, ys, xs, scores, strict=True):
        box = _box(maps, c, y, x, stride, scale)
        if (y, x) in done:
            continue
        v = local[:, y, x]
        post = None
        if len(done) < max_measured and not _sure(v, int(k), siblings, sizes):
            done.add((y, x))
            m = measure(image, box)
            if m is not None:
                likes = np.array([likelihood(m, tuple(g), profiles[j] if profiles else None) for j, g in enumerate(sizes)])
                post = reweigh(v, likes, siblings)
            elif sizes[k][2] > FLAT and bare_surface(image, box):
                continue  # a highlight on a bare counter top or wall: nothing stands there
        if post is None:
            if s >= score_threshold:
                found.append((int(k), float(s), box))
            continue
        for j in np.nonzero(post >= score_threshold)[0]:
            # a flat thing's measured pixels are its box
            flat = m.height <= FLAT and sizes[j][2] <= FLAT
            found.append((int(j), float(post[j]), m.box if flat else box))
    return [(names[k], s, b) for k, s, b in _nms(found)[:top_k]]


def _sure(v: np.ndarray, k: int, siblings: list[np.ndarray], sizes: np.ndarray) -> bool:
    """A place where the network is sure of one class that has no size siblings and is not flat
    (whose box the measurement would tighten): nothing for the size check to do (and the frame's
    time budget is 40 ms)."""
    if v[k] < 0.5 or sizes[k][2] <= FLAT or any(k in g for g in siblings):
        return False
    others = np.delete(v, k)
    return float(others.max(initial=0.0)) < 0.25 * float(v[k])


def _nms(found: list[tuple[int, float, tuple[float, float, float, float]]], iou_max: float = 0.5):  # type: ignore[no-untyped-def]
    """Per-class greedy non-maximum suppression, best first."""
    kept: list[tuple[int, float, tuple[float, float, float, float]]] = []
    for k, s, b in sorted(found, key=lambda t: -t[1]):
        if all(j != k or _iou(b, o) <= iou_max for j, _, o in kept):
            kept.append((k, s, b))
    return kept


def _iou(a: tuple[float, float, float, float], b: tuple[float, float, float, float]) -> float:
    ix = max(0.0, min(a[2], b[2]) - max(a[0], b[0]))
    iy = max(0.0, min(a[3], b[3]) - max(a[1], b[1]))
    inter = ix * iy
    union = (a[2] - a[0]) * (a[3] - a[1]) + (b[2] - b[0]) * (b[3] - b[1]) - inter
    return inter / union if union > 0 else 0.0


class CenterNetDetector:
    """The ``default`` detector: a CenterNet ONNX file (with its ``.yaml`` of class names) on cv2.dnn."""

    name = "default"

    def __init__(self, model: str | Path, score_threshold: float = 0.3, threads: int = 1, camera: str = "head_rgbd",
                 size_check: bool = True) -> None:
        model = Path(model)
        meta_file = model.with_suffix(".yaml")
        if not model.exists() or not meta_file.exists():
            raise NotAvailable(f"detector model {model} (or its {meta_file.name}) is missing",
                               hint="train one with `homebot detector train --data DIR --out FILE.onnx`")
        meta = yaml.safe_load(meta_file.read_text())
        self.names: list[str] = list(meta["names"])
        self.stride = int(meta.get("stride", 8))
        self.input_hw = tuple(meta.get("input", [480, 640]))
        sizes = meta.get("sizes") or {}
        # the size check needs every class's geometry; size_check=False gives the network's own answer
        self.sizes = (np.array([sizes[n] for n in self.names], float)
                      if size_check and all(n in sizes for n in self.names) else None)
        index = {n: i for i, n in enumerate(self.names)}
        self.siblings = [np.array([index[n] for n in g if n in index]) for g in meta.get("siblings") or []]
        profiles = meta.get("profiles") or {}
        self.profiles = [[tuple(p) for p in profiles[n]] if n in profiles else None for n in self.names]
        self.score_threshold = float(score_threshold)
        self.camera = camera
        self._net = cv2.dnn.readNetFromONNX(str(model))
        self._threads = int(threads)

    def forward(self, rgb: np.ndarray) -> np.ndarray:
        """The raw ``(C + 4, H/8, W/8)`` maps of one RGB frame (resized to the model's input if needed)."""
        h, w = self.input_hw
        if rgb.shape[:2] != (h, w):
            rgb = cv2.resize(rgb, (w, h), interpolation=cv2.INTER_AREA)
        blob = np.ascontiguousarray(rgb.transpose(2, 0, 1)[None], dtype=np.float32)
        previous = cv2.getNumThreads()
        cv2.setNumThreads(self._threads)
        try:
            self._net.setInput(blob)
            return self._net.forward()[0]
        finally:
            cv2.setNumThreads(previous)

    def detect(self, image: RGBDImage) -> list[Detection]:
        rgb = image.rgb
        h, w = self.input_hw
        scale = (rgb.shape[1] / w, rgb.shape[0] / h)
        maps = self.forward(rgb)
        if self.sizes is not None and usable(image):
            found = decode_checked(maps, self.names, self.sizes, image, self.stride, self.score_threshold, scale=scale,
                                   siblings=self.siblings, profiles=self.profiles)
        else:
            found = decode_centernet(maps, self.names, self.stride, self.score_threshold, scale=scale)
        H, W = rgb.shape[:2]  # a box is what the frame shows: the network's box of a bottle the top edge cuts reaches past it
        return [Detection(label=label, score=min(1.0, score), camera=self.camera, stamp=image.stamp, detector=self.name,
                          box=(max(0.0, x0), max(0.0, y0), min(float(W), x1), min(float(H), y1)))
                for label, score, (x0, y0, x1, y1) in found]
