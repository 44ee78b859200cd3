"""xacro files that use each feature robot descriptions use, and a canonical form of a URDF, for
comparing pinarm's safe expansion with the xacro package's (the independent truth)."""

from __future__ import annotations

from pathlib import Path

from lxml import etree

HEAD = '<?xml version="1.0"?>\n<robot name="{name}" xmlns:xacro="http://www.ros.org/wiki/xacro">\n'

LINK = """
  <xacro:macro name="box_link" params="name mass:=1.0 size:='0.1 0.1 0.1' *origin">
    <link name="${name}">
      <inertial><xacro:insert_block name="origin"/><mass value="${mass}"/>
        <inertia ixx="${mass/12*(0.01+0.01)}" ixy="0" ixz="0" iyy="${mass/12*0.02}" iyz="0"
                 izz="${mass/12*0.02}"/></inertial>
      <visual><geometry><box size="${size}"/></geometry></visual>
    </link>
  </xacro:macro>
"""

FEATURES: dict[str, str] = {
    "properties_and_math": """
  <xacro:property name="L" value="0.4"/>
  <xacro:property name="half" value="${L/2}"/>
  <xacro:property name="lazy" value="${later * 2}"/>
  <xacro:property name="later" value="3"/>
  <link name="base"/>
  <link name="l1"><inertial><origin xyz="${half} 0 ${-L/4}" rpy="0 ${pi/2} ${radians(90)}"/>
    <mass value="${lazy}"/><inertia ixx="${sqrt(2)*1e-3}" ixy="0" ixz="0" iyy="${math.pow(0.1, 2)}"
    iyz="0" izz="${fabs(-0.01) + max(0.001, 0.002)}"/></inertial></link>
  <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/><axis xyz="0 0 1"/>
    <limit lower="${-pi}" upper="${pi}" effort="${int(10.7)}" velocity="${round(1.26, 1)}"/></joint>
""",
    "macros_blocks_defaults": LINK
    + """
  <xacro:macro name="rev" params="parent child *axis lo:=-1 hi:=1">
    <joint name="${parent}_${child}" type="revolute"><parent link="${parent}"/>
      <child link="${child}"/><xacro:insert_block name="axis"/>
      <limit lower="${lo}" upper="${hi}" effort="5" velocity="1"/></joint>
  </xacro:macro>
  <link name="base"/>
  <xacro:box_link name="a" mass="2"><origin xyz="0.1 0 0"/></xacro:box_link>
  <xacro:box_link name="b" size="0.2 0.1 0.1"><origin xyz="0 0 0.1"/></xacro:box_link>
  <xacro:rev parent="base" child="a" hi="2"><axis xyz="0 0 1"/></xacro:rev>
  <xacro:rev parent="a" child="b"><axis xyz="0 1 0"/></xacro:rev>
""",
    "conditionals_and_args": """
  <xacro:arg name="with_tool" default="true"/>
  <xacro:arg name="prefix" default="arm_"/>
  <xacro:property name="n" value="2"/>
  <link name="$(arg prefix)base"/>
  <link name="$(arg prefix)l1"><inertial><mass value="1"/>
    <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <joint name="$(arg prefix)j1" type="${'revolute' if n == 2 else 'prismatic'}">
    <parent link="$(arg prefix)base"/><child link="$(arg prefix)l1"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="5" velocity="1"/></joint>
  <xacro:if value="$(arg with_tool)">
    <link name="$(arg prefix)tool"><inertial><mass value="0.5"/>
      <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.001"/></inertial></link>
    <joint name="$(arg prefix)tool_joint" type="fixed"><parent link="$(arg prefix)l1"/>
      <child link="$(arg prefix)tool"/></joint>
  </xacro:if>
  <xacro:unless value="${n > 1 and not False}"><link name="never"/></xacro:unless>
  <xacro:if value="${n in [1, 2, 3]}"><link name="in_list"/>
    <joint name="jl" type="fixed"><parent link="$(arg prefix)base"/><child link="in_list"/></joint>
  </xacro:if>
""",
    "recursion_and_scopes": """
  <xacro:macro name="chain" params="i n parent">
    <xacro:if value="${i &lt;= n}">
      <xacro:property name="mass_here" value="${1.0 / i}"/>
      <link name="l${i}"><inertial><origin xyz="0.1 0 0"/><mass value="${mass_here}"/>
        <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
      <joint name="j${i}" type="revolute"><parent link="${parent}"/><child link="l${i}"/>
        <origin xyz="0.2 0 0"/><axis xyz="0 0 1"/>
        <limit lower="-1" upper="1" effort="5" velocity="1"/></joint>
      <xacro:chain i="${i+1}" n="${n}" parent="l${i}"/>
    </xacro:if>
  </xacro:macro>
  <xacro:property name="depth" value="4"/>
  <link name="base"/>
  <xacro:chain i="1" n="${depth}" parent="base"/>
""",
    "element_attribute_call_forward": """
  <xacro:property name="kind" value="link"/>
  <xacro:property name="shared" value="0.3"/>
  <xacro:macro name="mk" params="name shared:=^">
    <xacro:element xacro:name="${kind}" name="${name}">
      <inertial><mass value="${shared}"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0"
        izz="0.01"/></inertial></xacro:element>
  </xacro:macro>
  <link name="base"/>
  <xacro:call macro="mk" name="l1"/>
  <xacro:mk name="l2" shared="0.7"/>
  <joint name="j1" type="revolute"><xacro:attribute name="type" value="continuous"/>
    <parent link="base"/><child link="l1"/><axis xyz="0 0 1"/></joint>
  <joint name="j2" type="fixed"><parent link="l1"/><child link="l2"/></joint>
""",
    "block_property_strings_escape": """
  <xacro:property name="inertia_block">
    <inertia ixx="0.02" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.02"/>
  </xacro:property>
  <xacro:property name="color" value="'0 0 1 1'"/>
  <xacro:property name="label" value="${'arm' + '_' + str(2)}"/>
  <link name="base"/>
  <link name="${label}"><inertial><mass value="${len('abcd')}"/>
    <xacro:insert_block name="inertia_block"/></inertial>
    <visual><geometry><sphere radius="0.1"/></geometry>
      <material name="m"><color rgba="${color}"/></material></visual></link>
  <joint name="j" type="fixed"><parent link="base"/><child link="${label}"/></joint>
  <gazebo reference="base"><plugin filename="$${not_expanded}">text ${1+1} x</plugin></gazebo>
""",
}
"""Name → the body of a xacro file (after :data:`HEAD`, before ``</robot>``)."""

