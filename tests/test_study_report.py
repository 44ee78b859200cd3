"""The report reads well: it names the paper, shows the sliding mode, fits its tables and prints
numbers at the precision they are worth."""

from __future__ import annotations

import re
from itertools import pairwise
from pathlib import Path

import numpy as np
import pytest

from pinarm.study import paper
from pinarm.study.report.render import WIDE, _table_rows
from pinarm.study.report.table import Column, Table, format_value, per_joint

ROOT = Path(__file__).resolve().parents[1]


def _flat(text: str) -> str:
    return " ".join(text.split())


def test_report_and_readme_name_the_paper(short_run) -> None:
    """The report's first paragraph and the README give the paper's title as printed, where it
    appeared and that our copy prints no authors."""
    _, out = short_run
    md = (out / "report.md").read_text(encoding="utf-8")
    first = md.split("\n\n")[1]
    assert paper.TITLE in first and paper.PUBLISHED in first
    assert "authors not printed in our copy" in first
    assert paper.TITLE in (ROOT / "urdf" / "two_link.urdf").read_text().replace("\n  ", " ")
    assert paper.TITLE in _flat((out / "report.html").read_text(encoding="utf-8"))
    readme = _flat((ROOT / "README.md").read_text(encoding="utf-8"))
    assert paper.TITLE in readme and paper.PUBLISHED in readme


def test_report_shows_s_and_the_phase_portrait(short_run) -> None:
    """The sliding-variable and phase-portrait figures are written and shown in both reports."""
    _, out = short_run
    md = (out / "report.md").read_text(encoding="utf-8")
    html = (out / "report.html").read_text(encoding="utf-8")
    for name in ("figS_sliding_variable.png", "figS_phase_portrait.png"):
        assert (out / name).stat().st_size > 10_000
        assert f"]({name})" in md
    assert "sliding line ė = −Λe" in html


def test_smc_stays_in_its_boundary_layer_once_there(short_run) -> None:
    """What the figures show holds in the numbers: in each move of B, once |s| ≤ Φ the SMC keeps
    s inside the layer until the next move (exact model, no torque limit)."""
    results, _ = short_run
    run = results.regulation.runs["smc"]
    phi = np.asarray(results.gains.smc["phi"])
    starts = [m.t0 for m in results.regulation.moves] + [np.inf]
    for t0, t1 in pairwise(starts):
        part = (run.t >= t0) & (run.t < t1)
        s = run.s[part]
        for j in range(2):
            inside = np.flatnonzero(np.abs(s[:, j]) <= phi[j])
            assert inside.size > 0
            assert np.all(np.abs(s[inside[0] :, j]) <= phi[j] * (1 + 1e-9))


@pytest.mark.parametrize(
    ("value", "unit", "text"),
    [
        (9.59e-13, "%", "0"),
        (-0.04, "%", "0"),
        (23.34, "%", "23.3"),
        (0.06, "%", "0.1"),
        (1.16e-09, "", "1.16e-09"),
        (0.894, "s", "0.894"),
        (25243.7, "N·m/s", "25244"),
        (float("nan"), "s", "never"),
    ],
)
def test_cells_print_round_off_percentages_as_zero(value: float, unit: str, text: str) -> None:
    """A percentage is shown to 0.1 and is 0 when it rounds to 0 there; other small numbers keep
    their e-notation (an energy drift of 1e-9 J is a result, not round-off)."""
    assert format_value(value, unit) == text


def test_wide_per_joint_tables_are_shown_one_row_per_joint() -> None:
    """A table of more than WIDE per-joint columns becomes name | joint | one column per quantity,
    with the values in the right places; a narrow one keeps its columns."""
    cols = (*per_joint("a", "a", "s"), *per_joint("b", "b", "%"), *per_joint("c", "c", "rad"))
    cols = (*cols, *per_joint("d", "d", ""))
    assert len(cols) > WIDE
    table = Table("k", "title", cols, (("run", 1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0),))
    header, body, span = _table_rows(table)
    assert header == ["", "joint", "a [s]", "b [%]", "c [rad]", "d"] and span == 2
    assert body == [["run", "θ1", "1", "3.0", "5", "7"], ["", "θ2", "2", "4.0", "6", "8"]]
    narrow = Table("k", "t", (Column("x", "x"),), (("run", 1.5),))
    assert _table_rows(narrow) == (["", "x"], [["run", "1.5"]], 1)


def test_report_tables_fit_and_percentages_are_plain(short_run) -> None:
    """No table of report.md has more than 7 columns after the row name, and no percentage cell
    is in e-notation."""
    _, out = short_run
    md = (out / "report.md").read_text(encoding="utf-8")
    tables = re.findall(r"((?:^\|.*\|\n)+)", md, flags=re.M)
    assert len(tables) >= 8
    for block in tables:
        rows = [re.split(r"(?<!\\)\|", ln)[1:-1] for ln in block.strip().splitlines()]
        assert len(rows[0]) - 1 <= 7, rows[0]
        percent = [i for i, head in enumerate(rows[0]) if head.strip().endswith("[%]")]
        for row in rows[2:]:
            for i in percent:
                assert "e-" not in row[i], (rows[0][i], row[i])
