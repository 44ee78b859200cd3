"""The study's tables: one data structure feeds report.md, report.html and metrics.json."""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from pinarm.metrics import to_jsonable

UNDERSHOOT_SHOWN = 0.05
"""Undershoot [%] above which a table gets undershoot columns and the report mentions it (below
it they would read 0)."""


@dataclass(frozen=True)
class Column:
    """A table column: ``key`` in metrics.json, ``label`` in the report, ``unit`` ("" if none)."""

    key: str
    label: str
    unit: str = ""


@dataclass(frozen=True)
class Table:
    """A titled table; the first cell of every row is its name.

    Attributes:
        key: the table's key in metrics.json.
        title: the caption in the report.
        columns: the columns after the row name.
        rows: (row name, value per column); values are floats (NaN for "never") or strings.
        note: a sentence printed under the table.
    """

    key: str
    title: str
    columns: tuple[Column, ...]
    rows: tuple[tuple[Any, ...], ...]
    note: str = ""

    def to_json(self) -> dict[str, Any]:
        """The table as JSON-safe data (NaN becomes ``null``), with its units."""
        return {
            "title": self.title,
            "columns": [{"key": c.key, "label": c.label, "unit": c.unit} for c in self.columns],
            "rows": [
                {
                    "name": row[0],
                    **{c.key: to_jsonable(v) for c, v in zip(self.columns, row[1:], strict=True)},
                }
                for row in self.rows
            ],
            "note": self.note,
        }


def per_joint(key: str, label: str, unit: str) -> tuple[Column, Column]:
    """Two columns ``key_1``, ``key_2`` labelled ``label θ1``, ``label θ2``."""
    return (Column(f"{key}_1", f"{label} θ1", unit), Column(f"{key}_2", f"{label} θ2", unit))


def cells(*arrays: Sequence[float] | np.ndarray) -> tuple[float, ...]:
    """The entries of per-joint arrays, flattened into row cells."""
    return tuple(float(x) for a in arrays for x in np.asarray(a, dtype=float))


def format_value(value: Any, unit: str = "") -> str:
    """A cell as text: NaN as "never", 4 significant digits, small numbers in e-notation; a
    percentage to 0.1, and 0 when it rounds to 0 there (round-off such as 9.6e-13 % is 0)."""
    if isinstance(value, str):
        return value
    x = float(value)
    if math.isnan(x):
        return "never"
    if math.isinf(x):
        return "∞"
    if x == 0 or (unit == "%" and abs(x) < 0.05):
        return "0"
    if unit == "%":
        return f"{x:.1f}"
    if abs(x) >= 1e5 or abs(x) < 1e-3:
        return f"{x:.2e}"
    return f"{x:.0f}" if abs(x) >= 1e3 else f"{x:.4g}"  # 25240, not 2.524e+04
