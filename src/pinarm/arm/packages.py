"""Finding ROS packages like ROS tools do, without ROS: ``package://PKG/...`` and ``$(find PKG)``.

A package is a folder holding a ``package.xml`` whose ``<name>`` is the package's name.
:class:`PackageMap` finds PKG, in this order:

1. an explicit mapping, ``package_dirs={"PKG": folder}``;
2. a package folder above the URDF: its folder and up to :data:`MAX_LEVELS_UP` parents, never
   past the user's home folder or the file system's root;
3. under each search folder (``package_dirs`` entries, then ``ROS_PACKAGE_PATH``, then
   example-robot-data's share folder, then the folder holding the URDF's own package, as in a
   ROS workspace), down to :data:`MAX_DEPTH` levels: a folder with a matching ``package.xml``,
   or else a folder named PKG (how example-robot-data lays out its packages).
"""

from __future__ import annotations

import os
import re
from collections.abc import Iterator, Mapping, Sequence
from pathlib import Path

MAX_LEVELS_UP = 6
"""How many parents of the URDF's folder are searched for the package that holds it."""

MAX_DEPTH = 3
"""How deep below a search folder a ``package.xml`` is looked for."""

_NAME = re.compile(rb"<name>\s*([^<\s]+)\s*</name>")


def package_name(folder: Path) -> str | None:
    """The ``<name>`` in ``folder/package.xml``, or ``None``."""
    try:
        head = (folder / "package.xml").read_bytes()[:65536]
    except OSError:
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


class PackageMap:
    """Where each ROS package lives (see the module's docstring for the search order).

    Args:
        urdf_folder: the folder of the URDF (or xacro) file, or ``None``.
        explicit: package name → folder, from ``package_dirs={"PKG": folder}``.
        roots: folders to search below, in order.
    """

    def __init__(
        self,
        urdf_folder: Path | None,
        explicit: Mapping[str, Path] | None = None,
        roots: Sequence[Path] = (),
    ) -> None:
        self.explicit = {k: Path(v) for k, v in (explicit or {}).items()}
        self.above = ancestors(urdf_folder) if urdf_folder is not None else []
        # the folder holding the URDF's own package is a workspace: its sibling packages count
        workspaces = [d.parent for d in self.above if package_name(d) is not None][:1]
        self.roots = list(dict.fromkeys([*(Path(r) for r in roots), *workspaces]))
        self._found: dict[str, Path | None] = {}

    @property
    def searched(self) -> list[Path]:
        """The folders searched, for messages."""
        return list(dict.fromkeys([*self.explicit.values(), *self.above, *self.roots]))

    def find(self, package: str) -> Path | None:
        """The folder of ``package``, or ``None``."""
        if package not in self._found:
            self._found[package] = self._search(package)
        return self._found[package]

    def resolve(self, url: str) -> Path | None:
        """The file a ``package://PKG/REST`` URL names, or ``None`` when it does not exist."""
        package, _, rest = url[len("package://") :].partition("/")
        folder = self.find(package)
        if folder is not None and (folder / rest).is_file():
            return (folder / rest).resolve()
        for d in [*self.above, *self.roots]:  # older layouts: DIR/PKG/REST, or DIR named PKG
            for candidate in (d / package / rest, d / rest if d.name == package else None):
                if candidate is not None and candidate.is_file():
                    return candidate.resolve()
        return None

    def _search(self, package: str) -> Path | None:
        if package in self.explicit:
            return self.explicit[package]
        for d in self.above:
            if package_name(d) == package:
                return d
        for root in self.roots:
            named = None
            for d in _walk(root, MAX_DEPTH):
                if package_name(d) == package:
                    return d
                if named is None and d.name == package:
                    named = d
            if named is not None:
                return named
        return None


def _walk(root: Path, depth: int) -> Iterator[Path]:
    """``root`` and its sub-folders down to ``depth`` levels, breadth first, hidden ones skipped."""
    level = [root]
    for _ in range(depth + 1):
        following: list[Path] = []
        for d in level:
            yield d
            try:
                following.extend(
                    sorted(c for c in d.iterdir() if c.is_dir() and not c.name.startswith("."))
                )
            except OSError:
                continue
        level = following


def ros_package_path() -> list[Path]:
    """The folders of ``ROS_PACKAGE_PATH`` that exist."""
    raw = os.environ.get("ROS_PACKAGE_PATH", "")
    return [Path(p).expanduser() for p in raw.split(os.pathsep) if p and Path(p).is_dir()]
