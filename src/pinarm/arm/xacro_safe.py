"""Expanding a ``.xacro`` file safely: pinarm's own xacro processor (the default of ``load_arm``).

It does what xacro does — properties (lazy, ``default``, ``scope``, blocks), macros (parameters
with defaults, ``^`` forwarding, ``*block`` and ``**block``), ``xacro:if``/``unless``,
``xacro:include`` (with ``ns``), ``xacro:arg``, ``xacro:element``, ``xacro:attribute``,
``xacro:call``, ``insert_block``, ``$(arg)``, ``$(find)``, ``$(dirname)``, ``$(eval)`` and
``xacro.load_yaml`` — with these differences, each refused by a named error
(:class:`~pinarm.errors.XacroUnsafeError`, :class:`~pinarm.errors.XacroLimitError`):

- expressions are evaluated by :mod:`pinarm.arm.xacro_eval` (no Python ``eval``);
- an include or YAML file must lie in the xacro file's package (or folder) or in a package found
  by ``$(find)``/``package://`` (see :mod:`pinarm.arm.packages`), be a regular file and at most
  ``pinarm.arm.limits.max_file_bytes``; glob patterns are not expanded;
- ``$(env NAME)`` and ``$(optenv NAME ...)`` read ``xacro_args`` (what the user passes), never the
  process's environment; ``$(cwd)`` is refused;
- the time, output size, nesting and files of an expansion are bounded
  (:data:`~pinarm.arm.xacro_eval.xacro_limits`).
"""

from __future__ import annotations

import re
import sys
from collections.abc import Callable, Iterator, Mapping
from pathlib import Path
from typing import Any

from lxml import etree

from pinarm.arm.guard import limits, read_regular
from pinarm.arm.packages import PackageMap, ancestors, inside, package_name
from pinarm.arm.xacro_eval import Budget, Evaluator, Function, NameSpace, global_names
from pinarm.errors import MissingDependencyError, URDFError, XacroUnsafeError, listing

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
        self.values: dict[str, Any] = {}
        self.raw: set[str] = set()
        self.resolving: list[str] = []

    def lookup(self, name: str, x: Expander) -> Any:
        scope: Scope | None = self
        while scope is not None:
            if name in scope.values:
                return scope.resolve(name, x)
            scope = scope.parent
        raise KeyError(name)

    def resolve(self, name: str, x: Expander) -> Any:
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

    def set(self, name: str, value: Any, lazy: bool) -> None:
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


def literal(value: Any) -> Any:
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


def boolean(value: Any, condition: str, x: Expander) -> bool:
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
    def __init__(self, body: etree._Element, params: list[str], defaults: dict[str, Any]) -> None:
        self.body, self.params, self.defaults = body, params, defaults


def _local(el: etree._Element) -> str | None:
    """The xacro tag of ``el`` (``"macro"`` for ``xacro:macro``), or ``None``."""
    if not isinstance(el.tag, str):
        return None
    q = etree.QName(el)
    return q.localname if q.namespace == XACRO_NS or el.prefix == "xacro" else None


