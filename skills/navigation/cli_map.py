"""``homebot map``: build occupancy maps by driving the simulated robot, and inspect map files.

``homebot map build --world NAME --out FILE.yaml`` explores the world with the robot's lidar
(frontier exploration, the base's own motion, no teleporting), integrating every scan at the
pose the robot estimates (ICP-based SLAM on wheel odometry and the IMU, sensor noise on), and
writes a ROS ``map_server`` map plus ``FILE.doors.yaml``: the world's doors (the hinged ones are
opened for the build, so the rooms behind them are mapped; doorways to outside close the map at
the house's edge). ``homebot map survey FILE.yaml`` drives a route on an existing map and writes
its localisation layer ``FILE.loc.yaml`` (:mod:`skills.navigation.survey`). ``homebot map info
FILE.yaml`` validates a map file and prints its size and free area.
"""

from __future__ import annotations

import argparse
import sys
import time

SUMMARY = "build an occupancy map by exploring a simulated world with the lidar; inspect map files"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.formatter_class = argparse.RawDescriptionHelpFormatter
    parser.epilog = ("examples:\n  homebot map build --world apartment --out maps/apartment.yaml\n"
                     "  homebot map survey skills/navigation/maps/apartment.yaml --world apartment\n"
                     "  homebot map info skills/navigation/maps/apartment.yaml")
    sub = parser.add_subparsers(dest="map_command", metavar="ACTION", required=True)
    b = sub.add_parser("build", help="explore a world with the robot's lidar and save the map",
                       formatter_class=argparse.RawDescriptionHelpFormatter,
                       description="Explore a simulated world with the robot's own base and lidar (frontier\n"
                                   "exploration), mapping at the pose the robot estimates (wheel odometry + IMU,\n"
                                   "corrected by ICP scan matching against the map so far), with sensor noise and\n"
                                   "odometry drift on. Writes FILE.yaml + FILE.pgm (ROS map_server) and FILE.doors.yaml.",
                       epilog="examples:\n"
                              "  homebot map build --world apartment --out maps/apartment.yaml\n"
                              "  homebot map build --world lab --out /tmp/lab.yaml --budget 120\n"
                              "  homebot map build --world apartment --out /tmp/a.yaml --doors as-is --ideal-sensors\n"
                              "  homebot world generate --seed 123 --out h.yaml && homebot map build --world h.yaml")
    b.add_argument("--world", default=None, help="world name or file (default: the default world)")
    b.add_argument("--robot", default="hsr", help="robot to drive (default hsr)")
    b.add_argument("--out", default=None,
                   help="output map .yaml (a .pgm is written beside it); default: the cache keyed by the world file's "
                        "content (~/.cache/homebot/maps/world-<hash>.yaml), which navigation then uses for that "
                        "world, and an existing cached map is kept (pass --out to rebuild)")
    b.add_argument("--seed", type=int, default=0, help="seed of the backend's noise and placements (default 0)")
    b.add_argument("--resolution", type=float, default=0.05, help="metres per cell (default 0.05)")
    b.add_argument("--budget", type=float, default=600.0, help="simulated seconds of exploring at most")
    b.add_argument("--backend", default="sim", help="backend to drive (default sim)")
    b.add_argument("--doors", choices=("open", "as-is"), default="open",
                   help="open: open every hinged door for the build so the rooms behind are mapped (default); "
                        "as-is: leave them as the world has them")
    b.add_argument("--ideal-sensors", action="store_true", help="sensors without noise (noise is on by default)")
    b.add_argument("--no-scan-matching", action="store_true",
                   help="map on dead reckoning alone (odometry + IMU, no ICP): to see what scan matching adds")
    b.add_argument("--quiet", action="store_true", help="no progress lines while exploring")
    v = sub.add_parser("survey", help="drive a route on a map and write its localisation layer (MAP.loc.yaml)",
                       formatter_class=argparse.RawDescriptionHelpFormatter,
                       description="Drive the robot along named locations (the navigate skill, localising in MAP)\n"
                                   "while the ICP SLAM of `map build` maps every other tick from the world's\n"
                                   "robot_start, and write MAP.loc.yaml + .png: the surfaces where the laser\n"
                                   "measured them on a 1 cm grid, which the localiser then uses instead of MAP's\n"
                                   "5 cm cells (planning stays on MAP). Hinged doors are opened first.",
                       epilog="examples:\n"
                              "  homebot map survey skills/navigation/maps/apartment.yaml --world apartment\n"
                              "  homebot map survey maps/a.yaml --world apartment --route 'desk,bed,sink' --out /tmp/a.loc.yaml")
    v.add_argument("map", help="map .yaml to survey (the robot plans and localises on it)")
    v.add_argument("--world", default=None, help="world name or file (default: the default world)")
    v.add_argument("--robot", default="hsr", help="robot to drive (default hsr)")
    v.add_argument("--seed", type=int, default=0, help="seed of the backend's noise (default 0)")
    v.add_argument("--route", default=None, help="comma-separated location names (default: the apartment's survey)")
    v.add_argument("--out", default=None, help="output .yaml (default: MAP.loc.yaml beside the map)")
    v.add_argument("--backend", default="sim", help="backend to drive (default sim)")
    v.add_argument("--quiet", action="store_true", help="no progress lines")
    i = sub.add_parser("info", help="validate a map file and print its size")
    i.add_argument("map", help="map .yaml")


