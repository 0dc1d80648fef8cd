"""Reading a mission file safely, keeping the line and column of every node.

A mission file is data, never code: it is composed with PyYAML's *safe* loader into a node
graph, and the nodes are turned into plain Python values (dict, list, str, int, float, bool,
None) while a side table remembers where each value and each mapping key stood in the file.
The validator then reports ``file:line:column`` for any value by its path, e.g.
``("states", "grasp", "params", "force")``.

What is refused, each with a located message instead of a crash or a hang:

* input that is not UTF-8 (the offending byte's line and column are given);
* files larger than :data:`MAX_BYTES` or with more than :data:`MAX_NODES` nodes;
* anchors and aliases (``&a`` / ``*a``) and therefore merge keys: a mission never needs them,
  and refusing them outright is the only sure defence against "billion laughs" expansion;
* tags other than YAML's standard scalar types (``!!python/object`` and friends);
* duplicate keys in a mapping (PyYAML would silently keep the last one).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import yaml
from yaml.nodes import MappingNode, Node, ScalarNode, SequenceNode

from engine.errors import SourceErrors, SourceProblem

MAX_BYTES = 1_000_000
"""A mission file above a megabyte is a generated accident, not a mission."""

MAX_NODES = 100_000
"""A cap on YAML nodes, so a pathological file cannot exhaust memory while being converted."""

Path_ = tuple[str | int, ...]
"""The path of a value inside a document: mapping keys and list indices from the root."""

_STANDARD_TAGS = {
    "tag:yaml.org,2002:str",
    "tag:yaml.org,2002:int",
    "tag:yaml.org,2002:float",
    "tag:yaml.org,2002:bool",
    "tag:yaml.org,2002:null",
    "tag:yaml.org,2002:map",
    "tag:yaml.org,2002:seq",
}


@dataclass(frozen=True, slots=True)
class Mark:
    """A 1-based line and column in a source file."""

    line: int
    column: int


@dataclass
class Document:
    """A loaded file: its plain data and where every value and key came from."""

    file: str
    data: Any
    source_lines: list[str] = field(default_factory=list)
    values: dict[Path_, Mark] = field(default_factory=dict)
    keys: dict[Path_, Mark] = field(default_factory=dict)

    def where(self, path: Path_, *, key: bool = False) -> Mark:
        """The position of the value at ``path`` (or of its mapping key), else its nearest ancestor."""
        path = tuple(path)
        if key and path in self.keys:
            return self.keys[path]
        while path:
            if path in self.values:
                return self.values[path]
            path = path[:-1]
        return self.values.get((), Mark(1, 1))

    def problem(self, path: Path_, message: str, hint: str | None = None, *, key: bool = False,
                reference: str = "invalid") -> SourceProblem:
        """A :class:`SourceProblem` located at ``path`` in this document."""
        mark = self.where(path, key=key)
        return SourceProblem(self.file, mark.line, mark.column, message, hint, reference)


def _mark(node: Node) -> Mark:
    return Mark(node.start_mark.line + 1, node.start_mark.column + 1)


def _decode(raw: bytes, file: str) -> str:
    if len(raw) > MAX_BYTES:
        raise SourceErrors([SourceProblem(
            file, 1, 1, f"file is {len(raw)} bytes, larger than the {MAX_BYTES}-byte limit for mission files",
            "split the mission into machines and `include:` them", "too-large")])
    try:
        text = raw.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        before = raw[: exc.start]
        line = before.count(b"\n") + 1
        column = exc.start - (before.rfind(b"\n") + 1) + 1
        raise SourceErrors([SourceProblem(
            file, line, column, f"file is not UTF-8 text (byte 0x{raw[exc.start]:02x} cannot be decoded)",
            "save the file as UTF-8", "not-utf8")]) from None
    return text


class _Converter:
    """Turns a composed node graph into plain values and a position table, refusing what is unsafe."""

    def __init__(self, doc: Document) -> None:
        self.doc = doc
        self.count = 0
        self.problems: list[SourceProblem] = []
        self.constructor = yaml.SafeLoader("")  # only for its safe scalar resolution

    def _problem(self, node: Node, message: str, hint: str, reference: str) -> None:
        m = _mark(node)
        self.problems.append(SourceProblem(self.doc.file, m.line, m.column, message, hint, reference))

    def convert(self, node: Node, path: Path_) -> Any:
        self.count += 1
        if self.count > MAX_NODES:
            raise _TooMany(node)
        self.doc.values[path] = _mark(node)
        if isinstance(node, ScalarNode) and node.tag == "tag:yaml.org,2002:timestamp":
            return node.value  # a date is just text in a mission (no datetime objects)
        if node.tag not in _STANDARD_TAGS:
            self._problem(node, f"YAML tag {node.tag!r} is not allowed in a mission file",
                          "mission files hold plain data: mappings, lists, strings, numbers, booleans",
                          "unsafe-tag")
            return None
        if isinstance(node, ScalarNode):
            try:
                return self.constructor.construct_object(node, deep=True)
            except (yaml.YAMLError, ValueError) as exc:
                self._problem(node, f"cannot read value {node.value!r}: {exc}", "quote it to make it a string",
                              "bad-scalar")
                return None
        if isinstance(node, SequenceNode):
            return [self.convert(child, path + (i,)) for i, child in enumerate(node.value)]
        if isinstance(node, MappingNode):
            out: dict[Any, Any] = {}
            for knode, vnode in node.value:
                self.count += 1
                if isinstance(knode, ScalarNode) and knode.value == "<<":
                    self._problem(knode, "merge keys (`<<`) are not allowed in mission files",
                                  "write the keys out, or put shared parts in a machine and `include:` it",
                                  "alias")
                    continue
                if not isinstance(knode, ScalarNode) or knode.tag not in _STANDARD_TAGS:
                    self._problem(knode, "a mapping key must be a plain scalar", "use a name such as `grasp:`",
                                  "bad-key")
                    continue
                key = self.constructor.construct_object(knode)
                if not isinstance(key, str | int | float | bool) and key is not None:
                    self._problem(knode, "a mapping key must be a plain scalar", "use a name", "bad-key")
                    continue
                key = str(key) if not isinstance(key, str) else key
                if key in out:
                    first = self.doc.keys[path + (key,)]
                    self._problem(knode, f"duplicate key {key!r} (first defined at line {first.line})",
                                  "remove one of them; YAML would silently keep only the last", "duplicate-key")
                    continue
                self.doc.keys[path + (key,)] = _mark(knode)
                out[key] = self.convert(vnode, path + (key,))
            return out
        raise AssertionError(f"unknown YAML node {node!r}")  # pragma: no cover


class _TooMany(Exception):
    def __init__(self, node: Node) -> None:
        self.node = node


class _NoAliasComposer(yaml.SafeLoader):
    """The safe loader, but an anchor or alias is an error at its position (no expansion at all)."""

    def compose_node(self, parent: Node | None, index: Any) -> Node | None:  # type: ignore[override]
        event = self.peek_event()
        if isinstance(event, yaml.AliasEvent):
            raise _AliasFound(event.start_mark, f"alias *{event.anchor}")
        anchor = getattr(event, "anchor", None)
        if anchor is not None:
            raise _AliasFound(event.start_mark, f"anchor &{anchor}")
        return super().compose_node(parent, index)


class _Composed(Exception):
    """Internal: the fast path composed the file; skip the pure-Python composer."""


def _compose_fast(text: str) -> Node | None:
    """Compose with libyaml when PyYAML has it (60x faster on a 1000-state mission).

    Anchors and aliases are looked for in libyaml's event stream first, so an alias is never
    composed. Any problem at all returns None: the pure-Python path then reports it with its
    exact position and message, so both paths give the same errors.
    """
    if not getattr(yaml, "__with_libyaml__", False):
        return None
    try:
        for event in yaml.parse(text, Loader=yaml.CSafeLoader):
            if isinstance(event, yaml.AliasEvent) or getattr(event, "anchor", None) is not None:
                return None
        loader = yaml.CSafeLoader(text)
        try:
            return loader.get_single_node()
        finally:
            loader.dispose()
    except Exception:  # noqa: BLE001 - the precise report comes from the pure-Python composer
        return None


class _AliasFound(Exception):
    def __init__(self, mark: yaml.Mark, what: str) -> None:
        self.mark = mark
        self.what = what


def load_text(text: str | bytes, file: str = "<string>") -> Document:
    """Parse mission YAML from text into a :class:`Document`; every problem raises :class:`SourceErrors`."""
    if isinstance(text, bytes):
        text = _decode(text, file)
    elif len(text.encode("utf-8", "surrogatepass")) > MAX_BYTES:
        raise SourceErrors([SourceProblem(file, 1, 1, f"file is larger than the {MAX_BYTES}-byte limit",
                                          "split the mission into machines and `include:` them", "too-large")])
    doc = Document(file, None, text.splitlines())
    node = _compose_fast(text)
    loader = None
    try:
        if node is not None:
            raise _Composed
        loader = _NoAliasComposer(text)
        node = loader.get_single_node()
    except _AliasFound as exc:
        raise SourceErrors([SourceProblem(
            file, exc.mark.line + 1, exc.mark.column + 1,
            f"YAML anchors and aliases are not allowed in mission files (found {exc.what})",
            "write the value out, or put a shared part in its own machine file and `include:` it",
            "alias")]) from None
    except yaml.MarkedYAMLError as exc:
        mark = exc.problem_mark or exc.context_mark
        line, column = (mark.line + 1, mark.column + 1) if mark else (1, 1)
        message = f"YAML syntax error: {exc.problem or exc.context}"
        if exc.context and exc.problem:
            message += f" ({exc.context})"
        raise SourceErrors([SourceProblem(file, line, column, message,
                                          "check the indentation and the `key: value` form near here",
                                          "yaml-syntax")]) from None
    except _Composed:
        pass
    except yaml.reader.ReaderError as exc:
        before = text[: exc.position]
        line = before.count("\n") + 1
        column = exc.position - (before.rfind("\n") + 1) + 1
        raise SourceErrors([SourceProblem(
            file, line, column, f"character {exc.character!r} is not allowed in YAML text",
            "remove the control character", "bad-character")]) from None
    except yaml.YAMLError as exc:
        raise SourceErrors([SourceProblem(file, 1, 1, f"YAML error: {exc}", None, "yaml-syntax")]) from None
    finally:
        if loader is not None:
            loader.dispose()
    if node is None:
        raise SourceErrors([SourceProblem(file, 1, 1, "file is empty", "a mission starts with `version: 1`",
                                          "empty")])
    conv = _Converter(doc)
    try:
        doc.data = conv.convert(node, ())
    except _TooMany as exc:
        m = _mark(exc.node)
        raise SourceErrors([SourceProblem(file, m.line, m.column, f"file has more than {MAX_NODES} YAML nodes",
                                          "split the mission into machines and `include:` them",
                                          "too-large")]) from None
    except RecursionError:
        raise SourceErrors([SourceProblem(file, 1, 1, "file is nested too deeply", None, "too-deep")]) from None
    if conv.problems:
        raise SourceErrors(conv.problems)
    return doc


def load_file(path: str | Path, display: str | None = None) -> Document:
    """Read and parse a mission file; a missing or unreadable file is a located problem too."""
    path = Path(path)
    name = display or str(path)
    try:
        with path.open("rb") as fh:
            raw = fh.read(MAX_BYTES + 1)
    except FileNotFoundError:
        raise SourceErrors([SourceProblem(name, 1, 1, "file not found", "check the path", "not-found")]) from None
    except OSError as exc:
        raise SourceErrors([SourceProblem(name, 1, 1, f"cannot read file: {exc.strerror}", None,
                                          "unreadable")]) from None
    if len(raw) > MAX_BYTES:
        raise SourceErrors([SourceProblem(
            name, 1, 1, f"file is larger than the {MAX_BYTES}-byte limit for mission files",
            "split the mission into machines and `include:` them", "too-large")])
    return load_text(raw, name)
