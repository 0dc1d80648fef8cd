"""Property: a mutated valid mission never crashes the validator.

Valid missions (the golden ones and the demo) are mutated the ways a user's typing does:
a key deleted or renamed, a value replaced by one of another type, two scalars swapped, the
text cut short. Whatever comes out, the validator either accepts it or raises SourceErrors
whose every problem is located (a file, a line and a column >= 1, a message) - never any
other exception. A mutant the validator accepts must then build and run on the dry backend
without an internal error: "validated" has to mean "sound".
"""

from __future__ import annotations

import copy
import shutil
from pathlib import Path
from typing import Any

import pytest
import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from engine.dsl.mission import global_blackboard, root_node
from engine.dsl.validate import validate
from engine.errors import HomebotError, SourceErrors
from engine.runner import Runner

ROOT = Path(__file__).resolve().parents[2]
SOURCES = sorted((ROOT / "missions" / "golden").glob("g*.yaml")) + [ROOT / "missions" / "demo.yaml"]
ODD_VALUES = [None, 0, -1, 2.5, True, "", "x", "$nope", "$$", [], {}, [1, "a"], {"skill": "fail"}, "succeeded",
              "a b", 10**12]


@pytest.fixture(scope="module")
def workdir(tmp_path_factory: pytest.TempPathFactory) -> Path:
    work = tmp_path_factory.mktemp("mutants")
    shutil.copytree(ROOT / "missions" / "golden", work / "golden")
    return work / "golden"


def _paths(data: Any, prefix: tuple = ()) -> list[tuple]:
    out = [prefix]
    if isinstance(data, dict):
        for k, v in data.items():
            out.extend(_paths(v, prefix + (k,)))
    elif isinstance(data, list):
        for i, v in enumerate(data):
            out.extend(_paths(v, prefix + (i,)))
    return out


def _get(data: Any, path: tuple) -> Any:
    for step in path:
        data = data[step]
    return data


def _mutate(data: Any, draw: Any) -> Any:
    paths = [p for p in _paths(data) if p]
    path = draw(st.sampled_from(paths))
    parent = _get(data, path[:-1])
    key = path[-1]
    kind = draw(st.sampled_from(["delete", "rename", "retype", "swap"]))
    if kind == "delete":
        del parent[key]
    elif kind == "rename" and isinstance(parent, dict):
        new = draw(st.sampled_from(["skil", "transition", "state", "initial", "params", "x", "on_entry", "remap"]))
        parent[new] = parent.pop(key)
    elif kind == "swap":
        other = draw(st.sampled_from(paths))
        try:
            oparent = _get(data, other[:-1])
            a, b = copy.deepcopy(parent[key]), copy.deepcopy(oparent[other[-1]])
            parent[key], oparent[other[-1]] = b, a
        except (KeyError, IndexError, TypeError):
            parent[key] = copy.deepcopy(draw(st.sampled_from(ODD_VALUES)))
    else:
        parent[key] = copy.deepcopy(draw(st.sampled_from(ODD_VALUES)))  # never share the module's objects
    return data


def _check(path: Path) -> None:
    try:
        (mf,) = validate(path)
    except SourceErrors as exc:
        assert exc.problems
        for p in exc.problems:
            assert p.file and p.message
            assert p.line >= 1 and p.column >= 1
        return
    # accepted: then it must also build and run on the dry backend without an internal error
    # (a HomebotError, such as a skill refusing a value at run time, is a user-level error)
    try:
        Runner(root_node(mf), blackboard=global_blackboard(mf), max_ticks=300).run()
    except HomebotError:
        pass


@settings(max_examples=300, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(data=st.data(), source=st.sampled_from(SOURCES), rounds=st.integers(1, 3))
def test_mutated_missions_never_crash_the_validator(workdir: Path, data: st.DataObject, source: Path,
                                                    rounds: int) -> None:
    doc = yaml.safe_load(source.read_text())
    for _ in range(rounds):
        if not isinstance(doc, dict | list) or not _paths(doc)[1:]:
            break
        doc = _mutate(doc, data.draw)
    target = workdir / "mutant.yaml"
    target.write_text(yaml.safe_dump(doc, sort_keys=False))
    _check(target)


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(source=st.sampled_from(SOURCES), cut=st.floats(0, 1))
def test_truncated_missions_never_crash_the_validator(workdir: Path, source: Path, cut: float) -> None:
    text = source.read_text()
    target = workdir / "truncated.yaml"
    target.write_text(text[: int(len(text) * cut)])
    _check(target)


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(source=st.sampled_from(SOURCES), junk=st.binary(min_size=1, max_size=8), at=st.floats(0, 1))
def test_missions_with_junk_bytes_never_crash_the_validator(workdir: Path, source: Path, junk: bytes,
                                                            at: float) -> None:
    raw = source.read_bytes()
    i = int(len(raw) * at)
    target = workdir / "junk.yaml"
    target.write_bytes(raw[:i] + junk + raw[i:])
    _check(target)
