"""A controller's gains are declared once (its class's GAINS); the factory, the CLI, the sweep, the
gain search and simulate_batch read that declaration, and no other module lists gain names."""

from __future__ import annotations

import argparse
import ast
import math
from pathlib import Path

import numpy as np
import pytest

import pinarm
from pinarm.cli._shared import GAIN_FLAGS, explicit_gains
from pinarm.cli.simulate import add as add_simulate
from pinarm.controllers import factory
from pinarm.controllers.base import Controller, GainSpec
from pinarm.errors import ConfigurationError
from pinarm.sweep.gains import gain_names, nominal_gains

SRC = Path(pinarm.__file__).parent
BUILTIN = [
    pinarm.PID, pinarm.SlidingMode, pinarm.SuperTwistingSMC, pinarm.IntegralSMC,
    pinarm.AdaptiveSMC, pinarm.ComputedTorquePD, pinarm.OperationalSpaceController,
    pinarm.ZeroTorque,
]  # fmt: skip


def _names(cls: type[Controller]) -> list[str]:
    return [spec.name for spec in cls.GAINS]


@pytest.mark.parametrize("cls", BUILTIN, ids=lambda c: c.__name__)
def test_every_builtin_declares_its_constructor_gains(cls: type[Controller]) -> None:
    """Each declared gain is a keyword of the constructor with a unit and a label, names are
    unique, bounds are an interval, and every built-in computes on rows."""
    import inspect

    params = inspect.signature(cls).parameters
    assert cls.ROWS
    assert len(set(_names(cls))) == len(cls.GAINS)
    for spec in cls.GAINS:
        assert isinstance(spec, GainSpec) and spec.name in params, spec
        assert spec.unit and spec.label and spec.low <= spec.high and math.isinf(spec.high)


@pytest.mark.parametrize("kind", factory.KINDS)
def test_the_factory_and_its_rules_read_the_declaration(kind: str, paper_arm) -> None:
    """A kind's gains are its class's GAINS; the design rules produce exactly those names, and
    make_controller builds from them."""
    cls = factory.CLASSES[kind]
    assert [s.name for s in factory.gain_specs(kind)] == _names(cls)
    gains = factory.default_gains(paper_arm, kind, largest_step=[1.0, 1.0], control_period=0.001)
    assert sorted(gains) == sorted(_names(cls))
    ctl = factory.make_controller(kind, paper_arm, **gains)
    assert type(ctl) is cls and gain_names(ctl) == tuple(_names(cls))


def test_the_cli_gain_flags_are_the_declared_gains(paper_arm) -> None:
    """--kp … are the union of the kinds' GAINS; each kind takes exactly its own flags."""
    union = list(dict.fromkeys(n for kind in factory.KINDS for n in _names(factory.CLASSES[kind])))
    assert list(GAIN_FLAGS) == union
    parser = argparse.ArgumentParser()
    add_simulate(parser.add_subparsers())
    for kind in factory.KINDS:
        mine = _names(factory.CLASSES[kind])
        for flag in GAIN_FLAGS:
            args = argparse.Namespace(**{f: None for f in GAIN_FLAGS}, switching=None,
                                      derivative=None)  # fmt: skip
            setattr(args, flag, 2.0)
            gains: dict = {}
            if flag in mine:
                given, _ = explicit_gains(paper_arm, kind, gains, args)
                assert given == [flag] and gains[flag] == 2.0
            else:
                with pytest.raises(ConfigurationError, match=f"--{flag}: not used by"):
                    explicit_gains(paper_arm, kind, gains, args)


@pytest.mark.parametrize("cls", BUILTIN, ids=lambda c: c.__name__)
def test_sweeps_and_with_gains_take_every_declared_gain(cls, paper_arm) -> None:
    """nominal_gains lists every declared gain at its size, and with_gains sets each of them."""
    from test_controller_rows import KINDS, _osc

    make = (
        _osc
        if cls is pinarm.OperationalSpaceController
        else next(m for m in KINDS.values() if type(m(paper_arm)) is cls)
    )
    ctl = make(paper_arm)
    ctl.bind(paper_arm)  # the PID learns its size here
    nominal = nominal_gains(ctl, paper_arm.nv)
    assert list(nominal) == _names(cls)
    for spec in cls.GAINS:
        assert nominal[spec.name].shape == (spec.size(paper_arm.nv),)
        value = nominal[spec.name] * 1.5 + 0.25
        other = ctl.with_gains({spec.name: value})
        np.testing.assert_array_equal(getattr(other, spec.name), value)
        np.testing.assert_array_equal(other.row_gains[spec.name], value[None])
        np.testing.assert_array_equal(getattr(ctl, spec.name), nominal[spec.name])  # unchanged


GAIN_WORDS = {spec.name for cls in BUILTIN for spec in cls.GAINS} - {"k"}
"""Names that are gains and nothing else (``k`` is also an everyday index)."""


def test_no_module_outside_the_controllers_lists_gain_names() -> None:
    """No tuple, list or set literal of two or more gain names outside pinarm/controllers/ (the
    copies the declaration replaced: GAIN_NAMES, GAIN_FLAGS, the CLI help table, DERIVED)."""
    found = []
    for path in SRC.rglob("*.py"):
        if path.parent.name == "controllers":
            continue
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, (ast.Tuple, ast.List, ast.Set)):
                words = [
                    e.value for e in node.elts
                    if isinstance(e, ast.Constant) and isinstance(e.value, str)
                ]  # fmt: skip
                if len(words) >= 2 and sum(w in GAIN_WORDS for w in words) >= 2:
                    found.append(f"{path.relative_to(SRC)}:{node.lineno} {words}")
    assert not found, found
