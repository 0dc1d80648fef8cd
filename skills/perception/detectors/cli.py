"""``homebot detector``: train homebot's default detector, list the back ends, run one on an image.

    homebot detector list
    homebot detector train --data data/apartment --out my_detector.onnx --minutes 14
    homebot detector train --data data/apartment --out my_detector.onnx --cpu-minutes 60
    homebot detector detect frame.png [--detector yolo --model best.onnx]
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from engine.errors import HomebotError

SUMMARY = "train homebot's CPU object detector, list detector back ends, run one on an image"
DESCRIPTION = (
    "homebot's default detector is a small CenterNet trained here with PyTorch on the CPU and run with OpenCV's "
    "DNN module (no torch at run time). `train` needs the train extra: pip install -e '.[train]'."
)
EPILOG = """examples:
  homebot detector list
  homebot dataset build --world apartment --out data/apartment
  homebot detector train --data data/apartment --out my_detector.onnx --minutes 14
  homebot detector train --data data/apartment --out my_detector.onnx --cpu-minutes 60   # 2 cores x 30 min
  homebot dataset build --world apartment --out data/bottles --images 1200 --seed 3000 --focus 'iced tea,water'
  homebot detector train --data data/apartment --data data/bottles --init my_detector.pt --out tuned.onnx \\
      --cpu-minutes 20 --lr 0.0006 --focus 'iced tea,water'
  homebot detector detect frame.png --model my_detector.onnx
  homebot detector detect frame.png --detector yolo --model best.onnx --jsonl
