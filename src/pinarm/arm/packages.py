"""Finding ROS packages like ROS tools do, without ROS: ``package://PKG/...`` and ``$(find PKG)``.

A package is a folder holding a ``package.xml`` whose ``<name>`` is the package's name.
:class:`PackageMap` finds PKG, in this order (what the user gave always comes first):

1. an explicit mapping, ``package_dirs={"PKG": folder}`` (``--package-dir PKG=DIR``);
2. under each folder the user gave (``package_dirs=[...]``, ``--package-dir DIR``);
3. a package folder above the URDF: its folder and up to :data:`MAX_LEVELS_UP` parents, never
   past the user's home folder or the file system's root;
4. under each system folder: ``ROS_PACKAGE_PATH``'s entries, ``AMENT_PREFIX_PATH``'s
   ``PREFIX/share`` (ROS 2), example-robot-data's share folder, then the folder holding the
   URDF's own package (as in a ROS workspace).

Under a folder the search goes down :data:`MAX_DEPTH` levels and visits at most
:data:`MAX_FOLDERS` folders, never the same real folder twice (a symbolic link to a parent is not
a way round); it takes a folder with a matching ``package.xml``, or else a folder named PKG (how
example-robot-data lays out its packages). Only a regular ``package.xml`` of at most
:data:`MAX_PACKAGE_XML` bytes is read (a FIFO or ``/dev/zero`` planted there is skipped). A
``package://PKG/REST`` path never leaves PKG's folder (``..`` or a symbolic link out of it does
not resolve).
"""

from __future__ import annotations

import os
import re
from collections.abc import Iterator, Mapping, Sequence
from pathlib import Path

from pinarm.arm.guard import read_regular
from pinarm.errors import URDFError

MAX_LEVELS_UP = 6
"""How many parents of the URDF's folder are searched for the package that holds it."""

MAX_DEPTH = 3
"""How deep below a search folder a ``package.xml`` is looked for."""

MAX_FOLDERS = 5000
"""The most folders visited below one search folder."""

MAX_PACKAGE_XML = 1 << 20
"""The largest ``package.xml`` read [bytes]."""

_NAME = re.compile(rb"<name>\s*([^<\s]+)\s*</name>")


def package_name(folder: Path) -> str | None:
    """The ``<name>`` in ``folder/package.xml``, or ``None`` (none, not a regular file, too
    large or unreadable)."""
    xml = folder / "package.xml"
    try:
        if not xml.is_file():
            return None
        head = read_regular(xml, MAX_PACKAGE_XML, "package.xml")
    except (URDFError, OSError):
        return None
    match = _NAME.search(head)
    return match.group(1).decode(errors="replace") if match else None


def ancestors(folder: Path) -> list[Path]:
    """``folder`` and up to :data:`MAX_LEVELS_UP` parents, stopping before the user's home folder
    and the file system's root."""
    home = Path.home().resolve()
    out: list[Path] = []
    for level, d in enumerate([folder, *folder.parents]):
        if level > MAX_LEVELS_UP or d == home or d.parent == d:
            break
        out.append(d)
    return out


def inside(path: Path, folder: Path) -> bool:
    """Whether ``path`` (resolved: ``..`` and symbolic links followed) lies in ``folder``."""
    try:
        return path.resolve().is_relative_to(folder.resolve())
    except (OSError, RuntimeError, ValueError):
        return False


class PackageMap:
    """Where each ROS package lives (see the module's docstring for the search order).

    Args:
        urdf_folder: the folder of the URDF (or xacro) file, or ``None``.
        explicit: package name → folder, from ``package_dirs={"PKG": folder}``.
        roots: folders the user gave, searched below, in order.
        system: the system's folders (``ROS_PACKAGE_PATH`` …), searched after the URDF's own
            package.
    """

    def __init__(
        self,
        urdf_folder: Path | None,
        explicit: Mapping[str, Path] | None = None,
        roots: Sequence[Path] = (),
        system: Sequence[Path] = (),
    ) -> None:
        self.explicit = {k: Path(v) for k, v in (explicit or {}).items()}
        self.above = ancestors(urdf_folder) if urdf_folder is not None else []
        # the folder holding the URDF's own package is a workspace: its sibling packages count
        workspaces = [d.parent for d in self.above if package_name(d) is not None][:1]
        self.roots = list(dict.fromkeys(Path(r) for r in roots))
        self.system = list(dict.fromkeys([*(Path(r) for r in system), *workspaces]))
        self._found: dict[str, Path | None] = {}

    @property
    def searched(self) -> list[Path]:
        """The folders searched, in order, for messages."""
        return list(
            dict.fromkeys([*self.explicit.values(), *self.roots, *self.above, *self.system])
        )

    def find(self, package: str) -> Path | None:
        """The folder of ``package``, or ``None``."""
        if package not in self._found:
            self._found[package] = self._search(package)
        return self._found[package]

    def resolve(self, url: str) -> Path | None:
        """The file a ``package://PKG/REST`` URL names, or ``None`` when it does not exist or
        would lie outside PKG's folder."""
        package, _, rest = url[len("package://") :].partition("/")
        if not package or package in (".", ".."):
            return None
        folder = self.find(package)
        if folder is not None:
            candidate = folder / rest
            if candidate.is_file() and inside(candidate, folder):
                return candidate.resolve()
        for d in [*self.roots, *self.above, *self.system]:  # older layouts: DIR/PKG, DIR named PKG
            for base in (d / package, d if d.name == package else None):
                if base is not None and (base / rest).is_file() and inside(base / rest, base):
                    return (base / rest).resolve()
        return None

    def _search(self, package: str) -> Path | None:
        if package in self.explicit:
            return self.explicit[package]
        found = _search_under(self.roots, package)
        if found is not None:
            return found
        for d in self.above:
            if package_name(d) == package:
                return d
        return _search_under(self.system, package)


def _search_under(roots: Sequence[Path], package: str) -> Path | None:
    for root in roots:
        named = None
        for d in walk(root, MAX_DEPTH):
            if package_name(d) == package:
                return d
            if named is None and d.name == package:
                named = d
        if named is not None:
            return named
    return None


def walk(root: Path, depth: int, max_folders: int = MAX_FOLDERS) -> Iterator[Path]:
    """``root`` and its sub-folders down to ``depth`` levels, breadth first, hidden ones skipped,
    each real folder once (symbolic-link cycles end), at most ``max_folders`` of them."""
    seen: set[tuple[int, int]] = set()
    level = [root]
    visited = 0
    for _ in range(depth + 1):
        following: list[Path] = []
        for d in level:
            try:
                info = d.stat()
            except OSError:
                continue
            key = (info.st_dev, info.st_ino)
            if key in seen:
                continue
            seen.add(key)
            visited += 1
            if visited > max_folders:
                return
            yield d
            try:
                following.extend(
                    sorted(c for c in d.iterdir() if not c.name.startswith(".") and c.is_dir())
                )
            except OSError:
                continue
        level = following


def ros_package_path() -> list[Path]:
    """The folders of ``ROS_PACKAGE_PATH`` that exist, then ``PREFIX/share`` for each prefix of
    ``AMENT_PREFIX_PATH`` (ROS 2) that exists."""
    out = []
    for raw, tail in (("ROS_PACKAGE_PATH", ""), ("AMENT_PREFIX_PATH", "share")):
        for p in os.environ.get(raw, "").split(os.pathsep):
            if p:
                folder = Path(p).expanduser() / tail
                if folder.is_dir():
                    out.append(folder)
    return out
