"""Table 2 inverted: which PID and SMC gains give the paper's step figures on its arm.

The paper prints settling times and overshoots (Table 2) but no gains. This module searches the
per-joint gains of each controller (CMA-ES, :func:`pinarm.tuning.search.search_gains`, every
generation one batch of rollouts) that bring the first move of experiment B (rest → pick, the
study's 2 % band, measured until the second step) closest to Table 2, with the cost

.. math:: J = \\sum_j \\Big(\\frac{t_{s,j} - t^{paper}_{s,j}}{t^{paper}_{s,j}}\\Big)^2
          + \\Big(\\frac{OS_j - OS^{paper}_j}{\\max(OS^{paper}_j, 1)}\\Big)^2 .

The best gains are then checked with one :func:`pinarm.simulate` run of that move and measured as
the study measures Table 2. This is an added section of the report (``pinarm compare
--table2-inversion``); the stated-rule results are left as they are.
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from typing import Any

import numpy as np

from pinarm.controllers.factory import label, make_controller
from pinarm.references import Step
from pinarm.simulation import simulate
from pinarm.study import paper
from pinarm.study.analysis import measure
from pinarm.study.analysis.measure import StepFigures
from pinarm.study.report.blocks import Block, Heading, Paragraph, TableBlock
from pinarm.study.report.table import Column, Table
from pinarm.study.runner import StudyResults
from pinarm.study.scenarios import controller_gains, sim_options
from pinarm.tuning.search import search_gains

BOUNDS: dict[str, dict[str, tuple[float, float]]] = {
    "pid": {"kp": (1.0, 2000.0), "ki": (0.1, 5000.0), "kd": (0.1, 500.0)},
    "smc": {"lam": (0.5, 50.0), "k": (0.5, 500.0), "phi": (0.01, 10.0)},
}
"""The search box of each gain, per joint (searched on a log scale)."""

POPULATION = 16
"""Rollouts per CMA-ES generation (one batch)."""

GENERATIONS = {"pid": 40, "smc": 15}
"""CMA-ES generations per controller."""

SIGMA = 0.35
"""CMA-ES's initial step in the unit cube of the log-scaled gains."""


@dataclass(frozen=True)
class Inversion:
    """The gains of one controller that come closest to Table 2, and how close.

    Attributes:
        kind: ``"pid"`` or ``"smc"``.
        rule: the stated-rule gains the study ran with.
        found: the gains the search found, per joint.
        rule_figures: the first move of B with the rule's gains (the study's Table 2 row).
        found_figures: the same move with the found gains, one :func:`pinarm.simulate` run.
        cost: the search's cost J of the found gains.
        evaluations: rollouts simulated by the search.
        elapsed: the search's wall-clock time [s].
    """

    kind: str
    rule: dict[str, Any]
    found: dict[str, list[float]]
    rule_figures: StepFigures
    found_figures: StepFigures
    cost: float
    evaluations: int
    elapsed: float


def invert_table2(
    results: StudyResults, *, seed: int = 0, num_threads: int | None = 1
) -> dict[str, Inversion]:
    """Search the PID and SMC gains that reproduce Table 2 on the study's arm and first move.

    Args:
        results: the study's results (its config, arm and gains).
        seed: the searches' seed.
        num_threads: OpenMP threads of each batch (1: no idle spinning on a busy machine).
    """
    config, arm = results.config, results.arm
    move = results.regulation.moves[0]
    rest, pick = np.array(move.start), np.array(move.target)
    options = sim_options(config)
    duration = move.t1 - options["dt"]  # the samples before the second step, as B measures
    out = {}
    for kind in ("pid", "smc"):
        start = time.perf_counter()
        gains = controller_gains(kind, config, results.gains)
        controller = make_controller(kind, arm, **gains)
        row = paper.TABLE2[kind]
        target = {f"settling_time[{j}]": row["settling_time"][j] for j in range(arm.nv)}
        target |= {f"overshoot[{j}]": row["overshoot"][j] for j in range(arm.nv)}
        bounds = {f"{n}[{j}]": b for n, b in BOUNDS[kind].items() for j in range(arm.nv)}
        found = search_gains(
            arm, controller, Step(pick, initial=rest), duration, q0=rest, bounds=bounds,
            objective=target, population=POPULATION, generations=GENERATIONS[kind], seed=seed,
            sigma=SIGMA,
            num_threads=num_threads, **options,
        )  # fmt: skip
        best = {k: [float(x) for x in v] for k, v in found.gains.items()}
        run = simulate(
            arm, make_controller(kind, arm, **{**gains, **best}), Step(pick, initial=rest),
            move.t1, q0=rest, **options,
        )  # fmt: skip
        figures = measure.step_figures(
            run.t, run.q, move.t0, move.t1, rest, pick, config.metrics.settling_band
        )
        out[kind] = Inversion(
            kind=kind, rule={k: gains[k] for k in best}, found=best,
            rule_figures=results.regulation.steps[kind][0], found_figures=figures,
            cost=found.cost, evaluations=found.evaluations,
            elapsed=time.perf_counter() - start,
        )  # fmt: skip
    return out


