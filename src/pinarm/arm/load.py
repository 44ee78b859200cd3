""":func:`load_arm`: a URDF file, a robot name or the paper's arm, checked and loaded."""

from __future__ import annotations

import os
import warnings
from collections.abc import Mapping, Sequence
from pathlib import Path

import numpy as np
import pinocchio as pin
from lxml import etree

from pinarm.arm.arm import Arm
from pinarm.arm.guard import MAX_GRAVITY, audit_model, check_file, check_source
from pinarm.arm.lock import Locked, locked_positions, reduce, welded_at
from pinarm.arm.meshes import (
    drop_meshes_coal_rejects,
    drop_non_finite,
    drop_unloadable_meshes,
    resolve_meshes,
)
from pinarm.arm.mimic import Mimic, lock_followers, mimic_joints
from pinarm.arm.native import call_parser, check_mass_matrix
from pinarm.arm.packages import PackageMap, ancestors, ros_package_path
from pinarm.arm.robots import ROBOTS, default_urdf, example_robot_data_share, registry_path
from pinarm.arm.units import STANDARD_GRAVITY
from pinarm.arm.urdf import URDFDocument, parse_urdf
from pinarm.arm.xacro_expand import expand_xacro, is_xacro
from pinarm.arm.xacro_safe import expand_safely
from pinarm.errors import ConfigurationError, URDFError, URDFWarning

PathLike = str | os.PathLike[str]

LOAD_OPTIONS = ("package_dirs", "gravity", "strict", "locked", "xacro_args", "trust_xacro")
""":func:`load_arm`'s loading options: the keys of a config file's ``[arm]`` section, and what
every command's arm flags set (:mod:`pinarm.cli.arm_options`)."""


