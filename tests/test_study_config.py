"""The study's config: TOML round trip, defaults, derived gains and clear errors."""

from __future__ import annotations

import sys

import numpy as np
import pytest

from pinarm import load_arm
from pinarm.cli import main
from pinarm.controllers.gains import workspace_poses
from pinarm.errors import ConfigurationError
from pinarm.study import (
    config_from_dict,
    default_config,
    design_gains,
    gains_used,
    load_config,
    save_config,
)

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover - Python 3.10
    import tomli as tomllib

M1 = M2 = 0.5
L1, L2 = 1.0, 0.8
G = 9.8


@pytest.fixture(scope="module")
def arm():
    return load_arm(gravity=G)


@pytest.fixture(scope="module")
def config():
    return default_config()


def used(config, arm):
    """The gains a study with this config runs with (what run_study derives)."""
    d = config.design
    return gains_used(config, design_gains(arm, d, config.poses, config.simulation.control_period))


def test_config_round_trips_through_toml(config, tmp_path):
    """Loading a saved config, saving it again and loading it once more gives equal configs."""
    first = tmp_path / "a.toml"
    second = tmp_path / "b.toml"
    save_config(config, first)
    loaded = load_config(first)
    save_config(loaded, second)
    assert loaded == config
    assert load_config(second) == loaded
    assert first.read_text() == second.read_text()


def test_pid_rule_places_a_triple_pole(config, arm):
    """The PID rule puts the three poles of J s³ + Kd s² + Kp s + Ki at −ω, with J = max M_ii
    from the closed form (m1 l1² + m2 (l1 + l2)² for joint 1, m2 l2² for joint 2)."""
    w = config.design.bandwidth
    pid = used(config, arm).pid
    inertia = [M1 * L1**2 + M2 * (L1 + L2) ** 2, M2 * L2**2]
    for j, J in enumerate(inertia):
        poles = np.roots([J, pid["kd"][j], pid["kp"][j], pid["ki"][j]])
        np.testing.assert_allclose(poles.real, -w, rtol=2e-2)
        np.testing.assert_allclose(poles.imag, 0.0, atol=2e-2 * w)


def test_torque_limit_is_a_multiple_of_the_largest_gravity_torque(config, arm):
    """The fairness limit is torque_factor × max |g_i|, with the closed-form maxima
    (m1 + m2) g l1 + m2 g l2 and m2 g l2 (arm stretched horizontally)."""
    factor = config.design.torque_factor
    expected = [factor * ((M1 + M2) * G * L1 + M2 * G * L2), factor * M2 * G * L2]
    np.testing.assert_allclose(used(config, arm).torque_limit, expected, rtol=1e-5)


def test_switching_gain_bounds_the_model_error_at_random_poses(config, arm):
    """K − η bounds |M̂⁻¹(Δg + d)| (payload gravity plus a worst-case disturbance) at random
    configurations, to within the 5° resolution of the design grid."""
    d = config.design
    rules = design_gains(arm, d, config.poses, config.simulation.control_period)
    loaded = arm.with_payload(d.payload_bound)
    rng = np.random.default_rng(3)
    bound = np.subtract(used(config, arm).smc["k"], rules.margin)
    for q in rng.uniform(-np.pi, np.pi, size=(200, 2)):
        M_inv = np.linalg.inv(arm.mass_matrix(q))
        for signs in ((1, 1), (1, -1), (-1, 1), (-1, -1)):
            err = M_inv @ (
                loaded.gravity(q) - arm.gravity(q) + np.multiply(signs, d.disturbance_bound)
            )
            assert np.all(np.abs(err) <= 1.02 * bound)
    grid = workspace_poses(arm)  # the rules' workspace: 73 × 73 poses over [−π, π]², 5° apart
    assert grid.shape == (73 * 73, 2)
    np.testing.assert_allclose([grid.min(axis=0), grid.max(axis=0)], [[-np.pi] * 2, [np.pi] * 2])


