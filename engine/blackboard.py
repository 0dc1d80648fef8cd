"""The blackboard: scoped key/value memory that skills and machines share.

Scopes. Every state machine owns a :class:`Blackboard` scope, a child of its parent machine's
scope (the runner owns the global one). Reading a key looks in the scope, then in its parent,
and so on up (a child sees its parents' keys unless it shadows them). Writing a key writes the
scope itself, so a nested machine's scratch values never leak out - except through its ports.

Ports and remapping. A nested machine declares ``inputs`` and ``outputs``; each port key is
*remapped* to a key of the parent scope (``remap={"target": "object_name"}``: the child's
``target`` is the parent's ``object_name``; a port without an entry maps to the same name). A
read or write of a port key goes straight to the parent's key, so outputs leave the machine
and inputs are read live (SMACH's userdata remapping, BT.CPP's subtree ports - the source of
confusion listed in BT.CPP #419 and YASMIN #87, made explicit here).

Types. Keys may be declared with a type (``types={"count": int}``); a write of a value of
another type raises :class:`BlackboardTypeError` naming the key, the scope and both types.
The mission loader checks port types statically, before anything runs; this runtime check is
the cheap second line (one dict lookup and one ``isinstance`` per write). ``float`` accepts an
``int``; ``typing`` generics are checked by their origin (``list[str]`` as ``list``).

Recording. Every write is reported to the trace as a ``bb`` event with the scope's path.
"""

from __future__ import annotations

import types as _types
import typing
from collections.abc import Callable
from typing import Any

from engine.errors import HomebotError

TYPE_NAMES: dict[str, Any] = {
    "any": Any,
    "str": str,
    "int": int,
    "float": float,
    "bool": bool,
    "list": list,
    "dict": dict,
}
"""Type names mission files may use for blackboard keys and ports."""

_MISSING = object()


class BlackboardError(HomebotError):
    reference = "blackboard"


class BlackboardTypeError(BlackboardError):
    reference = "blackboard-type"


def type_name(typ: Any) -> str:
    if typ is Any or typ is object:
        return "any"
    return getattr(typ, "__name__", None) or str(typ)


def type_matches(value: Any, typ: Any) -> bool:
    """Does ``value`` fit the declared ``typ``? Cheap and permissive where typing is vague."""
    if typ is Any or typ is object or typ is None:
        return True
    if isinstance(typ, str):
        typ = TYPE_NAMES.get(typ, Any)
        if typ is Any:
            return True
    if typ is float:
        return isinstance(value, (int, float)) and not isinstance(value, bool)
    if typ is int:
        return isinstance(value, int) and not isinstance(value, bool)
    origin = typing.get_origin(typ)
    if origin is typing.Union or origin is _types.UnionType:
        return any(type_matches(value, arg) for arg in typing.get_args(typ))
    if origin is typing.Literal:
        return value in typing.get_args(typ)
    try:
        return isinstance(value, origin or typ)
    except TypeError:
        return True


Recorder = Callable[[str, str, Any], None]
"""``recorder(scope_path, key, value)``: how writes reach the trace."""


