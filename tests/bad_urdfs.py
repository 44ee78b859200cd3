"""Broken URDF files for the error tests: a small valid arm and one mutation of it per failure.

Each :class:`BadURDF` says which element the error message must name and a fragment of the fix
it must suggest.
"""

from __future__ import annotations

from typing import NamedTuple

VALID = """<?xml version="1.0"?>
<robot name="probe">
  <link name="base"/>
  <joint name="j1" type="revolute">
    <parent link="base"/>
    <child link="l1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="10" velocity="1"/>
  </joint>
  <link name="l1">
    <inertial>
      <origin xyz="0.5 0 0"/>
      <mass value="1"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/>
    </inertial>
  </link>
</robot>
"""
"""One revolute joint ``j1`` from ``base`` to ``l1``, 1 kg off the axis: loads."""

LIMIT = '<limit lower="-1" upper="1" effort="10" velocity="1"/>'
INERTIA = 'ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"'
END = "</robot>"


class BadURDF(NamedTuple):
    """A broken URDF text, the element its error names (or ``None``) and a fragment of the fix."""

    id: str
    text: str
    element: str | None
    fix: str


def mutate(old: str, new: str, text: str = VALID) -> str:
    """``text`` with ``old`` (which must occur) replaced by ``new``."""
    assert old in text, old
    return text.replace(old, new)


def extra(xml: str) -> str:
    """The valid arm with ``xml`` added before ``</robot>``."""
    return mutate(END, xml + END)


def fixed(name: str, parent: str, child: str) -> str:
    """A fixed joint's XML."""
    return f'<joint name="{name}" type="fixed"><parent link="{parent}"/><child link="{child}"/></joint>'


def _bomb() -> str:
    entities = ['<!ENTITY lol0 "lol">'] + [
        f'<!ENTITY lol{i} "{f"&lol{i - 1};" * 10}">' for i in range(1, 10)
    ]
    return f'<?xml version="1.0"?>\n<!DOCTYPE robot [{"".join(entities)}]>\n<robot name="&lol9;"/>'


LINK_J1, JOINT_J1 = "link 'l1'", "joint 'j1'"

