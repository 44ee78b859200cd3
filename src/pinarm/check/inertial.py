"""Inertial plausibility per link: mass, the inertia tensor, and what the link's geometry implies.

The geometry (:mod:`pinarm.check.geometry`) is a uniform solid filling the link's shapes. A real
link is not uniform (motors and gears are dense, covers hollow), so the comparisons are loose: they
are meant to catch the defects of a file (units, frames, axes), which are off by orders of
magnitude or by a right angle, not to grade a CAD export's accuracy.
"""

from __future__ import annotations

import math

import numpy as np

from pinarm.check.geometry import Solid
from pinarm.check.moments import against_geometry, fmt
from pinarm.check.result import Check, Status, grade
from pinarm.check.source import Facts, LinkFacts

DENSITY_FAIL = (5.0, 25_000.0)
"""[kg/m³]: outside, the mass cannot fill the geometry (osmium is 22,600; foam is ~30)."""
DENSITY_WARN = (50.0, 12_000.0)
COM_OUTSIDE = (0.15, 1.0)
"""The centre of mass's distance outside the geometry's box, as a share of the box's diagonal
(warn, fail): UR's wrists, as example-robot-data ships them, are 30–47 % outside."""
MM_SCALE = 30.0
"""A link geometry more than this many times larger than the arm's joint spacing reads as mm."""
RADIUS_OF_GYRATION = (3.0, 10.0)
"""Without geometry: the radius of gyration √(I/m) over the link's size (its farthest child
joint or centre of mass, at least 5 cm)."""


def inertial_checks(facts: Facts) -> list[Check]:
    """Every inertial check on every link of the file that has an ``<inertial>`` or moves."""
    spacing = _arm_spacing(facts)
    masses = [lk.mass for lk in facts.links.values() if lk.moving and lk.mass > 0]
    typical = float(np.median(masses)) if masses else 0.0
    out: list[Check] = []
    for lk in facts.links.values():
        if lk.solid is not None:
            out.append(_scale(lk, lk.solid, spacing))
        if lk.visual is not None:
            out.append(_scale(lk, lk.visual, spacing, "visual"))
        if not lk.has_inertial and not (lk.moving and lk.carries):
            continue
        out.append(_mass(lk, typical))
        if lk.mass <= 0:
            continue
        tensor = _tensor(lk)
        out.extend(tensor)
        if any(c.status == "fail" for c in tensor):
            continue
        if lk.solid is None or not _measurable(lk.solid, spacing):
            out.append(_gyration(lk))
            continue
        out.append(_density(lk, lk.solid))
        out.append(_com(lk, lk.solid))
        out.extend(against_geometry(lk, lk.solid))
    return out


def _arm_spacing(facts: Facts) -> float:
    """The typical distance between joints [m] (the median of the non-zero joint offsets)."""
    d = [float(np.linalg.norm(j.origin)) for j in facts.joints.values()]
    d = [x for x in d if x > 1e-6 and math.isfinite(x)]
    return float(np.median(d)) if d else 0.0


def _measurable(solid: Solid, spacing: float) -> bool:
    return solid.volume > 0 and (spacing == 0 or solid.size < MM_SCALE * spacing)


def _scale(lk: LinkFacts, solid: Solid, spacing: float, which: str = "") -> Check:
    ratio = solid.size / spacing if spacing > 0 else math.nan
    name = "geometry.scale" + (f"_{which}" if which else "")
    if spacing > 0 and ratio > MM_SCALE:
        mesh = f" (mesh scale {list(solid.meshes[0][1])})" if solid.meshes else ""
        return Check(
            name,
            lk.name,
            "fail",
            ratio,
            MM_SCALE,
            f"the geometry is {solid.size:.3g} m across{mesh}, {ratio:.0f}× the arm's joint "
            'spacing: its mesh is probably in millimetres; give it scale="0.001 0.001 0.001"',
        )
    if spacing > 0 and ratio < 1 / (MM_SCALE * 100):
        return Check(
            name,
            lk.name,
            "warn",
            ratio,
            1 / (MM_SCALE * 100),
            f"the geometry is only {solid.size:.3g} m across, {ratio:.2g}× the joint spacing: "
            "a scale applied twice? check its mesh scale",
        )
    return Check(name, lk.name, "pass", ratio, MM_SCALE, f"geometry {solid.size:.3g} m across")


def _mass(lk: LinkFacts, typical: float) -> Check:
    name = "inertia.mass"
    if lk.mass <= 0 and lk.moving and lk.carries and lk.on_movable:
        return Check(
            name,
            lk.name,
            "warn",
            lk.mass,
            0.0,
            "a moving link that carries other moving links has no mass: give it its mass and "
            "inertia (it is read as a massless connector)",
        )
    if lk.on_movable and lk.carries and 0 < lk.mass < 1e-3 * typical:
        return Check(
            name,
            lk.name,
            "warn",
            lk.mass,
            1e-3 * typical,
            f"mass {lk.mass:.3g} kg is negligible beside the arm's typical link "
            f"({typical:.3g} kg) although it carries moving links: grams written as kg? "
            "check its <mass value>",
        )
    return Check(name, lk.name, "pass", lk.mass, 0.0, f"mass {lk.mass:.4g} kg")


