"""What urdfdom accepts without a change to the dynamics loads, with a warning saying what was
ignored or reinterpreted and where; ``strict`` decides about non-physical inertias."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import pinarm
from bad_urdfs import INERTIA, VALID, extra, mutate
from pinarm import PhysicsWarning, URDFError, URDFWarning
from pinarm.arm import arm_from_document, parse_urdf

BOX = '<geometry><box size="0.1 0.1 0.1"/></geometry>'


def load(text: str, strict: bool = True) -> pinarm.Arm:
    return arm_from_document(parse_urdf(text, "probe.urdf", strict=strict))


def reference() -> pinarm.Arm:
    return load(VALID)


def same_dynamics(arm: pinarm.Arm) -> None:
    ref = reference()
    for q in ([0.3], [-0.7]):
        np.testing.assert_allclose(arm.mass_matrix(q), ref.mass_matrix(q), rtol=0, atol=1e-15)
        np.testing.assert_allclose(arm.gravity(q), ref.gravity(q), rtol=0, atol=1e-15)


def test_inline_material_reused_by_name_later_loads_silently() -> None:
    """A colour defined inline in one visual may be named by a later visual (urdfdom does it)."""
    text = mutate(
        "</inertial>",
        f'</inertial><visual>{BOX}<material name="red"><color rgba="1 0 0 1"/></material></visual>'
        f'<visual>{BOX}<material name="red"/></visual>',
    )
    assert len(load(text).visual_model.geometryObjects) == 2


def test_a_material_defined_nowhere_is_a_warning_in_both_modes() -> None:
    """A material named but defined nowhere changes no dynamics: strict or not, the visual loads
    without its colour and a warning names the material; the dynamics equal the file's without it."""
    text = mutate("</inertial>", f'</inertial><visual>{BOX}<material name="nope"/></visual>')
    for strict in (True, False):
        with pytest.warns(URDFWarning, match=r"probe.urdf: link 'l1': <material> skipped: "
                          r"material 'nope' is not defined"):  # fmt: skip
            arm = load(text, strict=strict)
        assert len(arm.visual_model.geometryObjects) == 1
        same_dynamics(arm)


@pytest.mark.parametrize(
    "head",
    [
        '<?xml version="0.0"?>\n',
        '<!-- written by a tool -->\n<?xml version="1.0"?>\n',
        '<?xml version="0.0" encoding="ISO-8859-1"?>\n',
    ],
    ids=["version_0.0", "after_a_comment", "latin1"],
)
def test_an_xml_declaration_lxml_refuses_is_ignored_with_a_warning(head: str) -> None:
    """pybullet's ``<?xml version="0.0"?>`` and a declaration after a comment are ignored."""
    text = head + VALID.split("\n", 1)[1].replace('"probe"', '"prob\u00e9"')
    data = text.encode("latin-1" if "ISO" in head else "utf-8")
    with pytest.warns(URDFWarning, match="XML declaration .* ignored"):
        arm = arm_from_document(parse_urdf(data, "probe.urdf"))
    assert arm.name == "prob\u00e9"
    same_dynamics(arm)


def test_a_file_without_moving_joint_says_so_despite_its_declaration() -> None:
    """The declaration no longer hides the real reason a file is refused."""
    text = '<?xml version="0.0"?>\n' + mutate('type="revolute"', 'type="fixed"').split("\n", 1)[1]
    with pytest.warns(URDFWarning), pytest.raises(URDFError, match="no movable joint"):
        parse_urdf(text, "probe.urdf")


def test_a_material_inside_geometry_is_ignored_with_a_warning() -> None:
    """A stray <material> inside <geometry> is ignored (urdfdom reads only the shape)."""
    stray = '<geometry><box size="0.1 0.1 0.1"/><material name="grey"/></geometry>'
    text = mutate("</inertial>", f"</inertial><visual>{stray}</visual>")
    with pytest.warns(URDFWarning, match=r"link 'l1': <material name='grey'> inside <geometry>"):
        arm = load(text)
    assert len(arm.visual_model.geometryObjects) == 1


def test_inertia_round_off_is_judged_at_the_links_scale() -> None:
    """A point mass written with a 4e-18 kg·m² round-off (icub's r_upper_leg) loads silently: the
    tolerance is relative to the link's scale m·L², not absolute."""
    noise = 'ixx="0" ixy="0" ixz="0" iyy="4.07592e-18" iyz="-2.71051e-20" izz="0"'
    arm = load(mutate(INERTIA, noise))
    assert arm.nv == 1


