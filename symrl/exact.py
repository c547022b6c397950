"""Exact numbers from data files, parsed without ever running code.

Group generators and part outlines are data, yet they need exact numbers such as cos(2*pi/5).
Python's (and sympy's) `eval` would run whatever a shared file contains, so an entry is parsed
with `ast` in eval mode and built into a sympy number from a small grammar only:

    number literals, + - * /, unary -, ** with a small integer literal exponent,
    the name pi, and calls of ALLOWED_FUNCTIONS with positional arguments.

Everything else (attributes, subscripts, strings, lambdas, comprehensions, conditionals,
keyword arguments, other names) is refused.  The length, the nesting depth, every exponent
and every literal are bounded, so no entry takes more than a moment to build.
"""

from __future__ import annotations

import ast
import math
from typing import Any, Callable

import sympy as sp

MAX_LENGTH = 200          # characters in one entry
MAX_DEPTH = 12            # nested operations or calls
MAX_EXPONENT = 16         # |n| in x**n
MAX_LITERAL = 10 ** 12    # |integer literal|, and the integer arguments of Rational/Integer/root

ALLOWED_FUNCTIONS: dict[str, Callable[..., sp.Expr]] = {
    "sqrt": sp.sqrt, "cos": sp.cos, "sin": sp.sin, "tan": sp.tan, "acos": sp.acos,
    "asin": sp.asin, "atan": sp.atan, "root": sp.root, "Rational": sp.Rational,
    "Integer": sp.Integer,
}
_ARITY = {"root": 2, "Rational": 2}
_INTEGER_ARGS = {"Rational", "Integer", "root"}   # these take integer literals (root: its 2nd)
_NAMES = {"pi": sp.pi}
_BINARY = {ast.Add: lambda a, b: a + b, ast.Sub: lambda a, b: a - b,
           ast.Mult: lambda a, b: a * b, ast.Div: lambda a, b: a / b}


class ExpressionError(ValueError):
    """An entry outside the grammar; the message says which construct, without the location."""


def allowed_summary() -> str:
    return (f"numbers, + - * /, ** with an integer exponent up to {MAX_EXPONENT}, pi, "
            f"{', '.join(sorted(ALLOWED_FUNCTIONS))}")


def parse_exact(value: Any) -> sp.Expr:
    """A real constant from an int, a float (taken at its exact decimal value) or a string
    expression in the grammar above.  Raises ExpressionError naming what is wrong."""
    if isinstance(value, bool) or not isinstance(value, (int, float, str)):
        raise ExpressionError(f"expected a number or an expression, got {type(value).__name__} "
                              f"{value!r}")
    if isinstance(value, str):
        expr = _parse_text(value)
    else:
        expr = _number(value)
    if not isinstance(expr, sp.Expr) or expr.free_symbols or expr.is_real is not True:
        raise ExpressionError(f"{value!r} is not a real constant")
    return expr


def _parse_text(text: str) -> sp.Expr:
    if len(text) > MAX_LENGTH:
        raise ExpressionError(f"expression longer than {MAX_LENGTH} characters")
    try:
        tree = ast.parse(text.strip(), mode="eval")
    except (SyntaxError, ValueError):
        raise ExpressionError(f"cannot parse {text!r} as an expression ({allowed_summary()})") from None
    except RecursionError:
        raise ExpressionError(f"{text!r} is nested too deeply") from None
    return _build(tree.body, 0)


def _number(value: int | float) -> sp.Expr:
    if isinstance(value, float):
        if not math.isfinite(value):
            raise ExpressionError(f"{value!r} is not a finite number")
        return sp.Rational(repr(value))
    if abs(value) > MAX_LITERAL:
        raise ExpressionError(f"integer {value} is larger than {MAX_LITERAL:.0e}")
    return sp.Integer(value)


def _construct(node: ast.AST) -> str:
    names = {ast.Attribute: "an attribute (.)", ast.Subscript: "a subscript ([])",
             ast.Lambda: "a lambda", ast.IfExp: "a conditional", ast.Compare: "a comparison",
             ast.BoolOp: "and/or", ast.ListComp: "a comprehension", ast.GeneratorExp: "a comprehension",
             ast.SetComp: "a comprehension", ast.DictComp: "a comprehension",
             ast.Starred: "* unpacking", ast.NamedExpr: "an assignment (:=)"}
    return names.get(type(node), f"{type(node).__name__}")


