""":func:`load_arm`: a URDF file, a robot name or the paper's arm, checked and loaded."""

from __future__ import annotations

import math
import os
import warnings
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

import numpy as np
import pinocchio as pin
from lxml import etree

from pinarm.arm.arm import Arm
from pinarm.arm.meshes import drop_meshes_coal_rejects, drop_unloadable_meshes, resolve_meshes
from pinarm.arm.native import captured_stderr
from pinarm.arm.robots import ROBOTS, default_urdf, example_robot_data_share, registry_path
from pinarm.arm.urdf import URDFDocument, parse_urdf
from pinarm.errors import PinarmError, PinarmWarning, URDFError

PathLike = str | os.PathLike[str]


def load_arm(
    source: PathLike | None = None,
    *,
    package_dirs: PathLike | Sequence[PathLike] | None = None,
    gravity: float = 9.81,
) -> Arm:
    """Load a fixed-base arm from a URDF.

    Args:
        source: ``None`` for the paper's two-link arm (``urdf/two_link.urdf``); a path to a URDF
            file; or the name of a robot shipped by example-robot-data (``"ur5"``, ``"panda"``, …,
            see :func:`pinarm.robot_names`).
        package_dirs: extra folders in which ``package://`` and relative mesh paths are resolved,
            after the URDF's folder and its parents and example-robot-data's share folder.
        gravity: magnitude of gravity [m/s²], pointing along −z (the paper uses 9.8).

    Returns:
        The :class:`Arm`.

    Raises:
        URDFError: the file is missing, unsafe, malformed or physically implausible.
        UnknownRobotError: ``source`` is neither a file nor a known robot name.
    """
    g = _gravity(gravity)
    path, ee_frame = _resolve_source(source)
    try:
        data = path.read_bytes()
    except OSError as err:
        raise URDFError(path, f"cannot read the file: {err.strerror or err}") from err
    doc = parse_urdf(data, path)
    dirs = _search_dirs(path, package_dirs)
    resolve_meshes(doc, dirs)
    drop_unloadable_meshes(doc)
    return arm_from_document(doc, gravity=g, ee_frame=ee_frame, package_dirs=dirs)


def arm_from_document(
    doc: URDFDocument,
    *,
    gravity: float = 9.81,
    ee_frame: str | None = None,
    package_dirs: Sequence[Path] = (),
) -> Arm:
    """Build an :class:`Arm` from a parsed, checked URDF (see :func:`pinarm.arm.urdf.parse_urdf`)."""
    xml = doc.to_string()
    model = _call_parser(doc.path, "build the model", lambda: pin.buildModelFromXML(xml))
    model.name = doc.name
    model.gravity.linear = np.array([0.0, 0.0, -gravity])
    _check_mass_matrix(model, doc.path)
    dirs = [str(d) for d in package_dirs]

    def load_geometry(m: Any, geom_type: Any) -> Any:
        def build(text: str) -> Any:
            return _call_parser(
                doc.path,
                "load the geometry",
                lambda: pin.buildGeomFromUrdfString(m, text, geom_type, package_dirs=dirs),
            )

        try:
            return build(xml)
        except URDFError:  # a mesh coal cannot read? drop it (warning) and load the rest
            root = etree.fromstring(xml.encode())
            element = "visual" if geom_type == pin.GeometryType.VISUAL else "collision"
            if not drop_meshes_coal_rejects(root, doc.path, element):
                raise
            return build(etree.tostring(root, encoding="unicode"))

    if ee_frame is not None and not any(f.name == ee_frame for f in model.frames):
        ee_frame = None
    return Arm(
        model,
        name=doc.name,
        urdf_path=doc.path if doc.path != "<string>" else None,
        ee_frame=ee_frame,
        geometry_loader=load_geometry,
        link_masses=doc.link_masses,
        joint_axes=doc.joint_axes(),
    )


