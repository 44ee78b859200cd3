"""The file's inertia against its geometry's at the same mass: principal moments, frame, axes.

The geometry is a uniform solid (:mod:`pinarm.check.geometry`); a real link is not uniform, so the
limits are loose, set on the arms pinarm ships (see ``docs/notes/2026-12-18-issue-19.md``).
"""

from __future__ import annotations

import math

import numpy as np

from pinarm.check.geometry import Solid
from pinarm.check.result import Check, grade
from pinarm.check.source import LinkFacts

INERTIA_RATIO = (8.0, 40.0)
"""The largest ratio of a principal moment to the geometry's at the same mass (either way):
above the first a warning, above the second a failure (kg·mm² is 10⁶)."""
UNIT_RATIO = 1e4
"""At or beyond this ratio the finding is ``inertia.units``: no mass distribution explains it, a
unit does (kg·mm² is 10⁶ kg·m² written as kg·m²)."""
FRAME_RATIO = (1.5, 2.2)
"""The inertia reads as written about the link frame's origin (not the centre of mass) when it
matches the geometry's shifted there within 2.2× and 1.5× better than about the centre of mass;
measured on the arms pinarm ships, clean links match about their centre of mass (1–5×, or about
neither) and links with the mistake planted match about the origin (1–2×)."""
FRAME_SHIFT = 0.5
"""The shift m(|c|²I − ccᵀ) must add at least half the geometry's own trace to be told apart."""
FRAME_CLEAR = 1.5
"""A failure (not a warning) when the match about the origin is this close and the one about the
centre of mass beyond INERTIA_RATIO's warning."""
AXES_DEG = 45.0
"""The angle between the file's and the geometry's distinct principal axis above which the axes
are reported [deg]. A warning, never a failure: real links are not uniform (a motor off the
link's axis turns its principal axes), and several clean arms are off by more."""
ANISOTROPY = 0.25
"""The relative gap of the distinct principal moment below which a body counts as round (its
axes are then not compared)."""


def fmt(moments: np.ndarray) -> str:
    """Principal moments as text [kg·m²]."""
    return "[" + ", ".join(f"{m:.4g}" for m in moments) + "]"


def against_geometry(lk: LinkFacts, solid: Solid) -> list[Check]:
    """The file's inertia against the geometry's at the same mass: moments, frame and axes."""
    moments = np.linalg.eigvalsh(lk.inertia)
    if moments.max() <= 0:  # a point mass: nothing to compare
        return []
    geo = solid.inertia_at_mass(lk.mass)
    g_moments = np.linalg.eigvalsh(geo)
    if not g_moments.min() > 0:
        return []
    ratio = _ratio(moments, g_moments)
    out = []
    frame = _frame(lk, geo)
    if frame is not None:
        out.append(frame)
    status = grade(ratio, *INERTIA_RATIO)
    big = float(np.max(moments / g_moments))
    way = "larger" if big >= 1 else "smaller"
    hint = (
        "a unit (kg·mm² written as kg·m² is 10⁶×) or a placeholder value; recompute it from "
        "the CAD model"
        if ratio >= UNIT_RATIO
        else "a placeholder value, another link's inertia, or a CAD export in other units? "
        "recompute it"
    )
    out.append(
        Check(
            "inertia.units" if ratio >= UNIT_RATIO else "inertia.geometry",
            lk.name,
            status,
            ratio,
            INERTIA_RATIO[1] if status == "fail" else INERTIA_RATIO[0],
            f"principal moments {fmt(moments)} kg·m², {ratio:.2g}× {way} than the geometry's "
            f"{fmt(g_moments)} at {lk.mass:.3g} kg: {hint}"
            if status != "pass"
            else f"principal moments within {ratio:.2g}× of the geometry's",
        )
    )
    out.append(_axes(lk, geo))
    return out


