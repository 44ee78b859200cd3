"""Metric results turn into strict JSON, and the metrics package exports what it lists."""

from __future__ import annotations

import dataclasses
import json
import math

import numpy as np
import pytest

import pinarm
from pinarm import metrics
from pinarm.metrics import StepInfo, step_info, to_jsonable


def test_every_name_in_metrics_all_exists_and_is_sorted() -> None:
    """Every name in ``pinarm.metrics.__all__`` exists, the list is sorted, and pinarm exports it."""
    for name in metrics.__all__:
        assert hasattr(metrics, name), name
    assert list(metrics.__all__) == sorted(metrics.__all__)
    assert pinarm.metrics is metrics
    assert pinarm.metrics.step_info is step_info


def test_step_info_with_nan_serializes_as_strict_json_with_null() -> None:
    """A StepInfo holding NaN dumps with allow_nan=False, NaN written as null, floats kept exactly."""
    t = np.linspace(0.0, 1.0, 11)
    info = step_info(t, 1.0 - np.cos(10 * t), 0.0, 1.0)
    assert isinstance(info, StepInfo)
    assert math.isnan(info.settling_time)
    loaded = json.loads(json.dumps(info.as_dict(), allow_nan=False))
    assert loaded["settling_time"] is None
    assert loaded["overshoot"] == info.overshoot
    assert set(loaded) == set(StepInfo.UNITS) == {f.name for f in dataclasses.fields(StepInfo)}


def test_to_jsonable_converts_nested_numpy_and_results() -> None:
    """Nested dicts, tuples of results, numpy arrays and scalars become plain JSON values."""
    t = np.linspace(0.0, 2.0, 201)
    e = np.column_stack([np.sin(t), np.cos(t)])
    data = {
        "tracking": metrics.tracking_metrics(t, e),
        "chattering": metrics.chattering_index(t, e),
        "steps": step_info(t, e + 1.0, [1.0, 2.5], [2.0, 1.5]),
        "array": np.array([[1.0, np.inf], [-np.inf, np.nan]]),
        "scalars": (np.float32(0.5), np.int64(3), np.bool_(True), None, "text"),
        7: 1.0,
    }
    result = to_jsonable(data)
    text = json.dumps(result, allow_nan=False)
    loaded = json.loads(text)
    assert loaded["array"] == [[1.0, None], [None, None]]
    assert loaded["scalars"] == [0.5, 3, True, None, "text"]
    assert loaded["7"] == 1.0
    assert len(loaded["steps"]) == 2
    assert loaded["tracking"]["max"] == pytest.approx(np.abs(e).max(axis=0).tolist())
    assert type(result["scalars"][1]) is int and type(result["scalars"][2]) is bool


def test_to_jsonable_rejects_unknown_objects() -> None:
    """A value JSON cannot represent raises a TypeError naming its type."""
    with pytest.raises(TypeError, match="complex"):
        to_jsonable({"z": 1j})
