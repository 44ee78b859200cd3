"""The page's plot panel: the recorded signals as small time series, one plot per signal.

From a result: the joint errors e, the torques τ and, for a sliding mode controller, the sliding
variable s; from bare arrays of t and q: the joint positions q. Units come from the joints (rad,
N·m and rad/s for a revolute joint, m, N and m/s for a prismatic one, as the result or the arm
says); an arm with both kinds gets one plot per unit, since one axis cannot carry two. In a
comparison each run's lines take its color and the joints are told apart by dashes; a single run
colors its joints (:func:`joint_color`: distinct for any number of joints). A line of more than 2 · :data:`BUCKETS` samples keeps each bucket's minimum
and maximum (so chattering stays visible), and values keep 5 significant digits of the line's
largest magnitude (an error below 1/20 000 of the plot's height, under a pixel).
"""

from __future__ import annotations

import colorsys
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

BUCKETS = 400
SIGNALS = (
    ("e", "joint error e", "rad"),
    ("tau", "torque \u03c4", "N\u00b7m"),
    ("s", "sliding variable s", "rad/s"),
    ("q", "joint position q", "rad"),
)
"""(name, title, unit for a revolute joint); the unit of each joint comes from :data:`KIND_OF`."""
KIND_OF = {"e": "position", "tau": "effort", "s": "velocity", "q": "position"}
"""Which of the joints' units (``Arm.position_units``, ...) each signal is measured in."""
JOINT_COLORS = (
    "#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd",
    "#8c564b", "#e377c2", "#7f7f7f", "#bcbd22", "#17becf",
)  # fmt: skip
"""The first joints' colors (matplotlib's tab10); :func:`joint_color` goes on beyond them."""
DASHES: tuple[tuple[int, ...], ...] = ((), (6, 3), (2, 2), (8, 3, 2, 3), (4, 4), (1, 3))


