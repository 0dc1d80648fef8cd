"""The blackboard's small type vocabulary, and how skill ports and parameters map onto it.

Mission files name types as words (``str``, ``int``, ``float``, ``bool``, ``list``, ``dict``,
``any``); skills declare ports with Python types and parameters with pydantic annotations. The
validator compares them here, once, so a port type mismatch is found when the file is loaded
(BT.CPP #623: "once declared, the type of a port shall not change") and not on first write.
"""

from __future__ import annotations

import types
import typing
from typing import Any

TYPE_NAMES = ("str", "int", "float", "bool", "list", "dict", "any")


def type_name(tp: Any) -> str:
    """The vocabulary word for a Python type or annotation (``any`` when it cannot be said)."""
    names = annotation_names(tp)
    return names.pop() if len(names) == 1 else "any"


def annotation_names(tp: Any) -> set[str]:
    """Every vocabulary word a value of annotation ``tp`` may have (``{'any'}`` for Any)."""
    if tp is Any or tp is None or tp is object:
        return {"any"}
    origin = typing.get_origin(tp)
    if origin is typing.Annotated:
        return annotation_names(typing.get_args(tp)[0])
    if origin is typing.Union or origin is types.UnionType:
        out: set[str] = set()
        for arg in typing.get_args(tp):
            if arg is type(None):
                continue
            out |= annotation_names(arg)
        return out or {"any"}
    if origin is typing.Literal:
        return {value_name(v) for v in typing.get_args(tp)}
    if origin is not None:
        tp = origin
    if isinstance(tp, type):
        if issubclass(tp, bool):
            return {"bool"}
        if issubclass(tp, int):
            return {"int"}
        if issubclass(tp, float):
            return {"float"}
        if issubclass(tp, str):
            return {"str"}
        if issubclass(tp, list | tuple | set | frozenset):
            return {"list"}
        if issubclass(tp, dict):
            return {"dict"}
    return {"any"}


def value_name(value: Any) -> str:
    """The vocabulary word of a literal value from YAML."""
    if isinstance(value, bool):
        return "bool"
    if isinstance(value, int):
        return "int"
    if isinstance(value, float):
        return "float"
    if isinstance(value, str):
        return "str"
    if isinstance(value, list):
        return "list"
    if isinstance(value, dict):
        return "dict"
    return "any"


def compatible(provided: str, expected: str | set[str]) -> bool:
    """Whether a value of type ``provided`` may be used where ``expected`` is wanted (int -> float ok)."""
    wanted = {expected} if isinstance(expected, str) else set(expected)
    if "any" in wanted or provided == "any":
        return True
    if provided in wanted:
        return True
    return provided == "int" and "float" in wanted


def matches(value: Any, expected: str) -> bool:
    """Whether a literal value (a default, a task arg) fits a declared type."""
    return value is None or compatible(value_name(value), expected)
