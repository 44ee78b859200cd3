"""Checks of the URDF values that Pinocchio's C++ parser (urdfdom) reads besides the tree.

urdfdom does not stop at a malformed visual, material or inertial: it prints an error on stderr and
drops the element, so a model would load with a visual missing or, worse, a link without its
inertia. :func:`check_values` refuses such files first, with the file, the element and the fix.
:func:`unique_name`, :func:`number` and :func:`floats` read one checked name, value or vector for
the other checks (links and inertias in :mod:`pinarm.arm.urdf`, joints in
:mod:`pinarm.arm.urdf_tree`).
"""

from __future__ import annotations

import math
from collections.abc import Container

import numpy as np
from lxml import etree

from pinarm.arm.urdf_lenient import Report, owner
from pinarm.errors import URDFError

SHAPES: dict[str, tuple[str, ...]] = {
    "box": ("size",),
    "cylinder": ("radius", "length"),
    "sphere": ("radius",),
    "mesh": ("filename",),
}
"""The geometry elements and their required attributes."""

OPTIONAL_NUMBERS: dict[str, tuple[str, ...]] = {
    "dynamics": ("damping", "friction", "armature"),
    "safety_controller": ("soft_lower_limit", "soft_upper_limit", "k_position", "k_velocity"),
    "calibration": ("rising", "falling"),
    "mimic": ("multiplier", "offset"),
}
"""Per-joint elements whose attributes, when present, must be finite numbers."""


def numbers(el: etree._Element, attr: str, n: int, path: str, *, required: bool = True) -> None:
    """Check that ``el``'s attribute holds ``n`` finite numbers (or is absent if not required)."""
    raw = el.get(attr)
    where = owner(el)
    if raw is None:
        if required:
            raise URDFError(path, f'<{el.tag}> has no {attr} attribute; add {attr}="..."', where)
        return
    parts = raw.split()
    try:
        values = [float(x) for x in parts]
    except ValueError:
        values = []
    if len(values) != n or not all(math.isfinite(x) for x in values):
        count = "a finite number" if n == 1 else f"{n} finite numbers"
        raise URDFError(path, f'<{el.tag} {attr}="{raw}">: {attr} must be {count}', where)


def unique_name(el: etree._Element, seen: Container[str], path: str) -> tuple[str, str]:
    """A ``<link>``'s or ``<joint>``'s name, refused when missing or already in ``seen``, and the
    element as messages name it (``"link 'name'"``)."""
    name = el.get("name")
    if not name:
        raise URDFError(
            path, f"a <{el.tag}> has no name attribute; give every {el.tag} a unique name"
        )
    # a newline or a control character in a name is shown escaped, so messages stay one line
    where = f"{el.tag} '{name}'" if name.isprintable() else f"{el.tag} {name!r}"
    if name in seen:
        raise URDFError(
            path, f"the {el.tag} name is used twice; {el.tag} names must be unique", where
        )
    return name, where


def floats(text: str | None, n: int, path: str, where: str, what: str) -> np.ndarray:
    """``text`` as ``n`` finite numbers; ``what`` names the value in the message."""
    try:
        values = np.array([float(x) for x in (text or "").split()], dtype=float)
    except ValueError as err:
        raise URDFError(path, f"{what} must be {n} numbers, got {text!r}", where) from err
    if values.shape != (n,) or not np.isfinite(values).all():
        raise URDFError(path, f"{what} must be {n} finite numbers, got {text!r}", where)
    return values


def number(el: etree._Element, attr: str, path: str, where: str, default: float | None) -> float:
    """``el``'s attribute as a finite number; ``default`` when absent (``None``: required)."""
    raw = el.get(attr)
    if raw is None:
        if default is None:
            raise URDFError(path, f'<{el.tag}> has no {attr} attribute; add {attr}="..."', where)
        return default
    try:
        value = float(raw)
    except ValueError as err:
        raise URDFError(path, f'<{el.tag} {attr}="{raw}"> is not a number', where) from err
    if not math.isfinite(value):
        raise URDFError(path, f'<{el.tag} {attr}="{raw}"> must be finite', where)
    return value