def test_left_out_gains_follow_the_design_section(arm):
    """A file that sets only the bandwidth gets PID gains scaled as ω, ω², ω³ and Λ = ω."""
    base = default_config()
    fast = config_from_dict({"design": {"bandwidth": 2 * base.design.bandwidth}})
    slow_gains, fast_gains = used(base, arm), used(fast, arm)
    np.testing.assert_allclose(
        fast_gains.pid["kd"], np.multiply(slow_gains.pid["kd"], 2), rtol=1e-5
    )
    np.testing.assert_allclose(
        fast_gains.pid["kp"], np.multiply(slow_gains.pid["kp"], 4), rtol=1e-5
    )
    np.testing.assert_allclose(
        fast_gains.pid["ki"], np.multiply(slow_gains.pid["ki"], 8), rtol=1e-5
    )
    np.testing.assert_allclose(fast_gains.smc["lam"], np.multiply(slow_gains.smc["lam"], 2))
    assert fast_gains.set_by_config == ()
    assert fast.tracking == base.tracking


def test_written_config_keeps_the_gains_derived(tmp_path, arm):
    """A config.toml written with the gains a run used lists the derived ones as comments only:
    editing its bandwidth changes the gains (the file does not pin them), and uncommenting a
    line pins that gain to the value the run used."""
    config = default_config()
    path = save_config(config, tmp_path / "config.toml", gains=used(config, arm))
    text = path.read_text()
    assert "\n# kp = [159.0, 24.0]  # derived\n" in text  # the PID's, under [pid]
    assert text.index("[pid]") < text.index("# kp = [159.0") < text.index("[smc]")
    assert load_config(path) == config
    faster = text.replace("bandwidth = 5.0", "bandwidth = 10.0")
    assert used(config_from_dict(tomllib.loads(faster)), arm).pid["kd"] == (63.6, 9.6)
    pinned = text.replace("# kp = [159.0, 24.0]  # derived", "kp = [159.0, 24.0]")
    pinned = pinned.replace("bandwidth = 5.0", "bandwidth = 10.0")
    gains = used(config_from_dict(tomllib.loads(pinned)), arm)
    assert gains.pid["kp"] == (159.0, 24.0) and gains.set_by_config == ("pid.kp",)


def test_explicit_gains_override_the_rules(arm):
    """A gain given in the file is used as given; the others still come from the rules."""
    cfg = config_from_dict({"pid": {"kp": [10, 20]}})
    assert cfg.pid.kp == (10.0, 20.0)
    gains = used(cfg, arm)
    assert gains.pid["kp"] == (10.0, 20.0) and gains.set_by_config == ("pid.kp",)
    assert gains.pid["ki"] == used(default_config(), arm).pid["ki"]


@pytest.mark.parametrize(
    ("data", "words"),
    [
        ({"pid": {"kpp": [1, 2]}}, ["unknown key 'kpp'", "[pid]", "kp, ki, kd"]),
        ({"pdi": {}}, ["unknown section [pdi]", "pid"]),
        ({"pid": {"kp": [-1, 2]}}, ["[pid] kp", ">= 0"]),
        ({"smc": {"phi": [0.0, 1.0]}}, ["[smc] phi", "> 0"]),
        ({"poses": {"pick": [1, 2, 3]}}, ["[poses] pick", "expected 2 numbers"]),
        ({"simulation": {"dt": "fast"}}, ["[simulation] dt", "expected a number"]),
        ({"smc": {"switching": "relay"}}, ["[smc] switching", "'sat'"]),
        ({"tracking": {"transient": 20.0}}, ["[tracking] transient", "shorter than duration"]),
        ({"output": {"animations": "yes"}}, ["[output] animations", "true or false"]),
        ({"output": {"fps": 24}}, ["[output] fps", "from 30 to 60"]),
        ({"poses": {"pick": [-np.pi / 2, 0.0]}}, ["[poses] pick", "joint 1", "rest → pick"]),
        ({"poses": {"place": [-0.6, 1.2]}}, ["[poses] place", "joint 1", "pick → place"]),
        ({"poses": {"place": [0.5, 1.2]}}, ["[poses] place", "joint 2", "more than"]),
        (
            {"robustness": {"disturbance_time": 50.0}},
            ["[robustness] disturbance_time", "shorter than duration"],
        ),
        ({"robustness": {"disturbance_time": 0.0}}, ["[robustness] disturbance_time", "> 0"]),
        ({"chattering": {"control_dt": 0.0015}}, ["[chattering] control_dt", "multiple of dt"]),
        ({"simulation": {"control_dt": 0.0025}}, ["[simulation] control_dt", "multiple of dt"]),
        ({"metrics": {"settling_band": 2}}, ["[metrics] settling_band", "(0, 1)"]),
        ({"metrics": {"settling_band": 0}}, ["[metrics] settling_band", "> 0"]),
        ({"regulation": {"move_duration": 0}}, ["[regulation] move_duration", "> 0"]),
        ({"simulation": {"dt": -1e-3}}, ["[simulation] dt", "> 0"]),
        ({"fairness": {"torque_limit": [10.0, 0.0]}}, ["[fairness] torque_limit", "> 0"]),
        ({"pid": {"kp": "5"}}, ["[pid] kp", "list of 2 numbers"]),
        ({"smc": {"phi": 0.0}}, ["[smc] phi", "> 0"]),
    ],
)
def test_bad_config_names_the_key(data, words):
    """An unknown section or key, or a bad value, is a ConfigurationError naming it."""
    with pytest.raises(ConfigurationError) as info:
        config_from_dict(data, source="my.toml")
    message = str(info.value)
    assert message.startswith("my.toml: ")
    for word in words:
        assert word in message


