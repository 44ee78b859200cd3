"""The plot panel of a batch page (:mod:`pinarm.viz.batch`): envelopes and every ghost's curves.

Per signal (e, τ, s) and joint: the median and the 5–95 % band over every rollout of a group,
taken per bucket of samples (:data:`~pinarm.viz.panel.BUCKETS` of them) over each rollout's
minimum (5 %) and maximum (95 %) in the bucket, so a chattering torque's band is as wide as its
chattering; and each shown rollout's own curve, a minimum and maximum per bucket of
:data:`CURVE_BUCKETS`. Units come from the joints (rad or m, N·m or N).
"""

from __future__ import annotations

import warnings
from collections.abc import Mapping, Sequence
from typing import TYPE_CHECKING, Any

import numpy as np

from pinarm.arm import Arm
from pinarm.viz.packing import Quantised
from pinarm.viz.panel import BUCKETS, JOINT_COLORS, min_max

if TYPE_CHECKING:
    from pinarm.viz.group import Group

CURVE_BUCKETS = BUCKETS // 2
"""A rollout's curve keeps the minimum and maximum of this many buckets (400 points)."""
SIGNALS = (("e", "joint error e", "position"), ("tau", "torque τ", "effort"),
           ("s", "sliding variable s", "velocity"))  # fmt: skip


def _unit(arm: Arm, kind: str) -> str:
    units = {"position": arm.position_units, "effort": arm.effort_units,
             "velocity": arm.velocity_units}[kind]  # fmt: skip
    shown = list(dict.fromkeys(str(u) for u in units))
    return " or ".join(shown)


def batch_panel(
    arm: Arm, groups: Sequence[Group], ghosts: Sequence[Mapping[str, Any]], t0: float, t1: float
) -> dict[str, Any]:
    """Per signal: each group's median and 5–95 % band per joint (over every rollout of the
    group, each bucket's minimum and maximum), and every ghost's curve (min/max per bucket)."""
    t = groups[0].rollouts[0].t
    plots = []
    env_t, curve_t = _bucket_edges_times(t), t
    for name, title, kind in SIGNALS:
        if any(getattr(r, name) is None for g in groups for r in g.rollouts):
            continue
        bands = []
        for gi, group in enumerate(groups):
            stack = np.stack([getattr(r, name) for r in group.rollouts])  # (K, N, nv)
            with np.errstate(all="ignore"), warnings.catch_warnings():
                warnings.simplefilter("ignore", RuntimeWarning)  # a bucket where all failed
                lo_b = _bucketed(t, stack, np.minimum.reduceat, 5)
                hi_b = _bucketed(t, stack, np.maximum.reduceat, 95)
                mid = _bucketed(t, stack, None, 50)
            for j in range(stack.shape[2]):
                bands.append({"group": gi, "color": JOINT_COLORS[j % len(JOINT_COLORS)],
                              "lo": _finite(lo_b[:, j]), "mid": _finite(mid[:, j]),
                              "hi": _finite(hi_b[:, j])})  # fmt: skip
        curves = []
        for g in ghosts:
            r = groups[int(g["group"])].rollouts[int(g["position"])]
            y = np.where(np.isfinite(getattr(r, name)), getattr(r, name), 0.0)
            curve_t, yb = min_max(t, y, CURVE_BUCKETS)
            curves.append(yb)
        plots.append({"title": title, "unit": _unit(arm, kind), "lines": [], "bands": bands,
                      "curves": Quantised(np.hstack(curves)), "nv": arm.nv})  # fmt: skip
    key = [{"label": n, "color": JOINT_COLORS[j % len(JOINT_COLORS)], "dash": []}
           for j, n in enumerate(arm.joint_names)]  # fmt: skip
    return {"t0": t0, "t1": t1, "times": [np.asarray(env_t), np.asarray(curve_t)],
            "plots": plots, "key": key, "ghosts": len(ghosts),
            "until": [float(g["until"]) for g in ghosts]}  # fmt: skip


def _edges(n: int) -> np.ndarray:
    return np.linspace(0, n, min(n, BUCKETS) + 1).astype(int)


def _bucket_edges_times(t: np.ndarray) -> np.ndarray:
    e = _edges(t.size)
    return 0.5 * (t[e[:-1]] + t[e[1:] - 1])


def _bucketed(t: np.ndarray, stack: np.ndarray, reduce: Any, q: float) -> np.ndarray:
    """(K, N, nv) → (buckets, nv): per bucket of samples, the ``q``-th percentile over the
    rollouts of each rollout's bucket ``reduce`` (minimum, maximum; the middle sample for
    ``None``); NaN samples (after a rollout failed) are left out."""
    e = _edges(t.size)
    per = stack[:, (e[:-1] + e[1:] - 1) // 2] if reduce is None else reduce(stack, e[:-1], axis=1)
    return np.asarray(np.nanpercentile(per, q, axis=0))


def _finite(y: np.ndarray) -> np.ndarray:
    return np.where(np.isfinite(y), y, 0.0).astype(float)