def load_arm(
    source: PathLike | None = None,
    *,
    package_dirs: PathLike | Sequence[PathLike] | Mapping[str, PathLike] | None = None,
    gravity: float = STANDARD_GRAVITY,
    strict: bool = True,
    locked: Locked | None = None,
    xacro_args: Mapping[str, str | float | bool] | None = None,
    trust_xacro: bool = False,
) -> Arm:
    """Load a fixed-base arm from a URDF.

    Args:
        source: ``None`` for the paper's two-link arm (``urdf/two_link.urdf``); a path to a URDF
            file; or the name of a robot shipped by example-robot-data (``"ur5"``, ``"panda"``, …,
            see :func:`pinarm.robot_names`).
        package_dirs: where ``package://PKG/...`` and relative mesh paths are resolved: folders
            to search (a package is a folder whose ``package.xml`` names it, see
            :mod:`pinarm.arm.packages`), or a mapping ``{"PKG": folder}``. Also searched: the
            package above the URDF (at most 6 levels up, never past the home folder),
            ``ROS_PACKAGE_PATH`` and example-robot-data's share folder.
        gravity: magnitude of gravity [m/s²], pointing along −z (the paper uses 9.8).
        strict: refuse non-physical inertias (triangle inequality, negative principal moments)
            and malformed visuals. With ``False`` such a file loads, with a
            :class:`~pinarm.errors.PhysicsWarning` naming the link and the size of the violation
            (a malformed visual is skipped with a :class:`~pinarm.errors.URDFWarning`). What
            makes the dynamics undefined (singular M, NaN, a massless moving subtree) is refused
            in both modes.
        locked: joints to weld, each at a position [rad or m] (``{"panda_finger_joint1": 0.02}``)
            or, given as names, at its neutral position: the arm is Pinocchio's reduced model
            (``buildReducedModel``), without those degrees of freedom. A registry robot may lock
            joints itself (``"panda_arm"`` is Panda with its fingers locked).
        xacro_args: arguments of a ``.xacro`` source (``{"arm_id": "fr3"}``): its ``$(arg NAME)``
            and ``$(env NAME)`` see these names and no others. ``$(find PKG)`` resolves like
            ``package://`` paths.
        trust_xacro: a ``.xacro`` source is a program. By default pinarm expands it with its own
            restricted evaluator (:mod:`pinarm.arm.xacro_safe`: numbers, strings, arithmetic,
            comparisons, conditionals, ``math`` functions, properties, macros; includes and
            ``load_yaml`` only inside the file's folder and the package folders; limits on time,
            size and recursion). ``True`` runs the full ``xacro`` package instead (``pip install
            'pinarm[xacro]'``), which can run any Python code and read any file: only for files
            you trust.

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
    if not isinstance(trust_xacro, bool):
        raise ConfigurationError(f"trust_xacro must be True or False, got {trust_xacro!r}")
    if not isinstance(strict, bool):
        raise ConfigurationError(f"strict must be True or False, got {strict!r}")
    args = _xacro_args(xacro_args)
    path, ee_frame, preset = _resolve_source(source)
    check_file(path)
    dirs, packages = _search_dirs(path, package_dirs)
    if is_xacro(path):
        if trust_xacro:
            data = expand_xacro(path, args, packages)
        else:
            data = expand_safely(path, args, packages)
    else:
        try:
            data = path.read_bytes()
        except OSError as err:
            raise URDFError(path, f"cannot read the file: {err.strerror or err}") from err
    doc = parse_urdf(data, path, strict=strict)
    resolve_meshes(doc, dirs, packages)
    drop_unloadable_meshes(doc)
    lock = {**dict.fromkeys(preset), **locked_positions(locked)}
    return arm_from_document(doc, gravity=g, ee_frame=ee_frame, package_dirs=dirs, locked=lock)


def arm_from_document(
    doc: URDFDocument,
    *,
    gravity: float = STANDARD_GRAVITY,
    ee_frame: str | None = None,
    package_dirs: Sequence[Path] = (),
    locked: Locked | None = None,
) -> Arm:
    """Build an :class:`Arm` from a parsed, checked URDF (see :func:`pinarm.arm.parse_urdf`);
    ``locked`` as :func:`load_arm`'s."""
    xml = doc.to_string()

    def build_model(mimic: bool) -> pin.Model:
        model = call_parser(
            doc.path,
            "build the model",
            lambda: pin.buildModelFromXML(xml, mimic=mimic),
            strict=doc.strict,
        )
        audit_model(model, doc)
        model.name = doc.name
        _remove_limits(model, doc.unlimited)
        model.gravity.linear = np.array([0.0, 0.0, -gravity])
        check_mass_matrix(model, doc.path)
        return model

    model = build_model(False)
    full, lock, mimics = model, locked_positions(locked), mimic_joints(doc.root)
    mimic = None
    lock_ids: list[int] = []
    lock_q = None
    base = full  # the model that locking reduces, and its geometry with it
    if (
        lock
        and mimics
        and not any(n in lock or leader in lock for n, (leader, *_) in mimics.items())
    ):
        base = build_model(True)  # the mimic pairs stay free: reduce the mimic model
        model, lock_ids, lock_q = reduce(base, lock)
        mimic = Mimic.build(model, reduce(full, lock)[0], mimics)
    elif lock:  # a mimic pair touched by the lock: reduce the full model, lock followers too
        model, lock_ids, lock_q = reduce(full, lock_followers(lock, mimics, doc.path))
    if lock:
        model.name = doc.name
        check_mass_matrix(model, doc.path)
    elif mimics:
        try:
            model = build_model(True)
        except URDFError as err:  # e.g. a mimic joint before its leader in the tree
            warnings.warn(
                f"{doc.path}: its mimic joints are not honoured (they move as independent "
                f"joints): {err.problem}",
                URDFWarning,
                stacklevel=3,
            )
        else:
            mimic = Mimic.build(model, full, mimics)
    if ee_frame is not None and not any(f.name == ee_frame for f in model.frames):
        ee_frame = None
    return Arm(
        model,
        name=doc.name,
        urdf_path=doc.path if doc.path != "<string>" else None,
        ee_frame=ee_frame,
        geometry_loader=GeometryBuilder(
            xml,
            doc.path,
            [str(d) for d in package_dirs],
            strict=doc.strict,
            full=base if lock else None,
            lock_ids=lock_ids,
            lock_q=lock_q,
        ),
        link_masses=doc.link_masses,
        joint_axes=doc.joint_axes(),
        armature=doc.joint_armature(),
        mimic=mimic,
        mimic_joints=mimics,
        locked_joints=welded_at(base, lock_ids, lock_q) if lock_q is not None else None,
    )


class GeometryBuilder:
    """Builds an arm's visual or collision geometry from its URDF text: a picklable
    :data:`~pinarm.arm.arm.GeometryLoader`, so that a pickled arm still has its meshes.

    Args:
        xml: the checked URDF text.
        path: the URDF's path (for messages), or ``"<string>"``.
        package_dirs: the folders meshes are resolved in.
        strict: :func:`load_arm`'s ``strict`` (how the parser's complaints are taken).
        full: for a locked arm, the model before locking; its geometry is built and reduced as
            the model was (``lock_ids``, ``lock_q``: :func:`pinarm.arm.lock.reduce`'s).
    """

    def __init__(
        self,
        xml: str,
        path: str,
        package_dirs: Sequence[str],
        *,
        strict: bool = True,
        full: pin.Model | None = None,
        lock_ids: Sequence[int] = (),
        lock_q: np.ndarray | None = None,
    ) -> None:
        self.xml = xml
        self.path = path
        self.package_dirs = list(package_dirs)
        self.strict = strict
        self.full = full
        self.lock_ids = list(lock_ids)
        self.lock_q = lock_q

    def __call__(self, m: pin.Model, geom_type: pin.GeometryType) -> pin.GeometryModel:
        if self.full is not None:  # the geometry of the full model, reduced as the model was
            geometry = self._build(self.full, geom_type)
            return pin.buildReducedModel(self.full, geometry, self.lock_ids, self.lock_q)[1]
        return self._build(m, geom_type)

    def _build(self, m: pin.Model, geom_type: pin.GeometryType) -> pin.GeometryModel:
        def build(text: str) -> pin.GeometryModel:
            geometry = call_parser(
                self.path,
                "load the geometry",
                lambda: pin.buildGeomFromUrdfString(
                    m, text, geom_type, package_dirs=self.package_dirs
                ),
                strict=self.strict,
            )
            return drop_non_finite(geometry, self.path)

        try:
            return build(self.xml)
        except URDFError:  # a mesh coal cannot read? drop it (warning) and load the rest
            root = etree.fromstring(self.xml.encode())
            element = "visual" if geom_type == pin.GeometryType.VISUAL else "collision"
            if not drop_meshes_coal_rejects(root, self.path, element):
                raise
            return build(etree.tostring(root, encoding="unicode"))


