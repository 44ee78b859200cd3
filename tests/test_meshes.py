"""Mesh paths: ``package://`` and relative names resolve; a missing mesh warns and is skipped."""

from __future__ import annotations

from pathlib import Path

import pytest

import pinarm
from bad_urdfs import mutate
from pinarm import MeshNotFoundWarning

TRIANGLE_STL = """solid triangle
facet normal 0 0 1
  outer loop
    vertex 0 0 0
    vertex 0.1 0 0
    vertex 0 0.1 0
  endloop
endfacet
endsolid triangle
"""


def with_meshes(*filenames: str) -> str:
    """The valid test arm with one visual per mesh filename on link ``l1``, after a box visual."""
    visuals = '<visual><geometry><box size="0.1 0.1 0.1"/></geometry></visual>' + "".join(
        f'<visual><geometry><mesh filename="{f}"/></geometry></visual>' for f in filenames
    )
    return mutate("</inertial>", "</inertial>" + visuals)


def write(path: Path, text: str) -> Path:
    """Write ``text`` to ``path``, creating its folder."""
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(text)
    return path


def mesh_paths(arm: pinarm.Arm) -> list[str]:
    """The mesh files of the arm's visual geometry objects."""
    return [g.meshPath for g in arm.visual_model.geometryObjects if Path(g.meshPath).is_absolute()]


def test_missing_mesh_warns_and_is_skipped(tmp_path: Path) -> None:
    """A missing mesh warns, naming the file and the folders searched; dynamics and other visuals load."""
    urdf = write(tmp_path / "robot" / "arm.urdf", with_meshes("package://nopkg/meshes/gone.stl"))
    with pytest.warns(MeshNotFoundWarning) as record:
        arm = pinarm.load_arm(urdf)
    message = str(record[0].message)
    assert str(urdf) in message
    assert "package://nopkg/meshes/gone.stl" in message
    assert str(urdf.parent) in message  # the folders searched are listed
    assert "package_dirs" in message  # and the fix
    assert arm.nv == 1
    assert arm.visual_model.ngeoms == 1  # the box only


def test_package_mesh_resolves_in_package_dirs(tmp_path: Path) -> None:
    """``package://PKG/REST`` resolves to ``DIR/PKG/REST`` for a folder DIR given in package_dirs."""
    mesh = write(tmp_path / "share" / "mypkg" / "meshes" / "tri.stl", TRIANGLE_STL)
    urdf = write(tmp_path / "robot" / "arm.urdf", with_meshes("package://mypkg/meshes/tri.stl"))
    arm = pinarm.load_arm(urdf, package_dirs=[tmp_path / "share"])
    assert mesh_paths(arm) == [str(mesh.resolve())]


def test_package_mesh_without_package_dirs_warns(tmp_path: Path) -> None:
    """The same ``package://`` mesh without its package_dirs folder is reported missing."""
    write(tmp_path / "share" / "mypkg" / "meshes" / "tri.stl", TRIANGLE_STL)
    urdf = write(tmp_path / "robot" / "arm.urdf", with_meshes("package://mypkg/meshes/tri.stl"))
    with pytest.warns(MeshNotFoundWarning, match="mypkg/meshes/tri.stl"):
        arm = pinarm.load_arm(urdf)
    assert mesh_paths(arm) == []


def test_relative_mesh_next_to_the_urdf_resolves(tmp_path: Path) -> None:
    """A relative mesh filename resolves against the URDF's folder, whatever the working folder."""
    mesh = write(tmp_path / "robot" / "meshes" / "tri.stl", TRIANGLE_STL)
    urdf = write(tmp_path / "robot" / "arm.urdf", with_meshes("meshes/tri.stl"))
    arm = pinarm.load_arm(urdf)
    assert mesh_paths(arm) == [str(mesh.resolve())]


def test_package_dirs_must_be_folders(tmp_path: Path) -> None:
    """A package_dirs entry that is not a folder raises a ConfigurationError naming it."""
    urdf = write(tmp_path / "arm.urdf", with_meshes())
    with pytest.raises(pinarm.ConfigurationError, match="is not a folder") as info:
        pinarm.load_arm(urdf, package_dirs=[tmp_path / "missing"])
    assert str(tmp_path / "missing") in str(info.value)


def test_registry_robot_meshes_resolve() -> None:
    """UR5's ``package://example-robot-data/...`` meshes resolve without package_dirs."""
    arm = pinarm.load_arm("ur5")
    paths = mesh_paths(arm)
    assert paths and all(Path(p).is_file() for p in paths)
