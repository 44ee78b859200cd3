"""pinarm loads the real URDF files of installed packages exactly when it should, with Pinocchio's
dynamics (``benchmarks/urdf_corpus.py`` prints the same walk as a table)."""

from __future__ import annotations

import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "benchmarks"))
import urdf_corpus

pytest.importorskip("pybullet_data")


@pytest.fixture(scope="module")
def rows() -> list[urdf_corpus.Row]:
    """Every file of the installed corpus (pybullet_data, example-robot-data), checked once."""
    files = urdf_corpus.corpus_files()
    if not files:
        pytest.skip("no URDF corpus installed")
    return [urdf_corpus.check_file(p) for p in files]


def test_pinarm_loads_a_file_exactly_when_pinocchio_does_and_mass_moves(
    rows: list[urdf_corpus.Row],
) -> None:
    """strict=False: a fixed-base file loads iff raw Pinocchio loads it, it has a moving joint
    and its mass matrix is regular (mass beyond every moving joint)."""
    wrong = [f"{r.path}: {r.reason or 'loaded'} (expected: {r.kind or 'load'})" for r in rows
             if r.pinarm != r.expected]  # fmt: skip
    assert not wrong, "\n".join(wrong)
    assert sum(r.expected for r in rows) >= 50  # the walk saw the corpus's arms


def test_loaded_files_have_raw_pinocchios_dynamics(rows: list[urdf_corpus.Row]) -> None:
    """Where both load a file, M, g and τ equal raw Pinocchio's to 1e-12 at random states."""
    worst = max(rows, key=lambda r: r.error)
    assert worst.error <= 1e-12, worst.path


def test_correct_refusals_say_why(rows: list[urdf_corpus.Row]) -> None:
    """A file without a moving joint is refused for that reason, not for its XML declaration."""
    no_joint = [r for r in rows if r.kind == "no moving joint"]
    assert no_joint
    assert all("no movable joint" in r.reason for r in no_joint)
