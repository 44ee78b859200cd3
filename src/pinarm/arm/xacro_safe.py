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
  (:data:`pinarm.arm.xacro_limits`).
"""

from __future__ import annotations

import sys
from collections.abc import Callable, Iterator, Mapping
from pathlib import Path
from typing import Any

from lxml import etree

from pinarm.arm.guard import limits, read_regular
from pinarm.arm.packages import PackageMap, ancestors, inside, package_name
from pinarm.arm.xacro_budget import Budget, NameSpace, Value
from pinarm.arm.xacro_elements import Elements
from pinarm.arm.xacro_eval import Evaluator
from pinarm.arm.xacro_functions import Function, global_names
from pinarm.arm.xacro_scope import (
    _PARSER,
    XACRO_NS,
    MacroTable,
    Scope,
    _local,
    append_text,
    next_token,
    tokenize,
)
from pinarm.errors import MissingDependencyError, URDFError, XacroUnsafeError, listing


class Expander(Elements):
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
                lambda s, sep=",; ", skip_empty=True: tokenize(s, sep, skip_empty)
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

    def _fatal(self, *args: object) -> None:
        raise self.error("xacro.fatal: " + " ".join(map(str, args)))

    # -- text ------------------------------------------------------------------------------------

    def text(self, text: str, scope: Scope) -> Value:
        """``text`` with its ``${...}`` and ``$(...)`` evaluated; a lone expression keeps its type."""
        results: list[Value] = []
        rest = text
        while rest:
            self.budget.step()
            kind, token = next_token(rest)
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

    def load_yaml(self, name: str) -> Value:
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

    def _dotted(self, value: Value, depth: int) -> Value:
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
        self, src: etree._Element, dst: etree._Element, macros: MacroTable, scope: Scope
    ) -> None:
        """Expand the content of ``src`` (its text and children) into ``dst``."""
        if src.text:
            append_text(dst, str(self.text(src.text, scope)), self.budget)
        for child in src:
            self.node(child, dst, macros, scope)
            if child.tail:
                append_text(dst, str(self.text(child.tail, scope)), self.budget)

    def node(
        self, el: etree._Element, dst: etree._Element, macros: MacroTable, scope: Scope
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


def _no_names(name: str) -> Value:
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
