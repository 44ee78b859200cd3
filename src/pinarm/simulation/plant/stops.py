"""The joint stops' clamp and the stepper's record of hits (the seam's ``hits``/``hit_v``)."""

from __future__ import annotations

import numpy as np

from pinarm.simulation.plant.seam import Interval

NO_HITS = np.empty((0, 3), dtype=np.intp)
NO_HIT_V = np.empty(0)


def clamp_row(
    q: np.ndarray, v: np.ndarray, lo: np.ndarray, hi: np.ndarray, v_index: np.ndarray, j: int,
    r: int, hits: list[tuple[int, int, int]], hit_v: list[float],
) -> tuple[np.ndarray, np.ndarray]:  # fmt: skip
    """Clamp one row's q to [lo, hi]; zero the velocity that points out; note the hits."""
    up, down = q > hi, q < lo
    v = v.copy()
    for iq in np.flatnonzero(up | down).tolist():
        iv = int(v_index[iq])
        hits.append((j, r, iq))
        hit_v.append(float(v[iv]))
        if (v[iv] > 0.0) if up[iq] else (v[iv] < 0.0):
            v[iv] = 0.0
    return np.minimum(np.maximum(q, lo), hi), v


def clamp_rows(
    q: np.ndarray, v: np.ndarray, up: np.ndarray, hit: np.ndarray, lo: np.ndarray,
    hi: np.ndarray, v_index: np.ndarray, j: int, hits: list[np.ndarray], hit_v: list[np.ndarray],
) -> tuple[np.ndarray, np.ndarray]:  # fmt: skip
    """The vector form of :func:`clamp_row`."""
    rows, iqs = np.nonzero(hit)
    ivs = v_index[iqs]
    before = v[rows, ivs]
    out = np.where(up[rows, iqs], before > 0.0, before < 0.0)
    v = v.copy()
    v[rows[out], ivs[out]] = 0.0
    hits.append(np.column_stack((np.full(len(rows), j), rows, iqs)).astype(np.intp))
    hit_v.append(before)
    return np.minimum(np.maximum(q, lo), hi), v


def hit_arrays(
    hits: list[tuple[int, int, int]] | None, hit_v: list[float]
) -> tuple[np.ndarray, np.ndarray]:
    if not hits:
        return NO_HITS, NO_HIT_V
    return np.array(hits, dtype=np.intp).reshape(-1, 3), np.array(hit_v)


def stack_hits(
    hits: list[np.ndarray], hit_v: list[np.ndarray], sort: bool = False
) -> tuple[np.ndarray, np.ndarray]:
    hits = [h for h in hits if len(h)]
    if not hits:
        return NO_HITS, NO_HIT_V
    h, hv = np.concatenate(hits), np.concatenate([x for x in hit_v if len(x)])
    if sort:  # by sample, then row, then coordinate
        order = np.lexsort((h[:, 2], h[:, 1], h[:, 0]))
        h, hv = h[order], hv[order]
    return h, hv


def merge(parts: list[Interval], q: np.ndarray, v: np.ndarray) -> Interval:
    """The intervals of rows stepped one by one, as one."""
    q_end = np.concatenate([p.q for p in parts])
    v_end = np.concatenate([p.v for p in parts])
    failed = np.zeros(len(q), dtype=np.intp)
    for r, p in enumerate(parts):
        if p.failed is not None:
            failed[r] = p.failed[r]
    h, hv = stack_hits([p.hits for p in parts], [p.hit_v for p in parts], sort=True)
    return Interval(q_end, v_end, failed if failed.any() else None, h, hv)