def test_cli_rejects_a_bad_config_with_one_line(tmp_path, capsys):
    """`pinarm compare --config` with a bad value exits with status 2 and one line on stderr."""
    bad = tmp_path / "bad.toml"
    bad.write_text("[pid]\nkp = [1.0, -2.0]\n")
    assert main(["compare", "--config", str(bad), "--out", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1
    assert "[pid] kp" in err and str(bad) in err
    assert not (tmp_path / "out").exists()


def test_cli_rejects_invalid_toml(tmp_path, capsys):
    """A file that is not TOML is reported as such, in one line, with exit status 2."""
    bad = tmp_path / "bad.toml"
    bad.write_text("[pid\nkp = 1\n")
    assert main(["compare", "--config", str(bad)]) == 2
    err = capsys.readouterr().err
    assert "not valid TOML" in err and err.count("\n") == 1


def test_scalar_gain_is_used_for_both_joints(tmp_path):
    """A gain or torque limit given as one number in TOML is the same per-joint value for both
    joints, exactly as the two-entry list would be."""
    path = tmp_path / "scalar.toml"
    path.write_text("[pid]\nkp = 5.0\n[smc]\nphi = 0.2\n[fairness]\ntorque_limit = 30\n")
    scalar = load_config(path)
    listed = config_from_dict(
        {
            "pid": {"kp": [5.0, 5.0]},
            "smc": {"phi": [0.2, 0.2]},
            "fairness": {"torque_limit": [30, 30]},
        },
    )
    assert scalar == listed
    assert scalar.pid.kp == (5.0, 5.0)


def test_multiple_of_dt_accepts_whole_ratios():
    """A control period of exactly 5 plant steps (a ratio not exact in binary) is accepted."""
    cfg = config_from_dict({"chattering": {"dt": 2e-4, "control_dt": 1e-3}})
    assert cfg.chattering.control_dt == 1e-3


def test_cli_rejects_a_file_as_output_folder_before_running(tmp_path, capsys):
    """`pinarm compare --out FILE` exits with status 2 and one line on stderr, before any run
    (nothing is printed on stdout and the file is unchanged)."""
    target = tmp_path / "a_file"
    target.write_text("keep me")
    assert main(["compare", "--no-animations", "--out", str(target)]) == 2
    captured = capsys.readouterr()
    assert captured.err.count("\n") == 1 and "--out" in captured.err and "file" in captured.err
    assert captured.out == ""
    assert target.read_text() == "keep me"


def test_sections_name_every_field_of_the_config():
    """config.SECTIONS lists each field of StudyConfig with its settings class, in file order."""
    import dataclasses

    from pinarm.study.config import SECTION_ORDER, SECTIONS, StudyConfig

    fields = {f.name: f.default_factory for f in dataclasses.fields(StudyConfig)}
    assert fields == SECTIONS
    assert SECTION_ORDER == tuple(SECTIONS)


def test_reading_a_config_loads_neither_the_runner_nor_matplotlib() -> None:
    """`pinarm compare --config bad.toml` refuses the file before any heavy import: pinarm.study
    imports its public names on first use, and reading a config needs none of the runner, the
    report or matplotlib (measured: 2.5 s → 1.0 s to reject a bad file)."""
    import subprocess
    import sys

    code = (
        "import sys; from pinarm.study import load_config; "
        "print(sorted(m for m in ('pinarm.study.runner', 'pinarm.study.report.write', "
        "'matplotlib.pyplot', 'matplotlib.figure') if m in sys.modules))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60)
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip() == "[]"
