"""Every bad input to ``load_arm`` raises the documented error, whose message helps fix it."""

from __future__ import annotations

from pathlib import Path

import pytest

import pinarm
from bad_urdfs import BAD_URDFS, VALID, BadURDF
from pinarm import UnknownRobotError, URDFError
from pinarm.arm import parse_urdf


@pytest.mark.parametrize("bad", BAD_URDFS, ids=[b.id for b in BAD_URDFS])
def test_bad_urdf_raises_urdf_error(bad: BadURDF, tmp_path: Path) -> None:
    """A broken URDF raises URDFError naming the file, the link or joint at fault and the fix."""
    path = tmp_path / f"{bad.id}.urdf"
    path.write_text(bad.text)
    with pytest.raises(URDFError) as info:
        pinarm.load_arm(path)
    err = info.value
    message = str(err)
    assert err.path == str(path)
    assert message.startswith(f"{path}: ")
    assert err.element == bad.element
    if bad.element is not None:
        assert bad.element in message
    assert bad.fix in message


def test_valid_base_file_loads(tmp_path: Path) -> None:
    """The arm the broken files are made from loads, so each failure is due to its one mutation."""
    path = tmp_path / "valid.urdf"
    path.write_text(VALID)
    arm = pinarm.load_arm(path)
    assert arm.joint_names == ("j1",)


@pytest.mark.parametrize("tag", ["link", "joint"])
def test_a_link_or_joint_without_a_name_is_refused(tag: str) -> None:
    """A <link> or <joint> without a name attribute is refused, asking for a unique name."""
    named = '<link name="l1">' if tag == "link" else '<joint name="j1" type="revolute">'
    assert named in VALID
    text = VALID.replace(named, named.replace(' name="l1"', "").replace(' name="j1"', ""))
    with pytest.raises(URDFError) as info:
        parse_urdf(text, "unnamed.urdf")
    assert str(info.value) == (
        f"unnamed.urdf: a <{tag}> has no name attribute; give every {tag} a unique name"
    )


@pytest.mark.parametrize(
    "hostile", ["external_entity", "entity_expansion_bomb", "parameter_entity"]
)
def test_hostile_xml_is_refused_before_parsing(hostile: str) -> None:
    """A DTD (external entity, entity bomb, parameter entity) is refused before libxml2 parses it,
    so nothing is expanded or read and the refusal is immediate."""
    bad = next(b for b in BAD_URDFS if b.id == hostile)
    with pytest.raises(URDFError) as info:
        parse_urdf(bad.text, "hostile.urdf")
    assert info.value.__cause__ is None  # no parser error behind it: the XML was never parsed
    assert "refuses DTDs and entities" in str(info.value)
    assert "root:" not in str(info.value)  # /etc/passwd's content did not leak in
    assert "lollol" not in str(info.value)


def test_doctype_in_utf16_is_refused() -> None:
    """A DTD the byte scan cannot see (UTF-16 text) is still refused, after a non-expanding parse."""
    bad = next(b for b in BAD_URDFS if b.id == "entity_expansion_bomb")
    text = bad.text.replace('<?xml version="1.0"?>', '<?xml version="1.0" encoding="UTF-16"?>')
    with pytest.raises(URDFError, match="refuses DTDs and entities"):
        parse_urdf(text.encode("utf-16"), "utf16.urdf")


def test_missing_file(tmp_path: Path) -> None:
    """A path that does not exist raises URDFError naming it."""
    path = tmp_path / "nope.urdf"
    with pytest.raises(URDFError, match="no such file; check the path") as info:
        pinarm.load_arm(path)
    assert str(path) in str(info.value)


def test_folder_instead_of_file(tmp_path: Path) -> None:
    """A folder raises URDFError asking for the .urdf file inside it."""
    with pytest.raises(URDFError, match=r"is a folder; give the path of the \.urdf file") as info:
        pinarm.load_arm(tmp_path)
    assert str(tmp_path) in str(info.value)


def test_unknown_robot_name_lists_the_valid_names() -> None:
    """An unknown robot name raises UnknownRobotError whose message lists every valid name."""
    with pytest.raises(UnknownRobotError) as info:
        pinarm.load_arm("ur55")
    message = str(info.value)
    assert "'ur55'" in message
    for name in pinarm.robot_names():
        assert name in message
    assert info.value.valid == tuple(pinarm.robot_names())


def test_source_of_wrong_type() -> None:
    """A source that is neither None, a path nor a name raises a ConfigurationError saying what
    is allowed."""
    with pytest.raises(
        pinarm.ConfigurationError, match="source must be None, a path to a URDF file"
    ):
        pinarm.load_arm(3)  # type: ignore[arg-type]


@pytest.mark.parametrize("gravity", [-9.81, float("nan"), "down"])
def test_bad_gravity(gravity: object) -> None:
    """Gravity must be a finite magnitude >= 0 m/s² (a ConfigurationError otherwise)."""
    with pytest.raises(pinarm.ConfigurationError, match="gravity must be"):
        pinarm.load_arm(gravity=gravity)  # type: ignore[arg-type]


def test_fixed_world_link_inertia_is_not_checked(tmp_path: Path) -> None:
    """A link fixed to the world does not move, so an implausible inertia there is accepted."""
    text = VALID.replace(
        '<link name="base"/>',
        '<link name="base"><inertial><mass value="1"/>'
        '<inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="1"/></inertial></link>',
    )
    path = tmp_path / "base_inertia.urdf"
    path.write_text(text)
    assert pinarm.load_arm(path).nv == 1


def test_absurd_mass_overflows_into_a_clear_error(tmp_path) -> None:  # type: ignore[no-untyped-def]
    """A mass so large that M overflows is refused instead of giving NaN dynamics."""
    from pathlib import Path

    import pinarm
    from pinarm.arm import default_urdf

    text = Path(default_urdf()).read_text().replace('<mass value="0.5"/>', '<mass value="1e308"/>')
    path = tmp_path / "huge.urdf"
    path.write_text(text)
    with pytest.raises(pinarm.URDFError, match="overflows"):
        pinarm.load_arm(path)
