""":func:`load_arm`: a URDF file, a robot name or the paper's arm, checked and loaded."""

from __future__ import annotations

import os
from collections.abc import Sequence
from pathlib import Path

import numpy as np
import pinocchio as pin
from lxml import etree

from pinarm.arm.arm import Arm
from pinarm.arm.guard import MAX_GRAVITY, audit_model, check_file, check_source
from pinarm.arm.meshes import drop_meshes_coal_rejects, drop_unloadable_meshes, resolve_meshes
from pinarm.arm.native import call_parser, check_mass_matrix
from pinarm.arm.robots import ROBOTS, default_urdf, example_robot_data_share, registry_path
from pinarm.arm.urdf import URDFDocument, parse_urdf
from pinarm.errors import ConfigurationError, URDFError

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
        ConfigurationError: ``source`` is not a path or a name, ``gravity`` is not a finite
            number >= 0, or a ``package_dirs`` entry is not a folder.

    Examples:
        >>> import pinarm
        >>> arm = pinarm.load_arm()  # the paper's arm: two links of 1 m and 0.8 m, 0.5 kg each
        >>> arm
        Arm(name='two_link', nq=2, nv=2, joints=['joint1', 'joint2'], gravity=9.81 m/s²)
        >>> arm.ee_frame, arm.end_effector_position([0.0, 0.0]).round(4).tolist()
        ('ee', [1.8, 0.0, 0.0])
    """
    g = _gravity(gravity)
    path, ee_frame = _resolve_source(source)
    check_file(path)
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
    """Build an :class:`Arm` from a parsed, checked URDF (see :func:`pinarm.arm.parse_urdf`)."""
    xml = doc.to_string()
    model = call_parser(doc.path, "build the model", lambda: pin.buildModelFromXML(xml))
    audit_model(model, doc)
    model.name = doc.name
    model.gravity.linear = np.array([0.0, 0.0, -gravity])
    check_mass_matrix(model, doc.path)
    dirs = [str(d) for d in package_dirs]

    def load_geometry(m: pin.Model, geom_type: pin.GeometryType) -> pin.GeometryModel:
        def build(text: str) -> pin.GeometryModel:
            return call_parser(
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


def _gravity(gravity: float) -> float:
    try:
        g = float(gravity)
    except (TypeError, ValueError) as err:
        raise ConfigurationError(f"gravity must be a number [m/s²], got {gravity!r}") from err
    if not (0 <= g <= MAX_GRAVITY):
        raise ConfigurationError(
            f"gravity must be a finite magnitude >= 0 m/s² (along -z) and <= {MAX_GRAVITY:g}, "
            f"got {g}"
        )
    return g


def _resolve_source(source: PathLike | None) -> tuple[Path, str | None]:
    if source is None:
        return default_urdf(), "ee"
    if not isinstance(source, (str, os.PathLike)):
        raise ConfigurationError(
            f"source must be None, a path to a URDF file or a robot name, got {type(source).__name__}"
        )
    text = os.fspath(source)
    if not text.strip():
        raise ConfigurationError(
            "source is empty: give a path to a URDF file, a robot name, or None for the paper's arm"
        )
    path = Path(text).expanduser()
    check_source(path)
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
            raise ConfigurationError(f"package_dirs: {p} is not a folder")
        dirs.append(p.resolve())
    return list(dict.fromkeys(dirs))