def test_a_violated_triangle_inequality_is_refused_strictly_and_warned_otherwise() -> None:
    """strict=True refuses, naming the link, the moments without -0 and the size of the
    violation; strict=False loads with a PhysicsWarning saying the same."""
    bad = 'ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.01"'
    text = mutate(INERTIA, bad)
    with pytest.raises(URDFError) as info:
        load(text)
    message = str(info.value)
    assert message.startswith("probe.urdf: link 'l1': the principal moments of inertia")
    assert "[0.001, 0.001, 0.01] kg·m²" in message and "80 % below I3" in message
    assert "strict=False" in message and "-0" not in message
    with pytest.warns(PhysicsWarning, match=r"link 'l1': .*80 % below I3"):
        arm = load(text, strict=False)
    assert arm.nv == 1


def test_negative_principal_moments_warn_with_their_size_when_not_strict() -> None:
    """A slightly negative principal moment is a PhysicsWarning giving how far below zero it is."""
    text = mutate('ixx="0.01"', 'ixx="-0.0001"')
    with pytest.raises(URDFError, match="not positive semi-definite"):
        load(text)
    with pytest.warns(PhysicsWarning, match=r"0.0001 kg·m² below zero"):
        load(text, strict=False)


def test_no_message_prints_minus_zero() -> None:
    """Moments within round-off of zero print as 0, never -0.0."""
    text = mutate(INERTIA, 'ixx="-1e-30" ixy="0" ixz="0" iyy="0" iyz="0" izz="0.01"')
    with pytest.raises(URDFError) as info:
        load(mutate('<origin xyz="0.5 0 0"/>', "", text))
    assert "-0" not in str(info.value)
    assert "[0, 0, 0.01]" in str(info.value)


def test_lower_above_upper_means_no_limit_with_a_warning() -> None:
    """lower > upper (pybullet's "no limit") loads unlimited, with a warning naming the joint."""
    text = mutate('lower="-1" upper="1"', 'lower="1" upper="-1"')
    with pytest.warns(URDFWarning, match=r"joint 'j1': limit lower=1 exceeds upper=-1: read as no"):
        arm = load(text)
    assert arm.lower.tolist() == [-np.inf] and arm.upper.tolist() == [np.inf]
    same_dynamics(arm)


def test_an_undeclared_world_link_is_the_world() -> None:
    """A base attached to an undeclared ``world`` link (Drake's Acrobot) is bolted to the world."""
    text = mutate(
        '<link name="base"/>',
        '<link name="base"/><joint name="weld" type="fixed"><parent link="world"/>'
        '<child link="base"/></joint>',
    )
    with pytest.warns(URDFWarning, match="link 'world' is not declared; read as the world frame"):
        arm = load(text)
    assert arm.joint_names == ("j1",)
    same_dynamics(arm)


def test_a_malformed_visual_is_refused_strictly_and_skipped_otherwise() -> None:
    """A visual urdfdom drops (a mesh scale of 4 numbers): error, or skipped with a warning."""
    bad = '<visual><geometry><mesh filename="x.stl" scale="1 1 1 1"/></geometry></visual>'
    text = extra("").replace("</inertial>", "</inertial>" + bad)
    with pytest.raises(URDFError, match="scale must be 3 finite numbers"):
        parse_urdf(text, "probe.urdf")
    with pytest.warns(URDFWarning, match=r"link 'l1': <visual> skipped \(strict=False\)"):
        doc = parse_urdf(text, "probe.urdf", strict=False)
    assert doc.root.find("link/visual") is None


def test_what_makes_the_dynamics_undefined_is_refused_in_both_modes(tmp_path: Path) -> None:
    """A massless moving subtree is refused even with strict=False."""
    path = tmp_path / "massless.urdf"
    path.write_text(mutate('<mass value="1"/>', '<mass value="0"/>'))
    for strict in (True, False):
        with pytest.raises(URDFError, match="nothing with mass moves"):
            pinarm.load_arm(path, strict=strict)


@pytest.mark.parametrize(
    "where",
    ['<mass value="5<?xml version="1.0"?>0"/>', '<mass value="5"/><?xml version="1.0"?>'],
    ids=["inside_an_attribute", "inside_the_markup"],
)
def test_a_declaration_inside_the_markup_is_not_removed(where: str) -> None:
    """The leniency applies to the prolog only: a declaration inside an attribute value (which
    would read 5…0 as 50 kg) or after the first element is a URDFError, not a silent change."""
    text = VALID.replace('<mass value="1"/>', where, 1)
    assert text != VALID
    with pytest.raises(pinarm.URDFError, match=r"(?i)xml"):
        arm_from_document(parse_urdf(text.encode(), "probe.urdf"))
