"""Train homebot's default detector on the CPU (PyTorch), then export it to ONNX for cv2.dnn.

Needs the ``train`` extra (``pip install -e '.[train]'``: torch, onnx). Nothing at run time imports
this module: the robot runs the exported ONNX file with OpenCV (:mod:`.centernet`).

Training follows CenterNet: a Gaussian peak per object on its class heatmap (radius from the box
size), the penalty-reduced focal loss on the heatmaps, L1 on log size and centre offset at the
peaks. Random 160 x 192 crops of the images shrunk to 320 x 240 (half of them zoomed by 0.8-1.25)
keep a step cheap (the net is fully convolutional, so it runs on whole frames afterwards); an object
the crop cuts mostly away is ignored (no positive, no background loss over it) rather than taught
as background, which made large boxes (cereal) the ones least often found; AdamW with a cosine learning rate, for a
wall-clock budget (``--minutes``) or a CPU-time one (``--cpu-minutes``) rather than a number of
epochs, since the machine's speed is what is fixed. The run is deterministic for a seed on one thread count.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import cv2
import numpy as np
import yaml

from engine.errors import HomebotError
from skills.perception.detectors.grid import INPUT_HW, STRIDE

CROP = (160, 192)  # h, w of a crop of the half-size frame (a cereal box near the robot is 95 px tall there)
SCALE = (0.8, 1.25)  # random zoom of half the crops (CenterNet's scale augmentation, narrowed: sizes are physical)


@dataclass
class Sample:
    jpeg: bytes
    boxes: np.ndarray  # (n, 5): class, x0, y0, x1, y1 in pixels
    half: np.ndarray | None = None  # the decoded half-size RGB frame, cached on first use (4000 are 0.9 GB)


def read_yolo(data_yaml: Path, split: str) -> tuple[list[str], list[Sample]]:
    """The names and the samples (JPEG bytes kept encoded: 4000 images are 200 MB, not 3.7 GB)."""
    meta = yaml.safe_load(Path(data_yaml).read_text())
    root = Path(meta.get("path") or Path(data_yaml).parent)
    if not root.exists():
        root = Path(data_yaml).parent
    names = meta["names"]
    names = [names[k] for k in sorted(names)] if isinstance(names, dict) else list(names)
    samples = []
    for img in sorted((root / meta[split]).glob("*.jpg")):
        lab = root / "labels" / split / (img.stem + ".txt")
        rows = np.loadtxt(lab, ndmin=2) if lab.exists() and lab.stat().st_size else np.zeros((0, 5))
        raw = img.read_bytes()
        h, w = 480, 640
        boxes = np.zeros((len(rows), 5), np.float32)
        if len(rows):
            boxes[:, 0] = rows[:, 0]
            boxes[:, 1] = (rows[:, 1] - rows[:, 3] / 2) * w
            boxes[:, 2] = (rows[:, 2] - rows[:, 4] / 2) * h
            boxes[:, 3] = (rows[:, 1] + rows[:, 3] / 2) * w
            boxes[:, 4] = (rows[:, 2] + rows[:, 4] / 2) * h
        samples.append(Sample(raw, boxes))
    return names, samples


def gaussian_radius(h: float, w: float, min_overlap: float = 0.7) -> float:
    """CenterNet's radius: the largest centre shift that keeps IoU >= ``min_overlap`` (in cells)."""
    a1, b1, c1 = 1, h + w, w * h * (1 - min_overlap) / (1 + min_overlap)
    r1 = (b1 + math.sqrt(b1 ** 2 - 4 * a1 * c1)) / 2
    a2, b2, c2 = 4, 2 * (h + w), (1 - min_overlap) * w * h
    r2 = (b2 + math.sqrt(b2 ** 2 - 4 * a2 * c2)) / 2
    a3, b3, c3 = 4 * min_overlap, -2 * min_overlap * (h + w), (min_overlap - 1) * w * h
    r3 = (b3 + math.sqrt(b3 ** 2 - 4 * a3 * c3)) / 2
    return max(0.0, min(r1, r2, r3))


