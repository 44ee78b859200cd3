"""Read and write a :class:`StudyConfig` as TOML; build the default one.

A config file may give any subset of the keys: the others keep their defaults, and gains it leaves out
are derived by the design rules (:mod:`pinarm.study.design`) from its ``[design]``, ``[poses]``,
``[arm]`` and ``[simulation]`` sections. A file written by :func:`save_config` holds every key, so
that reading it back gives an equal config.
"""

from __future__ import annotations

import dataclasses
import sys
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import tomli_w

from pinarm.arm import Arm
from pinarm.arm.load import load_arm
from pinarm.errors import ConfigurationError
from pinarm.study.config import DERIVED, SECTION_ORDER, StudyConfig
from pinarm.study.design import design_gains

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover - Python 3.10
    import tomli as tomllib

HEADER = """\
# pinarm compare: every setting of the study. `pinarm compare --config THIS_FILE` reproduces it.
# Units: angles [rad], times [s], frequencies [Hz], masses [kg], torques [N·m]; per-joint values are
# [joint 1, joint 2] (a gain or torque_limit may be one number, used for both joints). Keys left out
# of a file keep their defaults; gains left out are derived from [design] by the rules of
# pinarm.study.design.

"""


def _section_types() -> dict[str, type]:
    hints = {f.name: f.type for f in dataclasses.fields(StudyConfig)}
    classes = {cls.__name__: cls for cls in _section_classes()}
    return {name: classes[str(hints[name])] for name in SECTION_ORDER}


def _section_classes() -> list[type]:
    from pinarm.study import config, experiment_settings

    return [
        obj
        for module in (config, experiment_settings)
        for obj in vars(module).values()
        if isinstance(obj, type) and obj.__name__.endswith("Settings")
    ]


def config_from_dict(
    data: Mapping[str, Any], *, source: str = "config", arm: Arm | None = None
) -> StudyConfig:
    """Build a config from nested mappings (a parsed TOML file), filling in defaults and gains.

    Args:
        data: ``{section: {key: value}}``; every section and key is optional.
        source: where ``data`` came from, for error messages (a file name).
        arm: the nominal arm for the gain rules; default the paper's arm at the config's gravity.

    Raises:
        ConfigurationError: an unknown section or key, or a bad value; the message names it.
    """
    types = _section_types()
    if not isinstance(data, Mapping):
        raise ConfigurationError(f"{source}: expected sections of keys, got {type(data).__name__}")
    for name, body in data.items():
        if name not in types:
            raise ConfigurationError(
                f"{source}: unknown section [{name}]; valid sections: {', '.join(SECTION_ORDER)}"
            )
        if not isinstance(body, Mapping):
            raise ConfigurationError(f"{source}: [{name}] must be a table of keys, got {body!r}")
        valid = [f.name for f in dataclasses.fields(types[name])]
        for key in body:
            if key not in valid:
                raise ConfigurationError(
                    f"{source}: unknown key {key!r} in [{name}]; valid keys: {', '.join(valid)}"
                )
    sections: dict[str, Any] = {}
    for name in SECTION_ORDER:
        if name not in DERIVED:
            sections[name] = _build(types[name], dict(data.get(name, {})), name, source)
    if arm is None:
        arm = load_arm(gravity=sections["arm"].gravity)
    rules = design_gains(
        arm, sections["design"], sections["poses"], sections["simulation"].control_period
    )
    derived = {"pid": rules.pid, "smc": rules.smc, "ctc": rules.ctc}
    derived["fairness"] = {"torque_limit": rules.torque_limit}
    for name in DERIVED:
        body = {**derived[name], **dict(data.get(name, {}))}
        sections[name] = _build(types[name], body, name, source)
    return StudyConfig(**sections)


def _build(cls: type, body: dict[str, Any], section: str, source: str) -> Any:
    try:
        return cls(**body)
    except ConfigurationError as err:
        raise ConfigurationError(f"{source}: [{section}] {err}") from None


def default_config(arm: Arm | None = None) -> StudyConfig:
    """The study's default config: the settings' defaults and the gains of the design rules."""
    return config_from_dict({}, source="defaults", arm=arm)


def config_to_dict(config: StudyConfig) -> dict[str, dict[str, Any]]:
    """The config as nested plain dicts (lists for per-joint values, no ``None`` entries)."""
    out: dict[str, dict[str, Any]] = {}
    for name in SECTION_ORDER:
        section = getattr(config, name)
        out[name] = {
            f.name: list(v) if isinstance(v, tuple) else v
            for f in dataclasses.fields(section)
            if (v := getattr(section, f.name)) is not None
        }
    return out


def load_config(path: str | Path, *, arm: Arm | None = None) -> StudyConfig:
    """Read a TOML config file (see :func:`config_from_dict` for what may be left out).

    Raises:
        ConfigurationError: the file is missing, not TOML, or holds an unknown key or bad value.
    """
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except OSError as err:
        raise ConfigurationError(f"{path}: cannot read the config file ({err.strerror})") from err
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as err:
        raise ConfigurationError(f"{path}: not valid TOML: {err}") from err
    return config_from_dict(data, source=str(path), arm=arm)


def save_config(config: StudyConfig, path: str | Path) -> Path:
    """Write every setting as TOML that :func:`load_config` reads back to an equal config."""
    path = Path(path)
    path.write_text(HEADER + tomli_w.dumps(config_to_dict(config)), encoding="utf-8")
    return path