BAD_URDFS: list[BadURDF] = [
    BadURDF("not_xml", "this is not XML", None, "fix the XML syntax"),
    BadURDF("truncated", VALID[: len(VALID) // 2], None, "fix the XML syntax"),
    BadURDF("empty_file", "", None, "fix the XML syntax"),
    BadURDF("wrong_root", "<model name='x'><link name='a'/></model>", None, "expected <robot"),
    BadURDF("no_robot_name", mutate('<robot name="probe">', "<robot>"), None, 'add name="..."'),
    BadURDF(
        "duplicate_link",
        mutate('<link name="base"/>', '<link name="base"/><link name="base"/>'),
        "link 'base'",
        "must be unique",
    ),
    BadURDF(
        "duplicate_joint",
        extra(fixed("j1", "l1", "l2") + '<link name="l2"/>'),
        JOINT_J1,
        "must be unique",
    ),
    BadURDF(
        "unknown_parent",
        mutate('<parent link="base"/>', '<parent link="bsae"/>'),
        JOINT_J1,
        '<link name="bsae">',
    ),
    BadURDF(
        "unknown_child",
        mutate('<child link="l1"/>', '<child link="l9"/>'),
        JOINT_J1,
        '<link name="l9">',
    ),
    BadURDF("two_parents", extra(fixed("j2", "base", "l1")), "joint 'j2'", "must be a tree"),
    BadURDF("two_roots", extra('<link name="stray"/>'), None, "exactly one root link"),
    BadURDF(
        "cycle",
        extra('<link name="a"/><link name="b"/>' + fixed("ja", "a", "b") + fixed("jb", "b", "a")),
        "link 'a'",
        "must be a tree",
    ),
    BadURDF("floating_joint", mutate('type="revolute"', 'type="floating"'), JOINT_J1, "fixed-base"),
    BadURDF("planar_joint", mutate('type="revolute"', 'type="planar"'), JOINT_J1, "fixed-base"),
    BadURDF(
        "unknown_joint_type", mutate('type="revolute"', 'type="hinge"'), JOINT_J1, "use one of"
    ),
    BadURDF("no_movable_joint", mutate('type="revolute"', 'type="fixed"'), None, "at least one"),
    BadURDF(
        "negative_mass",
        mutate('<mass value="1"/>', '<mass value="-1"/>'),
        LINK_J1,
        "must be >= 0 kg",
    ),
    BadURDF(
        "mass_not_a_number",
        mutate('<mass value="1"/>', '<mass value="heavy"/>'),
        LINK_J1,
        "not a number",
    ),
    BadURDF(
        "inertia_not_psd",
        mutate('ixx="0.01"', 'ixx="-0.01"'),
        LINK_J1,
        "check the signs",
    ),
    BadURDF(
        "inertia_triangle_inequality",
        mutate(INERTIA, 'ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.01"'),
        LINK_J1,
        "recompute the inertia tensor",
    ),
    BadURDF(
        "inertia_attribute_missing",
        mutate('ixx="0.01" ', ""),
        LINK_J1,
        'add ixx="..."',
    ),
    BadURDF("inertial_without_mass", mutate('<mass value="1"/>', ""), LINK_J1, "<mass"),
    BadURDF(
        "massless_subtree",
        mutate('<mass value="1"/>', '<mass value="0"/>'),
        JOINT_J1,
        "give a link downstream of the joint a positive mass",
    ),
    BadURDF(
        "mass_on_the_axis",
        mutate('<origin xyz="0.5 0 0"/>', "").replace(INERTIA, INERTIA.replace("0.01", "0")),
        JOINT_J1,
        "rotational inertia or move their masses off the axis",
    ),
    BadURDF("revolute_without_limit", mutate(LIMIT, ""), JOINT_J1, "<limit lower="),
    BadURDF(
        "limit_without_effort",
        mutate(' effort="10"', ""),
        JOINT_J1,
        'add effort="..."',
    ),
    BadURDF(
        "nan_in_origin",
        mutate('xyz="0 0 0" rpy', 'xyz="0 nan 0" rpy'),
        JOINT_J1,
        "3 finite numbers",
    ),
    BadURDF(
        "nan_in_inertial_origin",
        mutate('<origin xyz="0.5 0 0"/>', '<origin xyz="0.5 nan 0"/>'),
        LINK_J1,
        "3 finite numbers",
    ),
    BadURDF(
        "zero_axis", mutate('<axis xyz="0 0 1"/>', '<axis xyz="0 0 0"/>'), JOINT_J1, "unit axis"
    ),
    BadURDF(
        "bad_visual_shape",
        mutate(
            "</inertial>",
            '</inertial><visual><geometry><cylinder radius="abc" length="1"/></geometry></visual>',
        ),
        LINK_J1,
        "must be a finite number",
    ),
    BadURDF(
        "empty_geometry",
        mutate("</inertial>", "</inertial><collision><geometry/></collision>"),
        LINK_J1,
        "remove the <collision>",
    ),
    BadURDF(
        "bad_damping",
        mutate("<axis", '<dynamics damping="x"/><axis'),
        JOINT_J1,
        "must be a finite number",
    ),
    BadURDF(
        "mimic_unknown_joint",
        mutate("<axis", '<mimic joint="j7"/><axis'),
        JOINT_J1,
        "name an existing joint",
    ),
    BadURDF(
        "external_entity",
        mutate(
            '<robot name="probe">',
            '<!DOCTYPE robot [<!ENTITY x SYSTEM "file:///etc/passwd">]>\n<robot name="&x;">',
        ),
        None,
        "Remove the <!DOCTYPE",
    ),
    BadURDF("entity_expansion_bomb", _bomb(), None, "Remove the <!DOCTYPE"),
    BadURDF(
        "parameter_entity",
        '<?xml version="1.0"?>\n<!DOCTYPE robot [<!ENTITY % ext SYSTEM "file:///etc/passwd"> '
        '%ext;]>\n<robot name="x"/>',
        None,
        "Remove the <!DOCTYPE",
    ),
]