def build_map(backend, robot: str, resolution: float = 0.05, budget: float = 600.0, doors: str = "open",  # type: ignore[no-untyped-def]
              scan_matching: bool = True, log=lambda s: None):
    """Explore ``backend``'s world and return (grid, door entries, explore report): the pipeline
    of ``homebot map build`` (the map benchmark runs the same one and scores it)."""
    from skills.navigation.doors import close_boundaries, doors_from_world
    from skills.navigation.explore import crop_to_known, explore
    from skills.navigation.limits import BaseLimits
    from skills.navigation.world_data import places

    if backend.robot is None or not backend.robot.has("lidar"):
        from engine.errors import NotAvailable

        raise NotAvailable("the backend gives no robot with a lidar", hint="use --backend sim")
    wpath = getattr(backend, "world_path", None)
    world_doors = doors_from_world(wpath) if wpath is not None else []
    if doors == "open" and hasattr(backend, "open_doors"):
        backend.open_doors([d.name for d in world_doors if d.kind == "door"])
    # the map frame is the world's: the robot is told where it starts (amcl's initial pose)
    start = places(wpath).start if wpath is not None else None
    rep = explore(backend.robot, backend.step, BaseLimits.for_robot(robot), resolution=resolution, budget=budget,
                  log=log, scan_matching=scan_matching, initial_pose=start)
    return crop_to_known(close_boundaries(rep.grid, world_doors, inside=rep.start[:2])), world_doors, rep


def save_surfaces(rep, grid, map_yaml, doors=()):  # type: ignore[no-untyped-def]
    """Write ``<map>.loc.yaml``: the surfaces where the laser measured them, on a 1 cm grid
    (:func:`skills.navigation.mapping.surface_grid`), the map the robot's localiser uses, closed
    at the boundary doorways as the map is (the laser measures no surface there: open, a wrong
    pose's beams out of the doorway would count neither way, see :mod:`skills.navigation.survey`)."""
    from robots.localisation.maps import save_localisation_map
    from skills.navigation.doors import close_boundaries
    from skills.navigation.mapping import surface_grid

    if getattr(rep, "mapper", None) is None:
        return None
    layer = close_boundaries(surface_grid(rep.mapper, grid), list(doors), inside=rep.start[:2])
    return save_localisation_map(layer, map_yaml)


