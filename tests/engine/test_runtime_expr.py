"""The safe condition language of the ``check`` skill: parsing, evaluation, errors, no eval."""

from __future__ import annotations

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from engine.expr import ExprError, compile_expr

BB = {"n": 3, "objs": ["cola", "milk"], "pose": {"x": 1.5, "room": "kitchen"}, "s": "kitchen", "flag": False, "none": None}


@pytest.mark.parametrize(
    "text, value",
    [
        ("$n >= 3 and $s == 'kitchen'", True),
        ("$n > 3 or $flag", False),
        ("not $flag", True),
        ("len($objs) == 2", True),
        ('"cola" in $objs', True),
        ("'tea' not in $objs", True),
        ("$pose.x < 2 and $pose.room == $s", True),
        ("$none == null", True),
        ("-1.5e1 < $n", True),
        ("($n == 3) == true", True),
        ('len("abc") == 3', True),
        ("$n", 3),
    ],
)
def test_evaluates(text, value):
    assert compile_expr(text).evaluate(BB.get) == value


def test_keys_lists_the_blackboard_keys_read():
    assert compile_expr("$a > 1 and len($b) == $a or $c.x").keys == ("a", "b", "c")


@pytest.mark.parametrize(
    "text, column",
    [("$n >", 4), ("$n === 3", 6), ("and", 1), ("$n > 3 )", 8), ("__import__('os')", 1), ("$n.__class__", 3)],
)
def test_syntax_errors_carry_the_column(text, column):
    with pytest.raises(ExprError) as info:
        compile_expr(text)
    assert info.value.column == column
    assert "hint" not in info.value.message and info.value.hint


def test_runtime_errors_are_clear():
    with pytest.raises(ExprError, match=r"blackboard key \$missing is not set"):
        compile_expr("$missing == 1").evaluate(BB.get)
    with pytest.raises(ExprError, match="cannot compare int 3 < str 'a'"):
        compile_expr("$n < 'a'").evaluate(BB.get)
    with pytest.raises(ExprError, match="no field 'z'"):
        compile_expr("$pose.z == 1").evaluate(BB.get)
    with pytest.raises(ExprError, match=r"len\(\) of a int"):
        compile_expr("len($n) == 1").evaluate(BB.get)


# -- property: random expressions agree with a reference evaluator over the same AST -------------

ints = st.integers(-5, 5)
keys = st.sampled_from(["a", "b"])


@st.composite
def exprs(draw, depth=0):
    """(text, reference value) pairs over $a, $b and small integers."""
    if depth > 3 or draw(st.booleans()):
        x = draw(st.one_of(ints.map(lambda i: (str(i), i)), keys.map(lambda k: (f"${k}", {"a": 2, "b": -1}[k]))))
        y = draw(st.one_of(ints.map(lambda i: (str(i), i)), keys.map(lambda k: (f"${k}", {"a": 2, "b": -1}[k]))))
        op = draw(st.sampled_from(["==", "!=", "<", "<=", ">", ">="]))
        ref = {"==": x[1] == y[1], "!=": x[1] != y[1], "<": x[1] < y[1], "<=": x[1] <= y[1], ">": x[1] > y[1], ">=": x[1] >= y[1]}[op]
        return f"{x[0]} {op} {y[0]}", ref
    kind = draw(st.sampled_from(["and", "or", "not"]))
    left = draw(exprs(depth + 1))
    if kind == "not":
        return f"not ({left[0]})", not left[1]
    right = draw(exprs(depth + 1))
    ref = (left[1] and right[1]) if kind == "and" else (left[1] or right[1])
    return f"({left[0]}) {kind} ({right[0]})", ref


@settings(max_examples=150, deadline=None)
@given(exprs())
def test_random_expressions_match_the_reference(pair):
    text, ref = pair
    assert compile_expr(text).truth({"a": 2, "b": -1}.get) is ref


@settings(max_examples=200, deadline=None)
@given(st.text(alphabet="$ab()<=>!'\"01 andortlenu.", max_size=30))
def test_arbitrary_text_compiles_or_fails_with_an_expr_error(text):
    try:
        compile_expr(text)
    except ExprError as exc:
        assert exc.column is not None and exc.column >= 1
