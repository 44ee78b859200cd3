"""Fixtures shared by several test modules."""

from __future__ import annotations

import pytest

from pinarm.study import compare, config_from_dict

SHORT = {
    "uncompensated": {"duration": 2.0},
    "regulation": {"move_duration": 4.0},
    "tracking": {"duration": 3.0, "transient": 1.5},
    "chattering": {"duration": 1.5, "window_start": 1.0},
    "robustness": {"duration": 4.0, "disturbance_time": 2.5},
    "fairness": {"duration": 3.0},
}
"""A study with short durations: every experiment, a few seconds of simulated time each."""


@pytest.fixture(scope="session")
def short_run(tmp_path_factory):
    """A short study's results and its output folder (report, figures and animations)."""
    out = tmp_path_factory.mktemp("compare")
    results = compare(config_from_dict(SHORT), out)
    return results, out
