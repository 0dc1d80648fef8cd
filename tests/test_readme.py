"""The README and the --help texts are what a newcomer runs first: every example must work.

* ``.ci/run`` runs the README's test command as written, one part per line (a green CI means the
  README's set-up works).
* Every ``homebot ...`` command in the README's code blocks and inline code runs without an
  internal error, in a scratch folder beside links to the repository's folders. Commands that
  drive the simulator for long get a short path (``--max-time``); the ones that cannot be run as
  a test are skipped with the reason (``-ra`` lists them).
* Every subcommand, found from the CLI's own parser (so a new plug-in command is covered without
  an edit here), answers ``--help`` with exit 0, gives every argument a help text, and names
  only files that exist in its examples.
"""

from __future__ import annotations

import argparse
import io
import re
import shlex
import sys
from pathlib import Path

import pytest

from engine.cli import _available, _summary, build_parser, main

ROOT = Path(__file__).resolve().parents[1]
README = (ROOT / "README.md").read_text(encoding="utf-8")

SHORT_PATH: dict[str, list[str]] = {
    # `homebot repl --backend sim` reads commands from stdin: the short path types none (EOF).
}
FULL_ELSEWHERE = ("run in full, on this robot and twice with one seed, by "
                  "tests/sim/test_determinism.py (through the same `main`)")
SKIP = {
    "homebot run missions/smoke.yaml": FULL_ELSEWHERE,
    "homebot run missions/smoke.yaml --robot msr1": FULL_ELSEWHERE,
    "homebot map build --world apartment --out maps/apartment.yaml":
        "explores the home with the simulated lidar (16 s even with --budget 1); "
        "tests/navigation/test_sim_navigation.py builds maps",
    "homebot dataset build --world apartment --out DIR2000 --images 4000 --seed 2000 --views 120 --backgrounds 500":
        "how the shipped network's data was made (an hour of rendering); tests/detection/test_dataset_build.py builds a small set",
    "homebot dataset build --world apartment --out bottles --images 1500 --views 120 --backgrounds 500 --seed 3000 "
    "--focus 'iced tea,water'":
        "how the shipped network's fine-tuning data was made (4 minutes of rendering); "
        "tests/detection/test_dataset_build.py builds a small --focus set",
    "homebot perceive ../shared/benchmarks/realdata/table_scene_lms400_downsampled.pcd --planes --clusters":
        "reads a real capture from ../shared (absent in a fresh clone); tests/perception/test_geometry_realdata.py "
        "runs it when present",
}
EXPECTED_STATUS: dict[str, int] = {}
SILENT = {"homebot repl --backend sim"}
"""Commands that print nothing on their short path (the REPL at end of input)."""
STDIN = {"homebot parse --jsonl": "go to the kitchen\nfind a cup in the kitchen\n",
         "homebot repl --backend sim": ""}


def _commands() -> list[tuple[str, str | None]]:
    """(command, reason to skip or None) for every example of the README, in order."""
    found: list[str] = []
    blocks = re.findall(r"```(?:sh|bash|console)?\n(.*?)```", README, flags=re.S)
    indented = re.findall(r"(?m)^    (\S.*)$", README)
    for line in [ln for b in blocks for ln in b.splitlines()] + indented:
        for part in line.split("&&"):
            part = part.strip()
            if part.startswith(("homebot ", "python ", "pip ")):
                found.append(re.sub(r"\s+#.*$", "", part).strip())
    for inline in re.findall(r"`((?:homebot|python|pip) [^`]*)`", README):
        found.append(" ".join(inline.split()))
    out: list[tuple[str, str | None]] = []
    for cmd in dict.fromkeys(found):
        if cmd.startswith("pip "):
            out.append((cmd, "installs homebot: .ci/run and the fresh-clone check run it"))
        elif cmd.startswith("python "):
            out.append((cmd, "a benchmark harness (minutes of timing, not a test: DESIGN.md)"))
        elif re.search(r"\b[A-Z]{3,}\b|\[|\||\.\.\.", cmd):
            out.append((cmd, "a synopsis (placeholders, alternatives, `...`), not an example"))
        elif re.match(r"homebot bench \w", cmd):
            out.append((cmd, "a benchmark run (minutes of simulation; benchmarks are never timed tests: DESIGN.md)"))
        else:
            out.append((cmd, SKIP.get(cmd)))
    return out


COMMANDS = _commands()


