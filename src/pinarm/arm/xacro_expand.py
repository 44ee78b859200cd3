"""Expanding a ``.xacro`` file into URDF without ROS (the ``xacro`` package from PyPI).

``load_arm("robot.urdf.xacro", xacro_args={"arm_id": "fr3"})`` runs xacro on the file with those
arguments; ``$(find PKG)`` resolves through pinarm's package map
(:class:`~pinarm.arm.packages.PackageMap`), the same that resolves ``package://`` meshes. xacro is
an optional dependency: ``pip install 'pinarm[xacro]'``.
"""

from __future__ import annotations

import contextlib
from collections.abc import Iterator, Mapping
from pathlib import Path
from typing import Any

from pinarm.arm.packages import PackageMap
from pinarm.errors import PinarmError, URDFError, listing

XACRO_SUFFIX = ".xacro"


def is_xacro(path: Path) -> bool:
    """Whether ``path`` names a xacro file (``robot.xacro``, ``robot.urdf.xacro``)."""
    return path.name.lower().endswith(XACRO_SUFFIX)


def expand_xacro(path: Path, args: Mapping[str, object] | None, packages: PackageMap) -> bytes:
    """The URDF that xacro makes of ``path`` with the arguments ``args``, as UTF-8 XML.

    Raises:
        PinarmError: the ``xacro`` package is not installed (the message names the extra).
        URDFError: xacro cannot expand the file, or a ``$(find PKG)`` names a package that is
            not found.
    """
    try:
        import xacro
        from xacro import substitution_args
    except ImportError as err:
        raise PinarmError(
            f"{path}: reading a .xacro file needs the xacro package: pip install 'pinarm[xacro]'"
        ) from err
    mappings = {str(k): str(v) for k, v in (args or {}).items()}
    with _finding_packages(substitution_args, path, packages):
        try:
            doc = xacro.process_file(str(path), mappings=mappings)
        except URDFError:
            raise
        except Exception as err:  # xacro raises its own and plain exceptions
            raise URDFError(path, f"xacro could not expand the file: {err}") from err
    text: bytes = doc.toxml(encoding="utf-8")
    return text


@contextlib.contextmanager
def _finding_packages(module: Any, path: Path, packages: PackageMap) -> Iterator[None]:
    """Make xacro's ``$(find PKG)`` (and ``${find('PKG')}``) use ``packages`` for the block."""

    def find(package: str) -> str:
        folder = packages.find(package)
        if folder is None:
            searched = listing(packages.searched, 4) or "nowhere"
            raise URDFError(
                path,
                f"$(find {package}): package {package!r} not found (searched {searched}); pass "
                f'package_dirs={{"{package}": folder}} or a folder holding it',
            )
        return str(folder)

    saved = module._eval_find, module._eval_dict.get("find")
    module._eval_find = find
    module._eval_dict["find"] = find
    try:
        yield
    finally:
        module._eval_find, module._eval_dict["find"] = saved
