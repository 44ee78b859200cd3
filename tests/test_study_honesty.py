"""The report says only what its numbers support: undetermined claims, undershoot, error sign."""

from __future__ import annotations

import dataclasses

import numpy as np

from pinarm.study import FIGURES, build_tables, claim_bullets
from pinarm.study.report.claims import settles_before, verdict
from pinarm.study.report.table import UNDERSHOOT_SHOWN


def _wrong_way(q: np.ndarray, start: np.ndarray, target: np.ndarray) -> np.ndarray:
    """Per joint, how far q first goes away from the target, in percent of the step (≥ 0)."""
    progress = (q - start) / (target - start)
    return np.maximum(0.0, -100.0 * progress.min(axis=0))


def test_settling_comparison_is_undetermined_when_neither_settles():
    """Two "never settled" (NaN) times cannot be ordered; one settling beats one that never does."""
    nan = float("nan")
    assert settles_before(np.array([nan, 1.0]), np.array([nan, 2.0])) is None
    assert settles_before(np.array([1.0, 1.0]), np.array([nan, 2.0])) is True
    assert settles_before(np.array([nan, 1.0]), np.array([1.0, 2.0])) is False
    assert "undetermined" in verdict(None) and "agrees" not in verdict(None)


def test_claims_with_unsettled_runs_are_not_judged(short_run):
    """When no controller settles in B, neither "settles faster" nor Table 2's numbers get a
    verdict of agrees or disagrees."""
    results, _ = short_run
    nan2 = np.full(2, np.nan)
    reg = results.regulation
    steps = {
        n: (dataclasses.replace(moves[0], settling_time=nan2), *moves[1:])
        for n, moves in reg.steps.items()
    }
    unsettled = dataclasses.replace(results, regulation=dataclasses.replace(reg, steps=steps))
    bullets = claim_bullets(unsettled)
    for claim in (bullets[1], bullets[3]):
        assert "undetermined" in claim and "agrees" not in claim, claim


def test_fairness_table_shows_undershoot_measured_from_the_run(short_run):
    """E2's table has undershoot columns when a joint first moves away from its target, with the
    wrong-way excursion computed directly from the simulated q; its time-at-limit share has a unit."""
    results, _ = short_run
    poses = results.config.poses
    start, target = np.array(poses.rest), np.array(poses.pick)
    table = build_tables(results)["fairness"]
    keys = [c.key for c in table.columns]
    expected = {  # by the row's name: the controller's label
        results.label(kind): _wrong_way(run.q, start, target)
        for kind, run in results.fairness.runs.items()
    }
    shown = any(np.max(e) > UNDERSHOOT_SHOWN for e in expected.values())
    assert ("undershoot_2" in keys) == shown
    assert shown, "the short E2 run is expected to undershoot somewhere (SMC joint 2)"
    for row in table.rows:
        cells = dict(zip(keys, row[1:], strict=True))
        np.testing.assert_allclose(
            [cells["undershoot_1"], cells["undershoot_2"]], expected[row[0]], atol=1e-9
        )
    saturated = next(c for c in table.columns if c.key == "saturated_1")
    assert "share" in saturated.label and saturated.unit == "-"


def test_error_figures_plot_q_minus_q_d(short_run):
    """The B error figure starts at e = rest − pick (e = q − q_d, the README's sign) on each joint."""
    results, _ = short_run
    poses = results.config.poses
    draw = {name: fn for name, _, caption, fn in FIGURES if "e = q − q_d" in caption}
    assert "fig3_5_error_joint1.png" in draw and "fig4_6_error_joint2.png" in draw
    for j, name in enumerate(("fig3_5_error_joint1.png", "fig4_6_error_joint2.png")):
        fig = draw[name](results)
        lines = [ln for ln in fig.axes[0].get_lines() if len(ln.get_ydata()) > 2]
        assert lines
        for line in lines:
            assert np.asarray(line.get_ydata())[0] == poses.rest[j] - poses.pick[j]
        assert f"e{j + 1} = θ{j + 1} − θ{j + 1},d" in fig.axes[0].get_ylabel()
