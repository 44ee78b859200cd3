"""The expressions of a ``.xacro`` file, evaluated without Python's ``eval``.

xacro evaluates ``${...}`` with Python's ``eval`` behind a thin guard that can be walked to the
``os`` module. :func:`evaluate` instead walks the expression's syntax tree and allows only what
robot descriptions use: numbers, strings, lists, tuples and dicts; arithmetic, comparisons,
``and``/``or``/``not`` and ``a if c else b``; properties and namespaces (``ns.name``); indexing;
the ``math`` functions and a few built-ins (:data:`BUILTINS`); ``xacro.load_yaml`` and friends
(given by the caller). No attribute of any other object is reachable (no ``__class__``, no
methods except a few of ``str``, ``list`` and ``dict``), and every operation that can grow a value
(``**``, ``*``, ``+``, ``<<``, ``%``, ``range``, ``factorial``) is checked against
:class:`Budget`'s limits before it runs, so ``${9**9**9}`` is a named error, not a hang.
"""

from __future__ import annotations

import ast
import operator
import re
from collections.abc import Callable, Mapping

from pinarm.arm.xacro_budget import Budget, NameSpace, Value
from pinarm.arm.xacro_functions import Function
from pinarm.errors import XacroUnsafeError


class Method:
    """A permitted method of a str, list or dict, bound to its object."""

    def __init__(self, obj: Value, name: str) -> None:
        self.obj, self.name = obj, name


METHODS: dict[type, frozenset[str]] = {
    str: frozenset({"upper", "lower", "strip", "lstrip", "rstrip", "split", "startswith",
                    "endswith", "replace", "join", "count", "find", "isdigit", "title"}),
    list: frozenset({"index", "count"}),
    dict: frozenset({"keys", "values", "items", "get"}),
    NameSpace: frozenset({"keys", "values", "items", "get"}),
}  # fmt: skip
"""The methods an expression may call, per type."""

_BIN: dict[type, Callable[[Value, Value], Value]] = {
    ast.Add: operator.add, ast.Sub: operator.sub, ast.Mult: operator.mul,
    ast.Div: operator.truediv, ast.FloorDiv: operator.floordiv, ast.Mod: operator.mod,
    ast.Pow: operator.pow, ast.LShift: operator.lshift, ast.RShift: operator.rshift,
    ast.BitAnd: operator.and_, ast.BitOr: operator.or_, ast.BitXor: operator.xor,
}  # fmt: skip
_CMP: dict[type, Callable[[Value, Value], Value]] = {
    ast.Eq: operator.eq, ast.NotEq: operator.ne, ast.Lt: operator.lt, ast.LtE: operator.le,
    ast.Gt: operator.gt, ast.GtE: operator.ge, ast.In: lambda a, b: a in b,
    ast.NotIn: lambda a, b: a not in b, ast.Is: operator.is_, ast.IsNot: operator.is_not,
}  # fmt: skip
_UNARY: dict[type, Callable[[Value], Value]] = {
    ast.USub: operator.neg, ast.UAdd: operator.pos, ast.Not: operator.not_,
    ast.Invert: operator.invert,
}  # fmt: skip

_WIDTH = re.compile(r"%[-+ #0]*(\d+|\*)?(?:\.(\d+|\*))?")
MAX_EXPRESSION = 10_000
"""The longest expression text [characters]."""


def _size(value: Value) -> int:
    return len(value) if isinstance(value, (str, list, tuple, dict, range)) else 1


