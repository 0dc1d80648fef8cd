"""``homebot graph FILE``: draw a mission as Mermaid or Graphviz DOT (nested machines included)."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from engine.cli import status
from engine.dsl.problems import render_with_context
from engine.errors import SourceErrors

SUMMARY = "export a mission's state machines as Mermaid or DOT"
DESCRIPTION = """\
Draw a mission file: its machine, nested and included machines, behaviour-tree composites and
decorators as boxes inside boxes, transitions labelled with outcomes. The file is validated
first; an invalid file is reported like `homebot validate` does."""
EPILOG = """\
examples:
  homebot graph missions/demo.yaml                      # Mermaid, paste into a GitHub comment
  homebot graph missions/demo.yaml --format dot | dot -Tsvg > demo.svg
  homebot graph missions/demo.yaml --format dot -o demo.dot
  homebot run missions/demo.yaml --backend dry --trace t.jsonl
  homebot graph missions/demo.yaml --trace t.jsonl      # states the run entered, coloured"""


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.formatter_class = argparse.RawDescriptionHelpFormatter
    parser.epilog = EPILOG
    parser.add_argument("file", metavar="FILE", help="the mission file")
    parser.add_argument("--format", choices=("mermaid", "dot"), default="mermaid", help="output format (mermaid)")
    parser.add_argument("-o", "--output", metavar="PATH", help="write to PATH instead of stdout")
    parser.add_argument("--trace", metavar="FILE", help="colour the states a run entered (a `homebot run --trace` file)")


def run(args: argparse.Namespace) -> int:
    from engine.dsl.graph import render
    from engine.dsl.validate import validate

    try:
        (mf,) = validate(args.file)
    except SourceErrors as exc:
        print(render_with_context(exc.problems), file=sys.stderr)
        return status.FAILURE
    events = None
    if args.trace:
        from engine.trace import read_trace

        events = read_trace(args.trace)
    text = render(mf, args.format, events)
    if args.output:
        Path(args.output).write_text(text, encoding="utf-8")
    else:
        sys.stdout.write(text)
    return status.SUCCESS
