"""A ``.xacro`` file loads without ROS, its arguments applied and ``$(find PKG)`` resolved."""

from __future__ import annotations

import sys
from pathlib import Path

import pytest

import pinarm
from test_meshes import TRIANGLE_STL, mesh_paths, write

XACRO = """<?xml version="1.0"?>
<robot name="probe" xmlns:xacro="http://www.ros.org/wiki/xacro">
  <xacro:arg name="mass" default="1"/>
  <xacro:include filename="$(find probe_description)/urdf/parts.xacro"/>
  <link name="base"/>
  <joint name="j1" type="revolute">
    <parent link="base"/><child link="l1"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="10" velocity="1"/>
  </joint>
  <xacro:heavy_link name="l1" mass="$(arg mass)"/>
</robot>
"""

PARTS = """<?xml version="1.0"?>
<robot xmlns:xacro="http://www.ros.org/wiki/xacro">
  <xacro:macro name="heavy_link" params="name mass">
    <link name="${name}">
      <inertial><origin xyz="0.5 0 0"/><mass value="${mass}"/>
        <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>
      <visual><geometry><mesh filename="package://probe_description/meshes/tri.stl"/></geometry>
      </visual>
    </link>
  </xacro:macro>
</robot>
"""


@pytest.fixture
def xacro_file(tmp_path: Path) -> Path:
    """probe_description/{package.xml, urdf/probe.urdf.xacro, urdf/parts.xacro, meshes/tri.stl}."""
    pkg = tmp_path / "src" / "probe_description"
    write(pkg / "package.xml", "<package><name>probe_description</name></package>")
    write(pkg / "urdf" / "parts.xacro", PARTS)
    write(pkg / "meshes" / "tri.stl", TRIANGLE_STL)
    return write(pkg / "urdf" / "probe.urdf.xacro", XACRO)


def test_xacro_loads_with_its_arguments_and_find(xacro_file: Path) -> None:
    """The xacro expands (include via $(find), macro, arg), its mesh resolves, mass = the arg."""
    pytest.importorskip("xacro")
    arm = pinarm.load_arm(xacro_file, xacro_args={"mass": 2.5})
    assert arm.joint_names == ("j1",)
    assert arm.link_masses["l1"] == 2.5
    assert mesh_paths(arm) == [str((xacro_file.parents[1] / "meshes" / "tri.stl").resolve())]
    plain = pinarm.load_arm(xacro_file)
    assert plain.link_masses["l1"] == 1.0


def test_find_of_an_unknown_package_says_how_to_map_it(tmp_path: Path) -> None:
    """$(find nope) is a URDFError naming the package and package_dirs={...}."""
    pytest.importorskip("xacro")
    path = write(tmp_path / "a.xacro", XACRO.replace("probe_description)", "nope)"))
    with pytest.raises(pinarm.URDFError, match=r"\$\(find nope\): package 'nope' not found"):
        pinarm.load_arm(path)


def test_an_explicit_package_mapping_serves_find(xacro_file: Path, tmp_path: Path) -> None:
    """package_dirs={"probe_description": folder} also resolves $(find ...)."""
    pytest.importorskip("xacro")
    moved = write(tmp_path / "else" / "robot.xacro", xacro_file.read_text())
    arm = pinarm.load_arm(moved, package_dirs={"probe_description": xacro_file.parents[1]})
    assert arm.nv == 1


def test_without_xacro_the_error_names_the_extra(
    xacro_file: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """No xacro installed: trust_xacro=True is a PinarmError saying pip install 'pinarm[xacro]';
    the safe evaluator (the default) needs no xacro package."""
    monkeypatch.setitem(sys.modules, "xacro", None)
    with pytest.raises(pinarm.PinarmError, match=r"pip install 'pinarm\[xacro\]'"):
        pinarm.load_arm(xacro_file, trust_xacro=True)
    assert pinarm.load_arm(xacro_file).nv == 1