def _frame(lk: LinkFacts, geo: np.ndarray) -> Check | None:
    """A finding when the inertia reads as written about the link frame's origin: it matches the
    geometry's shifted there by m(|c|²I − ccᵀ) well, and much better than about the centre of
    mass (tensors compared in the link frame's axes, :func:`aligned_ratio`)."""
    c = lk.com
    shift = lk.mass * (float(c @ c) * np.eye(3) - np.outer(c, c))
    if float(np.trace(shift)) < FRAME_SHIFT * float(np.trace(geo)):
        return None  # the mistake would change little
    about_com = aligned_ratio(lk.inertia, geo)
    about_origin = aligned_ratio(lk.inertia, geo + shift)
    if not (about_origin < FRAME_RATIO[1] and about_origin * FRAME_RATIO[0] < about_com):
        return None
    clear = about_com > INERTIA_RATIO[0] and about_origin < FRAME_CLEAR
    return Check(
        "inertia.frame",
        lk.name,
        "fail" if clear else "warn",
        about_com,
        INERTIA_RATIO[0],
        f"the inertia matches the geometry's about the link frame's origin "
        f"({about_origin:.2g}× off), not about the centre of mass ({about_com:.2g}× off): URDF "
        "wants it about the centre of mass (subtract m(|c|²I − ccᵀ)), or the link is far from "
        "uniform",
    )


def aligned_ratio(a: np.ndarray, b: np.ndarray) -> float:
    """How far tensor ``a`` is from ``b`` in every direction: the largest of λ and 1/λ over the
    eigenvalues λ of b^(−½) a b^(−½) (1 for equal tensors; a turned tensor is far even when its
    principal moments equal b's). ``b`` positive definite."""
    w, V = np.linalg.eigh(b)
    root = V @ np.diag(w**-0.5) @ V.T
    lam = np.linalg.eigvalsh(root @ a @ root)
    lam = np.maximum(lam, 1e-12 * max(float(lam.max()), 1e-300))
    return float(max(lam.max(), 1.0 / lam.min()))


def _ratio(a: np.ndarray, b: np.ndarray) -> float:
    """The largest ratio (either way) between sorted principal moments."""
    a = np.maximum(a, 1e-12 * max(float(a.max()), 1e-300))
    return float(np.exp(np.abs(np.log(a / b)).max()))


def _distinct(moments: np.ndarray) -> tuple[int, float]:
    """The index of the principal moment most apart from the other two, and its relative gap."""
    low = (moments[1] - moments[0]) / moments[2]
    high = (moments[2] - moments[1]) / moments[2]
    return (0, low) if low >= high else (2, high)


def _axes(lk: LinkFacts, geo: np.ndarray) -> Check:
    g_moments, g_axes = np.linalg.eigh(geo)
    f_moments, f_axes = np.linalg.eigh(lk.inertia)
    k, gap = _distinct(g_moments)
    k_file, gap_file = _distinct(f_moments)
    if gap < ANISOTROPY or gap_file < ANISOTROPY or k != k_file:
        return Check(
            "inertia.axes", lk.name, "pass", None, AXES_DEG, "a round body: axes not compared"
        )
    cos = abs(float(g_axes[:, k] @ f_axes[:, k]))
    angle = math.degrees(math.acos(min(1.0, cos)))
    if angle <= AXES_DEG:
        return Check(
            "inertia.axes",
            lk.name,
            "pass",
            angle,
            AXES_DEG,
            f"principal axes within {angle:.0f}° of the geometry's",
        )
    return Check(
        "inertia.axes",
        lk.name,
        "warn",
        angle,
        AXES_DEG,
        f"the inertia's principal axes are {angle:.0f}° off the geometry's (its "
        f"{'long' if k == 0 else 'flat'} axis is {np.round(g_axes[:, k], 2).tolist()}, the "
        f"file's {np.round(f_axes[:, k], 2).tolist()}): check the <inertial><origin rpy> and "
        "which of ixx, iyy, izz is which (a real link's motor can turn them too)",
    )
