"""A small safe evaluator for the constants of figures: numbers, names, arithmetic, math.

"Every constant is a number or an expression of potentiometers and time." Expressions are
parsed with :mod:`ast` and only a whitelist of node types is accepted: numbers, names,
``+ - * / // % **``, unary signs, and calls of whitelisted math functions. Nothing is ever
passed to ``eval``. The result is a tree of closures that evaluates on numpy arrays, so one
expression gives every frame of a track at once.
"""

from __future__ import annotations

import ast
import math
import operator
import warnings
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Any, NamedTuple

import numpy as np
from numpy.typing import NDArray

from .errors import InbetweenerError

__all__ = ["CONSTANTS", "FUNCTIONS", "Expr", "ExprError", "Function", "compile_expr"]

Value = float | NDArray[np.float64]
Env = Mapping[str, Value]


class ExprError(InbetweenerError):
    """An expression that is malformed, hostile, or refers to unknown names."""


def _clamp(x: Value, lo: Value, hi: Value) -> Value:
    # np.clip's own steps without its Python wrapper (a few µs a call on one number).
    return np.minimum(np.maximum(x, lo), hi)


class Function(NamedTuple):
    """A math function an expression may call: what it computes, and how many arguments."""

    fn: Callable[..., Value]
    arity: int


FUNCTIONS: dict[str, Function] = {
    "sin": Function(np.sin, 1), "cos": Function(np.cos, 1), "tan": Function(np.tan, 1),
    "asin": Function(np.arcsin, 1), "acos": Function(np.arccos, 1),
    "atan": Function(np.arctan, 1), "atan2": Function(np.arctan2, 2),
    "sqrt": Function(np.sqrt, 1), "exp": Function(np.exp, 1), "log": Function(np.log, 1),
    "abs": Function(np.abs, 1), "floor": Function(np.floor, 1), "ceil": Function(np.ceil, 1),
    "min": Function(np.minimum, 2), "max": Function(np.maximum, 2),
    "clamp": Function(_clamp, 3), "radians": Function(np.radians, 1),
    "degrees": Function(np.degrees, 1),
}  # fmt: skip
CONSTANTS = {"pi": math.pi, "tau": math.tau, "e": math.e}

_BINARY: dict[type[ast.operator], Callable[[Any, Any], Any]] = {
    ast.Add: operator.add, ast.Sub: operator.sub, ast.Mult: operator.mul,
    ast.Div: operator.truediv, ast.FloorDiv: operator.floordiv, ast.Mod: operator.mod,
    ast.Pow: operator.pow,
}  # fmt: skip
_MAX_LENGTH = 400
_MAX_DEPTH = 40
_MAX_EXPONENT = 64.0

Node = Callable[[Env], Value]


@dataclass(frozen=True)
class Expr:
    """A compiled expression: call it with a mapping of names to numbers or arrays."""

    text: str
    names: frozenset[str]
    _fn: Node
    constant: float | None = None
    _number: Node | None = None  # the same for one setting of numpy floats (see `number`)

    def __call__(self, env: Env | None = None) -> Value:
        if self.constant is not None:
            return self.constant
        try:
            with np.errstate(all="ignore"):
                value = self._fn(env or {})
        except (ArithmeticError, ValueError) as exc:
            raise ExprError(f"{self.text!r} cannot be evaluated ({exc})") from None
        if not np.all(np.isfinite(value)):
            raise ExprError(f"{self.text!r} gives a value that is not finite")
        return value

    def number(self, env: Env) -> float:
        """The value for one setting, as a float, with the checks of a call; without a
        call's ``np.errstate``: the caller holds one for many expressions (as
        :meth:`inbetweener.analog.Figure.draw` does), which costs more than a small one.
        ``env``'s values are numpy floats (``np.float64``): read as they are, so that the
        arithmetic is numpy's, as for arrays (1/0 is inf, refused), in a fifth of the time
        of the arrays' tree."""
        if self.constant is not None:
            return self.constant
        try:
            value = float((self._number or self._fn)(env))
        except (ArithmeticError, ValueError) as exc:
            raise ExprError(f"{self.text!r} cannot be evaluated ({exc})") from None
        if not math.isfinite(value):
            raise ExprError(f"{self.text!r} gives a value that is not finite")
        return value


