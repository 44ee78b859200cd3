"""The functions a safe xacro expression may call: xacro's built-ins and :mod:`math`, each
wrapped in a :class:`Function` that checks its arguments' sizes against the :class:`Budget`."""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping

from pinarm.arm.xacro_budget import Budget, NameSpace, Value


class Function:
    """A function an expression may call, with a check of its arguments' sizes."""

    def __init__(
        self, func: Callable[..., Value], check: Callable[..., None] | None = None
    ) -> None:
        self.func, self.check = func, check

    def call(self, budget: Budget, args: list[Value], kwargs: dict[str, Value]) -> Value:
        for a in args:
            if isinstance(a, (range, list, tuple, str, dict)):
                budget.items(len(a), "an argument")
        if self.check is not None:
            self.check(budget, *args, **kwargs)
        result = self.func(*args, **kwargs)
        if isinstance(result, int) and not isinstance(result, bool):
            budget.bits(result.bit_length(), "a number")
        return result


def _check_range(budget: Budget, *args: Value, **_: Value) -> None:
    budget.items(len(range(*args)), "range()")


def _check_small(budget: Budget, *args: Value, **_: Value) -> None:
    if any(isinstance(a, int) and a > 1000 for a in args):
        budget.fail("max_int_bits", f"factorial/comb/perm of {max(args)} is too large")


def _check_pow(budget: Budget, a: Value = 0, b: Value = 0, *rest: Value) -> None:
    if isinstance(a, int) and isinstance(b, int) and b > 0 and abs(a) > 1 and not rest:
        budget.bits(abs(a).bit_length() * b, "pow()")


def _check_str(budget: Budget, value: Value = "", *_: Value) -> None:
    budget.items(len(repr(value)) if isinstance(value, (list, tuple, dict)) else 1, "str()")


def _listing(func: Callable[..., Value]) -> Callable[..., list[Value]]:
    return lambda *a: list(func(*a))


BUILTINS: dict[str, Function] = {
    "list": Function(list), "dict": Function(dict), "tuple": Function(tuple),
    "len": Function(len), "str": Function(str, _check_str), "float": Function(float),
    "int": Function(int), "bool": Function(bool), "min": Function(min), "max": Function(max),
    "round": Function(round), "abs": Function(abs), "sum": Function(sum),
    "sorted": Function(sorted), "range": Function(range, _check_range),
    "map": Function(_listing(map)), "zip": Function(_listing(zip)),
    "enumerate": Function(_listing(enumerate)), "reversed": Function(_listing(reversed)),
    "all": Function(all), "any": Function(any), "divmod": Function(divmod),
    "pow": Function(pow, _check_pow),
}  # fmt: skip
"""The built-ins an expression may call (xacro's own list, less those that reach types)."""

_MATH_CHECKS = {"factorial": _check_small, "comb": _check_small, "perm": _check_small,
                "pow": _check_pow}  # fmt: skip


def math_names() -> dict[str, Value]:
    """Every public name of :mod:`math`, callables wrapped as :class:`Function`."""
    out: dict[str, Value] = {}
    for name, value in vars(math).items():
        if name.startswith("_"):
            continue
        out[name] = Function(value, _MATH_CHECKS.get(name)) if callable(value) else value
    return out


def global_names(xacro: Mapping[str, Value]) -> dict[str, Value]:
    """The names every expression sees: xacro's built-ins, ``math``'s names (also as ``math.x``),
    ``python.x`` and ``xacro.x`` (``xacro``: the functions of that namespace)."""
    m = math_names()
    names: dict[str, Value] = {**m, **BUILTINS, "True": True, "False": False}
    names["math"] = NameSpace(m)
    names["python"] = NameSpace({**BUILTINS, "True": True, "False": False})
    names["xacro"] = NameSpace(xacro)
    for key in ("load_yaml", "dotify", "tokenize"):
        if key in xacro:
            names[key] = xacro[key]
    return names