def _build(node: ast.AST, depth: int) -> sp.Expr:
    if depth > MAX_DEPTH:
        raise ExpressionError(f"nested deeper than {MAX_DEPTH} levels")
    if isinstance(node, ast.Constant):
        if isinstance(node.value, bool) or not isinstance(node.value, (int, float)):
            raise ExpressionError(f"literal {node.value!r} is not a number")
        return _number(node.value)
    if isinstance(node, ast.Name):
        if node.id in _NAMES:
            return _NAMES[node.id]
        if node.id in ALLOWED_FUNCTIONS:
            raise ExpressionError(f"function {node.id} must be called, as {node.id}(...)")
        raise ExpressionError(f"unknown name {node.id!r} (allowed: {allowed_summary()})")
    if isinstance(node, ast.UnaryOp) and isinstance(node.op, (ast.USub, ast.UAdd)):
        operand = _build(node.operand, depth + 1)
        return -operand if isinstance(node.op, ast.USub) else operand
    if isinstance(node, ast.BinOp) and type(node.op) in _BINARY:
        left, right = _build(node.left, depth + 1), _build(node.right, depth + 1)
        if isinstance(node.op, ast.Div) and right == 0:
            raise ExpressionError("division by zero")
        return _BINARY[type(node.op)](left, right)
    if isinstance(node, ast.BinOp) and isinstance(node.op, ast.Pow):
        base = _build(node.left, depth + 1)
        exponent = _small_integer(node.right, f"an exponent (an integer from -{MAX_EXPONENT} "
                                              f"to {MAX_EXPONENT})", MAX_EXPONENT)
        if base == 0 and exponent < 0:
            raise ExpressionError("division by zero")
        return base ** exponent
    if isinstance(node, ast.BinOp):
        raise ExpressionError(f"operator {type(node.op).__name__} is not allowed "
                              f"(allowed: {allowed_summary()})")
    if isinstance(node, ast.Call):
        return _call(node, depth)
    raise ExpressionError(f"{_construct(node)} is not allowed (allowed: {allowed_summary()})")


def _call(node: ast.Call, depth: int) -> sp.Expr:
    if not isinstance(node.func, ast.Name) or node.func.id not in ALLOWED_FUNCTIONS:
        what = node.func.id if isinstance(node.func, ast.Name) else _construct(node.func)
        raise ExpressionError(f"calling {what} is not allowed (functions: "
                              f"{', '.join(sorted(ALLOWED_FUNCTIONS))})")
    name = node.func.id
    if node.keywords:
        raise ExpressionError(f"{name}(...): keyword arguments are not allowed")
    arity = _ARITY.get(name, 1)
    if len(node.args) != arity:
        raise ExpressionError(f"{name} takes {arity} argument{'s' * (arity > 1)}, "
                              f"got {len(node.args)}")
    if name in ("Rational", "Integer"):
        args = [sp.Integer(_small_integer(a, f"an argument of {name} (an integer literal)",
                                          MAX_LITERAL)) for a in node.args]
        if name == "Rational" and args[1] == 0:
            raise ExpressionError("Rational(p, 0): division by zero")
    elif name == "root":
        n = _small_integer(node.args[1], f"root's degree (an integer from 1 to {MAX_EXPONENT})",
                           MAX_EXPONENT)
        if n < 1:
            raise ExpressionError(f"root's degree must be ≥ 1, got {n}")
        args = [_build(node.args[0], depth + 1), sp.Integer(n)]
    else:
        args = [_build(a, depth + 1) for a in node.args]
    return ALLOWED_FUNCTIONS[name](*args)


def _small_integer(node: ast.AST, what: str, bound: int) -> int:
    """An integer literal, possibly negated, with |n| ≤ bound (no arithmetic: 10**10**10 is
    exactly what this refuses)."""
    sign = 1
    if isinstance(node, ast.UnaryOp) and isinstance(node.op, (ast.USub, ast.UAdd)):
        sign = -1 if isinstance(node.op, ast.USub) else 1
        node = node.operand
    if not (isinstance(node, ast.Constant) and isinstance(node.value, int)
            and not isinstance(node.value, bool)):
        raise ExpressionError(f"expected {what}, got {ast.unparse(node)[:40]!r}")
    if node.value > bound:
        raise ExpressionError(f"expected {what}, got {sign * node.value}")
    return sign * node.value