class Evaluator:
    """Evaluates expressions of one expansion against ``lookup`` (properties) and ``functions``.

    Args:
        budget: the expansion's :class:`Budget`.
        functions: names usable in every expression (:func:`global_names` and the caller's).
    """

    def __init__(self, budget: Budget, functions: Mapping[str, Value]) -> None:
        self.budget = budget
        self.functions = dict(functions)

    def evaluate(self, text: str, lookup: Callable[[str], Value]) -> Value:
        """The value of the expression ``text``; names are looked up with ``lookup`` first."""
        if len(text) > MAX_EXPRESSION:
            raise XacroUnsafeError(
                self.budget.path, f"an expression of {len(text)} characters is too long"
            )
        try:
            tree = ast.parse(text.strip(), mode="eval")
        except (SyntaxError, ValueError, RecursionError, MemoryError) as err:
            raise XacroUnsafeError(
                self.budget.path, f"invalid expression {text.strip()[:80]!r}: {err}"
            ) from None
        return self._eval(tree.body, lookup)

    def _name(self, name: str, lookup: Callable[[str], Value]) -> Value:
        if name.startswith("__"):
            raise XacroUnsafeError(self.budget.path, f"the name {name!r} is not allowed")
        try:
            return lookup(name)
        except KeyError:
            pass
        if name in self.functions:
            return self.functions[name]
        raise NameError(f"name '{name}' is not defined")

    def _eval(self, node: ast.AST, lookup: Callable[[str], Value]) -> Value:
        self.budget.step()
        ev = self._eval
        if isinstance(node, ast.Constant):
            if not isinstance(node.value, (int, float, str, bool, type(None))):
                raise self._refuse(node)
            return node.value
        if isinstance(node, ast.Name):
            return self._name(node.id, lookup)
        if isinstance(node, ast.BinOp) and type(node.op) in _BIN:
            return self._binary(node.op, ev(node.left, lookup), ev(node.right, lookup))
        if isinstance(node, ast.UnaryOp) and type(node.op) in _UNARY:
            return _UNARY[type(node.op)](ev(node.operand, lookup))
        if isinstance(node, ast.BoolOp):
            value: Value = None
            for operand in node.values:
                value = ev(operand, lookup)
                if isinstance(node.op, ast.And) and not value:
                    return value
                if isinstance(node.op, ast.Or) and value:
                    return value
            return value
        if isinstance(node, ast.Compare):
            left = ev(node.left, lookup)
            for op, right_node in zip(node.ops, node.comparators, strict=True):
                right = ev(right_node, lookup)
                if not _CMP[type(op)](left, right):
                    return False
                left = right
            return True
        if isinstance(node, ast.IfExp):
            return ev(node.body if ev(node.test, lookup) else node.orelse, lookup)
        if isinstance(node, (ast.List, ast.Tuple)):
            items = [ev(e, lookup) for e in node.elts]
            return items if isinstance(node, ast.List) else tuple(items)
        if isinstance(node, ast.Dict):
            if any(k is None for k in node.keys):
                raise self._refuse(node)
            return {
                ev(k, lookup): ev(v, lookup)
                for k, v in zip(node.keys, node.values, strict=True)
                if k is not None
            }
        if isinstance(node, ast.Subscript):
            return ev(node.value, lookup)[ev(node.slice, lookup)]
        if isinstance(node, ast.Slice):
            parts = [
                None if p is None else ev(p, lookup) for p in (node.lower, node.upper, node.step)
            ]
            return slice(*parts)
        if isinstance(node, ast.Attribute):
            return self._attribute(ev(node.value, lookup), node.attr)
        if isinstance(node, ast.Call):
            if any(isinstance(a, ast.Starred) for a in node.args):
                raise self._refuse(node)
            func = ev(node.func, lookup)
            args = [ev(a, lookup) for a in node.args]
            kwargs = {k.arg: ev(k.value, lookup) for k in node.keywords if k.arg is not None}
            if len(kwargs) != len(node.keywords):
                raise self._refuse(node)
            return self._call(func, args, kwargs)
        if isinstance(node, ast.JoinedStr):
            raise self._refuse(node)
        raise self._refuse(node)

    def _refuse(self, node: ast.AST) -> XacroUnsafeError:
        what = type(node).__name__
        return XacroUnsafeError(
            self.budget.path,
            f"a {what} in an expression is not allowed by pinarm's safe xacro evaluator "
            "(numbers, strings, arithmetic, comparisons, conditionals, math functions, "
            "properties and macros); load a file you trust with trust_xacro=True",
        )

    def _attribute(self, obj: Value, name: str) -> Value:
        if name.startswith("_"):
            raise XacroUnsafeError(self.budget.path, f"the attribute {name!r} is not allowed")
        if isinstance(obj, NameSpace) and name in obj:
            return obj[name]
        for kind, names in METHODS.items():
            if type(obj) is kind and name in names:
                return Method(obj, name)
        if isinstance(obj, NameSpace):
            raise NameError(f"name '{name}' is not defined")
        raise XacroUnsafeError(
            self.budget.path,
            f"the attribute {name!r} of a {type(obj).__name__} is not allowed in an expression",
        )

    def _call(self, func: Value, args: list[Value], kwargs: dict[str, Value]) -> Value:
        if isinstance(func, Method):
            if func.name == "replace" and len(args) >= 2:
                s, old, new = func.obj, str(args[0]), str(args[1])
                n = s.count(old) if old else len(s) + 1
                self.budget.items(len(s) + n * max(len(new) - len(old), 0), "str.replace")
            if func.name == "join":
                self.budget.items(sum(_size(x) for x in args[0]) if args else 0, "str.join")
            result = getattr(func.obj, func.name)(*args, **kwargs)
        elif isinstance(func, Function):
            result = func.call(self.budget, args, kwargs)
        else:
            raise XacroUnsafeError(
                self.budget.path, f"a {type(func).__name__} cannot be called in an expression"
            )
        if isinstance(result, (dict, list)) and not isinstance(result, NameSpace):
            return result
        return list(result) if type(result).__name__.endswith("_iterator") else result

    def _binary(self, op: ast.operator, a: Value, b: Value) -> Value:
        budget = self.budget
        if isinstance(op, ast.Pow) and isinstance(a, int) and isinstance(b, int) and b > 0:
            budget.bits(max(abs(a).bit_length(), 1) * b if abs(a) > 1 else 1, "a power")
        elif isinstance(op, ast.LShift) and isinstance(a, int) and isinstance(b, int):
            budget.bits(abs(a).bit_length() + max(b, 0), "a shift")
        elif isinstance(op, ast.Mult):
            if isinstance(a, int) and isinstance(b, int):
                budget.bits(abs(a).bit_length() + abs(b).bit_length(), "a product")
            for seq, n in ((a, b), (b, a)):
                if isinstance(seq, (str, list, tuple)) and isinstance(n, int):
                    budget.items(len(seq) * max(n, 0), "a repetition")
        elif isinstance(op, ast.Add) and isinstance(a, (str, list, tuple)):
            budget.items(_size(a) + _size(b), "a concatenation")
        elif isinstance(op, ast.Mod) and isinstance(a, str):
            for width in _WIDTH.finditer(a):
                if any(g == "*" or (g and int(g) > 1000) for g in width.groups()):
                    budget.fail("max_items", f"a format width in {a[:40]!r} is too large")
        result = _BIN[type(op)](a, b)
        if isinstance(result, int) and not isinstance(result, bool):
            budget.bits(result.bit_length(), "a number")
        return result
