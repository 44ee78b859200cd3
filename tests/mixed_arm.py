"""A hand-written arm with every joint type pinarm models: revolute, continuous, prismatic, fixed
and mimic.

``shoulder`` (revolute about z, ±2 rad) turns ``upper``; ``elbow`` (continuous about y) turns
``fore``; ``slide`` (prismatic along x, 0 … 0.2 m) moves ``tool``; ``tip`` is fixed to ``tool``;
``twin_slide`` (prismatic along z) moves ``twin`` by half of ``slide`` (a mimic joint, like a
gripper's second finger). nq = 4 (the continuous joint is a (cos θ, sin θ) pair), nv = 3. Each
moving link carries a box visual, so an animation draws it.
"""

from __future__ import annotations

from pathlib import Path

LINK = """  <link name="{name}">
    <inertial><origin xyz="{com}"/><mass value="{mass}"/>
      <inertia ixx="{i}" ixy="0" ixz="0" iyy="{i}" iyz="0" izz="{i}"/></inertial>
    <visual><origin xyz="{com}"/><geometry><box size="0.05 0.05 0.05"/></geometry></visual>
  </link>
"""

MIXED_ARM = (
    '<?xml version="1.0"?>\n<robot name="mixed">\n  <link name="base"/>\n'
    + LINK.format(name="upper", com="0 0 0.15", mass=1.0, i=0.01)
    + LINK.format(name="fore", com="0.15 0 0", mass=0.6, i=0.005)
    + LINK.format(name="tool", com="0.05 0 0", mass=0.3, i=0.001)
    + LINK.format(name="twin", com="0 0 0.02", mass=0.2, i=0.001)
    + '  <link name="tip"/>\n'
    + """  <joint name="shoulder" type="revolute">
    <parent link="base"/><child link="upper"/><axis xyz="0 0 1"/>
    <limit lower="-2" upper="2" effort="30" velocity="3"/>
    <dynamics damping="0.1" friction="0.05"/>
  </joint>
  <joint name="elbow" type="continuous">
    <parent link="upper"/><child link="fore"/><origin xyz="0 0 0.3"/><axis xyz="0 1 0"/>
    <limit effort="20" velocity="3"/>
  </joint>
  <joint name="slide" type="prismatic">
    <parent link="fore"/><child link="tool"/><origin xyz="0.3 0 0"/><axis xyz="1 0 0"/>
    <limit lower="0" upper="0.2" effort="50" velocity="0.5"/>
    <dynamics damping="2.0"/>
  </joint>
  <joint name="twin_slide" type="prismatic">
    <parent link="fore"/><child link="twin"/><origin xyz="0.2 0 0"/><axis xyz="0 0 1"/>
    <limit lower="0" upper="0.1" effort="50" velocity="0.5"/>
    <mimic joint="slide" multiplier="0.5" offset="0"/>
  </joint>
  <joint name="tip_weld" type="fixed">
    <parent link="tool"/><child link="tip"/><origin xyz="0.1 0 0"/>
  </joint>
</robot>
"""
)


def write_mixed_arm(folder: Path) -> Path:
    """Write :data:`MIXED_ARM` to ``folder/mixed.urdf`` and return the path."""
    path = folder / "mixed.urdf"
    path.write_text(MIXED_ARM)
    return path