class Blackboard:
    """One scope of the blackboard.

    Args:
        path: the path of the machine owning the scope (``""`` for the global scope); it names the
            scope in errors and traces.
        parent: the enclosing scope, or ``None`` for the global one.
        remap: port keys of this scope mapped to keys of ``parent`` (child key -> parent key).
        types: declared types of keys stored in this scope.
        recorder: called on every write (the runner wires it to the trace); inherited by children.
    """

    __slots__ = ("path", "parent", "_data", "_types", "_remap", "_recorder")

    def __init__(
        self,
        path: str = "",
        parent: Blackboard | None = None,
        *,
        remap: dict[str, str] | None = None,
        types: dict[str, Any] | None = None,
        recorder: Recorder | None = None,
    ) -> None:
        if remap and parent is None:
            raise BlackboardError(f"scope {path!r} remaps keys but has no parent scope")
        self.path = path
        self.parent = parent
        self._data: dict[str, Any] = {}
        self._types: dict[str, Any] = dict(types or {})
        self._remap: dict[str, str] = dict(remap or {})
        self._recorder = recorder if recorder is not None else (parent._recorder if parent else None)

    def child(
        self, path: str, *, remap: dict[str, str] | None = None, types: dict[str, Any] | None = None
    ) -> Blackboard:
        """A nested scope (a nested machine's)."""
        return Blackboard(path, self, remap=remap, types=types, recorder=self._recorder)

    # -- reading -----------------------------------------------------------------------------
    def get(self, key: str, default: Any = None) -> Any:
        """The value visible under ``key`` from this scope, or ``default``."""
        scope: Blackboard | None = self
        while scope is not None:
            mapped = scope._remap.get(key)
            if mapped is not None:
                key = mapped
                scope = scope.parent
                continue
            value = scope._data.get(key, _MISSING)
            if value is not _MISSING:
                return value
            scope = scope.parent
        return default

    def __contains__(self, key: str) -> bool:
        return self.get(key, _MISSING) is not _MISSING

    def __getitem__(self, key: str) -> Any:
        value = self.get(key, _MISSING)
        if value is _MISSING:
            raise BlackboardError(
                f"blackboard key {key!r} is not set (scope {self.path or 'global'!r})",
                hint="a state that writes it must run first; `homebot validate` checks this",
            )
        return value

    # -- writing -----------------------------------------------------------------------------
    def set(self, key: str, value: Any) -> None:
        """Write ``key`` in the scope that owns it (through port remapping), type-checked."""
        scope = self
        mapped = scope._remap.get(key)
        while mapped is not None:  # a port: write the parent's key
            scope = scope.parent  # type: ignore[assignment]
            key = mapped
            mapped = scope._remap.get(key)
        typ = scope._types.get(key)
        if typ is not None and not type_matches(value, typ):
            raise BlackboardTypeError(
                f"blackboard key {key!r} (scope {scope.path or 'global'!r}) is declared "
                f"{type_name(typ)} but was given {type(value).__name__} {value!r}",
                hint="fix the writer, or change the key's declared type",
            )
        scope._data[key] = value
        if scope._recorder is not None:
            scope._recorder(scope.path, key, value)

    def declare(self, key: str, typ: Any) -> None:
        """Declare the type of a key stored in this scope."""
        self._types[key] = typ

    def declared(self, key: str) -> Any:
        """The declared type of ``key`` where it would be stored, or ``None``."""
        scope = self
        while key in scope._remap:
            key = scope._remap[key]
            scope = scope.parent  # type: ignore[assignment]
        return scope._types.get(key)

    def clear_local(self) -> None:
        """Forget this scope's own values (a machine re-entered afresh)."""
        self._data.clear()

    def local(self) -> dict[str, Any]:
        """A copy of this scope's own values (for inspection and tests)."""
        return dict(self._data)

    def snapshot(self) -> dict[str, Any]:
        """Every key visible from this scope, parents included, with its value."""
        chain = []
        scope: Blackboard | None = self
        while scope is not None:
            chain.append(scope)
            scope = scope.parent
        merged: dict[str, Any] = {}
        for s in reversed(chain):
            merged.update(s._data)
        for k in self._remap:
            if k in self:
                merged[k] = self.get(k)
        return merged

    def __repr__(self) -> str:
        return f"Blackboard({self.path or 'global'!r}, keys={sorted(self._data)})"


class PortView:
    """What a skill sees as ``ctx.blackboard``: its machine's scope plus its own port types.

    A write to a key the skill declared in ``outputs`` is checked against that type, so a skill
    that writes a str where it promised a float fails at the write, naming skill and key.
    """

    __slots__ = ("scope", "outputs", "owner")

    def __init__(self, scope: Blackboard, outputs: dict[str, Any], owner: str) -> None:
        self.scope = scope
        self.outputs = outputs
        self.owner = owner

    def get(self, key: str, default: Any = None) -> Any:
        return self.scope.get(key, default)

    def __contains__(self, key: str) -> bool:
        return key in self.scope

    def __getitem__(self, key: str) -> Any:
        return self.scope[key]

    def set(self, key: str, value: Any) -> None:
        typ = self.outputs.get(key)
        if typ is not None and not type_matches(value, typ):
            raise BlackboardTypeError(
                f"{self.owner} wrote {type(value).__name__} {value!r} to output {key!r} declared {type_name(typ)}",
                hint="the skill breaks its own port declaration; fix the skill",
            )
        self.scope.set(key, value)
