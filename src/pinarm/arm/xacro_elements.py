"""The xacro elements of pinarm's safe expansion (``xacro:property``, ``macro``, ``if``,
``include``, ``insert_block``, ``element``, ``attribute``, ``call`` and macro calls), as a mixin
of :class:`~pinarm.arm.xacro_safe.Expander`; each behaves as xacro's own."""

from __future__ import annotations

import re
from pathlib import Path
from typing import TYPE_CHECKING

from lxml import etree

from pinarm.arm.xacro_scope import (
    _MACRO_ARG,
    _PARSER,
    XACRO_NS,
    Macro,
    MacroTable,
    NamespaceProxy,
    Scope,
    _local,
    boolean,
    macro_table,
)
from pinarm.errors import URDFError

if TYPE_CHECKING:
    from pinarm.arm.xacro_budget import Budget, Value


class Elements:
    """``x_<tag>`` handles ``<xacro:tag>``; :meth:`call` expands a macro call."""

    if TYPE_CHECKING:  # what the Expander provides
        budget: Budget
        args: dict[str, str]
        files: list[Path]

        def text(self, text: str, scope: Scope) -> Value: ...
        def error(self, problem: str) -> URDFError: ...
        def open(self, name: str, what: str) -> tuple[Path, bytes]: ...
        def attributes(self, src: etree._Element, dst: etree._Element, scope: Scope) -> None: ...
        def children(
            self, src: etree._Element, dst: etree._Element, macros: MacroTable, scope: Scope
        ) -> None: ...
        def node(
            self, el: etree._Element, dst: etree._Element, macros: MacroTable, scope: Scope
        ) -> None: ...

    def attr(self, el: etree._Element, name: str, required: bool = True) -> str | None:
        value = el.get(name)
        if value is None and required:
            raise self.error(f"<xacro:{_local(el)}> needs the attribute {name!r}")
        return value

    def x_property(
        self, el: etree._Element, dst: etree._Element, macros: MacroTable, scope: Scope
    ) -> None:
        name = str(self.text(self.attr(el, "name") or "", scope))
        if not name.isidentifier() or name.startswith("__"):
            raise self.error(f"property name {name!r} is not a valid identifier")
        value, default = el.get("value"), el.get("default")
        remove = boolean(self.text(el.get("remove", "false"), scope), "remove", self)
        if remove:
            s: Scope | None = scope
            while s is not None and s.parent is not None:
                s.values.pop(name, None)
                s = s.parent
            return
        if default is not None:
            try:
                scope.lookup(name, self)
                return
            except KeyError:
                value = default
        stored: Value = value
        if value is None:
            name, stored = "**" + name, el
        lazy = boolean(self.text(el.get("lazy_eval", "true"), scope), "lazy_eval", self)
        target = scope
        where = el.get("scope")
        if where == "global":
            target, lazy = scope.top(), False
        elif where == "parent":
            if scope.parent is None or scope.parent.parent is None:
                return
            target, lazy = scope.parent, False
            if not scope.namespace:
                while target.namespace and target.parent is not None:
                    target = target.parent
        if not lazy and isinstance(stored, str):
            stored = self.text(stored, scope)
        target.set(name, stored, lazy)

    def x_macro(
        self, el: etree._Element, dst: etree._Element, macros: MacroTable, scope: Scope
    ) -> None:
        name = self.attr(el, "name") or ""
        params_text = el.get("params") or ""
        params: list[str] = []
        defaults: dict[str, tuple[str | None, str | None]] = {}
        while params_text and not params_text.isspace():
            self.budget.step()
            m = _MACRO_ARG.match(params_text)
            if m:
                param, forward, default, params_text = m.groups()
                defaults[param] = (param if forward else None, default or None)
            else:
                parts = params_text.lstrip().split(None, 1)
                param, params_text = parts[0], parts[1] if len(parts) > 1 else ""
            params.append(param)
        macros[name.removeprefix("xacro:")] = Macro(el, params, defaults)

    def x_arg(
        self, el: etree._Element, dst: etree._Element, macros: MacroTable, scope: Scope
    ) -> None:
        name = str(self.text(self.attr(el, "name") or "", scope))
        if name not in self.args:
            self.args[name] = str(self.text(self.attr(el, "default") or "", scope))

    def x_if(
        self, el: etree._Element, dst: etree._Element, macros: MacroTable, scope: Scope
    ) -> None:
        cond = self.attr(el, "value") or ""
        if boolean(self.text(cond, scope), cond, self) == (_local(el) == "if"):
            self.children(el, dst, macros, scope)

    x_unless = x_if

    def x_include(
        self, el: etree._Element, dst: etree._Element, macros: MacroTable, scope: Scope
    ) -> None:
        name = str(self.text(self.attr(el, "filename") or "", scope))
        ns = el.get("ns")
        if ns:
            ns = str(self.text(ns, scope))
            macros[ns] = inner_macros = {}
            inner_scope = Scope(scope, namespace=True)
            scope.values[ns] = NamespaceProxy(inner_scope, self)
        else:
            inner_macros, inner_scope = macros, scope
        optional = boolean(self.text(el.get("optional", "false"), scope), "optional", self)
        try:
            path, data = self.open(name, "include")
        except URDFError:
            if optional and not Path(name).exists():
                return
            raise
        try:
            root = etree.fromstring(data, _PARSER)
        except etree.XMLSyntaxError as err:
            raise URDFError(path, f"not well-formed XML: {err}") from None
        self.budget.enter(f"include {name}")
        self.files.append(path)
        try:
            self.children(root, dst, inner_macros, inner_scope)
        finally:
            self.files.pop()
            self.budget.leave()

    def x_insert_block(
        self, el: etree._Element, dst: etree._Element, macros: MacroTable, scope: Scope
    ) -> None:
        name = self.attr(el, "name") or ""
        for key, content_only in (("**" + name, True), ("*" + name, False)):
            try:
                block = scope.lookup(key, self)
            except KeyError:
                continue
            if content_only:
                self.children(block, dst, macros, scope)
            else:
                self.node(block, dst, macros, scope)
            return
        raise self.error(f"undefined block {name!r}")

    def x_element(
        self, el: etree._Element, dst: etree._Element, macros: MacroTable, scope: Scope
    ) -> None:
        name = str(self.text(el.get(f"{{{XACRO_NS}}}name") or el.get("xacro:name") or "", scope))
        if not re.fullmatch(r"(?:[^\W\d]|:)[\w.:-]*", name) or ":" in name:
            raise self.error(f"xacro:element: invalid element name {name!r}")
        new = etree.SubElement(dst, name)
        self.attributes(el, new, scope)
        self.children(el, new, macros, scope)

    def x_attribute(
        self, el: etree._Element, dst: etree._Element, macros: MacroTable, scope: Scope
    ) -> None:
        name = str(self.text(self.attr(el, "name") or "", scope))
        value = str(self.text(self.attr(el, "value") or "", scope))
        if not re.fullmatch(r"[^\W\d][\w.-]*", name):
            raise self.error(f"xacro:attribute: invalid attribute name {name!r}")
        dst.set(name, value)

    def x_call(
        self, el: etree._Element, dst: etree._Element, macros: MacroTable, scope: Scope
    ) -> None:
        name = str(self.text(self.attr(el, "macro") or "", scope))
        self.call(el, name, dst, macros, scope, skip=("macro",))

    def call(
        self,
        el: etree._Element,
        name: str,
        dst: etree._Element,
        macros: MacroTable,
        scope: Scope,
        skip: tuple[str, ...] = (),
    ) -> None:
        found_macros: Macro | MacroTable = macros
        found_scope, macro = scope, macros.get(name)
        if macro is None and "." in name:
            *spaces, last = name.split(".")
            for ns in spaces:
                found_macros = found_macros.get(ns, {}) if isinstance(found_macros, dict) else {}
                proxy = found_scope.values.get(ns) if found_scope else None
                found_scope = proxy.scope if isinstance(proxy, NamespaceProxy) else found_scope
            macro = found_macros.get(last) if isinstance(found_macros, dict) else None
        if not isinstance(macro, Macro):
            raise self.error(f"unknown macro name: xacro:{name}")
        self.budget.enter(f"macro {name}")
        try:
            local = Scope(found_scope)
            params = list(macro.params)
            for key, value in el.attrib.items():
                if key in skip:
                    continue
                if key not in params:
                    raise self.error(f"macro {name}: invalid parameter {key!r}")
                params.remove(key)
                local.set(key, self.text(value, scope), lazy=False)
            holder = etree.Element("blocks")
            self.children(el, holder, macros, scope)
            blocks = iter(list(holder))
            for param in [p for p in params if p.startswith("*")]:
                block = next(blocks, None)
                if block is None:
                    raise self.error(f"macro {name}: not enough blocks")
                params.remove(param)
                local.values[param] = block
            left = next(blocks, None)
            if left is not None:
                raise self.error(f"macro {name}: unused block <{left.tag}>")
            for param in list(params):
                forward, default = macro.defaults.get(param, (None, None))
                if forward is None:
                    if default is None:
                        continue
                    value = self.text(default, scope)
                else:
                    try:
                        value = scope.lookup(forward, self)
                    except KeyError:
                        if default is None:
                            raise self.error(f"undefined property to forward: {forward}") from None
                        value = self.text(default, scope)
                local.set(param, value, lazy=False)
                params.remove(param)
            if params:
                raise self.error(f"macro {name}: undefined parameters {', '.join(params)}")
            self.children(macro.body, dst, {**macros, **macro_table(found_macros)}, local)
        finally:
            self.budget.leave()
