"""Sweep summaries count every rollout: finished, settled, never settled (+inf), never rose."""

from __future__ import annotations

import numpy as np
import pytest

import pinarm
from pinarm import metrics
from pinarm.sweep import Space, Uniform, sweep
from pinarm.sweep.metrics import METRICS, never_settled, step_response
from pinarm.sweep.summary import MEANINGS, describe, format_text, label, summarize, summary_table

REST = np.array([-np.pi / 2, 0.0])
PICK = np.array([-0.6, 1.2])


def test_a_median_among_never_settled_rollouts_says_so() -> None:
    """198 of 200 rollouts never settle: the median and p95 read "> 4 s" with the count, and
    the two that settled are counted."""
    settling = np.full(200, np.inf)
    settling[:2] = [1.0, 1.5]
    columns = {"success": np.ones(200, bool), "settling_time": settling}
    s = summarize(columns, group="CTC-PD", horizon=4.0)
    assert (s.rollouts, s.finished, s.settled) == (200, 200, 2)
    (stat,) = s.stats
    assert stat.median == np.inf and stat.p95 == np.inf
    assert stat.cell() == "median > 4 s, p95 > 4 s (198 of 200 never settled)"
    assert "2 settled" in s.line() and "200 finished" in s.line()


def test_quantiles_equal_numpys_inverted_cdf_and_count_inf_as_a_rank() -> None:
    """On finite values the median and p95 are numpy's ``inverted_cdf`` percentiles; with +inf
    values they are the same percentiles of the values with inf sorted last."""
    rng = np.random.default_rng(3)
    for n in (1, 2, 7, 40, 201):
        v = rng.exponential(1.0, n)
        v[rng.random(n) < 0.3] = np.inf
        s = summarize({"success": np.ones(n, bool), "settling_time": v}).stats[0]
        big = np.where(np.isinf(v), 1e300, v)
        for got, q in ((s.median, 50), (s.p95, 95)):
            want = np.percentile(big, q, method="inverted_cdf")
            assert got == (np.inf if want == 1e300 else want)


def test_failed_rollouts_never_settled_and_are_left_out_of_the_others() -> None:
    """A rollout that blew up counts as never settled in the settling time and is left out
    (and counted) in the other metrics; overshoot leaves out those that never rose."""
    columns = {
        "success": np.array([True, True, True, False]),
        "settling_time": np.array([1.0, np.inf, np.inf, np.nan]),
        "overshoot": np.array([5.0, 30.0, np.nan, np.nan]),
        "peak_torque": np.array([10.0, 20.0, 30.0, np.nan]),
    }
    s = summarize(columns, horizon=3.0)
    settling, overshoot, peak = s.stats
    assert settling.counted == 4 and settling.infinite == 3 and settling.failed == 1
    assert "3 of 4 never settled, 1 of them failed" in settling.cell()
    assert overshoot.counted == 2 and overshoot.left_out == 2
    assert "1 never rose to the target" in overshoot.note() and "1 failed" in overshoot.note()
    assert peak.counted == 3 and "1 failed" in peak.note() and peak.median == 20.0


def test_never_settled_marks_inf_and_undefined_overshoot_on_known_responses() -> None:
    """Three responses of known shape: one settles (finite, its overshoot), one oscillates
    beyond the target without settling (+inf, overshoot defined), one creeps to half the step
    (+inf, overshoot undefined); a joint without a step stays NaN."""
    t = np.linspace(0.0, 5.0, 501)
    settle = 1 - np.exp(-3 * t) * np.cos(4 * t)
    ring = 1 + 0.5 * np.sin(6 * t)
    creep = 0.5 * (1 - np.exp(-t))
    y = np.stack([np.column_stack([settle, ring, creep, np.zeros_like(t)])])
    s, o = never_settled(*step_response(t, y, np.zeros((1, 4)), np.array([[1.0, 1.0, 1.0, 0.0]])))
    info = metrics.step_info(t, settle, 0.0, 1.0)
    assert isinstance(info, metrics.StepInfo)
    assert s[0, 0] == info.settling_time and o[0, 0] == pytest.approx(info.overshoot)
    assert s[0, 1] == np.inf and o[0, 1] == pytest.approx(50.0, abs=0.1)
    assert s[0, 2] == np.inf and np.isnan(o[0, 2])
    assert np.isnan(s[0, 3]) and np.isnan(o[0, 3])


def test_a_sweep_table_and_summary_agree_with_step_info_on_each_rerun() -> None:
    """PID under payloads: the table says +inf exactly for the rollouts whose rerun never
    settles by step_info (NaN), and the summary's settled count is the number that do."""
    arm = pinarm.load_arm(gravity=9.8)
    pid = pinarm.PID(kp=[159.0, 24.0], ki=[265.0, 40.0], kd=[31.8, 4.8])
    step = pinarm.Step(PICK, initial=REST)
    space = Space({"payload": Uniform(0.0, 1.0, step=0.25)}, n=6, seed=0)
    result = sweep(arm, pid, step, 3.0, q0=REST, space=space, num_threads=1)
    settled = 0
    for i in range(len(result)):
        run = result.rerun(i)
        infos = [metrics.step_info(run.t, run.q[:, j], REST[j], PICK[j]) for j in range(2)]
        never = any(np.isnan(info.settling_time) for info in infos)  # type: ignore[union-attr]
        assert (result.row(i)["settling_time"] == np.inf) == never
        settled += not never
    summary = result.summary()
    assert summary.settled == settled and summary.finished == len(result) == 6
    assert 0 < settled < 6  # the case has both kinds
    assert f"{6 - settled} of 6 never settled" in format_text([summary])
    assert f"{settled} settled within the 2 % band" in repr(result)
    assert result.horizon == 3.0


def test_every_column_is_labelled_with_unit_and_meaning() -> None:
    """Every metric has a meaning in words; its label carries the unit; hf_share reads as words."""
    assert set(MEANINGS) == set(METRICS)
    assert label("peak_torque") == "peak torque [N·m]"
    assert label("settling_time[1]") == "settling time, joint 1 [s]"
    assert "hf_share" not in label("hf_share") and "high-frequency" in label("hf_share")
    assert "never settled" in describe("settling_time") and "2 %" in describe("settling_time")
    assert label("payload") == "payload"
    head, rows = summary_table([summarize({"success": np.ones(2, bool), "overshoot": np.ones(2)})])
    assert head[:3] == ["controller", "rollouts", "finished (reached the end)"]
    assert "overshoot [%]: median, p95" in head and rows[0][2] == "2 of 2"