"""


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.formatter_class = argparse.RawDescriptionHelpFormatter
    parser.epilog = EPILOG
    sub = parser.add_subparsers(dest="detector_command", metavar="ACTION", required=True)
    sub.add_parser("list", help="the registered detector back ends (entry points homebot.detectors)")
    t = sub.add_parser("train", help="train the default detector on a `homebot dataset build` directory",
                       epilog=EPILOG, formatter_class=argparse.RawDescriptionHelpFormatter)
    t.add_argument("--data", required=True, action="append", help="data set directory (with data.yaml) or the data.yaml "
                   "itself; give it again to train on several data sets as one (e.g. a --focus build beside the main one)")
    t.add_argument("--out", required=True, help="ONNX file to write (a .yaml of class names is written beside it)")
    t.add_argument("--minutes", type=float, default=14.0, help="wall-clock training budget (default 14)")
    t.add_argument("--cpu-minutes", type=float, default=None, help="CPU-time budget instead (all threads of the run "
                   "together): what a shared machine gives reproducibly; 2 cores x 30 min = 60")
    t.add_argument("--batch", type=int, default=12, help="crops per step (default 12)")
    t.add_argument("--lr", type=float, default=2e-3, help="peak learning rate (default 0.002)")
    t.add_argument("--width", type=int, default=24, help="base channel width of the network (default 24)")
    t.add_argument("--seed", type=int, default=0, help="random seed (default 0)")
    t.add_argument("--focus", default=None, help="comma-separated classes whose images are drawn three times as often "
                   "(a fine-tune's hard examples), e.g. 'iced tea,fork'")
    t.add_argument("--init", default=None, help="go on training from these PyTorch weights (the .pt an earlier run wrote)")
    t.add_argument("--threads", type=int, default=1, help="torch threads (default 1: on a shared machine more threads "
                   "spin against each other; a step was 10x slower with 2 under load)")
    d = sub.add_parser("detect", help="run a detector on an RGB image and print the boxes")
    d.add_argument("image", help="PNG or JPEG file")
    d.add_argument("--detector", default="default", help="back end name (default, yolo, ...; see `list`)")
    d.add_argument("--model", default=None, help="model file for default or yolo")
    d.add_argument("--score", type=float, default=None, help="score threshold")
    d.add_argument("--jsonl", action="store_true", help="one JSON object per detection")


def run(args: argparse.Namespace) -> int:
    if args.detector_command == "list":
        from skills.perception.detectors import detector_names

        for name in detector_names():
            print(name)
        return 0
    if args.detector_command == "train":
        return _train(args)
    return _detect(args)


def _train(args: argparse.Namespace) -> int:
    from rich.progress import BarColumn, Progress, TextColumn, TimeElapsedColumn

    data_yamls = []
    for d in args.data:
        data = Path(d)
        data_yaml = data / "data.yaml" if data.is_dir() else data
        if not data_yaml.exists():
            raise HomebotError(f"--data {d}: no data.yaml there", hint="build one with `homebot dataset build --out DIR`")
        data_yamls.append(data_yaml)
    out = Path(args.out)
    if out.suffix != ".onnx":
        raise HomebotError(f"--out {out}: the model is written as ONNX", hint="name it something.onnx")
    if args.minutes <= 0 or args.batch < 1 or (args.cpu_minutes is not None and args.cpu_minutes <= 0):
        raise HomebotError("--minutes and --cpu-minutes must be positive and --batch at least 1", hint="e.g. --cpu-minutes 60")
    if args.init and not Path(args.init).is_file():
        raise HomebotError(f"--init {args.init}: no such file", hint="the .pt an earlier `detector train` wrote beside its .onnx")
    budget = args.cpu_minutes if args.cpu_minutes else args.minutes
    try:
        import torch  # noqa: F401
    except ImportError:
        raise HomebotError("training needs PyTorch, which is not installed", hint="pip install -e '.[train]'") from None
    from skills.perception.detectors.train import train

    with Progress(TextColumn("training"), BarColumn(), TextColumn("{task.fields[info]}"), TimeElapsedColumn()) as bar:
        task = bar.add_task("train", total=budget * 60.0, info="")

        def progress(p: dict) -> None:
            if p["step"] % 10 == 0 or p["step"] == 1:
                bar.update(task, completed=p["elapsed"],
                           info=f"step {p['step']}  loss {p['loss']:.3f} (heat {p['focal']:.3f} size {p['size']:.3f} off {p['offset']:.3f})")

        r = train(data_yamls, out, minutes=args.minutes, cpu_minutes=args.cpu_minutes, batch=args.batch, lr=args.lr, width=args.width, seed=args.seed,
                  threads=args.threads, progress=progress, init=Path(args.init) if args.init else None,
                  focus=[n.strip() for n in args.focus.split(",") if n.strip()] if args.focus else None)
    print(f"wrote {out} ({r['bytes'] / 1e6:.2f} MB, {r['classes']} classes): {r['steps']} steps, {r['crops']} crops of "
          f"{r['images']} images in {r['seconds'] / 60:.1f} min"
          + (f" ({r['cpu_seconds'] / 60:.1f} CPU-min)" if r.get("cpu_seconds") is not None else "")
          + f", final loss {r['loss']:.3f}")
    return 0


def _detect(args: argparse.Namespace) -> int:
    import cv2
    import numpy as np

    from robots.hal import CameraIntrinsics, RGBDImage
    from skills.perception.detectors import load_detector

    bgr = cv2.imread(args.image, cv2.IMREAD_COLOR) if Path(args.image).is_file() else None
    if bgr is None:
        raise HomebotError(f"{args.image}: not a readable image", hint="give a PNG or JPEG file")
    rgb = cv2.cvtColor(bgr, cv2.COLOR_BGR2RGB)
    options: dict = {}
    if args.model:
        options["model"] = args.model
    if args.score is not None:
        options["score_threshold"] = args.score
    det = load_detector(args.detector, where="--detector", **options)
    h, w = rgb.shape[:2]
    image = RGBDImage(rgb, np.full((h, w), np.nan, np.float32), CameraIntrinsics.from_fov(w, h, 1.047), np.eye(4))
    for d in det.detect(image):
        if args.jsonl:
            print(json.dumps(d.model_dump()))
        else:
            x0, y0, x1, y1 = d.box
            print(f"{d.label:<14} {d.score:.2f}  [{x0:.0f} {y0:.0f} {x1:.0f} {y1:.0f}]")
    return 0
