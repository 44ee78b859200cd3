"""pinarm.identify's bad input (one clear line each, nothing written half-way), the Excitation
trajectory (at rest at both ends, inside its limits, better conditioned than where it started,
its CSV) and the ``pinarm excite`` / ``pinarm identify`` commands."""

from __future__ import annotations

import numpy as np
import pytest

import pinarm
from pinarm.cli import main
from pinarm.errors import ConfigurationError
from pinarm.references import FourierSeries

pd = pytest.importorskip("pandas")


@pytest.fixture(scope="module")
def run(paper_arm):
    """8 s of a CTC tracking a Fourier series on the paper's arm (exact state)."""
    rng = np.random.default_rng(0)
    ref = FourierSeries(np.zeros(2), rng.normal(0, 0.3, (2, 3)), rng.normal(0, 0.3, (2, 3)), 4.0)
    ctc = pinarm.ComputedTorquePD(paper_arm, kp=100.0, kd=20.0)
    return pinarm.simulate(paper_arm, ctc, ref, 8.0, dt=2e-3)


@pytest.fixture(scope="module")
def table(run, paper_arm):
    """The run as ``pinarm simulate --csv`` writes it, as a DataFrame."""
    from pinarm.cli.export import time_series

    return pd.DataFrame(time_series(run, paper_arm))


def _frame(table, drop=(), rename=None, rows=None, nan=None):
    t = table.drop(columns=list(drop)).rename(columns=rename or {})
    if rows is not None:
        t = t.iloc[:rows]
    if nan is not None:
        t = t.copy()
        t.iloc[nan[1], t.columns.get_loc(nan[0])] = np.nan
    return t


BAD = [
    ("too few samples", dict(rows=10), "too few samples (10)"),
    ("NaN", dict(nan=("tau_joint2 [N·m]", 50)), "tau is NaN or infinite at sample 50"),
    ("missing column", dict(drop=["tau_joint1 [N·m]"]), "lacks the column tau_joint1 [N·m]"),
    ("misnamed", dict(rename={"q_joint1 [rad]": "q_j1 [rad]"}), "lacks the column q_joint1 [rad]"),
    ("wrong unit", dict(rename={"q_joint1 [rad]": "q_joint1 [deg]"}), "is in deg"),
]


@pytest.mark.parametrize("case, edit, words", BAD, ids=[b[0] for b in BAD])
def test_bad_tables_are_one_named_error(paper_arm, table, case, edit, words):
    """Each bad table is a ConfigurationError on one line that names the problem."""
    with pytest.raises(ConfigurationError) as err:
        pinarm.identify(paper_arm, _frame(table, **edit))
    assert words in str(err.value)
    assert "\n" not in str(err.value)


def test_joint_count_mismatch_names_both_counts(ur5, table):
    """A two-joint run for the six-joint UR5 says both counts."""
    with pytest.raises(ConfigurationError, match=r"positions of 2 joints .* 'ur5' has 6"):
        pinarm.identify(ur5, table)


def test_a_joint_that_never_moves_names_it_and_the_parameters(paper_arm, table):
    """Joint 2 held still: the error names the joint and the base parameters it hides."""
    still = table.copy()
    still["q_joint2 [rad]"] = 0.2
    for kind in ("v", "a"):
        if f"{kind}_joint2 [rad/s]" in still:
            still[f"{kind}_joint2 [rad/s]"] = 0.0
    with pytest.raises(ConfigurationError) as err:
        pinarm.identify(paper_arm, still)
    message = str(err.value)
    assert "'joint2' never moves" in message and "cannot be identified" in message
    assert "link2" in message or "joint2.viscous" in message