def _gains_text(gains: dict[str, Any]) -> str:
    return "; ".join(f"{k} " + " / ".join(f"{float(x):.4g}" for x in v) for k, v in gains.items())


def inversion_table(inversions: dict[str, Inversion], results: StudyResults) -> Table:
    """Paper, stated rule and inverted gains side by side, per controller."""
    rows: list[tuple[Any, ...]] = []
    for kind, inv in inversions.items():
        name = results.label(kind)
        t2 = paper.TABLE2[kind]
        rows.append((f"{name}: paper", *t2["settling_time"], *t2["overshoot"], "not given"))
        for what, fig, gains in (
            ("stated rule", inv.rule_figures, inv.rule),
            ("inverted", inv.found_figures, inv.found),
        ):
            rows.append(
                (f"{name}: {what}", *fig.settling_time[:2], *fig.overshoot[:2], _gains_text(gains))
            )
    return Table(
        key="table2_inversion",
        title="Table 2 inverted: the gains that come closest to the paper's step figures",
        columns=(
            Column("settling_time_1", "ts joint 1", "s"),
            Column("settling_time_2", "ts joint 2", "s"),
            Column("overshoot_1", "OS joint 1", "%"),
            Column("overshoot_2", "OS joint 2", "%"),
            Column("gains", "gains"),
        ),
        rows=tuple(rows),
        note="Inverted: CMA-ES over the per-joint gains (log scale), checked by one simulate run.",
    )


def _verdict(inv: Inversion) -> str:
    """How close the found gains come, computed from the numbers."""
    t2 = paper.TABLE2[inv.kind]
    ts = np.asarray(inv.found_figures.settling_time[:2], dtype=float)
    os_ = np.asarray(inv.found_figures.overshoot[:2], dtype=float)
    rel = np.abs(ts - t2["settling_time"]) / np.asarray(t2["settling_time"])
    gap = np.abs(os_ - t2["overshoot"])
    close = bool(np.all(rel <= paper.TABLE2_TOLERANCE) and np.all(gap <= 10.0))
    got = " / ".join(f"{x:.3g}" for x in ts) + " s, " + " / ".join(f"{x:.3g}" for x in os_) + " %"
    ratios = ", ".join(
        f"{k} ×" + " / ×".join(f"{f / r:.2g}" for f, r in zip(v, inv.rule[k], strict=True))
        for k, v in inv.found.items()
    )
    head = (
        f"{label(inv.kind)}: {got} against the paper's {paper.table2_numbers(inv.kind)} "
        f"({inv.evaluations} rollouts, {inv.elapsed:.1f} s), with gains of {ratios} the rule's"
    )
    if close:
        return head + (
            f" — within {paper.TABLE2_TOLERANCE:.0%} on settling and 10 points on overshoot, "
            "so a controller of this structure can produce Table 2's row on this arm; the gains "
            "it takes are listed, the paper's own are unknown."
        )
    worst = int(np.argmax(np.maximum(rel / paper.TABLE2_TOLERANCE, gap / 10.0)))
    return head + (
        f" — the closest the search reached; joint {worst + 1} stays furthest from the paper "
        "(settling time and overshoot pull against each other through the same gains)."
    )


def inversion_blocks(inversions: dict[str, Inversion], results: StudyResults) -> list[Block]:
    """The report's added section: text, then the table."""
    smc = (
        "With an exact model the SMC's error decays as e^(−Λt) on the sliding surface and never "
        "changes sign, so its overshoot is 0 % for any gains and its settling time follows Λ "
        "(after a reaching phase set by K); the PID's overshoot and settling time both move with "
        "its three gains per joint."
    )
    return [
        Heading(3, "Which gains reproduce Table 2? (inverted by search)"),
        Paragraph(
            "The paper gives Table 2 but no gains. A CMA-ES search over each controller's "
            "per-joint gains, each generation one batch of rollouts of B's first move, looks for "
            "the gains that reproduce it; the stated rules above stay what the study runs with. "
            + smc
        ),
        Paragraph(" ".join(_verdict(inv) for inv in inversions.values())),
        TableBlock(inversion_table(inversions, results)),
    ]
