"""The pieces of pinarm's safe xacro expansion that hold state: the lexer of ``${...}`` and
``$(...)``, property scopes (lazy, as xacro's), macros and namespaces."""

from __future__ import annotations

import re
from typing import Protocol, TypeAlias

from lxml import etree

from pinarm.arm.xacro_budget import Budget, NameSpace, Value
from pinarm.errors import URDFError


class Resolver(Protocol):
    """What a :class:`Scope` needs of the expansion to evaluate a lazy property."""

    budget: Budget

    def text(self, text: str, scope: Scope) -> Value: ...

    def error(self, problem: str) -> URDFError: ...


XACRO_NS = "http://www.ros.org/wiki/xacro"
_LEXER = [
    ("dollars", re.compile(r"\$\$+(\{|\()")),
    ("expr", re.compile(r"\$\{[^\}]*\}")),
    ("ext", re.compile(r"\$\([^\)]*\)")),
    ("text", re.compile(r"[^$]+|\$+[^{($]+|\$+$")),
]
_PARSER = etree.XMLParser(resolve_entities=False, no_network=True, huge_tree=False, remove_pis=True)
_MACRO_ARG = re.compile(
    r"^\s*([^\s:=]+?)\s*:?=\s*(\^\|?)?(\$\{.*?\}|\$\(.*?\)|(?:'.*?'|\".*?\"|[^\s'\"]+)+|)(?:\s+|$)(.*)"
)


class Scope:
    """Properties of one scope (the file, a macro call, a namespace), lazily evaluated."""

    def __init__(self, parent: Scope | None = None, namespace: bool = False) -> None:
        self.parent = parent
        self.namespace = namespace
        self.values: dict[str, Value] = {}
        self.raw: set[str] = set()
        self.resolving: list[str] = []

    def lookup(self, name: str, x: Resolver) -> Value:
        scope: Scope | None = self
        while scope is not None:
            if name in scope.values:
                return scope.resolve(name, x)
            scope = scope.parent
        raise KeyError(name)

    def resolve(self, name: str, x: Resolver) -> Value:
        if name in self.raw:
            if name in self.resolving:
                raise x.error(
                    f"circular property definition: {' -> '.join([*self.resolving, name])}"
                )
            self.resolving.append(name)
            x.budget.enter(f"property {name!r}")
            try:
                self.values[name] = literal(x.text(self.values[name], self))
            finally:
                x.budget.leave()
                self.resolving.remove(name)
            self.raw.discard(name)
        return self.values[name]

    def set(self, name: str, value: Value, lazy: bool) -> None:
        value = literal(value)
        self.values[name] = value
        if lazy and isinstance(value, str):
            self.raw.add(name)
        else:
            self.raw.discard(name)

    def top(self) -> Scope:
        scope = self
        while scope.parent is not None and scope.parent.parent is not None:
            scope = scope.parent
        return scope


def literal(value: Value) -> Value:
    """xacro's reading of a property's text: '…' a string, else int, float, boolean or text."""
    if not isinstance(value, str):
        return value
    if len(value) >= 2 and value[0] == value[-1] == "'":
        return value[1:-1]
    if "_" in value:
        return value
    for convert in (int, float):
        try:
            return convert(value)
        except (ValueError, OverflowError):
            pass
    return {"true": True, "True": True, "false": False, "False": False}.get(value, value)


def boolean(value: Value, condition: str, x: Resolver) -> bool:
    if isinstance(value, str):
        if value in ("true", "True"):
            return True
        if value in ("false", "False"):
            return False
        try:
            return bool(float(value))
        except ValueError:
            raise x.error(f"condition {condition!r} is {value!r}, not a boolean") from None
    return bool(value)


class Macro:
    def __init__(
        self,
        body: etree._Element,
        params: list[str],
        defaults: dict[str, tuple[str | None, str | None]],
    ) -> None:
        self.body, self.params, self.defaults = body, params, defaults


MacroTable: TypeAlias = dict[str, "Macro | MacroTable"]
"""The macros in reach by name; an included namespace (``ns="x"``) is a nested table under its name."""


def _local(el: etree._Element) -> str | None:
    """The xacro tag of ``el`` (``"macro"`` for ``xacro:macro``), or ``None``."""
    if not isinstance(el.tag, str):
        return None
    q = etree.QName(el)
    return q.localname if q.namespace == XACRO_NS or el.prefix == "xacro" else None


class NamespaceProxy(NameSpace):
    """A namespace (``xacro:include ns="x"``): ``x.prop`` reads the include's properties."""

    def __init__(self, scope: Scope, x: Resolver) -> None:
        super().__init__()
        self.scope, self.x = scope, x

    def __contains__(self, key: object) -> bool:
        return isinstance(key, str) and key in self.scope.values

    def __getitem__(self, key: str) -> Value:
        return self.scope.resolve(key, self.x)


def next_token(text: str) -> tuple[str, str]:
    """The first token of ``text`` by xacro's lexer: its kind and its text ("" if none)."""
    for kind, rx in _LEXER:
        m = rx.match(text)
        if m:
            return kind, m.group(0)
    return "", ""


def macro_table(macros: Macro | MacroTable | None) -> MacroTable:
    return macros if isinstance(macros, dict) else {}


def append_text(dst: etree._Element, text: str, budget: Budget) -> None:
    if not text:
        return
    budget.grow(len(text))
    if len(dst):
        last = dst[-1]
        last.tail = (last.tail or "") + text
    else:
        dst.text = (dst.text or "") + text


def tokenize(s: str, sep: str, skip_empty: bool) -> list[str]:
    parts = re.split(f"[{re.escape(sep)}]", s)
    return [p for p in parts if p] if skip_empty else parts
