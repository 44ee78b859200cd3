"""The sections and keys of a ``pinarm sweep --config`` TOML file, checked; the space it gives.

A file (see ``examples/sweeps/``) has the sections

- ``[arm]``: ``robot`` (``"paper"``, default, or a robot name such as ``"ur5"``), or ``urdf`` (a
  URDF or xacro path, relative to the file), and :func:`pinarm.load_arm`'s loading options under
  its own names (:data:`~pinarm.arm.load.LOAD_OPTIONS`, the same as every command's flags):
  ``gravity`` [m/s²] (default: the paper's 9.8 for its arm, 9.81 otherwise), ``strict``,
  ``locked`` (a list of joint names or a table name = position), ``package_dirs`` (a folder, a
  list, or a table PKG = folder, relative to the file), ``xacro_args`` (a table) and
  ``trust_xacro``;
- ``[task]``: ``reference`` (``"step"``, ``"sine"``, ``"pick-place"``), ``start``, ``target``,
  ``place``, ``amplitude``, ``frequency``, ``duration`` — as ``pinarm simulate``'s flags;
- ``[controllers]``: ``kinds`` (e.g. ``["pid", "smc", "ctc"]``), ``bandwidth``, ``switching``,
  and ``[controllers.pid]`` etc. with gains that replace the design rules' (``kp = [..]``);
- ``[simulation]``: ``dt``, ``integrator``, ``control_dt``, ``torque_limit`` (a number, a list or
  ``"urdf"``);
- ``[space]``: ``method`` (``"random"``, ``"lhs"``), ``n``, ``seed``, and ``[space.params]``
  with one dimension per parameter (:func:`pinarm.sweep.space.dimension_from_dict`);
- ``[sweep]``: ``metrics``, ``chunk``;
- ``[search]`` (instead of a plain sweep): ``population``, ``generations``, ``seed``, ``sigma``,
  and per controller kind ``[search.pid]`` with ``bounds`` (gain → [low, high]) and either
  ``objective`` (a metric) or ``target`` (metric → value), and optionally ``constraints``;
- ``[output]``: ``animations`` (true), ``fps``.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from pinarm.arm.load import LOAD_OPTIONS
from pinarm.errors import ConfigurationError, listing
from pinarm.sweep.space import MAX_ROLLOUTS, Space, dimension_from_dict

KEYS: dict[str, tuple[str, ...]] = {
    "arm": ("robot", "urdf", *LOAD_OPTIONS),
    "task": ("reference", "start", "target", "place", "amplitude", "frequency", "duration"),
    "controllers": ("kinds", "bandwidth", "switching", "pid", "smc", "ctc"),
    "simulation": ("dt", "integrator", "control_dt", "torque_limit"),
    "space": ("method", "n", "seed", "params"),
    "sweep": ("metrics", "chunk"),
    "search": ("population", "generations", "seed", "sigma", "pid", "smc", "ctc"),
    "output": ("animations", "fps"),
}
"""Every section and its keys."""

SEARCH_KEYS = ("bounds", "objective", "target", "constraints")
"""The keys of a ``[search.<kind>]`` table."""

_NUMBERS = ("number", "numbers")
TYPES: dict[str, str] = {
    "arm.robot": "string", "arm.urdf": "string", "arm.gravity": "number",
    "arm.strict": "bool", "arm.trust_xacro": "bool", "arm.xacro_args": "table",
    "task.reference": "string", "task.start": "numbers", "task.target": "numbers",
    "task.place": "numbers", "task.amplitude": "numbers", "task.frequency": "numbers",
    "task.duration": "number",
    "controllers.kinds": "strings", "controllers.bandwidth": "number",
    "controllers.switching": "string", "controllers.pid": "table", "controllers.smc": "table",
    "controllers.ctc": "table",
    "simulation.dt": "number", "simulation.integrator": "string",
    "simulation.control_dt": "number", "simulation.torque_limit": "limit",
    "space.method": "string", "space.n": "int", "space.seed": "int", "space.params": "table",
    "sweep.metrics": "strings", "sweep.chunk": "int",
    "search.population": "int", "search.generations": "int", "search.seed": "int",
    "search.sigma": "number", "search.pid": "table", "search.smc": "table",
    "search.ctc": "table",
    "search.bounds": "bounds", "search.objective": "string", "search.target": "metric_numbers",
    "search.constraints": "metric_numbers",
    "output.animations": "bool", "output.fps": "number",
}  # fmt: skip
"""The type of each key (``section.key``; ``search.bounds`` etc. for ``[search.<kind>]``):
a value of another type is one line naming the key, before anything runs."""

_WORDS = {
    "string": "a string", "strings": "a list of strings", "number": "a number",
    "numbers": "a number or a list of numbers", "int": "a whole number", "bool": "true or false",
    "table": "a table", "limit": 'a number, a list of numbers or "urdf"',
    "bounds": "a table gain = [low, high]", "metric_numbers": "a table metric = number",
}  # fmt: skip


def _is_number(v: Any) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool)


def _fits(value: Any, kind: str) -> bool:
    if kind == "string":
        return isinstance(value, str)
    if kind == "strings":
        return isinstance(value, list) and all(isinstance(v, str) for v in value)
    if kind == "number":
        return _is_number(value)
    if kind == "numbers":
        return _is_number(value) or (
            isinstance(value, list) and bool(value) and all(_is_number(v) for v in value)
        )
    if kind == "int":
        return isinstance(value, int) and not isinstance(value, bool)
    if kind == "bool":
        return isinstance(value, bool)
    if kind == "table":
        return isinstance(value, Mapping)
    if kind == "limit":
        return value == "urdf" or _fits(value, "numbers")
    if kind == "bounds":
        return isinstance(value, Mapping) and all(
            isinstance(v, list) and len(v) == 2 and all(_is_number(x) for x in v)
            for v in value.values()
        )
    if kind == "metric_numbers":
        return isinstance(value, Mapping) and all(_is_number(v) for v in value.values())
    return True


def _check_types(source: str, where: str, prefix: str, body: Mapping[str, Any]) -> None:
    for key, value in body.items():
        kind = TYPES.get(f"{prefix}.{key}")
        if kind is not None and not _fits(value, kind):
            raise ConfigurationError(
                f"{source}: [{where}] {key}: expected {_WORDS[kind]}, got {value!r}"
            )


def check_config(data: Mapping[str, Any], source: str = "config") -> dict[str, dict[str, Any]]:
    """The file's sections, every name checked (unknown ones are one clear line), defaults empty.

    Raises:
        ConfigurationError: an unknown section or key, or a ``[search]`` without a kind.
    """
    out: dict[str, dict[str, Any]] = {name: {} for name in KEYS}
    for name, body in data.items():
        if name not in KEYS:
            raise ConfigurationError(
                f"{source}: unknown section [{name}]; valid sections: {listing(list(KEYS), 10)}"
            )
        if not isinstance(body, Mapping):
            raise ConfigurationError(f"{source}: [{name}] must be a table of keys, got {body!r}")
        for key in body:
            if key not in KEYS[name]:
                raise ConfigurationError(
                    f"{source}: unknown key {key!r} in [{name}]; valid keys: {listing(KEYS[name], 10)}"
                )
        _check_types(source, name, name, body)
        out[name] = dict(body)
    for kind in ("pid", "smc", "ctc"):
        table = out["search"].get(kind)
        if table is None:
            continue
        _check_types(source, f"search.{kind}", "search", table)
        bad = [k for k in table if k not in SEARCH_KEYS]
        if bad:
            raise ConfigurationError(
                f"{source}: unknown key {bad[0]!r} in [search.{kind}]; valid keys: "
                f"{', '.join(SEARCH_KEYS)}"
            )
        if "bounds" not in table or ("objective" in table) == ("target" in table):
            raise ConfigurationError(
                f"{source}: [search.{kind}] needs bounds and either objective or target"
            )
    _check_search(source, out["search"])
    if out["search"] and out["space"]:
        raise ConfigurationError(f"{source}: give [space] (a sweep) or [search], not both")
    return out


def _check_search(source: str, search: Mapping[str, Any]) -> None:
    """The ranges of ``[search]``'s numbers: population >= 2, generations >= 1, sigma > 0 and
    at most :data:`~pinarm.sweep.space.MAX_ROLLOUTS` rollouts in all."""
    population, generations = search.get("population", 16), search.get("generations", 20)
    if population < 2:
        raise ConfigurationError(f"{source}: [search] population: at least 2, got {population}")
    if generations < 1:
        raise ConfigurationError(f"{source}: [search] generations: at least 1, got {generations}")
    if population * generations > MAX_ROLLOUTS:
        raise ConfigurationError(
            f"{source}: [search] population × generations = {population * generations} "
            f"rollouts, more than {MAX_ROLLOUTS} (pinarm.sweep.space.MAX_ROLLOUTS)"
        )
    sigma = search.get("sigma")
    if sigma is not None and not (0 < sigma < float("inf")):
        raise ConfigurationError(f"{source}: [search] sigma: a number > 0, got {sigma}")


def space_from_config(section: Mapping[str, Any], source: str = "config") -> Space | None:
    """The :class:`Space` of a ``[space]`` section, or ``None`` if it has no parameters."""
    params = section.get("params")
    if not params:
        if section:
            raise ConfigurationError(f"{source}: [space] has no [space.params]; name a parameter")
        return None
    dims = {name: dimension_from_dict(name, spec) for name, spec in params.items()}
    return Space(
        dims, n=section.get("n"), method=section.get("method", "random"), seed=section.get("seed")
    )
