"""Hostile URDFs made at test time: deep chains, reserved names, huge numbers, hostile names."""

from __future__ import annotations

INERTIAL = (
    '<inertial><origin xyz="0.05 0 0"/><mass value="{mass}"/>'
    '<inertia ixx="1e-4" ixy="0" ixz="0" iyy="1e-4" iyz="0" izz="1e-4"/></inertial>'
)


def chain(n_links: int, movable: int | None = None, mass: float = 0.1) -> str:
    """A serial chain of ``n_links`` links: the first ``movable`` joints revolute (default all),
    the rest fixed. 5,000 links make a 520 kB file that overflowed Pinocchio's C stack."""
    movable = n_links - 1 if movable is None else movable
    parts = ['<robot name="chain">', '<link name="l0"/>']
    for i in range(1, n_links):
        parts.append(f'<link name="l{i}">{INERTIAL.format(mass=mass)}</link>')
        kind = "revolute" if i <= movable else "fixed"
        limit = '<limit lower="-1" upper="1" effort="1" velocity="1"/>' if i <= movable else ""
        parts.append(
            f'<joint name="j{i}" type="{kind}"><parent link="l{i - 1}"/><child link="l{i}"/>'
            f'<origin xyz="0.1 0 0"/><axis xyz="0 0 1"/>{limit}</joint>'
        )
    parts.append("</robot>")
    return "\n".join(parts)


def tool_arm(
    *,
    base: str = "base",
    link: str = "link1",
    joint: str = "joint1",
    tool: str = "tool",
    tool_joint: str = "tool_joint",
    tool_mass: str = "2",
    origin: str = "1 0 0",
) -> str:
    """One revolute link of 0.5 kg and a 2 kg tool fixed at its tip; every name replaceable.
    The names are inserted as they are (callers escape them for XML where needed)."""
    return f"""<robot name="tool_arm">
  <link name="{base}"/>
  <link name="{link}">{INERTIAL.format(mass=0.5)}</link>
  <link name="{tool}"><inertial><mass value="{tool_mass}"/>
    <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <joint name="{joint}" type="revolute"><parent link="{base}"/><child link="{link}"/>
    <axis xyz="0 -1 0"/><limit lower="-3" upper="3" effort="5" velocity="1"/></joint>
  <joint name="{tool_joint}" type="fixed"><parent link="{link}"/><child link="{tool}"/>
    <origin xyz="{origin}"/></joint>
</robot>"""