def joint_color(j: int) -> str:
    """Joint ``j``'s color: :data:`JOINT_COLORS`, then hues a golden angle apart (each joint's
    color differs from every other's, however many joints)."""
    if j < len(JOINT_COLORS):
        return JOINT_COLORS[j]
    k = j - len(JOINT_COLORS)
    hue = (0.07 + k * 0.381966) % 1.0
    rgb = colorsys.hsv_to_rgb(hue, 0.75 - 0.25 * (k // 8 % 2), 0.55 + 0.3 * (k // 4 % 2))
    return _hex(rgb)


def joint_dash(j: int) -> tuple[int, ...]:
    """Joint ``j``'s dash pattern in a comparison: :data:`DASHES`, then longer patterns, each
    joint's its own."""
    return DASHES[j] if j < len(DASHES) else (j + 3, 2, 1, 2)


@dataclass(frozen=True)
class Signals:
    """One run's recorded signals on its own time base.

    Attributes:
        t: sample times, shape (N,) [s].
        series: by name (``"e"``, ``"tau"``, ``"s"``, ``"q"``), shape (N, n joints).
        joints: the joints' names.
        units: each joint's unit by kind (``"position"``, ``"velocity"``, ``"effort"``); a kind
            not given is the revolute joint's (rad, rad/s, N·m).
    """

    t: np.ndarray
    series: dict[str, np.ndarray] = field(default_factory=dict)
    joints: tuple[str, ...] = ()
    units: dict[str, tuple[str, ...]] = field(default_factory=dict)

    def unit(self, name: str, j: int) -> str:
        """The unit of signal ``name`` on joint ``j``."""
        given = self.units.get(KIND_OF[name], ())
        default = next(u for n, _, u in SIGNALS if n == name)
        return given[j] if j < len(given) else default


def signals_of(
    result: Any,
    t: np.ndarray,
    q: np.ndarray,
    nv: int,
    joints: Sequence[str],
    units: Mapping[str, Sequence[str]] | None = None,
) -> Signals:
    """The signals of a result (``e``, ``tau``, ``s`` where present), or of ``q`` alone; the units
    are the result's (``position_units``, ...) where it has them, else ``units`` (the arm's)."""
    series: dict[str, np.ndarray] = {}
    for name in ("e", "tau", "s"):
        value = getattr(result, name, None) if result is not None else None
        if value is None:
            continue
        arr = np.asarray(value, dtype=float)
        if arr.ndim == 2 and arr.shape[0] == t.size and np.isfinite(arr).all():
            series[name] = arr
    if not series and q.shape[1] == nv:
        series["q"] = q
    names = tuple(getattr(result, "joint_names", ()) or ()) or tuple(joints)
    known: dict[str, tuple[str, ...]] = {}
    for kind in ("position", "velocity", "effort"):
        own = tuple(getattr(result, f"{kind}_units", ()) or ())
        known[kind] = own or tuple((units or {}).get(kind, ()))
    return Signals(t=t, series=series, joints=names, units=known)


def panel_data(
    runs: Sequence[Signals], colors: Sequence[tuple[float, float, float]] | None
) -> dict[str, Any] | None:
    """The panel as JSON-ready data for the page (``None`` when no run has a signal).

    Args:
        runs: each run's signals.
        colors: each run's color (RGB in [0, 1]) in a comparison, or ``None`` for a single run
            (whose joints get a color each).
    """
    present = [name for name, _, _ in SIGNALS if any(name in r.series for r in runs)]
    if not present:
        return None
    times, plots = [], []
    for r in runs:
        times.append(_round(_bucket_times(r.t), 5))
    for name, title, _ in SIGNALS:
        if name not in present:
            continue
        by_unit: dict[str, list[dict[str, Any]]] = {}  # one plot per unit, in joint order
        for i, r in enumerate(runs):
            if name not in r.series:
                continue
            y = r.series[name]
            for j in range(y.shape[1]):
                color = _hex(colors[i]) if colors is not None else joint_color(j)
                dash = joint_dash(j) if colors is not None else ()
                by_unit.setdefault(r.unit(name, j), []).append(
                    {"run": i, "color": color, "dash": list(dash), "y": _line(r.t, y[:, j])}
                )
        for unit, lines in by_unit.items():
            plots.append({"title": title, "unit": unit, "lines": lines})
    joints = max((r.joints for r in runs), key=len)
    key = [
        {
            "label": joints[j] if j < len(joints) else f"joint {j + 1}",
            "color": "#444" if colors is not None else joint_color(j),
            "dash": list(joint_dash(j)) if colors is not None else [],
        }
        for j in range(max(y.shape[1] for r in runs for y in r.series.values()))
    ]
    t0 = min(float(r.t[0]) for r in runs)
    t1 = max(float(r.t[-1]) for r in runs)
    return {"t0": t0, "t1": t1, "times": times, "plots": plots, "key": key}


def _edges(n: int, buckets: int = BUCKETS) -> np.ndarray | None:
    return None if n <= 2 * buckets else np.linspace(0, n, buckets + 1).astype(int)


def _bucket_times(t: np.ndarray, buckets: int = BUCKETS) -> np.ndarray:
    edges = _edges(t.size, buckets)
    if edges is None:
        return t
    return np.column_stack([t[edges[:-1]], t[edges[1:] - 1]]).reshape(-1)


def min_max(t: np.ndarray, y: np.ndarray, buckets: int = BUCKETS) -> tuple[np.ndarray, np.ndarray]:
    """A line of more than 2 · ``buckets`` samples as each bucket's minimum and maximum (in the
    order they come), so chattering stays visible: the times (M,) and values (M, ...) along
    axis 0 of ``y`` (N, ...)."""
    edges = _edges(t.size, buckets)
    if edges is None:
        return t, y
    lo = np.minimum.reduceat(y, edges[:-1], axis=0)
    hi = np.maximum.reduceat(y, edges[:-1], axis=0)
    rising = y[edges[:-1]] <= y[edges[1:] - 1]
    pairs = np.stack([np.where(rising, lo, hi), np.where(rising, hi, lo)], axis=1)
    return _bucket_times(t, buckets), pairs.reshape(-1, *y.shape[1:])


def _line(t: np.ndarray, y: np.ndarray) -> list[float]:
    return _round(min_max(t, y)[1], 5)


def _round(y: np.ndarray, digits: int) -> list[float]:
    """``y`` rounded to ``digits`` significant digits of its largest magnitude."""
    top = float(np.max(np.abs(y))) if y.size else 0.0
    if top == 0.0 or not np.isfinite(top):
        return [float(v) for v in y]
    decimals = digits - 1 - int(np.floor(np.log10(top)))
    return [float(v) for v in np.round(y, decimals)]


def _hex(color: tuple[float, float, float]) -> str:
    r, g, b = (max(0, min(255, round(255 * float(c)))) for c in color)
    return f"#{r:02x}{g:02x}{b:02x}"