def test_ci_runs_the_readme_test_command_verbatim() -> None:
    (setup,) = re.findall(r"Run the tests:\n\n    (.+)\n", README)
    assert setup == "pip install -e '.[test]' && pytest -q"
    ci = (ROOT / ".ci" / "run").read_text().splitlines()
    parts = setup.split(" && ")  # under `set -e`, consecutive lines run as `&&` does
    assert any(ci[i : i + len(parts)] == parts for i in range(len(ci))), (
        "the README's test command must run in .ci/run as written: its parts as consecutive lines")
    assert any(line.startswith("set -euo pipefail") for line in ci)
    (install,) = re.findall(r"headless\):\n\n    (.+)\n", README)
    assert install == "pip install -e . && homebot run missions/smoke.yaml"


def test_the_readme_has_examples_of_every_command_group() -> None:
    runnable = {cmd.split()[1] for cmd, skip in COMMANDS if skip is None and cmd.startswith("homebot ")}
    assert {"run", "world", "parse", "repl", "validate", "trace", "graph", "robot", "nav"} <= runnable


@pytest.fixture
def scratch(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    for name in ("missions", "skills", "sim", "robots", "benchmarks"):
        (tmp_path / name).symlink_to(ROOT / name)
    monkeypatch.chdir(tmp_path)
    return tmp_path


@pytest.mark.parametrize("command,skip", COMMANDS, ids=[c for c, _ in COMMANDS])
def test_readme_example_runs(command: str, skip: str | None, scratch: Path, monkeypatch: pytest.MonkeyPatch,
                             capsys: pytest.CaptureFixture[str]) -> None:
    if skip:
        pytest.skip(skip)
    argv = shlex.split(command)
    stdin = STDIN.get(command, "")
    if "<" in argv:  # `homebot parse --jsonl < commands.txt`: the README's reader brings the file
        i = argv.index("<")
        argv = argv[:i]
        stdin = STDIN.get(" ".join(argv), stdin)
    monkeypatch.setattr(sys, "stdin", io.StringIO(stdin))
    if command == "homebot trace demo.jsonl --at 10":  # the README makes it with the line before
        assert main(["run", "missions/demo.yaml", "--backend", "dry", "--trace", "demo.jsonl"]) == 0
        capsys.readouterr()
    code = main(argv[1:] + SHORT_PATH.get(command, []))
    out, err = capsys.readouterr()
    assert "internal error" not in err and "Traceback" not in err, err
    assert code == EXPECTED_STATUS.get(command, 0), (code, err[-2000:])
    assert out or err or command in SILENT


def _subcommands() -> list[list[str]]:
    table = {n: (m, s or _summary(m)) for n, (m, s) in _available().items()}
    paths: list[list[str]] = []

    def walk(parser: argparse.ArgumentParser, path: list[str]) -> None:
        paths.append(path)
        for action in parser._actions:
            if isinstance(action, argparse._SubParsersAction):
                for name, sub in action.choices.items():
                    walk(sub, path + [name])

    walk(build_parser(table), [])
    return paths


SUBCOMMANDS = _subcommands()


@pytest.mark.parametrize("path", SUBCOMMANDS, ids=[" ".join(p) or "homebot" for p in SUBCOMMANDS])
def test_every_subcommand_has_help(path: list[str], capsys: pytest.CaptureFixture[str]) -> None:
    assert main(path + ["--help"]) == 0
    out, err = capsys.readouterr()
    assert out.startswith("usage: homebot" + "".join(" " + p for p in path)) and not err, err
    for named in re.findall(r"\b((?:missions|skills|sim|robots|grammars)/[\w/.-]+\.(?:yaml|yml|lark|pgm))\b", out):
        assert (ROOT / named).exists(), f"`homebot {' '.join(path)} --help` names {named}, which does not exist"


def test_every_argument_has_a_help_text() -> None:
    table = {n: (m, s or _summary(m)) for n, (m, s) in _available().items()}
    missing: list[str] = []

    def walk(parser: argparse.ArgumentParser, path: list[str]) -> None:
        for action in parser._actions:
            if isinstance(action, argparse._SubParsersAction):
                for name, sub in action.choices.items():
                    walk(sub, path + [name])
            elif not action.help and not isinstance(action, argparse._HelpAction):
                missing.append(f"homebot {' '.join(path)} {'/'.join(action.option_strings) or action.dest}")

    walk(build_parser(table), [])
    assert not missing, "arguments without help: " + "; ".join(missing)
