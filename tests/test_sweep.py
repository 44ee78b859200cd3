"""pinarm.sweep: spaces expand as stated, the batch metrics equal pinarm.metrics', bad input is one line."""

from __future__ import annotations

import numpy as np
import pytest

import pinarm
from pinarm import metrics
from pinarm.errors import ConfigurationError, PinarmError
from pinarm.sweep import Grid, LogUniform, Normal, Space, Uniform, pareto_mask, sweep
from pinarm.sweep.space import dimension_from_dict

REST = np.array([-np.pi / 2, 0.0])
PICK = np.array([-0.6, 1.2])


@pytest.fixture(scope="module")
def arm() -> pinarm.Arm:
    return pinarm.load_arm(gravity=9.8)


def test_grids_cross_and_draws_repeat_per_grid_point() -> None:
    """Grid dimensions form their product; every grid point gets the same n seeded draws."""
    space = Space(
        {"kp": Grid([1.0, 2.0]), "kd": Grid([3.0, 4.0, 5.0]), "payload": Uniform(0.0, 3.0)},
        n=4,
        seed=1,
    )
    cols = space.expand()
    assert space.size == 24 and all(v.shape == (24,) for v in cols.values())
    assert sorted(set(zip(cols["kp"], cols["kd"], strict=True))) == [
        (a, b) for a in (1.0, 2.0) for b in (3.0, 4.0, 5.0)
    ]
    draws = cols["payload"].reshape(6, 4)
    assert (draws == draws[0]).all() and ((draws >= 0) & (draws <= 3)).all()
    np.testing.assert_array_equal(cols["payload"], space.expand()["payload"])  # same seed
    assert not np.array_equal(cols["payload"], space.expand(seed=2)["payload"])


def test_latin_hypercube_puts_one_draw_in_every_stratum() -> None:
    """With method 'lhs', each of the n equal-probability strata of every dimension gets one draw."""
    n = 50
    space = Space({"a": Uniform(0.0, 1.0), "b": LogUniform(1.0, 100.0)}, n=n, method="lhs", seed=3)
    cols = space.expand()
    assert sorted(np.floor(cols["a"] * n).astype(int).tolist()) == list(range(n))
    strata = np.floor(np.log10(cols["b"]) / 2 * n).astype(int)
    assert sorted(strata.tolist()) == list(range(n))


def test_quantised_draws_fall_on_the_step() -> None:
    """A distribution with a step gives multiples of it only (so plants batch well)."""
    cols = Space({"payload": Uniform(0.0, 3.0, step=0.5)}, n=200, seed=0).expand()
    assert set(np.round(cols["payload"] / 0.5, 9)) <= {0.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0}
    normal = Space({"x": Normal(1.0, 0.1)}, n=4000, seed=0).expand()["x"]
    assert abs(normal.mean() - 1.0) < 0.01 and abs(normal.std() - 0.1) < 0.01


@pytest.mark.parametrize(
    ("make", "words"),
    [
        (lambda: Uniform(2.0, 1.0), "empty or inverted"),
        (lambda: Uniform(1.0, 1.0), "empty or inverted"),
        (lambda: Grid([]), "at least one value"),
        (lambda: LogUniform(0.0, 1.0), "low > 0"),
        (lambda: Normal(0.0, -1.0), "std must be > 0"),
        (lambda: Space({"kp": Uniform(0, 1)}, n=4).expand(), "need a seed"),
        (lambda: Space({"kp": Uniform(0, 1)}), "the number of draws"),
        (lambda: Space({"k p": Grid([1.0])}), "not a parameter name"),
        (lambda: Space({}), "no parameter"),
        (lambda: dimension_from_dict("kp", {"uniform": [0, 1], "grid": [1]}), "exactly one of"),
        (lambda: dimension_from_dict("kp", {"uniform": [0, 1, 2]}), "takes 2 numbers"),
    ],
)
def test_a_bad_space_is_one_clear_line(make: object, words: str) -> None:
    """Empty or inverted ranges, draws without a seed, bad names: one ConfigurationError line."""
    with pytest.raises(ConfigurationError, match=words) as err:
        make()  # type: ignore[operator]
    assert "\n" not in str(err.value)


def test_fresh_draws_are_allowed_when_reproducibility_is_not_asked() -> None:
    """reproducible=False draws without a seed."""
    space = Space({"kp": Uniform(0.0, 1.0)}, n=3, reproducible=False)
    assert space.expand()["kp"].shape == (3,)


