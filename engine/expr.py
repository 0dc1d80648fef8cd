"""A small, safe expression language for conditions on blackboard values - never ``eval``.

Grammar (a Lark LALR grammar, so errors point at the column)::

    expr   := or
    or     := and ("or" and)*
    and    := not ("and" not)*
    not    := "not" not | cmp
    cmp    := value (("==" | "!=" | "<" | "<=" | ">" | ">=" | "in" | "not in") value)?
    value  := NUMBER | STRING | true | false | null | $key | $key.field... | len(expr) | (expr)

``$key`` reads the blackboard (``$pose.x`` reads field ``x`` of a dict or object value; a
field may not start with ``_``, so no dunder attribute is reachable);
strings are single- or double-quoted. ``compile_expr(text)`` parses once (when the mission loads)
and returns an :class:`Expr` with ``keys`` (the blackboard keys it reads, for the validator's
read-before-write check) and ``evaluate(lookup)``. Comparing a string with a number, or reading
a key that is not set, is an :class:`ExprError`, not a silent ``False``.
"""

from __future__ import annotations

from collections.abc import Callable
from functools import lru_cache
from typing import Any

from lark import Lark, Token, Transformer, v_args
from lark.exceptions import UnexpectedInput

from engine.errors import HomebotError

_GRAMMAR = r"""
?start: or_
?or_: and_ ("or" and_)*  -> or_
?and_: not_ ("and" not_)* -> and_
?not_: "not" not_ -> neg
     | cmp
?cmp: value (CMP value)?
CMP.2: "==" | "!=" | "<=" | ">=" | "<" | ">" | /not\s+in\b/ | /in\b/
?value: NUMBER -> number
      | STRING -> string
      | "true" -> true
      | "false" -> false
      | "null" -> null
      | KEY -> key
      | "len" "(" or_ ")" -> length
      | "(" or_ ")"
KEY: "$" /[A-Za-z_][A-Za-z0-9_]*(\.[A-Za-z][A-Za-z0-9_]*)*/
STRING: /"(?:[^"\\]|\\.)*"/ | /'(?:[^'\\]|\\.)*'/
NUMBER: /-?\d+(\.\d+)?([eE][-+]?\d+)?/
%import common.WS
%ignore WS
"""

_MISSING = object()


class ExprError(HomebotError):
    """A condition that does not parse (with its column) or cannot be evaluated."""

    reference = "bad-expression"

    def __init__(self, message: str, *, column: int | None = None, hint: str | None = None) -> None:
        super().__init__(message, hint=hint)
        self.column = column


Lookup = Callable[[str, Any], Any]
"""``lookup(key, default)``: a blackboard's ``get``."""
Fn = Callable[[Lookup], Any]


def _field(value: Any, name: str, path: str) -> Any:
    if isinstance(value, dict):
        if name in value:
            return value[name]
    elif hasattr(value, name) and not name.startswith("_"):
        return getattr(value, name)
    raise ExprError(f"${path}: the value has no field {name!r}")


def _compare(op: str, a: Any, b: Any) -> bool:
    try:
        if op == "==":
            return a == b
        if op == "!=":
            return a != b
        if op == "<":
            return a < b
        if op == "<=":
            return a <= b
        if op == ">":
            return a > b
        if op == ">=":
            return a >= b
        if op == "in":
            return a in b
        return a not in b
    except TypeError:
        raise ExprError(f"cannot compare {type(a).__name__} {a!r} {op} {type(b).__name__} {b!r}") from None


@v_args(inline=True)
class _Compile(Transformer):
    """Turns the parse tree into closures (one per node), evaluated without any ``eval``."""

    def __init__(self) -> None:
        super().__init__()
        self.keys: list[str] = []

    def number(self, tok: Token) -> Fn:
        text = str(tok)
        v: Any = float(text) if any(c in text for c in ".eE") else int(text)
        return lambda _l: v

    def string(self, tok: Token) -> Fn:
        s = str(tok)[1:-1]
        v = s.encode("utf-8").decode("unicode_escape") if "\\" in s else s
        return lambda _l: v

    def true(self) -> Fn:
        return lambda _l: True

    def false(self) -> Fn:
        return lambda _l: False

    def null(self) -> Fn:
        return lambda _l: None

    def key(self, tok: Token) -> Fn:
        path = str(tok)[1:]
        root, *fields = path.split(".")
        if root not in self.keys:
            self.keys.append(root)

        def get(lookup: Lookup) -> Any:
            v = lookup(root, _MISSING)
            if v is _MISSING:
                raise ExprError(f"blackboard key ${root} is not set", hint="a state that writes it must run first")
            for f in fields:
                v = _field(v, f, path)
            return v

        return get

    def length(self, inner: Fn) -> Fn:
        def f(lookup: Lookup) -> int:
            v = inner(lookup)
            try:
                return len(v)
            except TypeError:
                raise ExprError(f"len() of a {type(v).__name__} {v!r}") from None

        return f

    def neg(self, inner: Fn) -> Fn:
        return lambda lookup: not inner(lookup)

    def or_(self, *items: Fn) -> Fn:
        if len(items) == 1:
            return items[0]
        return lambda lookup: any(i(lookup) for i in items)

    def and_(self, *items: Fn) -> Fn:
        if len(items) == 1:
            return items[0]
        return lambda lookup: all(i(lookup) for i in items)

    def cmp(self, a: Fn, op: Token, b: Fn) -> Fn:
        o = " ".join(str(op).split())
        return lambda lookup: _compare(o, a(lookup), b(lookup))


@lru_cache(maxsize=1)
def _parser() -> Lark:
    return Lark(_GRAMMAR, parser="lalr", maybe_placeholders=False)


class Expr:
    """A compiled condition. ``keys`` lists the blackboard keys it reads, in order."""

    __slots__ = ("text", "keys", "_fn")

    def __init__(self, text: str, keys: tuple[str, ...], fn: Fn) -> None:
        self.text = text
        self.keys = keys
        self._fn = fn

    def evaluate(self, lookup: Lookup) -> Any:
        return self._fn(lookup)

    def truth(self, lookup: Lookup) -> bool:
        return bool(self._fn(lookup))

    def __repr__(self) -> str:
        return f"Expr({self.text!r})"


@lru_cache(maxsize=512)
def compile_expr(text: str) -> Expr:
    """Parse ``text`` into an :class:`Expr`; an :class:`ExprError` carries the 1-based column."""
    if not isinstance(text, str) or not text.strip():
        raise ExprError("empty condition", column=1, hint="e.g. $count >= 3 and $object != 'none'")
    try:
        tree = _parser().parse(text)
    except UnexpectedInput as exc:
        col = getattr(exc, "column", None)
        ended = not (isinstance(col, int) and col > 0)
        if ended:  # the text ended too early: point at its last token ("$n >" -> the '>')
            col = len(text.rstrip())
        raise ExprError(
            f"bad condition at column {col}: {text!r}" + (" (it ends too early)" if ended else ""),
            column=col,
            hint="conditions use ==, !=, <, <=, >, >=, in, and, or, not, numbers, 'strings', $keys and len()",
        ) from None
    comp = _Compile()
    fn = comp.transform(tree)
    if isinstance(fn, Token):  # pragma: no cover - every terminal has a rule
        raise ExprError(f"bad condition {text!r}")
    return Expr(text, tuple(comp.keys), fn)
