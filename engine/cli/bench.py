"""``homebot bench [NAME]``: list and run the speed harnesses under ``benchmarks/``.

Benchmarks are scripts, never timed tests: each prints its own figures. A script named
``<peer>_adapter.py`` is an adapter for the peer harness ``../shared/benchmarks/peers/<peer>.py``
(it defines what the harness times, in the same process as py_trees and transitions); running it
runs that harness with ``--adapter <script>``.
"""

from __future__ import annotations

import argparse
import ast
import os
import subprocess
import sys
from pathlib import Path

from engine.cli import status
from engine.errors import HomebotError, NotAvailable

SUMMARY = "run the speed benchmarks under benchmarks/"
DESCRIPTION = """\
Without NAME, list the benchmark scripts under benchmarks/ with their one-line summaries. With
NAME, run that script (arguments after NAME are passed on); it prints its own figures."""
EPILOG = """\
examples:
  homebot bench                          # list them
  homebot bench bt_tick_adapter          # engine tick speed beside py_trees and transitions
  homebot bench nav_speed --help         # arguments after NAME go to the script"""


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.formatter_class = argparse.RawDescriptionHelpFormatter
    parser.epilog = EPILOG
    parser.add_argument("name", nargs="?", metavar="NAME", help="the benchmark to run (a script's name)")
    parser.add_argument("args", nargs=argparse.REMAINDER, help="arguments for the script")


def benchmarks_dir() -> Path:
    """``benchmarks/`` of the checkout homebot is installed from (editable install)."""
    here = Path(__file__).resolve().parents[2] / "benchmarks"
    if not here.is_dir():
        raise NotAvailable("no benchmarks/ directory next to this homebot installation",
                           hint="benchmarks ship with the source checkout; install with `pip install -e .`")
    return here


def summary(script: Path) -> str:
    """The first line of a script's module docstring, read without importing it."""
    try:
        doc = ast.get_docstring(ast.parse(script.read_text(encoding="utf-8")))
    except (SyntaxError, UnicodeDecodeError, OSError):
        return "(unreadable)"
    return (doc or "").strip().split("\n")[0]


def scripts() -> dict[str, Path]:
    return {p.stem: p for p in sorted(benchmarks_dir().glob("*.py")) if not p.name.startswith("_")}


def command(name: str, args: list[str]) -> list[str]:
    """The command line that runs benchmark ``name``."""
    table = scripts()
    if name not in table:
        from engine.registry import unknown_name_hint

        raise HomebotError(f"unknown benchmark {name!r}", hint=unknown_name_hint(name, set(table), "benchmarks"))
    script = table[name]
    if name.endswith("_adapter"):
        peer = name[: -len("_adapter")]
        root = script.parents[1]
        for shared in (root.parent / "shared", root.parent.parent / "shared"):
            harness = shared / "benchmarks" / "peers" / f"{peer}.py"
            if harness.exists():
                return [sys.executable, str(harness), "--adapter", str(script), *args]
        raise NotAvailable(f"benchmark {name!r} is an adapter for ../shared/benchmarks/peers/{peer}.py, "
                           "which is not here", hint="the peer harnesses live in the shared directory beside "
                                                     "the checkout")
    return [sys.executable, str(script), *args]


def run(args: argparse.Namespace) -> int:
    if not args.name:
        table = scripts()
        if not table:
            print("no benchmarks yet under benchmarks/")
            return status.SUCCESS
        width = max(len(n) for n in table)
        for name, path in table.items():
            print(f"{name:<{width}}  {summary(path)}")
        return status.SUCCESS
    cmd = command(args.name, list(args.args))
    env = dict(os.environ)
    root = str(Path(__file__).resolve().parents[2])
    env["PYTHONPATH"] = root + (os.pathsep + env["PYTHONPATH"] if env.get("PYTHONPATH") else "")
    return subprocess.call(cmd, env=env)