def _smc(arm: pinarm.Arm) -> pinarm.SlidingMode:
    return pinarm.SlidingMode(arm, lam=5.0, k=20.0, phi=0.2)


def test_unknown_parameter_and_metric_are_refused(arm: pinarm.Arm) -> None:
    """A parameter the controller does not have, a joint out of range, an unknown metric."""
    step = pinarm.Step(PICK, initial=REST)
    cases = [
        ({"space": Space({"kp": Grid([1.0])})}, "unknown parameter 'kp' for SMC"),
        ({"space": Space({"lam[2]": Grid([1.0])})}, "names joint 2"),
        ({"space": Space({"k": Grid([1.0])}), "metrics": ["speed"]}, "unknown metric 'speed'"),
    ]
    for kwargs, words in cases:
        with pytest.raises(ConfigurationError, match=words):
            sweep(arm, _smc(arm), step, 0.1, q0=REST, **kwargs)  # type: ignore[arg-type]
    with pytest.raises(ConfigurationError, match="needs a step reference"):
        sweep(
            arm,
            _smc(arm),
            pinarm.Sinusoid([0.1, 0.1], [1.0, 1.0]),
            0.1,
            q0=REST,
            metrics=["overshoot"],
        )


def test_every_metric_equals_the_single_run_function(arm: pinarm.Arm) -> None:
    """Each rollout's metrics equal pinarm.metrics' on that rollout's own simulate run."""
    step = pinarm.Step(PICK, initial=REST)
    space = Space(
        {"k": Uniform(5.0, 40.0), "payload": Uniform(0.0, 1.0), "q0[0]": Normal(REST[0], 0.05)},
        n=5,
        seed=4,
    )
    result = sweep(arm, _smc(arm), step, 2.0, q0=REST, space=space, chunk=2)
    table = result.table
    assert len(table) == 5 and table["success"].all()
    for i in range(5):
        run = result.rerun(i)
        row = table.loc[i]
        y0 = np.array([row["q0[0]"], REST[1]])
        for j in range(2):
            info = metrics.step_info(run.t, run.q[:, j], y0[j], PICK[j])
            assert isinstance(info, metrics.StepInfo)
            # a sweep's table says +inf where step_info says NaN (never settles within the run)
            settling = np.inf if np.isnan(info.settling_time) else info.settling_time
            np.testing.assert_allclose(row[f"settling_time[{j}]"], settling, atol=1e-12)
            if np.isfinite(settling) or info.overshoot > 0:
                np.testing.assert_allclose(row[f"overshoot[{j}]"], info.overshoot, atol=1e-8)
            else:  # it never rose to the target: undefined
                assert np.isnan(row[f"overshoot[{j}]"])
        chatter = metrics.chattering_index(run.t, run.tau, cutoff=10.0)
        singles = {
            "tracking_rms": metrics.rms_error(run.t, run.e),
            "max_error": metrics.max_error(run.t, run.e),
            "peak_torque": metrics.peak_torque(run.t, run.tau),
            "rms_torque": metrics.rms_torque(run.t, run.tau),
            "chattering": chatter.total_variation_rate,
            "hf_share": chatter.high_frequency_share,
        }
        for name, value in singles.items():
            got = [row[f"{name}[{j}]"] for j in range(2)]
            np.testing.assert_allclose(got, value, rtol=1e-8, atol=1e-10, err_msg=name)
            np.testing.assert_allclose(row[name], np.max(value), rtol=1e-8, atol=1e-10)
        both = [row["settling_time[0]"], row["settling_time[1]"]]
        np.testing.assert_equal(row["settling_time"], np.max(both))  # inf if a joint never settles


def test_vectorised_step_response_matches_step_info_on_random_signals() -> None:
    """step_response equals step_info column by column, including never-settling responses."""
    from pinarm.sweep import step_response

    rng = np.random.default_rng(0)
    t = np.linspace(0.0, 1.0, 201)
    y = 1.0 - np.exp(-rng.uniform(1, 20, (6, 1, 3)) * t[None, :, None])
    y = y * rng.uniform(0.5, 1.5, (6, 1, 3)) + 0.01 * rng.standard_normal((6, 201, 3))
    y0, yf = np.zeros((6, 3)), np.ones((6, 3))
    settling, overshoot = step_response(t, y, y0, yf)
    for b in range(6):
        for j in range(3):
            info = metrics.step_info(t, y[b, :, j], 0.0, 1.0)
            assert isinstance(info, metrics.StepInfo)
            np.testing.assert_equal(settling[b, j], info.settling_time)
            np.testing.assert_allclose(overshoot[b, j], info.overshoot, atol=1e-9)
    assert np.isnan(settling).any()  # some never settle: NaN, as step_info says


