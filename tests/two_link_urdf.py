"""URDF text for a two-link planar arm with arbitrary parameters, for tests.

The arm follows the convention of ``urdf/two_link.urdf``: both links along +x at q = 0, joint axes
along −y (positive angles raise the arm), masses at ``lc1`` and ``lc2`` from the joints, and each
link's inertia ``I`` about its centre of mass around the y axis (the plane's normal).
"""

from __future__ import annotations

from pathlib import Path

from pinarm.analytic import TwoLinkParameters


def _link(name: str, mass: float, lc: float, inertia: float) -> str:
    # A thin rod along x: ixx = 0, iyy = izz = I; this satisfies the triangle inequality.
    return f"""
  <link name="{name}">
    <inertial>
      <origin xyz="{lc!r} 0 0" rpy="0 0 0"/>
      <mass value="{mass!r}"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="{inertia!r}" iyz="0" izz="{inertia!r}"/>
    </inertial>
  </link>"""


def _joint(name: str, parent: str, child: str, x: float) -> str:
    return f"""
  <joint name="{name}" type="revolute">
    <parent link="{parent}"/>
    <child link="{child}"/>
    <origin xyz="{x!r} 0 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-3.141592653589793" upper="3.141592653589793" effort="50" velocity="10"/>
  </joint>"""


def two_link_urdf(p: TwoLinkParameters, name: str = "two_link_test") -> str:
    """The URDF text of the two-link arm with parameters ``p`` (``p.g`` is not part of URDF)."""
    return (
        f'<?xml version="1.0"?>\n<robot name="{name}">\n  <link name="base"/>'
        + _joint("joint1", "base", "link1", 0.0)
        + _link("link1", p.m1, p.c1, p.I1)
        + _joint("joint2", "link1", "link2", p.l1)
        + _link("link2", p.m2, p.c2, p.I2)
        + "\n</robot>\n"
    )


def write_two_link_urdf(folder: Path, p: TwoLinkParameters) -> Path:
    """Write :func:`two_link_urdf` to ``folder/two_link_test.urdf`` and return the path."""
    path = folder / "two_link_test.urdf"
    path.write_text(two_link_urdf(p))
    return path