def targets(boxes: np.ndarray, n_classes: int, out_h: int, out_w: int, max_objects: int = 32,  # type: ignore[no-untyped-def]
            ignore: np.ndarray | None = None):
    """Heatmap (C, H, W), and per object: cell index, log size (2), offset (2), mask; and the weight
    (H, W) of the heatmaps' negative term: 0 inside the ``ignore`` boxes (objects the crop cut
    mostly away: not a positive, but not background either), 1 elsewhere."""
    heat = np.zeros((n_classes, out_h, out_w), np.float32)
    weight = np.ones((out_h, out_w), np.float32)
    for x0, y0, x1, y1 in (ignore if ignore is not None else ()):
        weight[max(0, int(y0 / STRIDE)):math.ceil(y1 / STRIDE), max(0, int(x0 / STRIDE)):math.ceil(x1 / STRIDE)] = 0.0
    ind = np.zeros(max_objects, np.int64)
    size = np.zeros((max_objects, 2), np.float32)
    off = np.zeros((max_objects, 2), np.float32)
    mask = np.zeros(max_objects, np.float32)
    yy, xx = np.mgrid[0:out_h, 0:out_w]
    for k, (c, x0, y0, x1, y1) in enumerate(boxes[:max_objects]):
        bw, bh = (x1 - x0) / STRIDE, (y1 - y0) / STRIDE
        cx, cy = (x0 + x1) / 2 / STRIDE, (y0 + y1) / 2 / STRIDE
        ix, iy = min(int(cx), out_w - 1), min(int(cy), out_h - 1)
        r = max(0.0, gaussian_radius(bh, bw))
        sigma = (2 * int(r) + 1) / 6
        g = np.exp(-((xx - ix) ** 2 + (yy - iy) ** 2) / (2 * sigma * sigma))
        np.maximum(heat[int(c)], g, out=heat[int(c)])
        ind[k] = iy * out_w + ix
        size[k] = (math.log(max(bw, 0.1)), math.log(max(bh, 0.1)))
        off[k] = (cx - ix, cy - iy)
        mask[k] = 1.0
    return heat, ind, size, off, mask, weight


