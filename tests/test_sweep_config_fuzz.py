"""Sweep configs from strangers: random sections, keys and values of every TOML type end in a
checked config and its jobs, or one PinarmError line, never a raw exception or an "internal
error" (property-based; small here, large under -m fuzz)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import pinarm
from pinarm.cli import main
from pinarm.cli._sweep_jobs import build_jobs
from pinarm.sweep.config import KEYS, check_config

SCALARS = st.one_of(
    st.integers(-10, 10**12), st.floats(allow_nan=True, allow_infinity=True), st.booleans(),
    st.sampled_from(["", "a", "pid", "smc", "urdf", "rk4", "lhs", "step", "paper", "ur5"]),
)  # fmt: skip
VALUES = st.recursive(
    SCALARS,
    lambda inner: st.one_of(
        st.lists(inner, max_size=4),
        st.dictionaries(st.sampled_from(["kp", "k", "uniform", "grid", "x"]), inner, max_size=3),
    ),
    max_leaves=6,
)


@st.composite
def config(draw: st.DrawFn) -> dict[str, Any]:
    out: dict[str, Any] = {}
    for section in draw(st.lists(st.sampled_from([*KEYS, "bogus"]), max_size=5, unique=True)):
        keys = [*KEYS.get(section, ()), "bogus"]
        out[section] = {
            k: draw(VALUES) for k in draw(st.lists(st.sampled_from(keys), max_size=4, unique=True))
        }
    out.setdefault("task", {})["duration"] = draw(st.sampled_from([0.02, 0.05, "x", -1.0]))
    return out


def _check(data: dict[str, Any], folder: Path) -> None:
    try:
        checked = check_config(data, source="fuzz.toml")
        build_jobs(checked, folder)
    except pinarm.PinarmError as err:
        assert "\n" not in str(err)


@settings(
    max_examples=60,
    deadline=None,
    suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow],
)
@given(data=config())
def test_random_configs_are_checked_or_refused(tmp_path: Path, data: dict[str, Any]) -> None:
    """check_config + build_jobs: a job list or a PinarmError, whatever the keys and types."""
    _check(data, tmp_path)


@pytest.mark.fuzz
@settings(
    max_examples=3000,
    deadline=None,
    suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow],
)
@given(data=config())
def test_random_configs_many(tmp_path: Path, data: dict[str, Any]) -> None:
    """The same at a large size (pytest -m fuzz)."""
    _check(data, tmp_path)


BAD = {
    "duration text": ("[task]\nduration = 'x'\n", "[task] duration: expected a number"),
    "dt text": ("[simulation]\ndt = 'a'\n", "[simulation] dt: expected a number"),
    "bandwidth text": ("[controllers]\nbandwidth = 'a'\n", "[controllers] bandwidth"),
    "pid not a table": ("[controllers]\npid = 3\n", "[controllers] pid: expected a table"),
    "params not a table": ("[space]\nparams = 3\n", "[space] params: expected a table"),
    "chunk text": ("[sweep]\nchunk = 'a'\n", "[sweep] chunk: expected a whole number"),
    "objective int": (
        "[search.pid]\nbounds = {kp = [1, 2]}\nobjective = 3\n",
        "objective: expected a string",
    ),
    "bounds text": (
        "[search.pid]\nbounds = {kp = 'a'}\nobjective = 'peak_torque'\n",
        "bounds: expected a table",
    ),
    "sigma -1": (
        "[search]\nsigma = -1.0\n[search.pid]\nbounds = {kp = [1, 2]}\nobjective = 'peak_torque'\n",
        "sigma: a number > 0",
    ),
    "population 1e9": (
        "[search]\npopulation = 1000000000\n[search.pid]\nbounds = {kp = [1, 2]}\n"
        "objective = 'peak_torque'\n",
        "MAX_ROLLOUTS",
    ),
    "n = 1e9": (
        "[space]\nn = 1000000000\nseed = 0\n[space.params]\npayload = {uniform = [0, 1]}\n",
        "MAX_ROLLOUTS",
    ),
    "start text": ("[task]\nstart = 'a'\n", "[task] start: expected a number or a list"),
    "animations text": ("[output]\nanimations = 'no'\n", "animations: expected true or false"),
}


@pytest.mark.parametrize("name", list(BAD))
def test_a_config_value_of_the_wrong_type_is_one_line(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], name: str
) -> None:
    """pinarm sweep exits 2 with one line naming the section and key (was "internal error")."""
    text, words = BAD[name]
    path = tmp_path / "c.toml"
    path.write_text(text)
    assert main(["sweep", "--config", str(path), "--out", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and words in err and "internal error" not in err, err


def test_a_gain_the_controller_does_not_take_is_one_line(tmp_path: Path) -> None:
    """[controllers.smc] kp = 0 (found by the fuzz: a raw TypeError) names the kind's gains."""
    with pytest.raises(pinarm.PinarmError, match=r"'kp' is not a gain of smc; its gains are"):
        build_jobs(
            check_config({"controllers": {"smc": {"kp": 0}}, "task": {"duration": 0.02}}), tmp_path
        )