def test_unexcited_parameters_in_ols_mode_are_named(paper_arm, table):
    """Data with q̇ = q̈ = 0 (a quasi-static record) cannot show the inertias or the friction:
    OLS names them; consistent mode keeps the URDF's values for them and says so."""
    static = table.copy()
    for j in ("joint1", "joint2"):
        static[f"v_{j} [rad/s]"] = 0.0
        static[f"a_{j} [rad/s²]"] = 0.0
    with pytest.raises(ConfigurationError, match=r"link1\.Iyy .* cannot be identified"):
        pinarm.identify(paper_arm, static, consistent=False)
    ident = pinarm.identify(paper_arm, static, consistent=True)
    hidden = ident.base_parameters[~ident.base_parameters["excited"]]
    assert "link1.Iyy + link2.m" in hidden["name"].tolist()
    assert hidden["sigma"].isna().all()


@pytest.mark.parametrize(
    "kwargs, words",
    [
        (dict(friction="viscous+stiction"), "unknown term 'stiction'"),
        (dict(weights=[1.0]), "expected 2 positive numbers"),
        (dict(weights="gls"), "expected None, 'ols'"),
        (dict(cutoff=900.0), "below Nyquist"),
    ],
)
def test_bad_options_are_named(paper_arm, run, kwargs, words):
    """A bad option is a ConfigurationError naming it."""
    with pytest.raises(ConfigurationError, match=words):
        pinarm.identify(paper_arm, run, **kwargs)


def test_a_missing_file_and_a_bad_suffix(paper_arm, tmp_path):
    """A path that is not a file, or not CSV/Parquet, is named."""
    with pytest.raises(ConfigurationError, match="is not a file"):
        pinarm.identify(paper_arm, tmp_path / "none.csv")
    bad = tmp_path / "run.json"
    bad.write_text("{}")
    with pytest.raises(ConfigurationError, match=r"neither \.csv nor \.parquet"):
        pinarm.identify(paper_arm, bad)


def test_fourier_series_derivatives_are_its_finite_differences():
    """q̇ and q̈ of FourierSeries match central differences of q and q̇ (h = 1e-5 s)."""
    rng = np.random.default_rng(1)
    ref = FourierSeries(rng.normal(size=3), rng.normal(size=(3, 4)), rng.normal(size=(3, 4)), 3.0)
    h = 1e-5
    for t in (0.0, 0.7, 2.9):
        _, v0, a0 = ref(t)
        qp, vp, _ = ref(t + h)
        qm, vm, _ = ref(t - h)
        np.testing.assert_allclose((qp - qm) / (2 * h), v0, atol=1e-7)
        np.testing.assert_allclose((vp - vm) / (2 * h), a0, atol=1e-6)
    np.testing.assert_allclose(ref(0.4).q, ref(3.4).q, atol=1e-12)  # periodic


def test_excitation_rests_at_the_ends_and_keeps_its_limits(paper_arm):
    """The optimised series starts and ends at rest, stays inside its position range and
    under its velocity and acceleration limits on a fine grid, and is better conditioned than
    the best random start it began from."""
    ex = pinarm.Excitation(paper_arm, period=6.0, harmonics=4, restarts=4, iterations=15)
    start = pinarm.Excitation(paper_arm, period=6.0, harmonics=4, restarts=4, iterations=0)
    assert ex.condition_number <= start.condition_number
    for t in (0.0, ex.period):
        np.testing.assert_allclose(ex(t).v, 0.0, atol=1e-12)
        np.testing.assert_allclose(ex(t).a, 0.0, atol=1e-10)
    q, v, a = ex.sample(np.linspace(0.0, ex.period, 20001))
    assert (q >= ex.lower - 1e-9).all() and (q <= ex.upper + 1e-9).all()
    assert (np.abs(v) <= ex.velocity_limit + 1e-9).all()
    assert (np.abs(a) <= ex.acceleration_limit + 1e-9).all()