def _crop(sample: Sample, rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """A training crop, its boxes (class, x0, y0, x1, y1) and the boxes to ignore (x0, y0, x1, y1)."""
    if sample.half is None:
        img = cv2.imdecode(np.frombuffer(sample.jpeg, np.uint8), cv2.IMREAD_COLOR)
        sample.half = np.ascontiguousarray(cv2.resize(img, (INPUT_HW[1], INPUT_HW[0]), interpolation=cv2.INTER_AREA)[:, :, ::-1])  # as at run time
    img = sample.half
    boxes = sample.boxes.copy()
    boxes[:, 1:] *= img.shape[1] / 640.0  # labels are in full-frame pixels
    if rng.random() < 0.5:
        s = float(np.exp(rng.uniform(math.log(SCALE[0]), math.log(SCALE[1]))))
        img = cv2.resize(img, (int(round(img.shape[1] * s)), int(round(img.shape[0] * s))),
                         interpolation=cv2.INTER_AREA if s < 1 else cv2.INTER_LINEAR)
        boxes[:, 1:] *= s
    h, w = img.shape[:2]
    ch, cw = CROP
    if len(boxes) and rng.random() < 0.8:  # centre the crop near an object most of the time
        b = boxes[int(rng.integers(len(boxes)))]
        cx, cy = (b[1] + b[3]) / 2 + rng.uniform(-cw / 3, cw / 3), (b[2] + b[4]) / 2 + rng.uniform(-ch / 3, ch / 3)
        x0, y0 = int(np.clip(cx - cw / 2, 0, w - cw)), int(np.clip(cy - ch / 2, 0, h - ch))
    else:
        x0, y0 = int(rng.integers(0, w - cw + 1)), int(rng.integers(0, h - ch + 1))
    crop = img[y0:y0 + ch, x0:x0 + cw]
    out, ignore = [], []
    for c, bx0, by0, bx1, by1 in boxes:
        nx0, ny0, nx1, ny1 = max(bx0 - x0, 0), max(by0 - y0, 0), min(bx1 - x0, cw), min(by1 - y0, ch)
        if nx1 - nx0 < 2 or ny1 - ny0 < 2:
            continue
        if (nx1 - nx0) * (ny1 - ny0) < 0.4 * (bx1 - bx0) * (by1 - by0):
            ignore.append((nx0, ny0, nx1, ny1))  # mostly cut away: neither a positive nor a clean negative
            continue
        out.append((c, nx0, ny0, nx1, ny1))
    return (np.ascontiguousarray(crop), np.array(out, np.float32).reshape(-1, 5),
            np.array(ignore, np.float32).reshape(-1, 4))


def train(data_yaml: Path | list[Path], out: Path, minutes: float = 14.0, batch: int = 12, lr: float = 2e-3, width: int = 24,
          seed: int = 0, threads: int | None = None, progress: Callable[[dict], None] | None = None,
          init: Path | None = None, focus: list[str] | None = None, cpu_minutes: float | None = None,
          checkpoint_minutes: float = 5.0) -> dict:
    """Train for ``minutes`` of wall clock (or ``cpu_minutes`` of this process's CPU time, all its
    threads together), export ``out`` (.onnx) and a ``.yaml`` of names beside it.

    CPU time is the budget that means the same on a shared machine: "2 cores for 30 minutes" is 60
    CPU-minutes whether the run had the cores to itself or a tenth of one. The PyTorch weights go
    beside the model too (``.pt``, not needed at run time), written every ``checkpoint_minutes`` of
    wall clock as well, so a run killed halfway is not lost: ``init=`` that file to go on training
    a model instead of starting afresh. Several data sets (``data_yaml`` a list, one class list) are
    drawn from as one. ``focus`` names classes whose images are drawn three times as often
    (hard-example emphasis for a fine-tune).
    """
    try:
        import torch
    except ImportError as exc:  # pragma: no cover - depends on the extra
        raise HomebotError("training needs PyTorch", hint="pip install -e '.[train]'") from exc
    from skills.perception.detectors.net import CenterNetSmall

    if threads:
        torch.set_num_threads(threads)
    torch.manual_seed(seed)
    rng = np.random.default_rng(seed)
    yamls = [Path(d) for d in data_yaml] if isinstance(data_yaml, (list, tuple)) else [Path(data_yaml)]
    names, samples = read_yolo(yamls[0], "train")
    for extra in yamls[1:]:
        more_names, more = read_yolo(extra, "train")
        if more_names != names:
            raise HomebotError(f"{extra}: its classes differ from {yamls[0]}'s", hint="build both from one object library")
        samples += more
    if not samples:
        raise HomebotError(f"{yamls[0]}: no training images", hint="build a data set with `homebot dataset build`")
    n_classes = len(names)
    unknown = sorted(set(focus or ()) - set(names))
    if unknown:
        raise HomebotError(f"--focus: {', '.join(unknown)} not among the data set's classes", hint=", ".join(names))
    draw = None  # image sampling probabilities (None: uniform)
    if focus:
        want = [names.index(n) for n in focus]
        w = np.array([3.0 if np.isin(smp.boxes[:, 0].astype(int), want).any() else 1.0 for smp in samples])
        draw = w / w.sum()
    model = CenterNetSmall(n_classes, width)
    if init is not None:
        model.load_state_dict(torch.load(str(init), map_location="cpu"))
    opt = torch.optim.AdamW(model.parameters(), lr=lr, weight_decay=1e-4)
    oh, ow = CROP[0] // STRIDE, CROP[1] // STRIDE
    budget = (cpu_minutes if cpu_minutes else minutes) * 60.0
    clock = time.process_time if cpu_minutes else time.monotonic
    start, wall0 = clock(), time.monotonic()
    last_save = wall0
    step, seen, ema = 0, 0, None
    while True:
        elapsed = clock() - start
        if elapsed >= budget:
            break
        if time.monotonic() - last_save >= checkpoint_minutes * 60.0:
            torch.save(model.state_dict(), str(Path(out).with_suffix(".pt")))
            last_save = time.monotonic()
        frac = elapsed / budget
        for g in opt.param_groups:  # warm-up then cosine, on the clock
            g["lr"] = lr * min(1.0, (step + 1) / 50) * (0.5 * (1 + math.cos(math.pi * frac)) * 0.97 + 0.03)
        imgs, heats, inds, sizes, offs, masks, weights = [], [], [], [], [], [], []
        for _ in range(batch):
            s = samples[int(rng.integers(len(samples))) if draw is None else int(rng.choice(len(samples), p=draw))]
            img, boxes, ignore = _crop(s, rng)
            if rng.random() < 0.5:
                img = img[:, ::-1]
                boxes = boxes.copy()
                boxes[:, [1, 3]] = CROP[1] - boxes[:, [3, 1]]
                ignore = ignore.copy()
                ignore[:, [0, 2]] = CROP[1] - ignore[:, [2, 0]]
            h, i, sz, of, m, wt = targets(boxes, n_classes, oh, ow, ignore=ignore)
            imgs.append(np.ascontiguousarray(img.transpose(2, 0, 1)))
            heats.append(h); inds.append(i); sizes.append(sz); offs.append(of); masks.append(m); weights.append(wt)
        x = torch.from_numpy(np.stack(imgs)).float()
        y = model(x)
        loss, parts = _loss(torch, y, n_classes, torch.from_numpy(np.stack(heats)), torch.from_numpy(np.stack(inds)),
                            torch.from_numpy(np.stack(sizes)), torch.from_numpy(np.stack(offs)), torch.from_numpy(np.stack(masks)),
                            torch.from_numpy(np.stack(weights)))
        opt.zero_grad()
        loss.backward()
        torch.nn.utils.clip_grad_norm_(model.parameters(), 10.0)
        opt.step()
        step += 1
        seen += batch
        ema = loss.item() if ema is None else 0.95 * ema + 0.05 * loss.item()
        if progress:
            progress({"step": step, "elapsed": clock() - start, "budget": budget, "loss": ema, **parts})
    seconds = time.monotonic() - wall0
    cpu = clock() - start if cpu_minutes else None
    torch.save(model.state_dict(), str(Path(out).with_suffix(".pt")))
    meta = yaml.safe_load(yamls[0].read_text())
    export(model, out, names, sizes=meta.get("sizes"), siblings=meta.get("siblings"), profiles=meta.get("profiles"))
    return {"steps": step, "crops": seen, "seconds": seconds, "cpu_seconds": cpu, "loss": ema, "classes": n_classes,
            "images": len(samples), "bytes": Path(out).stat().st_size}


def _loss(torch, y, n_classes, heat, ind, size, off, mask, weight=None):  # type: ignore[no-untyped-def]
    pred = y[:, :n_classes].clamp(1e-4, 1 - 1e-4)
    pos = heat.eq(1).float()
    neg = 1 - pos
    if weight is not None:
        neg = neg * weight.unsqueeze(1)
    pos_loss = (torch.log(pred) * (1 - pred) ** 2 * pos).sum()
    neg_loss = (torch.log(1 - pred) * pred ** 2 * (1 - heat) ** 4 * neg).sum()
    n_pos = pos.sum().clamp(min=1.0)
    focal = -(pos_loss + neg_loss) / n_pos
    b = y.shape[0]
    reg = y[:, n_classes:].reshape(b, 4, -1)
    gathered = torch.gather(reg, 2, ind.unsqueeze(1).expand(b, 4, ind.shape[1]))  # b, 4, k
    m = mask.unsqueeze(1)
    denom = mask.sum().clamp(min=1.0)
    l_size = (torch.abs(gathered[:, :2] - size.transpose(1, 2)) * m).sum() / denom
    l_off = (torch.abs(gathered[:, 2:] - off.transpose(1, 2)) * m).sum() / denom
    loss = focal + 0.5 * l_size + l_off
    return loss, {"focal": focal.item(), "size": l_size.item(), "offset": l_off.item()}


def export(model, out: Path, names: list[str], sizes: dict | None = None,  # type: ignore[no-untyped-def]
           siblings: list | None = None, profiles: dict | None = None) -> None:
    """ONNX (opset 13, fixed 1x3x240x320 input: cv2.dnn runs fixed shapes fastest) + names YAML, with
    the classes' geometry and size siblings from the data set (``dataset build`` writes them) for
    the detector's size check."""
    import torch

    model.eval()
    out = Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    dummy = torch.zeros(1, 3, *INPUT_HW)
    torch.onnx.export(model, (dummy,), str(out), input_names=["image"], output_names=["maps"], opset_version=13,
                      dynamo=False)
    meta = {"names": names, "stride": STRIDE, "input": list(INPUT_HW), "arch": "centernet-small"}
    if sizes:
        meta["sizes"] = {n: list(sizes[n]) for n in names if n in sizes}
    if siblings:
        meta["siblings"] = [list(g) for g in siblings]
    if profiles:
        meta["profiles"] = {n: [list(p) for p in profiles[n]] for n in names if n in profiles}
    (out.with_suffix(".yaml")).write_text(yaml.safe_dump(meta, sort_keys=False, default_flow_style=None))