def check_values(root: etree._Element, path: str, report: Report | None = None) -> None:
    """Check every origin, geometry, colour and joint property that urdfdom parses.

    A malformed ``<visual>`` or ``<collision>`` (which urdfdom drops) and a material named but
    defined nowhere raise, or with ``report.strict`` false are removed with a warning.

    Raises:
        URDFError: a value is missing, not a number, not finite or of the wrong length.
    """
    report = report or Report(path)
    for origin in root.iter("origin"):
        for attr in ("xyz", "rpy"):
            numbers(origin, attr, 3, path, required=False)
    _check_materials(root, path, report)
    for kind in ("visual", "collision"):
        for element in list(root.iter(kind)):
            try:
                _check_geometry(element, path)
            except URDFError as err:
                report.drop(element, err.problem, err.element)
    joints = {joint.get("name") for joint in root.findall("joint")}
    for joint in root.findall("joint"):
        for mimic in joint.findall("mimic"):
            if mimic.get("joint") not in joints:  # urdfdom ignores it
                report.drop(
                    mimic,
                    f"<mimic joint={mimic.get('joint')!r}> names no joint of the robot; "
                    "name an existing joint or remove the <mimic>",
                    owner(mimic),
                )
        for tag, attrs in OPTIONAL_NUMBERS.items():
            for el in joint.findall(tag):
                for attr in attrs:
                    numbers(el, attr, 1, path, required=False)


def _check_materials(root: etree._Element, path: str, report: Report) -> None:
    for color in root.iter("color"):
        numbers(color, "rgba", 4, path)
        if any(not 0.0 <= float(x) <= 1.0 for x in (color.get("rgba") or "").split()):
            raise URDFError(
                path,
                f'<color rgba="{color.get("rgba")}">: each entry must be in [0, 1]',
                owner(color),
            )
    defined: set[str] = set()
    for material in root.findall("material"):
        name = material.get("name") or ""
        if name in defined:
            raise URDFError(
                path, f"material {name!r} is defined twice; give materials unique names"
            )
        if not _has_colour(material):
            raise URDFError(
                path, f"material {name!r} has neither <color> nor <texture>; add a color"
            )
        defined.add(name)
    # urdfdom also registers a material defined inline in a visual, by name, for later visuals
    defined |= {
        m.get("name") or "" for m in root.iterfind("link/visual/material") if _has_colour(m)
    }
    for visual in root.iter("visual"):
        for material in visual.findall("material"):
            name = material.get("name") or ""
            if not _has_colour(material) and name not in defined:
                # a color never changes the dynamics: skipped with a warning in both modes
                where = owner(material)
                visual.remove(material)
                report.note(
                    f"<material> skipped: material {name!r} is not defined, so the visual is "
                    f"drawn in the default color; define it at the top level "
                    f'(<material name="{name}"><color rgba="..."/></material>) to color it',
                    where,
                )


def _has_colour(material: etree._Element) -> bool:
    return material.find("color") is not None or material.find("texture") is not None


def _check_geometry(element: etree._Element, path: str) -> None:
    where = owner(element)
    geometry = element.find("geometry")
    shapes = [] if geometry is None else [c for c in geometry if isinstance(c.tag, str)]
    if not shapes:
        raise URDFError(
            path,
            f"a <{element.tag}> has no <geometry> shape; add one of "
            f"<{'/>, <'.join(SHAPES)}/> or remove the <{element.tag}>",
            where,
        )
    for shape in shapes:
        if shape.tag not in SHAPES:
            raise URDFError(
                path,
                f"<{shape.tag}> is not a URDF geometry; use one of <{'/>, <'.join(SHAPES)}/>",
                where,
            )
        for attr in SHAPES[shape.tag]:
            if attr == "filename":
                if not shape.get(attr):
                    raise URDFError(path, '<mesh> has no filename; add filename="..."', where)
                numbers(shape, "scale", 3, path, required=False)
            else:
                numbers(shape, attr, 3 if attr == "size" else 1, path)
                if any(float(x) < 0 for x in (shape.get(attr) or "").split()):
                    raise URDFError(path, f"<{shape.tag} {attr}> must be >= 0", where)
