"""Arithmetic expressions of a sweep file: ``[derived]`` values and the ``where`` filter.

An expression is a Python-syntax formula over the point's parameters (axes, ``[set]``
values and earlier ``[derived]`` names) with numbers, ``+ - * / ** %``, comparisons,
``and``/``or``/``not``, conditional ``a if c else b`` and the functions and constants of
``FUNCTIONS``/``CONSTANTS``, e.g. ``speed = "speed_fraction * sqrt(0.65 * radius)"``.
It is parsed once with :mod:`ast` and evaluated by walking the tree: no attribute access,
no subscripts, no calls other than the listed functions, nothing from Python's builtins.
"""

from __future__ import annotations

import ast
import math
import operator
from collections.abc import Mapping
from typing import Any

from trambogie.params import ParameterError

FUNCTIONS = {
    "sqrt": math.sqrt, "exp": math.exp, "log": math.log, "log10": math.log10,
    "sin": math.sin, "cos": math.cos, "tan": math.tan, "atan": math.atan,
    "abs": abs, "min": min, "max": max, "round": round,
}
CONSTANTS = {"pi": math.pi, "e": math.e}
_BINARY = {ast.Add: operator.add, ast.Sub: operator.sub, ast.Mult: operator.mul,
           ast.Div: operator.truediv, ast.Pow: operator.pow, ast.Mod: operator.mod}
_UNARY = {ast.USub: operator.neg, ast.UAdd: operator.pos, ast.Not: operator.not_}
_COMPARE = {ast.Lt: operator.lt, ast.LtE: operator.le, ast.Gt: operator.gt,
            ast.GtE: operator.ge, ast.Eq: operator.eq, ast.NotEq: operator.ne}


class Expression:
    """A parsed expression; ``where`` names it in error messages (file and key)."""

    def __init__(self, text: str, where: str) -> None:
        if not isinstance(text, str):
            raise ParameterError(f"{where}: must be a string expression, got {text!r}")
        self.text, self.where = text, where
        try:
            self.tree = ast.parse(text, mode="eval").body
        except SyntaxError as exc:
            raise ParameterError(f"{where}: invalid expression {text!r}: {exc.msg}") from None
        self.names = sorted(self._check(self.tree))

    def _check(self, node: ast.AST) -> set[str]:
        """Names the expression reads; anything outside the allowed grammar is an error."""
        if isinstance(node, ast.Constant):
            if isinstance(node.value, bool) or not isinstance(node.value, (int, float)):
                raise ParameterError(f"{self.where}: {self.text!r}: only numbers are allowed "
                                     f"as constants, got {node.value!r}")
            return set()
        if isinstance(node, ast.Name):
            return set() if node.id in CONSTANTS else {node.id}
        if isinstance(node, ast.BinOp) and type(node.op) in _BINARY:
            return self._check(node.left) | self._check(node.right)
        if isinstance(node, ast.UnaryOp) and type(node.op) in _UNARY:
            return self._check(node.operand)
        if isinstance(node, ast.BoolOp):
            return set().union(*(self._check(v) for v in node.values))
        if isinstance(node, ast.Compare) and all(type(op) in _COMPARE for op in node.ops):
            return set().union(self._check(node.left), *(self._check(c) for c in node.comparators))
        if isinstance(node, ast.IfExp):
            return self._check(node.test) | self._check(node.body) | self._check(node.orelse)
        if (isinstance(node, ast.Call) and isinstance(node.func, ast.Name)
                and node.func.id in FUNCTIONS and not node.keywords):
            return set().union(*(self._check(a) for a in node.args))
        raise ParameterError(f"{self.where}: {self.text!r}: {ast.unparse(node)!r} is not "
                             "allowed (numbers, parameter names, arithmetic, comparisons and "
                             f"the functions {', '.join(FUNCTIONS)})")

    def __call__(self, values: Mapping[str, Any]) -> Any:
        try:
            return self._eval(self.tree, values)
        except (ArithmeticError, ValueError, TypeError) as exc:
            shown = ", ".join(f"{n} = {values[n]!r}" for n in self.names if n in values)
            raise ParameterError(f"{self.where}: {self.text!r} fails at {shown}: {exc}") from None

    def _eval(self, node: ast.AST, values: Mapping[str, Any]) -> Any:
        if isinstance(node, ast.Constant):
            return node.value
        if isinstance(node, ast.Name):
            if node.id in CONSTANTS:
                return CONSTANTS[node.id]
            if node.id not in values:
                raise ParameterError(f"{self.where}: {self.text!r}: unknown name {node.id!r} "
                                     f"(known here: {', '.join(sorted(values)) or 'none'})")
            return values[node.id]
        if isinstance(node, ast.BinOp):
            return _BINARY[type(node.op)](self._eval(node.left, values),
                                          self._eval(node.right, values))
        if isinstance(node, ast.UnaryOp):
            return _UNARY[type(node.op)](self._eval(node.operand, values))
        if isinstance(node, ast.BoolOp):
            results = (self._eval(v, values) for v in node.values)
            return all(results) if isinstance(node.op, ast.And) else any(results)
        if isinstance(node, ast.Compare):
            left = self._eval(node.left, values)
            for op, comp in zip(node.ops, node.comparators, strict=True):
                right = self._eval(comp, values)
                if not _COMPARE[type(op)](left, right):
                    return False
                left = right
            return True
        if isinstance(node, ast.IfExp):
            branch = node.body if self._eval(node.test, values) else node.orelse
            return self._eval(branch, values)
        assert isinstance(node, ast.Call) and isinstance(node.func, ast.Name)
        return FUNCTIONS[node.func.id](*(self._eval(a, values) for a in node.args))