def test_explicit_rollouts_and_plants(arm: pinarm.Arm) -> None:
    """Per-rollout q0, gains and plants become the table's parameter columns, in order."""
    b = 3
    q0 = np.tile(REST, (b, 1)) + np.array([[0.0, 0.0], [0.1, 0.0], [0.0, 0.1]])
    plants = [arm, arm.with_payload(0.5), arm.with_scaled_masses(1.2)]
    result = sweep(
        arm, _smc(arm), pinarm.Step(PICK, initial=REST), 0.5, q0=q0,
        gains={"k": np.array([10.0, 20.0, 30.0])}, plants=plants, metrics=["peak_torque"],
        keep=[1],
    )  # fmt: skip
    table = result.table
    assert list(table.columns) == [
        "q0[0]", "q0[1]", "k", "plant", "peak_torque", "peak_torque[0]", "peak_torque[1]",
        "success", "message",
    ]  # fmt: skip
    run = pinarm.simulate(
        plants[1], pinarm.SlidingMode(arm, lam=5.0, k=20.0, phi=0.2),
        pinarm.Step(PICK, initial=REST), 0.5, q0=q0[1],
    )  # fmt: skip
    np.testing.assert_allclose(result.trajectories[1].q, run.q, atol=1e-10)
    np.testing.assert_allclose(table.loc[1, "peak_torque"], np.abs(run.tau).max(), rtol=1e-10)


def test_save_writes_parquet_and_csv(arm: pinarm.Arm, tmp_path: object) -> None:
    """save() writes results.parquet and results.csv that read back to the same table."""
    import pandas as pd

    space = Space({"k": Grid([10.0, 20.0])})
    result = sweep(
        arm, _smc(arm), pinarm.Step(PICK, initial=REST), 0.3, q0=REST, space=space, keep=[0]
    )
    paths = result.save(tmp_path)  # type: ignore[arg-type]
    assert set(paths) == {"results.parquet", "results.csv", "trajectories.npz"}
    back = pd.read_parquet(paths["results.parquet"])
    pd.testing.assert_frame_equal(back, result.table)
    assert len(pd.read_csv(paths["results.csv"])) == 2


def test_pareto_mask_keeps_exactly_the_non_dominated_rows() -> None:
    """A row is on the front iff no other row is <= everywhere and < somewhere (brute force)."""
    rng = np.random.default_rng(5)
    v = rng.integers(0, 6, (60, 3)).astype(float)
    v[3, 1] = np.nan
    mask = pareto_mask(v)
    for i in range(60):
        dominated = any(np.all(v[k] <= v[i]) and np.any(v[k] < v[i]) for k in range(60) if k != 3)
        assert mask[i] == (np.isfinite(v[i]).all() and not dominated)


def test_sweep_errors_are_pinarm_errors(arm: pinarm.Arm) -> None:
    """Giving a space and per-rollout arrays together is refused."""
    with pytest.raises(PinarmError, match="either a space"):
        sweep(
            arm, _smc(arm), pinarm.Step(PICK), 0.1, q0=np.tile(REST, (2, 1)),
            space=Space({"k": Grid([1.0])}),
        )  # fmt: skip


def _stub_chunks(
    monkeypatch: pytest.MonkeyPatch, fixed: float, per_rollout: float, calls: int
) -> list[int]:
    """Replace run_chunk by one whose chunk of b rollouts takes ``fixed + per_rollout * b``
    seconds of a fake clock (the sweep's time.perf_counter), records each chunk's size and stops
    the sweep (Ctrl-C) at its ``calls``-th chunk."""
    import types

    from pinarm.sweep import run
    from pinarm.sweep.case import ChunkOutput

    seen: list[int] = []
    clock = [0.0]

    def fake(case: object, idx: np.ndarray, cols: object, keep: object = ()) -> ChunkOutput:
        seen.append(len(idx))
        if len(seen) == calls:
            raise KeyboardInterrupt
        clock[0] += fixed + per_rollout * len(idx)
        ok = np.ones(len(idx), dtype=bool)
        return ChunkOutput(np.asarray(idx), {"success": ok}, ("",) * len(idx), ())

    monkeypatch.setattr(run, "run_chunk", fake)
    monkeypatch.setattr(run, "time", types.SimpleNamespace(perf_counter=lambda: clock[0]))
    return seen