def compile_expr(
    source: str | float | int,
    *,
    names: frozenset[str] | set[str] = frozenset(),
    where: str = "expression",
) -> Expr:
    """Compile ``source`` (a number or an expression text) allowing only ``names``.

    Errors name ``where`` (e.g. "figure 'obaq', curve 'eye_l', cx") and the text.
    """
    if isinstance(source, bool):
        raise ExprError(f"{where}: expected a number or an expression, got {source!r}")
    if isinstance(source, (int, float)):
        if not math.isfinite(source):
            raise ExprError(f"{where}: {source!r} is not a finite number")
        value = float(source)
        return Expr(repr(value), frozenset(), lambda env: value, constant=value)
    if not isinstance(source, str):
        raise ExprError(f"{where}: expected a number or an expression, got {source!r}")
    text = source.strip()
    if not text:
        raise ExprError(f"{where}: the expression is empty")
    if len(text) > _MAX_LENGTH:
        raise ExprError(f"{where}: the expression is longer than {_MAX_LENGTH} characters")
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # Python's own hints about odd literals
            tree = ast.parse(text, mode="eval")
    except (SyntaxError, ValueError) as exc:
        reason = getattr(exc, "msg", str(exc))
        raise ExprError(f"{where}: {text!r} is not a valid expression ({reason})") from None
    allowed = frozenset(names) | frozenset(CONSTANTS)
    used: set[str] = set()

    def fail(message: str) -> ExprError:
        return ExprError(f"{where}: {message} in {text!r}")

    def build(node: ast.AST, depth: int) -> tuple[Node, Node]:
        """The node for arrays, and the node for one setting of numpy floats (the same
        operations, but a name is read as it is: no array made of it)."""
        if depth > _MAX_DEPTH:
            raise fail("the expression is nested too deeply")
        if isinstance(node, ast.Expression):
            return build(node.body, depth + 1)
        if isinstance(node, ast.Constant):
            if isinstance(node.value, bool) or not isinstance(node.value, (int, float)):
                raise fail(f"only numbers are allowed, not {node.value!r}")
            try:
                v = np.float64(node.value)  # numpy floats: 1/0 is inf (refused), not an error
            except OverflowError:
                raise fail(f"the number {str(node.value)[:20]}… is too large") from None
            if not np.isfinite(v):
                raise fail(f"the number {str(node.value)[:20]}… is too large")
            return (lambda env: v), (lambda env: v)
        if isinstance(node, ast.Name):
            if node.id not in allowed:
                known = ", ".join(sorted(allowed - set(CONSTANTS))) or "none"
                raise fail(f"unknown name {node.id!r} (known: {known})")
            if node.id in CONSTANTS:
                c = np.float64(CONSTANTS[node.id])
                return (lambda env: c), (lambda env: c)
            used.add(node.id)
            name = node.id
            return (lambda env: np.asarray(env[name], dtype=np.float64)), (lambda env: env[name])
        if isinstance(node, ast.UnaryOp) and isinstance(node.op, (ast.USub, ast.UAdd)):
            inner, inner_n = build(node.operand, depth + 1)
            if isinstance(node.op, ast.USub):
                return (lambda env: -inner(env)), (lambda env: -inner_n(env))
            return inner, inner_n
        if isinstance(node, ast.BinOp) and type(node.op) in _BINARY:
            op = _BINARY[type(node.op)]
            (left, left_n), (right, right_n) = (
                build(node.left, depth + 1),
                build(node.right, depth + 1),
            )
            if isinstance(node.op, ast.Pow):
                exponent = node.right
                if isinstance(exponent, ast.UnaryOp) and isinstance(exponent.operand, ast.Constant):
                    exponent = exponent.operand
                if not isinstance(exponent, ast.Constant):
                    raise fail("exponents must be numbers")
                power = exponent.value
                if not isinstance(power, (int, float)) or abs(float(power)) > _MAX_EXPONENT:
                    raise fail(f"the exponent {power!r} is too large (at most {_MAX_EXPONENT:g})")
            return (lambda env: op(left(env), right(env))), (
                lambda env: op(left_n(env), right_n(env))
            )
        if isinstance(node, ast.Call):
            if not isinstance(node.func, ast.Name) or node.func.id not in FUNCTIONS:
                what = node.func.id if isinstance(node.func, ast.Name) else ast.unparse(node.func)
                raise fail(f"unknown function {what!r} (known: {', '.join(sorted(FUNCTIONS))})")
            if node.keywords:
                raise fail("functions take no keyword arguments")
            function = FUNCTIONS[node.func.id]
            fn = function.fn
            if len(node.args) != function.arity:
                raise fail(
                    f"{node.func.id} takes {function.arity} argument(s), got {len(node.args)}"
                )
            built = [build(a, depth + 1) for a in node.args]
            args = [a for a, _ in built]
            args_n = [a for _, a in built]
            if len(args_n) == 1:
                (only,) = args_n
                return (lambda env: fn(*(a(env) for a in args))), (lambda env: fn(only(env)))
            return (lambda env: fn(*(a(env) for a in args))), (
                lambda env: fn(*[a(env) for a in args_n])
            )
        kind = type(node).__name__
        raise fail(f"{kind} is not allowed (only numbers, names, arithmetic and math functions)")

    fn, number = build(tree, 0)
    constant = None
    if not used:
        try:
            with np.errstate(all="ignore"):
                folded = fn({})
        except (ArithmeticError, ValueError) as exc:
            raise fail(f"cannot be evaluated ({exc})") from None
        if not np.all(np.isfinite(folded)):
            raise fail("the value is not finite")
        constant = float(folded)
    return Expr(text, frozenset(used), fn, constant, number)
