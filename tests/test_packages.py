"""``package://PKG/...`` resolves like ROS tools resolve it: through package.xml names, above the
URDF (bounded), under package_dirs and ROS_PACKAGE_PATH, or an explicit mapping."""

from __future__ import annotations

from pathlib import Path

import pytest

import pinarm
from pinarm.arm.packages import MAX_LEVELS_UP, PackageMap, ancestors
from test_meshes import TRIANGLE_STL, mesh_paths, with_meshes, write

URL = "package://my_robot_description/meshes/tri.stl"


def package(folder: Path, name: str = "my_robot_description") -> Path:
    """A ROS package folder (its name in package.xml differs from the folder's) with a mesh."""
    write(folder / "package.xml", f"<package format='3'><name>{name}</name></package>")
    write(folder / "meshes" / "tri.stl", TRIANGLE_STL)
    return folder / "meshes" / "tri.stl"


def test_the_package_above_the_urdf_is_found_by_its_package_xml(tmp_path: Path) -> None:
    """A URDF in PKG/urdf/ finds PKG's meshes although PKG's folder has another name."""
    mesh = package(tmp_path / "ws" / "src" / "robot-folder")
    urdf = write(tmp_path / "ws" / "src" / "robot-folder" / "urdf" / "arm.urdf", with_meshes(URL))
    assert mesh_paths(pinarm.load_arm(urdf)) == [str(mesh.resolve())]


def test_a_sibling_package_of_the_workspace_is_found(tmp_path: Path) -> None:
    """A URDF in one package refers to another package of the same workspace."""
    package(tmp_path / "src" / "robot_bringup", "robot_bringup")
    mesh = package(tmp_path / "src" / "meshes_pkg")
    urdf = write(tmp_path / "src" / "robot_bringup" / "urdf" / "arm.urdf", with_meshes(URL))
    assert mesh_paths(pinarm.load_arm(urdf)) == [str(mesh.resolve())]


def test_packages_under_package_dirs_and_ros_package_path(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """A package.xml below a package_dirs entry, or below a ROS_PACKAGE_PATH folder, is found."""
    mesh = package(tmp_path / "share" / "deep" / "pkg-v2")
    urdf = write(tmp_path / "elsewhere" / "arm.urdf", with_meshes(URL))
    assert mesh_paths(pinarm.load_arm(urdf, package_dirs=[tmp_path / "share"])) == [
        str(mesh.resolve())
    ]
    monkeypatch.setenv("ROS_PACKAGE_PATH", str(tmp_path / "share"))
    assert mesh_paths(pinarm.load_arm(urdf)) == [str(mesh.resolve())]


def test_an_explicit_mapping_wins(tmp_path: Path) -> None:
    """package_dirs={"PKG": folder} maps PKG to the folder, no package.xml needed."""
    mesh = write(tmp_path / "anywhere" / "meshes" / "tri.stl", TRIANGLE_STL)
    urdf = write(tmp_path / "robot" / "arm.urdf", with_meshes(URL))
    arm = pinarm.load_arm(urdf, package_dirs={"my_robot_description": tmp_path / "anywhere"})
    assert mesh_paths(arm) == [str(mesh.resolve())]


def test_the_search_above_the_urdf_is_bounded(tmp_path: Path) -> None:
    """The search above the URDF stops after MAX_LEVELS_UP parents and never reaches /."""
    deep = tmp_path.joinpath(*[f"d{i}" for i in range(MAX_LEVELS_UP + 3)])
    found = ancestors(deep)
    assert len(found) <= MAX_LEVELS_UP + 1
    assert Path("/") not in found and Path.home() not in found
    package(tmp_path)  # a package far above: not found
    assert PackageMap(deep).find("my_robot_description") is None