class Expander:
    """One safe expansion of a xacro file (see the module's docstring)."""

    def __init__(self, path: Path, args: Mapping[str, str], packages: PackageMap) -> None:
        self.path = path
        self.budget = Budget(str(path))
        self.args = dict(args)
        self.user_args = dict(args)
        self.packages = packages
        own = [d for d in ancestors(path.parent) if package_name(d) is not None][:1]
        self.allowed: list[Path] = [path.parent.resolve(), *(d.resolve() for d in own)]
        self.files = [path]
        self.yaml_nodes = 0
        xacro_ns = {
            "load_yaml": Function(self.load_yaml),
            "dotify": Function(NameSpace),
            "arg": Function(lambda name: self.args[name]),
            "tokenize": Function(
                lambda s, sep=",; ", skip_empty=True: _tokenize(s, sep, skip_empty)
            ),
            "fatal": Function(self._fatal),
            "message": Function(lambda *a, **k: ""),
            "warning": Function(lambda *a, **k: ""),
            "error": Function(lambda *a, **k: ""),
            "print_location": Function(lambda *a, **k: ""),
        }
        self.evaluator = Evaluator(self.budget, global_names(xacro_ns))

    def error(self, problem: str) -> URDFError:
        return URDFError(self.files[-1], f"xacro: {problem}")

    def _fatal(self, *args: Any) -> None:
        raise self.error("xacro.fatal: " + " ".join(map(str, args)))

    # -- text ------------------------------------------------------------------------------------

    def text(self, text: str, scope: Scope) -> Any:
        """``text`` with its ``${...}`` and ``$(...)`` evaluated; a lone expression keeps its type."""
        results: list[Any] = []
        rest = text
        while rest:
            self.budget.step()
            kind, token = _token(rest)
            if not token:
                raise self.error(f"invalid expression: {rest[:80]!r}")
            rest = rest[len(token) :]
            if kind == "expr":
                inner = self.text(token[2:-1], scope)
                try:
                    results.append(
                        self.evaluator.evaluate(str(inner), lambda n: scope.lookup(n, self))
                    )
                except (URDFError, RecursionError, MemoryError):
                    raise
                except Exception as err:  # an expression's own error: the file's fault
                    raise self.error(f"{type(err).__name__}: {err} in ${{{token[2:-1]}}}") from None
            elif kind == "ext":
                results.append(self.substitution(str(self.text(token[2:-1], scope))))
            elif kind == "dollars":
                results.append(token[1:])
            else:
                results.append(token)
        if len(results) == 1:
            return results[0]
        out = "".join(map(str, results))
        self.budget.items(len(out), "a text")
        return out

    def substitution(self, body: str) -> str:
        """``$(arg x)``, ``$(find p)``, ``$(env x)``, ``$(optenv x d)``, ``$(dirname)``, ``$(eval e)``."""
        command, _, rest = body.strip().partition(" ")
        rest = rest.strip()
        if command == "arg":
            if rest not in self.args:
                raise self.error(f"$(arg {rest}): not given; pass xacro_args={{{rest!r}: ...}}")
            return self.args[rest]
        if command in ("env", "optenv"):
            name, _, default = rest.partition(" ")
            if name in self.user_args:
                return self.user_args[name]
            if command == "optenv":
                return default
            raise XacroUnsafeError(
                self.files[-1],
                f"$(env {name}): pinarm does not read the environment; pass the value as "
                f"xacro_args={{{name!r}: ...}} (--xacro-arg {name}=VALUE)",
            )
        if command == "find":
            return str(self.find(rest))
        if command == "dirname":
            return str(self.files[-1].parent)
        if command == "eval":
            return str(self.evaluator.evaluate(rest, lambda n: self.args[n]))
        raise XacroUnsafeError(self.files[-1], f"$({command} ...) is not supported in safe mode")

    def find(self, package: str) -> Path:
        folder = self.packages.find(package)
        if folder is None:
            searched = listing(self.packages.searched, 4) or "nowhere"
            raise self.error(
                f"$(find {package}): package {package!r} not found (searched {searched}); pass "
                f'package_dirs={{"{package}": folder}} or a folder holding it'
            )
        self.allowed.append(folder.resolve())
        return folder

    # -- files -----------------------------------------------------------------------------------

    def open(self, name: str, what: str) -> tuple[Path, bytes]:
        """Check and read an include or YAML file named ``name`` (relative to the current file)."""
        if name.startswith("package://"):
            package, _, rest = name[len("package://") :].partition("/")
            candidate = self.find(package) / rest
        else:
            candidate = Path(name)
            if not candidate.is_absolute():
                candidate = self.files[-1].parent / candidate
        if not any(inside(candidate, root) for root in self.allowed):
            raise XacroUnsafeError(
                self.files[-1],
                f"the {what} {name!r} lies outside the file's package and the packages it finds "
                f"({listing(list(dict.fromkeys(self.allowed)), 4)}); refused",
            )
        self.budget.files += 1
        if self.budget.files > self.budget.limits.max_files:
            self.budget.fail("max_files", f"reads more than {self.budget.limits.max_files} files")
        return candidate, read_regular(candidate, limits.max_file_bytes, what)

    def load_yaml(self, name: str) -> Any:
        try:
            import yaml
        except ImportError:
            raise MissingDependencyError(
                "xacro.load_yaml", "PyYAML", "pip install 'pinarm[xacro]' (or pyyaml)"
            ) from None

        path, data = self.open(str(name), "YAML file")
        try:
            value = yaml.load(data, Loader=_yaml_loader(self))
        except yaml.YAMLError as err:
            raise URDFError(path, f"not valid YAML: {err}") from None
        self.yaml_nodes = 0
        return self._dotted(value, 0)

    def _dotted(self, value: Any, depth: int) -> Any:
        self.yaml_nodes += 1  # an alias counts each time it is used: a "billion laughs" stops
        if self.yaml_nodes > self.budget.limits.max_yaml_values:
            self.budget.fail(
                "max_yaml_values",
                f"YAML file has more than {self.budget.limits.max_yaml_values} values (aliases "
                "counted where they are used)",
            )
        self.budget.step()
        if depth > self.budget.limits.max_depth:
            self.budget.fail("max_depth", "a YAML document nests too deep")
        if isinstance(value, dict):
            return NameSpace({str(k): self._dotted(v, depth + 1) for k, v in value.items()})
        if isinstance(value, list):
            return [self._dotted(v, depth + 1) for v in value]
        return value

    # -- elements --------------------------------------------------------------------------------

    def expand_file(self) -> etree._Element:
        data = read_regular(self.path, limits.max_file_bytes, "xacro file")
        try:
            root = etree.fromstring(data, _PARSER)
        except etree.XMLSyntaxError as err:
            raise URDFError(self.path, f"not well-formed XML: {err}") from None
        out = etree.Element(root.tag, nsmap={k: v for k, v in root.nsmap.items() if v != XACRO_NS})
        scope = Scope(Scope())
        self.attributes(root, out, scope)
        out.text = ""
        self.children(root, out, {}, scope)
        etree.cleanup_namespaces(out)
        return out

    def attributes(self, src: etree._Element, dst: etree._Element, scope: Scope) -> None:
        for key, value in src.attrib.items():
            if etree.QName(key).namespace == XACRO_NS:
                continue
            text = str(self.text(value, scope))
            self.budget.grow(len(text) + len(key))
            dst.set(key, text)

    def children(
        self, src: etree._Element, dst: etree._Element, macros: dict[str, Any], scope: Scope
    ) -> None:
        """Expand the content of ``src`` (its text and children) into ``dst``."""
        if src.text:
            _append_text(dst, str(self.text(src.text, scope)), self.budget)
        for child in src:
            self.node(child, dst, macros, scope)
            if child.tail:
                _append_text(dst, str(self.text(child.tail, scope)), self.budget)

    def node(
        self, el: etree._Element, dst: etree._Element, macros: dict[str, Any], scope: Scope
    ) -> None:
        self.budget.grow(16)
        if not isinstance(el.tag, str):  # a comment: kept as it is
            if isinstance(el, etree._Comment):
                dst.append(etree.Comment(el.text or ""))
            return
        tag = _local(el)
        if tag is None:
            nsmap = {k: v for k, v in el.nsmap.items() if v != XACRO_NS}
            new = etree.SubElement(dst, el.tag, nsmap=nsmap)
            self.attributes(el, new, scope)
            self.children(el, new, macros, scope)
            return
        handler = getattr(self, f"x_{tag}", None)
        if handler is not None:
            handler(el, dst, macros, scope)
        else:
            self.call(el, tag, dst, macros, scope)

    def attr(self, el: etree._Element, name: str, required: bool = True) -> str | None:
        value = el.get(name)
        if value is None and required:
            raise self.error(f"<xacro:{_local(el)}> needs the attribute {name!r}")
        return value

    def x_property(
        self, el: etree._Element, dst: etree._Element, macros: Any, scope: Scope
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
        stored: Any = value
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

    def x_macro(self, el: etree._Element, dst: etree._Element, macros: Any, scope: Scope) -> None:
        name = self.attr(el, "name") or ""
        params_text = el.get("params") or ""
        params: list[str] = []
        defaults: dict[str, Any] = {}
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

    def x_arg(self, el: etree._Element, dst: etree._Element, macros: Any, scope: Scope) -> None:
        name = str(self.text(self.attr(el, "name") or "", scope))
        if name not in self.args:
            self.args[name] = str(self.text(self.attr(el, "default") or "", scope))

    def x_if(self, el: etree._Element, dst: etree._Element, macros: Any, scope: Scope) -> None:
        cond = self.attr(el, "value") or ""
        if boolean(self.text(cond, scope), cond, self) == (_local(el) == "if"):
            self.children(el, dst, macros, scope)

    x_unless = x_if

    def x_include(self, el: etree._Element, dst: etree._Element, macros: Any, scope: Scope) -> None:
        name = str(self.text(self.attr(el, "filename") or "", scope))
        ns = el.get("ns")
        if ns:
            ns = str(self.text(ns, scope))
            macros[ns] = inner_macros = {}
            inner_scope = Scope(scope, namespace=True)
            scope.values[ns] = _NamespaceProxy(inner_scope, self)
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
        self, el: etree._Element, dst: etree._Element, macros: Any, scope: Scope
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

    def x_element(self, el: etree._Element, dst: etree._Element, macros: Any, scope: Scope) -> None:
        name = str(self.text(el.get(f"{{{XACRO_NS}}}name") or el.get("xacro:name") or "", scope))
        if not re.fullmatch(r"(?:[^\W\d]|:)[\w.:-]*", name) or ":" in name:
            raise self.error(f"xacro:element: invalid element name {name!r}")
        new = etree.SubElement(dst, name)
        self.attributes(el, new, scope)
        self.children(el, new, macros, scope)

    def x_attribute(
        self, el: etree._Element, dst: etree._Element, macros: Any, scope: Scope
    ) -> None:
        name = str(self.text(self.attr(el, "name") or "", scope))
        value = str(self.text(self.attr(el, "value") or "", scope))
        if not re.fullmatch(r"[^\W\d][\w.-]*", name):
            raise self.error(f"xacro:attribute: invalid attribute name {name!r}")
        dst.set(name, value)

    def x_call(self, el: etree._Element, dst: etree._Element, macros: Any, scope: Scope) -> None:
        name = str(self.text(self.attr(el, "macro") or "", scope))
        self.call(el, name, dst, macros, scope, skip=("macro",))

    def call(
        self,
        el: etree._Element,
        name: str,
        dst: etree._Element,
        macros: dict[str, Any],
        scope: Scope,
        skip: tuple[str, ...] = (),
    ) -> None:
        found_macros, found_scope, macro = macros, scope, macros.get(name)
        if macro is None and "." in name:
            *spaces, last = name.split(".")
            for ns in spaces:
                found_macros = found_macros.get(ns, {}) if isinstance(found_macros, dict) else {}
                proxy = found_scope.values.get(ns) if found_scope else None
                found_scope = proxy.scope if isinstance(proxy, _NamespaceProxy) else found_scope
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
                if forward is None and default is None:
                    continue
                if forward is not None:
                    try:
                        value = scope.lookup(forward, self)
                    except KeyError:
                        if default is None:
                            raise self.error(f"undefined property to forward: {forward}") from None
                        value = self.text(default, scope)
                else:
                    value = self.text(default, scope)
                local.set(param, value, lazy=False)
                params.remove(param)
            if params:
                raise self.error(f"macro {name}: undefined parameters {', '.join(params)}")
            self.children(macro.body, dst, {**macros, **_names(found_macros)}, local)
        finally:
            self.budget.leave()


class _NamespaceProxy(NameSpace):
    """A namespace (``xacro:include ns="x"``): ``x.prop`` reads the include's properties."""

    def __init__(self, scope: Scope, x: Expander) -> None:
        super().__init__()
        self.scope, self.x = scope, x

    def __contains__(self, key: object) -> bool:
        return isinstance(key, str) and key in self.scope.values

    def __getitem__(self, key: str) -> Any:
        return self.scope.resolve(key, self.x)


def _token(text: str) -> tuple[str, str]:
    """The first token of ``text`` by xacro's lexer: its kind and its text ("" if none)."""
    for kind, rx in _LEXER:
        m = rx.match(text)
        if m:
            return kind, m.group(0)
    return "", ""


def _names(macros: Any) -> dict[str, Any]:
    return macros if isinstance(macros, dict) else {}


def _append_text(dst: etree._Element, text: str, budget: Budget) -> None:
    if not text:
        return
    budget.grow(len(text))
    if len(dst):
        last = dst[-1]
        last.tail = (last.tail or "") + text
    else:
        dst.text = (dst.text or "") + text


def _tokenize(s: str, sep: str, skip_empty: bool) -> list[str]:
    parts = re.split(f"[{re.escape(sep)}]", s)
    return [p for p in parts if p] if skip_empty else parts


_UNITS = {"!radians": 1.0, "!degrees": 3.141592653589793 / 180.0, "!meters": 1.0,
          "!millimeters": 0.001, "!foot": 0.3048, "!inches": 0.0254}  # fmt: skip


def _yaml_loader(x: Expander) -> Any:
    import yaml

    class Loader(yaml.SafeLoader):
        pass

    def unit(factor: float) -> Callable[[Any, Any], float]:
        def construct(loader: Any, node: Any) -> float:
            value = loader.construct_scalar(node)
            return float(x.evaluator.evaluate(str(value), _no_names)) * factor

        return construct

    for tag, factor in _UNITS.items():
        Loader.add_constructor(tag, unit(factor))
    return Loader


def _no_names(name: str) -> Any:
    raise KeyError(name)


def expand_safely(path: Path, args: Mapping[str, str], packages: PackageMap) -> bytes:
    """The URDF that ``path`` expands to with ``args``, as UTF-8 XML (see the module's docstring).

    Raises:
        URDFError: the file cannot be expanded (its message says why);
            :class:`~pinarm.errors.XacroUnsafeError` for what safe mode refuses and
            :class:`~pinarm.errors.XacroLimitError` for a limit passed.
    """
    x = Expander(path, args, packages)
    old = sys.getrecursionlimit()
    sys.setrecursionlimit(max(old, 4000))
    try:
        root = x.expand_file()
    except RecursionError:
        x.budget.fail("max_depth", "nests too deep for Python's stack")
        raise  # unreachable: fail raises
    finally:
        sys.setrecursionlimit(old)
    out: bytes = etree.tostring(root, xml_declaration=True, encoding="utf-8")
    return out


def iter_xacro_files(folder: Path) -> Iterator[Path]:
    """The ``.xacro`` files below ``folder`` (for the corpus count in the tests)."""
    yield from sorted(folder.rglob("*.xacro"))
