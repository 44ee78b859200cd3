"""The Table 2 inversion: an added report section, checked by simulate; the study is unchanged."""

from __future__ import annotations

import numpy as np
import pytest

from pinarm.study import inversion, paper, run_study
from pinarm.study.config import StudyConfig
from pinarm.study.report.blocks import Heading, TableBlock
from pinarm.study.report.render import to_markdown


@pytest.fixture(scope="module")
def results():  # type: ignore[no-untyped-def]
    return run_study(StudyConfig())


@pytest.mark.slow
def test_the_inversion_is_a_section_of_its_own(results, monkeypatch) -> None:  # type: ignore[no-untyped-def]
    """A short search gives gains, figures checked by one simulate run, and a table with the
    paper's, the rule's and the inverted rows; the rule rows are the study's Table 2 numbers."""
    monkeypatch.setattr(inversion, "GENERATIONS", {"pid": 2, "smc": 2})
    monkeypatch.setattr(inversion, "POPULATION", 4)
    found = inversion.invert_table2(results)
    assert set(found) == {"pid", "smc"}
    for kind, inv in found.items():
        assert inv.evaluations == 8
        np.testing.assert_array_equal(
            inv.rule_figures.settling_time, results.regulation.steps[kind][0].settling_time
        )
        assert set(inv.found) == set(inversion.BOUNDS[kind])
        for name, values in inv.found.items():
            lo, hi = inversion.BOUNDS[kind][name]
            assert all(lo <= v <= hi for v in values)
    blocks = inversion.inversion_blocks(found, results)
    assert isinstance(blocks[0], Heading) and isinstance(blocks[-1], TableBlock)
    rows = blocks[-1].table.rows
    assert [r[0] for r in rows[:3]] == ["PID: paper", "PID: stated rule", "PID: inverted"]
    assert list(rows[0][1:5]) == [
        *paper.TABLE2["pid"]["settling_time"],
        *paper.TABLE2["pid"]["overshoot"],
    ]
    text = to_markdown(blocks)
    assert "Table 2 inverted" in text and "rollouts" in text


def test_the_inversion_is_opt_in() -> None:
    """pinarm compare runs the inversion only with --table2-inversion; the report adds no block
    by default."""
    import inspect

    from pinarm.cli import build_parser
    from pinarm.study.report.text import report_blocks
    from pinarm.study.report.write import write_outputs

    assert build_parser().parse_args(["compare", "--table2-inversion"]).table2_inversion
    assert not build_parser().parse_args(["compare"]).table2_inversion
    for fn in (report_blocks, write_outputs):
        assert inspect.signature(fn).parameters["extra"].default == ()
