"""``homebot dataset build``: the detector's training set, rendered from the object library and a world.

    homebot dataset build --world apartment --out data/apartment
    homebot dataset build --world apartment --out /tmp/tiny --images 8 --views 6 --seed 3
"""

from __future__ import annotations

import argparse
from pathlib import Path

from engine.errors import HomebotError

SUMMARY = "render the object library on a turntable and composite a YOLO-format detector data set"
DESCRIPTION = (
    "Render every model of the object library (sim/worlds/objects/library.yaml) on a turntable in an empty "
    "studio (all turntable angles, camera elevations 0-75 degrees, distances 0.45-2.2 m), cut each view out, "
    "and paste the cut-outs, lit and scaled as the robot's head camera would see them, onto views of the "
    "world's empty rooms. Writes images/{train,val}, labels/{train,val} (YOLO: class cx cy w h) and data.yaml, "
    "so `homebot detector train --data DIR` or an ultralytics `yolo train data=DIR/data.yaml` can use it."
)
EPILOG = """examples:
  homebot dataset build --world apartment --out data/apartment            # 3000 images, ~4 min
  homebot dataset build --world apartment --out /tmp/tiny --images 8 --views 6
  homebot dataset build --world apartment --out data/bottles --images 1200 --seed 3000 --focus 'iced tea,water'
"""


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.formatter_class = argparse.RawDescriptionHelpFormatter
    parser.epilog = EPILOG
    sub = parser.add_subparsers(dest="dataset_command", metavar="ACTION", required=True)
    b = sub.add_parser("build", help="render and composite a data set", description=DESCRIPTION, epilog=EPILOG,
                       formatter_class=argparse.RawDescriptionHelpFormatter)
    b.add_argument("--world", default="apartment", help="world name or .yaml whose rooms are the backgrounds and whose "
                   "object library is rendered (default apartment)")
    b.add_argument("--out", required=True, help="directory to write (created; an earlier data set there is replaced)")
    b.add_argument("--images", type=int, default=3000, help="composited images (default 3000; a tenth go to val)")
    b.add_argument("--views", type=int, default=72, help="turntable views per model (default 72)")
    b.add_argument("--backgrounds", type=int, default=None, help="room views to render (default min(images, 400))")
    b.add_argument("--seed", type=int, default=0, help="random seed of views, placements and jitter (default 0)")
    b.add_argument("--focus", default=None, help="comma-separated classes to build hard examples of (a fine-tune's extra "
                   "data): half the objects of those classes, most stood 5-16 cm from another so they hide each other, "
                   "e.g. 'iced tea,water'")


def run(args: argparse.Namespace) -> int:
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn, TimeRemainingColumn

    from sim.dataset import build_dataset

    if args.images < 1:
        raise HomebotError(f"--images {args.images}: need at least one image", hint="e.g. --images 3000")
    if args.views < 1:
        raise HomebotError(f"--views {args.views}: need at least one view per model", hint="e.g. --views 72")
    if args.backgrounds is not None and args.backgrounds < 1:
        raise HomebotError(f"--backgrounds {args.backgrounds}: need at least one room view", hint="leave it out for the default")
    out = Path(args.out)
    if out.exists() and not out.is_dir():
        raise HomebotError(f"--out {out}: exists and is not a directory", hint="give a directory name")
    if out.is_dir() and any(out.iterdir()) and not (out / "data.yaml").exists():
        raise HomebotError(f"--out {out}: directory is not empty and holds no data set",
                           hint="choose a new or empty directory (an earlier data set's directory may be reused)")
    if (out / "data.yaml").exists():
        for split in ("train", "val"):
            for sub in ("images", "labels"):
                for f in (out / sub / split).glob("*"):
                    f.unlink()
    labels = {"studio": "turntable views", "rooms": "room views", "composite": "composite images"}
    with Progress(TextColumn("{task.description:<17}"), BarColumn(), MofNCompleteColumn(), TimeElapsedColumn(),
                  TimeRemainingColumn(), transient=False) as bar:
        tasks: dict[str, int] = {}

        def progress(stage: str, done: int, total: int) -> None:
            if stage not in tasks:
                tasks[stage] = bar.add_task(labels.get(stage, stage), total=total)
            bar.update(tasks[stage], completed=done)

        report = build_dataset(args.world, out, images=args.images, seed=args.seed, views_per_model=args.views,
                               backgrounds=args.backgrounds, progress=progress,
                               focus=[n.strip() for n in args.focus.split(",") if n.strip()] if args.focus else None)
    rare = min(report["per_class"].items(), key=lambda kv: kv[1])
    print(f"wrote {out}/data.yaml: {report['images']} images ({report['val']} val), {report['boxes']} boxes of "
          f"{len(report['per_class'])} classes (fewest: {rare[0]} {rare[1]}), {report['cutouts']} cut-outs, "
          f"{report['backgrounds']} room views")
    return 0