def test_a_long_sweep_holds_one_chunk_of_trajectories_at_a_time(
    arm: pinarm.Arm, monkeypatch: pytest.MonkeyPatch
) -> None:
    """100,000 rollouts of 10 s: the first chunk measures (FIRST_CHUNK rollouts); however fast
    the rollouts, no chunk is larger than the memory budget (the engine is stubbed)."""
    from pinarm.sweep import run

    size = run.chunk_size(None, arm, 10.0, 1e-3)
    per_rollout = 8 * 10001 * (arm.nq + 6 * arm.nv)
    assert 1 <= size <= run.MAX_CHUNK and size * per_rollout <= run.CHUNK_BYTES
    seen = _stub_chunks(monkeypatch, 0.0, 1e-6, calls=4)
    space = Space({"payload": Uniform(0.0, 1.0, step=0.1)}, n=100_000, seed=0)
    with pytest.raises(KeyboardInterrupt) as err:
        sweep(arm, _smc(arm), pinarm.Step(PICK, initial=REST), 10.0, q0=REST, space=space)
    assert seen[0] == run.FIRST_CHUNK and seen[1:] == [size] * 3  # the last one interrupted
    assert len(err.value.partial) == run.FIRST_CHUNK + 2 * size  # type: ignore[attr-defined]


def test_chunks_are_sized_from_their_measured_cost(
    arm: pinarm.Arm, monkeypatch: pytest.MonkeyPatch
) -> None:
    """Chunks costing 0.3 s + 0.02 s per rollout: after the first two (4, then 16 rollouts) the
    fit gives the chunk of OVERHEAD times the fixed cost (60 rollouts, 1.5 s); rollouts of 0.5 s
    each with no fixed cost give chunks of CHUNK_SECONDS (2 rollouts)."""
    from pinarm.sweep import run

    space = Space({"payload": Uniform(0.0, 1.0)}, n=1000, seed=0)
    args = (arm, _smc(arm), pinarm.Step(PICK, initial=REST), 1.0)
    seen = _stub_chunks(monkeypatch, 0.3, 0.02, calls=5)
    with pytest.raises(KeyboardInterrupt):
        sweep(*args, q0=REST, space=space)
    assert seen[:2] == [run.FIRST_CHUNK, 4 * run.FIRST_CHUNK]
    assert seen[2] == seen[3] == round(run.OVERHEAD * 0.3 / 0.02)
    seen = _stub_chunks(monkeypatch, 0.0, 0.5, calls=5)
    with pytest.raises(KeyboardInterrupt):
        sweep(*args, q0=REST, space=space)
    assert seen[2:4] == [round(run.CHUNK_SECONDS / 0.5)] * 2


def test_the_table_does_not_depend_on_the_chunking(arm: pinarm.Arm) -> None:
    """The same space gives the same table with chunks of 1, of 3 and sized by time."""
    space = Space({"payload": Uniform(0.0, 1.0), "k": Grid([10.0, 30.0])}, n=3, seed=1)
    args = (arm, _smc(arm), pinarm.Step(PICK, initial=REST), 0.3)
    tables = [
        sweep(*args, q0=REST, space=space, chunk=c, metrics=["peak_torque", "tracking_rms"]).table
        for c in (1, 3, None)
    ]
    for t in tables[1:]:
        assert t.equals(tables[0])


def test_ctrl_c_keeps_the_finished_chunks(arm: pinarm.Arm) -> None:
    """An interrupt after the first chunk raises SweepInterrupted holding that chunk's rows."""
    from pinarm.sweep import SweepInterrupted

    def stop_after_first(done: int, total: int) -> None:
        raise KeyboardInterrupt

    space = Space({"k": Grid([10.0, 20.0, 30.0, 40.0])})
    with pytest.raises(SweepInterrupted) as err:
        sweep(
            arm, _smc(arm), pinarm.Step(PICK, initial=REST), 0.2, q0=REST, space=space, chunk=2,
            progress=stop_after_first,
        )  # fmt: skip
    partial = err.value.partial
    assert not partial.complete and partial.table.index.tolist() == [0, 1]
    assert partial.table["k"].tolist() == [10.0, 20.0]