def _remove_limits(model: pin.Model, joints: Sequence[str]) -> None:
    """Set the position limits of ``joints`` to ±inf (their URDF limits read as "no limit")."""
    lower, upper = model.lowerPositionLimit.copy(), model.upperPositionLimit.copy()
    for name in joints:
        if model.existJointName(name):
            joint = model.joints[model.getJointId(name)]
            sl = slice(joint.idx_q, joint.idx_q + joint.nq)
            lower[sl], upper[sl] = -np.inf, np.inf
    model.lowerPositionLimit, model.upperPositionLimit = lower, upper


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


def _resolve_source(source: PathLike | None) -> tuple[Path, str | None, tuple[str, ...]]:
    """The URDF file, its end-effector frame (``None``: the default) and the joints a registry
    entry locks."""
    if source is None:
        return default_urdf(), "ee", ()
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
        return path.resolve(), None, ()
    if path.is_dir():
        raise URDFError(path, "is a folder; give the path of the .urdf file inside it")
    looks_like_path = (
        text.lower().endswith((".urdf", ".xml", ".xacro")) or os.sep in text or "/" in text
    )
    if looks_like_path:
        raise URDFError(path, "no such file; check the path")
    if text.strip().lower() in ("two_link", "paper"):
        return default_urdf(), "ee", ()
    urdf, entry = registry_path(text)
    return urdf, entry.ee_frame if entry.name in ROBOTS else None, entry.locked


def _search_dirs(
    urdf: Path,
    extra: PathLike | Sequence[PathLike | Mapping[str, PathLike]] | Mapping[str, PathLike] | None,
) -> tuple[list[Path], PackageMap]:
    """The folders mesh names are resolved in, and the package map (:mod:`pinarm.arm.packages`):
    what the user gave first, then the URDF's own package and ``ROS_PACKAGE_PATH`` /
    ``AMENT_PREFIX_PATH``, then example-robot-data's share folder."""
    explicit: dict[str, Path] = {}
    given: list[Path] = []
    entries: list[object]
    if extra is None:
        entries = []
    elif isinstance(extra, (str, os.PathLike, Mapping)):
        entries = [extra]
    elif isinstance(extra, (list, tuple)):
        entries = list(extra)
    else:
        raise ConfigurationError(
            "package_dirs must be a folder, a list of folders or a mapping {package: folder}, "
            f"got {type(extra).__name__}"
        )
    for entry in entries:
        if isinstance(entry, Mapping):
            for k, v in entry.items():
                if not isinstance(k, str) or not k:
                    raise ConfigurationError(
                        f"package_dirs: a package name must be a non-empty string, got {k!r}"
                    )
                explicit[k] = _folder(v)
        else:
            given.append(_folder(entry))
    given.extend(explicit.values())
    share = example_robot_data_share()
    system = [*ros_package_path(), *([share] if share is not None else [])]
    dirs = list(dict.fromkeys([*given, *ancestors(urdf.parent), *system]))
    return dirs, PackageMap(urdf.parent, explicit, list(dict.fromkeys(given)), system)


def _xacro_args(args: Mapping[str, object] | None) -> dict[str, str]:
    if args is None:
        return {}
    if not isinstance(args, Mapping):
        raise ConfigurationError(
            f"xacro_args must be a mapping {{name: value}}, got {type(args).__name__}"
        )
    out = {}
    for k, v in args.items():
        if not isinstance(k, str) or not k:
            raise ConfigurationError(f"xacro_args: a name must be a non-empty string, got {k!r}")
        if not isinstance(v, (str, int, float, bool)):
            raise ConfigurationError(
                f"xacro_args: {k!r} must be a string or a number, got {type(v).__name__}"
            )
        out[k] = str(v).lower() if isinstance(v, bool) else str(v)
    return out


def _folder(d: object) -> Path:
    if not isinstance(d, (str, os.PathLike)):
        raise ConfigurationError(f"package_dirs: a folder must be a path, got {type(d).__name__}")
    p = Path(os.fspath(d)).expanduser()
    if not p.is_dir():
        raise ConfigurationError(f"package_dirs: {p} is not a folder")
    return p.resolve()
