"""The safe expression evaluator: fuzzed, and a list of hostile inputs (issue 5)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from inbetweener.expr import ExprError, compile_expr

NAMES = frozenset({"blink", "t"})


@given(st.text(max_size=60))
def test_any_text_compiles_or_gives_an_expression_error(text: str) -> None:
    try:
        e = compile_expr(text, names=NAMES, where="figure 'f', curve 'c', r")
    except ExprError as exc:
        assert "figure 'f', curve 'c', r" in str(exc)
        return
    try:
        value = e({"blink": 0.5, "t": 1.25})
    except ExprError:
        return
    assert np.all(np.isfinite(value))


leaf = st.one_of(st.integers(-9, 9).map(str), st.sampled_from(["blink", "t", "pi"]))


def tree(children: st.SearchStrategy[str]) -> st.SearchStrategy[str]:
    return st.one_of(
        st.tuples(children, st.sampled_from(["+", "-", "*"]), children).map(
            lambda p: f"({p[0]} {p[1]} {p[2]})"
        ),
        children.map(lambda c: f"-{c}"),
        children.map(lambda c: f"sin({c})"),
        children.map(lambda c: f"abs({c})"),
        st.tuples(children, children).map(lambda p: f"max({p[0]}, {p[1]})"),
    )


def reference(text: str, env: dict[str, float]) -> float:
    """An independent evaluator for the generated grammar (recursive descent on the AST)."""
    import ast

    def ev(n: ast.AST) -> float:
        if isinstance(n, ast.Expression):
            return ev(n.body)
        if isinstance(n, ast.Constant):
            assert isinstance(n.value, (int, float))
            return float(n.value)
        if isinstance(n, ast.Name):
            return {"pi": math.pi, **env}[n.id]
        if isinstance(n, ast.UnaryOp):
            return -ev(n.operand)
        if isinstance(n, ast.BinOp):
            a, b = ev(n.left), ev(n.right)
            return {ast.Add: a + b, ast.Sub: a - b, ast.Mult: a * b}[type(n.op)]
        assert isinstance(n, ast.Call) and isinstance(n.func, ast.Name)
        args = [ev(a) for a in n.args]
        return {
            "sin": lambda: math.sin(args[0]),
            "abs": lambda: abs(args[0]),
            "max": lambda: max(args),
        }[n.func.id]()

    return ev(ast.parse(text, mode="eval"))


@given(st.recursive(leaf, tree, max_leaves=12), st.floats(-3, 3), st.floats(0, 5))
def test_valid_expressions_compute_what_they_say(text: str, blink: float, t: float) -> None:
    env = {"blink": blink, "t": t}
    value = compile_expr(text, names=NAMES)(env)
    assert float(value) == pytest.approx(reference(text, env), rel=1e-9, abs=1e-9)


def test_expressions_work_on_arrays() -> None:
    e = compile_expr("0.5 * blink + sin(2 * pi * t)", names=NAMES)
    t = np.linspace(0, 1, 5)
    np.testing.assert_allclose(
        e({"blink": np.ones(5), "t": t}), 0.5 + np.sin(2 * np.pi * t), atol=1e-12
    )
    assert compile_expr("2 ** 3 + pi").constant == pytest.approx(8 + math.pi)


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("__import__('os').system('true')", "unknown function"),
        ("__import__('os')", "unknown function '__import__'"),
        ("().__class__.__bases__", "Attribute is not allowed"),
        ("blink.real", "Attribute is not allowed"),
        ("blink[0]", "Subscript is not allowed"),
        ("lambda: 1", "Lambda is not allowed"),
        ("[1, 2]", "List is not allowed"),
        ("'text'", "only numbers are allowed"),
        ("2 ** 1000", "the exponent 1000 is too large"),
        ("10 ** 10 ** 10", "exponents must be numbers"),
        ("2 ** blink", "exponents must be numbers"),
        ("open('x')", "unknown function 'open'"),
        ("blink if t else 1", "IfExp is not allowed"),
        ("blink and t", "BoolOp is not allowed"),
        ("blink < t", "Compare is not allowed"),
        ("wobble + 1", "unknown name 'wobble' (known: blink, t)"),
        ("sin(1, 2)", "sin takes 1 argument(s), got 2"),
        ("sin(x=1)", "functions take no keyword arguments"),
        ("x := 3", "not a valid expression"),
        ("1 +", "not a valid expression"),
        ("", "the expression is empty"),
        ("1" * 500, "longer than 400 characters"),
        ("-" * 60 + "1", "nested too deeply"),
        ("sin(" * 45 + "1" + ")" * 45, "nested too deeply"),
        ("1 / 0", "not finite"),
        ("True", "only numbers are allowed"),
    ],
)
def test_hostile_and_malformed_expressions_are_refused(text: str, message: str) -> None:
    with pytest.raises(ExprError) as info:
        compile_expr(text, names=NAMES, where="figure 'obaq', curve 'eye_l', ry")
    assert message in str(info.value)
    assert "figure 'obaq', curve 'eye_l', ry" in str(info.value)


def test_number_is_a_call_for_one_setting_with_the_same_checks() -> None:
    """Expr.number (figure.draw's path: one errstate held by the caller for many
    expressions) gives the call's value as a float and refuses what a call refuses."""
    e = compile_expr("0.5*sin(a) + b**2", names={"a", "b"})
    env = {"a": 0.3, "b": -1.5}
    assert e.number(env) == float(e(env))
    assert isinstance(e.number(env), float)
    assert compile_expr(2.5).number({}) == 2.5
    bad = compile_expr("log(a)", names={"a"})
    with np.errstate(all="ignore"), pytest.raises(ExprError, match="not finite"):
        bad.number({"a": 0.0})
    with pytest.raises(ExprError, match="not finite"):
        bad({"a": 0.0})