def build(args: argparse.Namespace) -> int:
    from engine.registry import backend_factory
    from skills.navigation.doors import save_doors
    from skills.navigation.mapio import save_map

    t0 = time.perf_counter()
    options: dict = {"ideal_sensors": True} if args.ideal_sensors else {}
    backend = backend_factory(args.backend)(robot=args.robot, world=args.world, seed=args.seed, **options)
    if args.out is None:  # cached by the world file's content: built once per distinct home
        from robots.localisation.maps import content_map_path

        wfile = getattr(backend, "world_path", None)
        cached = content_map_path(wfile) if wfile is not None else None
        if cached is None:
            backend.close()
            from engine.errors import HomebotError

            raise HomebotError("this backend names no world file to cache the map by", hint="pass --out FILE.yaml")
        if cached.is_file():
            backend.close()
            print(f"map of {wfile} is cached: {cached} (pass --out FILE.yaml to build it again)")
            return 0
        cached.parent.mkdir(parents=True, exist_ok=True)
        args.out = str(cached)
    try:
        log = (lambda s: None) if args.quiet else (lambda s: print(s, file=sys.stderr))
        grid, world_doors, rep = build_map(backend, args.robot, args.resolution, args.budget, args.doors,
                                           not args.no_scan_matching, log)
    finally:
        backend.close()
    path = save_map(grid, args.out)
    doors = save_doors(world_doors, path)
    save_surfaces(rep, grid, path, world_doors)
    g = grid
    free = float((g.data == 0).sum()) * g.resolution**2
    print(f"wrote {path}{f' and {doors.name}' if doors else ''} ({g.shape[1]}x{g.shape[0]} cells at {g.resolution:g} m, "
          f"{free:.1f} m^2 free): {rep.goals} frontiers, {rep.distance:.1f} m driven, {rep.sim_time:.0f} s simulated in "
          f"{time.perf_counter() - t0:.0f} s, {rep.matched}/{rep.scans} scans matched by ICP; stopped: {rep.reason}")
    return 0


def info(args: argparse.Namespace) -> int:
    from skills.navigation.mapio import load_map

    g = load_map(args.map)
    xmin, ymin, xmax, ymax = g.extent()
    n = g.data.size
    print(f"{args.map}: {g.shape[1]}x{g.shape[0]} cells at {g.resolution:g} m, x {xmin:.2f}..{xmax:.2f}, "
          f"y {ymin:.2f}..{ymax:.2f}; free {100 * (g.data == 0).sum() / n:.0f}%, occupied "
          f"{100 * (g.data == 100).sum() / n:.0f}%, unknown {100 * (g.data == -1).sum() / n:.0f}%")
    return 0


def survey_cmd(args: argparse.Namespace) -> int:
    from pathlib import Path

    from engine.errors import HomebotError
    from engine.registry import backend_factory
    from robots.localisation.maps import localisation_map_path, save_map
    from skills.navigation.doors import doors_from_world, load_doors
    from skills.navigation.limits import BaseLimits
    from skills.navigation.mapio import load_map
    from skills.navigation.survey import DEFAULT_ROUTE, survey
    from skills.navigation.world_data import places

    t0 = time.perf_counter()
    grid = load_map(args.map)
    route = [r.strip() for r in args.route.split(",") if r.strip()] if args.route else list(DEFAULT_ROUTE)
    backend = backend_factory(args.backend)(robot=args.robot, world=args.world, seed=args.seed, map=args.map)
    try:
        wpath = getattr(backend, "world_path", None)
        if wpath is None:
            raise HomebotError("this backend names no world file (its robot_start fixes the map frame)",
                               hint="use --backend sim")
        P = places(wpath)
        unknown = [r for r in route if r not in P.approaches]
        if unknown:
            raise HomebotError(f"unknown location(s) in --route: {', '.join(unknown)}",
                               hint=f"locations with an approach pose: {', '.join(sorted(P.approaches))}")
        if hasattr(backend, "open_doors"):
            backend.open_doors([d.name for d in doors_from_world(wpath) if d.kind == "door"])
        log = (lambda s: None) if args.quiet else (lambda s: print(s, file=sys.stderr))
        layer, _, stats = survey(backend, grid, route, P.start, BaseLimits.for_robot(args.robot).radius, log=log,
                                 doors=load_doors(args.map) or doors_from_world(wpath))
    finally:
        backend.close()
    out = Path(args.out) if args.out else localisation_map_path(args.map)
    save_map(layer, out, image=out.with_suffix(".png").name)
    ok = sum(o == "succeeded" for _, o in stats["legs"])
    print(f"wrote {out} ({layer.shape[1]}x{layer.shape[0]} cells at {layer.resolution:g} m): {ok}/{len(route)} legs "
          f"driven, {stats['matched']}/{stats['scans']} scans matched by ICP, {time.perf_counter() - t0:.0f} s")
    return 0


def run(args: argparse.Namespace) -> int:
    if args.map_command == "survey":
        return survey_cmd(args)
    return build(args) if args.map_command == "build" else info(args)