def _call_parser(path: str, what: str, parse: Callable[[], Any]) -> Any:
    """Run one of Pinocchio's URDF parsers with its C++ output caught.

    An exception, or an ``Error`` line that urdfdom prints when it skips an element, becomes a
    :class:`URDFError`; other output becomes a :class:`PinarmWarning`.
    """
    failure: Exception | None = None
    with captured_stderr() as cpp:
        try:
            result = parse()
        except (RuntimeError, ValueError) as err:
            failure = err
    if failure is not None or cpp.errors:
        reason = "; ".join(cpp.errors) or str(failure)
        raise URDFError(path, f"Pinocchio could not {what}: {reason}") from failure
    if cpp.lines:
        warnings.warn(
            f"{path}: Pinocchio's URDF parser said: {' '.join(cpp.lines)}",
            PinarmWarning,
            stacklevel=4,
        )
    return result


def _gravity(gravity: float) -> float:
    try:
        g = float(gravity)
    except (TypeError, ValueError) as err:
        raise PinarmError(f"gravity must be a number [m/s²], got {gravity!r}") from err
    if not math.isfinite(g) or g < 0:
        raise PinarmError(f"gravity must be a finite magnitude >= 0 m/s² (along -z), got {g}")
    return g


def _resolve_source(source: PathLike | None) -> tuple[Path, str | None]:
    if source is None:
        return default_urdf(), "ee"
    if not isinstance(source, (str, os.PathLike)):
        raise PinarmError(
            f"source must be None, a path to a URDF file or a robot name, got {type(source).__name__}"
        )
    text = os.fspath(source)
    if not text.strip():
        raise PinarmError(
            "source is empty: give a path to a URDF file, a robot name, or None for the paper's arm"
        )
    path = Path(text).expanduser()
    if path.is_file():
        return path.resolve(), None
    if path.is_dir():
        raise URDFError(path, "is a folder; give the path of the .urdf file inside it")
    looks_like_path = text.lower().endswith((".urdf", ".xml")) or os.sep in text or "/" in text
    if looks_like_path:
        raise URDFError(path, "no such file; check the path")
    if text.strip().lower() in ("two_link", "paper"):
        return default_urdf(), "ee"
    urdf, entry = registry_path(text)
    return urdf, entry.ee_frame if entry.name in ROBOTS else None


def _search_dirs(urdf: Path, extra: PathLike | Sequence[PathLike] | None) -> list[Path]:
    dirs: list[Path] = []
    folder = urdf.parent
    dirs.extend([folder, *folder.parents])
    share = example_robot_data_share()
    if share is not None:
        dirs.append(share)
    if isinstance(extra, (str, os.PathLike)):
        extra = [extra]
    for d in extra or ():
        p = Path(os.fspath(d)).expanduser()
        if not p.is_dir():
            raise PinarmError(f"package_dirs: {p} is not a folder")
        dirs.append(p.resolve())
    return list(dict.fromkeys(dirs))


def _check_mass_matrix(model: Any, path: str) -> None:
    """Refuse a model whose mass matrix is singular at every one of a few configurations."""
    data = model.createData()
    rng = np.random.default_rng(0)
    q0 = pin.neutral(model)
    for _ in range(3):
        q = pin.integrate(model, q0, rng.uniform(-1.0, 1.0, model.nv))
        M = pin.crba(model, data, q)
        M = np.triu(M) + np.triu(M, 1).T
        if (
            not np.isfinite(M).all()
            or not np.isfinite(pin.computeGeneralizedGravity(model, data, q)).all()
        ):
            raise URDFError(
                path,
                "the mass matrix or the gravity torque overflows (not finite): some mass, inertia "
                "or length is far too large; check the units (kg, kg·m², m)",
            )
        eig = np.linalg.eigvalsh(M)
        if eig.min() > 1e-12 * max(eig.max(), 1e-300):
            return
    weak = int(np.argmin(np.abs(np.diag(M))))
    raise URDFError(
        path,
        "the mass matrix is singular: some joint moves no mass or inertia (for example a point "
        "mass on its own axis), so forward dynamics is undefined. Give the links beyond it "
        "rotational inertia or move their masses off the axis.",
        f"joint '{model.names[weak + 1]}'",
    )
