"""Experiment F: its runs are the plant they claim to be, and the friction claim is computed."""

from __future__ import annotations

import numpy as np
import pytest

from pinarm.arm.load import load_arm
from pinarm.errors import ConfigurationError
from pinarm.study import config_from_dict
from pinarm.study.config import RealPlantSettings
from pinarm.study.design import design_gains, gains_used
from pinarm.study.real_plant import CONTROLLERS, conditions, run_real_plant
from pinarm.study.report.claims import friction_claim

SHORT_F = {"duration": 1.2, "window_start": 0.8, "dt": 1e-3}


def _run(**real_plant):
    config = config_from_dict({"real_plant": SHORT_F | real_plant})
    arm = load_arm(gravity=config.arm.gravity)
    design = design_gains(arm, config.design, config.poses, config.simulation.control_period)
    gains = gains_used(config, design)
    return config, run_real_plant(config, gains, arm)


@pytest.fixture(scope="module")
def default_f():
    return _run()


def test_every_condition_runs_the_plant_it_names(default_f) -> None:
    config, f = default_f
    assert conditions(config) == ("ideal", "friction", "delay 1", "delay 2")
    c = config.real_plant
    for cond in conditions(config):
        for key in CONTROLLERS:
            run = f.runs[cond][key]
            assert run.success
            assert (run.tau_friction is None) == (cond == "ideal")
            assert run.delay == (int(cond.split()[1]) if cond.startswith("delay") else 0)
            if cond != "ideal":  # the friction model of the config, at the recorded speeds
                expected = -np.array(c.viscous) * run.v - np.array(c.coulomb) * np.tanh(
                    run.v / c.v_s
                )
                np.testing.assert_allclose(run.tau_friction, expected, rtol=1e-12, atol=1e-15)


def test_the_claim_is_the_comparison_of_the_measured_increases(default_f) -> None:
    _, f = default_f
    increase = {k: f.rms["friction"][k] - f.rms["ideal"][k] for k in ("smc-sat", "pid")}
    assert f.robust_to_friction() == bool(np.all(increase["smc-sat"] < increase["pid"]))
    # friction can only be seen by the PID, which has no model and no switching term
    assert np.all(increase["pid"] > 0)


def test_without_friction_the_friction_condition_is_the_ideal_plant() -> None:
    _, f = _run(viscous=[0.0, 0.0], coulomb=[0.0, 0.0], delays=[1])
    for key in CONTROLLERS:
        np.testing.assert_array_equal(f.runs["friction"][key].q, f.runs["ideal"][key].q)
        np.testing.assert_array_equal(f.increase(key), 0.0)
    assert not f.robust_to_friction()  # 0 < 0 is false: nothing to be robust against


def test_friction_beyond_the_switching_gain_is_said_so() -> None:
    """Coulomb friction of 60 / 30 N·m gives |M⁻¹ τ_f| above K: the bullet says K does not
    exceed it, whatever the verdict on the errors."""
    _, f = _run(coulomb=[60.0, 30.0], delays=[1])

    class Results:
        real_plant = f

    text = friction_claim(Results())  # type: ignore[arg-type]
    assert np.any(f.friction_accel > f.k)
    assert "does not exceed the friction's acceleration" in text
    assert ("**agrees**" in text) == f.robust_to_friction()


@pytest.mark.parametrize(
    "body, words",
    [
        ({"delays": [1.5]}, "delays: every entry must be a whole number of control periods >= 1"),
        ({"delays": [0]}, "delays: every entry must be a whole number"),
        ({"delays": 2}, "delays: expected a list of whole numbers"),
        ({"coulomb": [-1.0, 0.0]}, "coulomb: every entry must be >= 0"),
        ({"control_dt": 1.5e-3, "dt": 1e-3}, "control_dt: must be a whole multiple of dt"),
    ],
)
def test_bad_real_plant_settings_are_one_line(body, words) -> None:
    with pytest.raises(ConfigurationError, match=words) as err:
        RealPlantSettings(**body)
    assert "\n" not in str(err.value)