PARTS = """<?xml version="1.0"?>
<robot xmlns:xacro="http://www.ros.org/wiki/xacro">
  <xacro:property name="part_mass" value="${load_yaml('cfg.yaml')['mass']}"/>
  <xacro:property name="cfg" value="${xacro.load_yaml('cfg.yaml')}"/>
  <xacro:macro name="part" params="name">
    <link name="${name}"><inertial><mass value="${part_mass}"/>
      <inertia ixx="${cfg.inertia.ixx}" ixy="0" ixz="0" iyy="${cfg['inertia']['iyy']}" iyz="0"
               izz="0.01"/></inertial></link>
  </xacro:macro>
</robot>
"""

YAML = "mass: 1.5\ninertia:\n  ixx: 0.011\n  iyy: 0.012\nangle: !degrees 90\n"

WITH_INCLUDES = """
  <xacro:include filename="parts.xacro"/>
  <xacro:include filename="$(find incl_pkg)/urdf/parts.xacro" ns="other"/>
  <link name="base"/>
  <xacro:part name="p1"/>
  <xacro:other.part name="p2"/>
  <joint name="j1" type="revolute"><parent link="base"/><child link="p1"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="5" velocity="1"/></joint>
  <joint name="j2" type="fixed"><parent link="p1"/><child link="p2"/>
    <origin rpy="0 0 ${other.cfg.angle}"/></joint>
"""


def write_corpus(folder: Path) -> list[Path]:
    """Write every feature file (and a package with includes and YAML) under ``folder``."""
    out = []
    for name, body in FEATURES.items():
        path = folder / f"{name}.urdf.xacro"
        path.write_text(HEAD.format(name=name) + body + "</robot>\n")
        out.append(path)
    pkg = folder / "incl_pkg"
    (pkg / "urdf").mkdir(parents=True)
    (pkg / "package.xml").write_text("<package><name>incl_pkg</name></package>")
    (pkg / "urdf" / "parts.xacro").write_text(PARTS)
    (pkg / "urdf" / "cfg.yaml").write_text(YAML)
    path = pkg / "urdf" / "robot.urdf.xacro"
    path.write_text(HEAD.format(name="includes") + WITH_INCLUDES + "</robot>\n")
    out.append(path)
    return out


def canonical(xml: bytes | str) -> str:
    """A URDF's canonical text: comments and whitespace-only text dropped, attributes sorted,
    numbers written as floats (``1`` and ``1.0`` compare equal only where xacro itself prints
    them so; the comparison is of what both tools wrote)."""
    data = xml.encode() if isinstance(xml, str) else xml
    root = etree.fromstring(data, etree.XMLParser(remove_comments=True, remove_blank_text=True))
    for el in root.iter():
        if el.text is not None and not el.text.strip():
            el.text = None
        if el.tail is not None and not el.tail.strip():
            el.tail = None
        if isinstance(el.tag, str):
            items = sorted(el.attrib.items())
            el.attrib.clear()
            el.attrib.update(items)
    etree.cleanup_namespaces(root)
    return etree.tostring(root, method="c14n").decode()