def test_excitation_csv_has_the_reference_columns(paper_arm, tmp_path):
    """to_csv writes t and q_ref/v_ref/a_ref per joint, the series' values at those times."""
    ex = pinarm.Excitation(paper_arm, period=4.0, harmonics=3, restarts=2, iterations=0)
    path = ex.to_csv(tmp_path / "traj.csv", duration=2.0, dt=0.01)
    frame = pd.read_csv(path)
    assert list(frame.columns)[:3] == ["t [s]", "q_ref_joint1 [rad]", "q_ref_joint2 [rad]"]
    assert "a_ref_joint2 [rad/s²]" in frame.columns and len(frame) == 201
    q, _, _ = ex.sample(frame["t [s]"].to_numpy())
    np.testing.assert_allclose(frame["q_ref_joint2 [rad]"], q[:, 1], rtol=1e-9, atol=1e-9)


def test_excitation_is_a_reference_for_simulate(paper_arm):
    """simulate starts at the series' start at rest and tracks it."""
    ex = pinarm.Excitation(paper_arm, period=4.0, harmonics=3, restarts=2, iterations=0)
    res = pinarm.simulate(paper_arm, pinarm.ComputedTorquePD(paper_arm, kp=100.0, kd=20.0), ex, 1.0)
    np.testing.assert_allclose(res.q[0], ex(0.0).q)
    assert res.success and np.abs(res.e).max() < 1e-3


def test_cli_excite_then_identify(paper_arm, run, tmp_path, capsys):
    """``pinarm excite`` writes the CSV; ``pinarm identify`` writes identified.urdf,
    parameters.csv (the base parameters) and report.html."""
    from pinarm.cli.export import write_csv

    traj = tmp_path / "traj.csv"
    assert main(["excite", "--duration", "2", "--out", str(traj), "--period", "2",
                 "--harmonics", "3"]) == 0  # fmt: skip
    assert "q_ref_joint1 [rad]" in traj.read_text().splitlines()[0]
    data = write_csv(run, paper_arm, tmp_path / "run.csv")
    out = tmp_path / "out"
    assert main(["identify", "--data", str(data), "--out", str(out), "--gravity", "9.8"]) == 0
    assert sorted(p.name for p in out.iterdir()) == ["identified.urdf", "parameters.csv",
                                                      "report.html"]  # fmt: skip
    params = pd.read_csv(out / "parameters.csv")
    assert list(params.columns) == ["name", "value", "sigma", "relative_sigma", "excited"]
    assert pinarm.load_arm(out / "identified.urdf").nv == 2


def test_cli_identify_bad_data_writes_nothing(tmp_path, capsys):
    """A run with the wrong columns: one error line, exit 2, and no output folder."""
    bad = tmp_path / "bad.csv"
    bad.write_text("t [s],x\n0,1\n0.1,2\n")
    out = tmp_path / "out"
    assert main(["identify", "--data", str(bad), "--out", str(out)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("pinarm identify: error: data:")
    assert not out.exists()


def test_exported_columns_take_each_joints_unit_from_the_arm(tmp_path):
    """The one column naming: a prismatic joint's columns are in m, m/s, m/s² and N, a
    revolute's in rad and N·m, as the arm's units say."""
    from mixed_arm import write_mixed_arm
    from pinarm.cli.export import time_series

    arm = pinarm.load_arm(write_mixed_arm(tmp_path))
    res = pinarm.simulate(arm, pinarm.ZeroTorque(), None, 0.01)
    names = list(time_series(res, arm))
    assert "q_slide [m]" in names and "tau_slide [N]" in names and "a_ref_slide [m/s²]" in names
    assert "q_shoulder [rad]" in names and "tau_shoulder [N·m]" in names


def test_without_pandas_the_error_names_the_extra(paper_arm, run, monkeypatch):
    """pandas missing: one MissingDependencyError naming `pip install 'pinarm[identify]'`."""
    import sys

    monkeypatch.setitem(sys.modules, "pandas", None)
    with pytest.raises(pinarm.errors.MissingDependencyError, match=r"pinarm\[identify\]"):
        pinarm.identify(paper_arm, run)
