"""Read and write a :class:`StudyConfig` as TOML; build the default one. Plain I/O: no arm, no rules.

A config file may give any subset of the keys: the others keep their defaults, and gains it leaves out
stay unset (``None``), to be derived by the design rules (:mod:`pinarm.study.design`) from its
``[design]``, ``[poses]``, ``[arm]`` and ``[simulation]`` sections when the study runs. A file
written by :func:`save_config` holds every key that is set, so that reading it back gives an equal
config; given the gains a run used, it also lists the derived ones as comments.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any, Protocol

import tomli_w

from pinarm._validate import read_toml
from pinarm.errors import ConfigurationError
from pinarm.study.config import DERIVED, SECTION_ORDER, SECTIONS, StudyConfig

if TYPE_CHECKING:
    from pinarm.arm import Arm

HEADER = """\
# pinarm compare: every setting of the study. `pinarm compare --config THIS_FILE` reproduces it.
# Units: angles [rad], times [s], frequencies [Hz], masses [kg], torques [N·m]; per-joint values are
# [joint 1, joint 2] (a gain or torque_limit may be one number, used for both joints). Keys left out
# of a file keep their defaults; gains left out are derived from [design], [poses], [arm] and
# [simulation] by the rules of pinarm.study.design, so they follow edits of those sections. The
# commented gains (# kp = ...) are the derived ones this run used: uncomment one to pin it.

"""


def config_from_dict(
    data: Mapping[str, Any], *, source: str = "config", arm: Arm | None = None
) -> StudyConfig:
    """Build a config from nested mappings (a parsed TOML file), filling in defaults.

    Gains left out stay ``None``: :func:`pinarm.study.run_study` derives them.

    Args:
        data: ``{section: {key: value}}``; every section and key is optional.
        source: where ``data`` came from, for error messages (a file name).
        arm: unused (the gains are derived when the study runs, on the arm it loads); accepted so
            that calls written for earlier versions keep working.

    Raises:
        ConfigurationError: an unknown section or key, or a bad value; the message names it.
    """
    del arm
    types = SECTIONS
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
    sections = {
        name: _build(types[name], dict(data.get(name, {})), name, source) for name in SECTION_ORDER
    }
    return StudyConfig(**sections)


def _build(cls: type, body: dict[str, Any], section: str, source: str) -> Any:
    try:
        return cls(**body)
    except ConfigurationError as err:
        raise ConfigurationError(f"{source}: [{section}] {err}") from None


def default_config(arm: Arm | None = None) -> StudyConfig:
    """The study's default config, ``StudyConfig()``: every setting's default, no gain set (the
    design rules give them when the study runs). ``arm`` is unused, accepted for older calls."""
    del arm
    return StudyConfig()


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
    """Read a TOML config file (see :func:`config_from_dict` for what may be left out; ``arm`` is
    unused, accepted for older calls).

    Raises:
        ConfigurationError: the file is missing, not TOML, or holds an unknown key or bad value.
    """
    path = Path(path)
    return config_from_dict(read_toml(path), source=str(path), arm=arm)


class UsedGains(Protocol):
    """The gains a run used, as :class:`pinarm.study.design.StudyGains` gives them (the config
    layer sits below the design rules, so it names only what it reads)."""

    @property
    def torque_limit(self) -> Sequence[float]:
        """The fairness experiment's |τ| bound per joint [N·m]."""

    def of(self, kind: str) -> Mapping[str, Sequence[float]]:
        """The gains of a controller kind, by name."""


def save_config(config: StudyConfig, path: str | Path, *, gains: UsedGains | None = None) -> Path:
    """Write every setting as TOML that :func:`load_config` reads back to an equal config.

    Args:
        config: the settings; only the gains it sets are written as keys.
        path: the file.
        gains: the gains a run used (:attr:`pinarm.study.StudyResults.gains`); those the config
            does not set are written as comments under their section (``# kp = [...]``).
    """
    path = Path(path)
    text = tomli_w.dumps(config_to_dict(config))
    if gains is not None:
        text = _with_derived(text, config, gains)
    path.write_text(HEADER + text, encoding="utf-8")
    return path


def _with_derived(text: str, config: StudyConfig, gains: UsedGains) -> str:
    """``text`` with a comment line per derived gain, right under its section's header."""
    used = {kind: gains.of(kind) for kind in ("pid", "smc", "ctc")}
    used["fairness"] = {"torque_limit": gains.torque_limit}
    for section, keys in DERIVED.items():
        lines = [
            f"# {key} = [{', '.join(repr(float(v)) for v in used[section][key])}]  # derived"
            for key in keys
            if getattr(getattr(config, section), key) is None
        ]
        header = f"[{section}]\n"
        if lines:
            text = text.replace(header, header + "\n".join(lines) + "\n", 1)
    return text
