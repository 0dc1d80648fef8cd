"""``homebot world``: list, validate and draw the simulated worlds.

    homebot world list
    homebot world validate FILE [FILE ...]   # schema + layout + physics contact check
    homebot world show NAME --out FILE.png   # labelled top-down picture
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from engine.errors import HomebotError, SourceErrors

SUMMARY = "list, validate and draw the simulated worlds (sim/worlds/*.yaml)"
DESCRIPTION = SUMMARY + ". A world file carries the arena vocabulary and the geometry of the home."


def add_arguments(parser: argparse.ArgumentParser) -> None:
    sub = parser.add_subparsers(dest="world_command", metavar="ACTION", required=True)
    sub.add_parser("list", help="the built-in worlds with their rooms, locations and objects")
    v = sub.add_parser("validate", help="check world files; report every problem as file:line:column")
    v.add_argument("files", nargs="+", help="world names or .yaml paths")
    v.add_argument("--no-physics", action="store_true", help="skip building the world in PyBullet (contact check)")
    v.add_argument("--seed", type=int, default=0, help="placement jitter seed (default 0)")
    s = sub.add_parser("show", help="draw a labelled top-down picture of a world")
    s.add_argument("name", help="world name (`homebot world list`) or a .yaml path")
    s.add_argument("--out", required=True, help="PNG file to write")
    s.add_argument("--seed", type=int, default=0, help="placement jitter seed (default 0)")


def run(args: argparse.Namespace) -> int:
    from sim.worlds import world_names
    from sim.worlds.loader import load_world

    if args.world_command == "list":
        for name in world_names():
            w = load_world(name)
            print(f"{name}: {len(w.arena.rooms)} rooms, {len(w.arena.locations)} locations, "
                  f"{len(w.objects)} objects, {len(w.geometry.people)} people, {len(w.doors)} hinged door(s)")
        return 0
    if args.world_command == "show":
        import cv2

        from sim.worlds.topdown import render

        world = load_world(args.name, seed=args.seed)
        out = Path(args.out)
        if out.suffix.lower() not in (".png", ".jpg", ".jpeg"):
            raise HomebotError(f"cannot write {out}: use a .png or .jpg file name")
        out.parent.mkdir(parents=True, exist_ok=True)
        if not cv2.imwrite(str(out), render(world)):
            raise HomebotError(f"could not write {out}", hint="check that the directory is writable")
        print(f"wrote {out}")
        return 0
    problems = []
    for f in args.files:
        try:
            world = load_world(f, seed=args.seed)
            if not args.no_physics:
                from sim.world import check_world

                check_world(world)
            print(f"{f}: ok ({len(world.pieces)} pieces, {len(world.objects)} objects, {len(world.geometry.people)} people)")
        except SourceErrors as exc:
            problems += exc.problems
    if problems:
        print(SourceErrors(problems).render(), file=sys.stderr)
        return 1
    return 0