def _tensor(lk: LinkFacts) -> list[Check]:
    moments = np.linalg.eigvalsh(lk.inertia)
    scale = max(float(np.abs(moments).max()), 1e-300)
    tol = 1e-9 * scale + 1e-18
    out = []
    if moments.min() < -tol:
        out.append(
            Check(
                "inertia.positive",
                lk.name,
                "fail",
                float(moments.min()),
                0.0,
                f"the inertia tensor is not positive definite (principal moments "
                f"{fmt(moments)} kg·m²): check the signs of ixx, iyy, izz and of the products",
            )
        )
        return out
    out.append(
        Check(
            "inertia.positive",
            lk.name,
            "pass",
            float(moments.min()),
            0.0,
            "point mass (zero inertia)"
            if moments.max() <= tol
            else f"moments {fmt(moments)} kg·m²",
        )
    )
    a, b, c = moments
    excess = (c - a - b) / scale
    status: Status = "fail" if excess > 1e-6 else "pass"
    out.append(
        Check(
            "inertia.triangle",
            lk.name,
            status,
            float(excess),
            1e-6,
            f"the principal moments {fmt(moments)} kg·m² violate I1 + I2 >= I3, which every "
            "body satisfies: recompute the inertia tensor (a product of inertia with the wrong "
            "sign, or a moment missing?)"
            if status == "fail"
            else "triangle inequality holds",
        )
    )
    return out


def _density(lk: LinkFacts, solid: Solid) -> Check:
    rho = lk.mass / solid.volume
    lo_fail, hi_fail = DENSITY_FAIL
    lo_warn, hi_warn = DENSITY_WARN
    name = "inertia.density"
    what = f"mass {lk.mass:.4g} kg in {solid.volume:.3g} m³ of {'/'.join(sorted(set(solid.kinds)))}"
    if rho > hi_fail:
        return Check(
            name,
            lk.name,
            "fail",
            rho,
            hi_fail,
            f"{what} is {rho:.3g} kg/m³, denser than any metal: a mass in grams written as kg? "
            "check <mass value> (kg) and the geometry's scale",
        )
    if rho < lo_fail:
        return Check(
            name,
            lk.name,
            "fail",
            rho,
            lo_fail,
            f"{what} is {rho:.3g} kg/m³, lighter than foam: a mass in tonnes, or a mesh in "
            "millimetres without scale 0.001? check <mass value> and the mesh scale",
        )
    if rho > hi_warn or rho < lo_warn:
        return Check(
            name,
            lk.name,
            "warn",
            rho,
            hi_warn if rho > hi_warn else lo_warn,
            f"{what} is {rho:.3g} kg/m³, unusual for an arm link (aluminium 2,700, steel "
            "7,850): check the mass and the geometry",
        )
    return Check(name, lk.name, "pass", rho, hi_fail, f"density {rho:.4g} kg/m³")


def _com(lk: LinkFacts, solid: Solid) -> Check:
    outside = np.maximum(np.maximum(solid.lower - lk.com, lk.com - solid.upper), 0.0)
    share = float(np.linalg.norm(outside)) / max(solid.size, 1e-9)
    status = grade(share, *COM_OUTSIDE)
    where = np.round(lk.com, 4).tolist()
    if status == "pass":
        return Check(
            "inertia.com",
            lk.name,
            "pass",
            share,
            COM_OUTSIDE[1],
            f"centre of mass {where} m inside the geometry",
        )
    return Check(
        "inertia.com",
        lk.name,
        status,
        share,
        COM_OUTSIDE[1] if status == "fail" else COM_OUTSIDE[0],
        f"the centre of mass {where} m lies {float(np.linalg.norm(outside)):.3g} m outside the "
        f"link's geometry ({share:.0%} of its size): check the <inertial><origin xyz> (sign, "
        "units, the frame it is written in)",
    )


def _gyration(lk: LinkFacts) -> Check:
    moments = np.linalg.eigvalsh(lk.inertia)
    size = max(lk.reach, float(np.linalg.norm(lk.com)), 0.05)
    radius = math.sqrt(max(float(moments.max()), 0.0) / lk.mass)
    ratio = radius / size
    status = grade(ratio, *RADIUS_OF_GYRATION)
    if status == "pass":
        return Check(
            "inertia.gyration",
            lk.name,
            "pass",
            ratio,
            RADIUS_OF_GYRATION[1],
            f"radius of gyration {radius:.3g} m for a link {size:.3g} m long (no geometry to compare)",
        )
    return Check(
        "inertia.gyration",
        lk.name,
        status,
        ratio,
        RADIUS_OF_GYRATION[1] if status == "fail" else RADIUS_OF_GYRATION[0],
        f"radius of gyration √(I/m) = {radius:.3g} m for a link {size:.3g} m long: the inertia is "
        "too large for its mass (kg·mm² written as kg·m²?), recompute it",
    )
