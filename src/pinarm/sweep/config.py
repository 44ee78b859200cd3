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
from pinarm.sweep.space import Space, dimension_from_dict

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
        out[name] = dict(body)
    for kind in ("pid", "smc", "ctc"):
        table = out["search"].get(kind)
        if table is None:
            continue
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
    if out["search"] and out["space"]:
        raise ConfigurationError(f"{source}: give [space] (a sweep) or [search], not both")
    return out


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
