"""The robots pinarm can load by name: the paper's arm and arms shipped by example-robot-data."""

from __future__ import annotations

from dataclasses import dataclass
from importlib import metadata, resources
from pathlib import Path

from pinarm.errors import PinarmError, UnknownRobotError

DEFAULT_ROBOT = "two_link"


@dataclass(frozen=True)
class RobotEntry:
    """A robot of the registry.

    Attributes:
        name: the name to pass to :func:`pinarm.load_arm`.
        subpath: the URDF's path below example-robot-data's ``robots`` folder.
        ee_frame: the end-effector frame.
        description: one line for listings.
        locked: joints locked at their neutral position (see ``load_arm(locked=...)``).
    """

    name: str
    subpath: str
    ee_frame: str
    description: str
    locked: tuple[str, ...] = ()


ROBOTS: dict[str, RobotEntry] = {
    e.name: e
    for e in (
        RobotEntry("ur3", "ur_description/urdf/ur3_robot.urdf", "tool0", "Universal Robots UR3"),
        RobotEntry("ur5", "ur_description/urdf/ur5_robot.urdf", "tool0", "Universal Robots UR5"),
        RobotEntry("ur10", "ur_description/urdf/ur10_robot.urdf", "tool0", "Universal Robots UR10"),
        RobotEntry("panda", "panda_description/urdf/panda.urdf", "panda_hand", "Franka Panda"),
        RobotEntry(
            "panda_arm",
            "panda_description/urdf/panda.urdf",
            "panda_hand",
            "Franka Panda, its fingers locked (7 DoF)",
            ("panda_finger_joint1", "panda_finger_joint2"),
        ),
        RobotEntry(
            "kinova",
            "kinova_description/robots/kinova.urdf",
            "j2s6s200_end_effector",
            "Kinova Jaco 2 (6 DoF)",
        ),
        RobotEntry("z1", "z1_description/urdf/z1.urdf", "gripperStator", "Unitree Z1"),
        RobotEntry("xarm7", "xarm_description/urdf/xarm7.urdf", "link_eef", "UFactory xArm 7"),
        RobotEntry("so100", "so_arm_description/urdf/so100.urdf", "gripper", "SO-100 arm"),
        RobotEntry(
            "double_pendulum",
            "double_pendulum_description/urdf/double_pendulum.urdf",
            "link2",
            "double pendulum",
        ),
    )
}


def robot_names() -> list[str]:
    """The names :func:`pinarm.load_arm` accepts, the paper's arm first."""
    return [DEFAULT_ROBOT, *sorted(ROBOTS)]


def default_urdf() -> Path:
    """The paper's two-link arm, ``urdf/two_link.urdf``, in a checkout or an installed wheel."""
    return urdf_dir() / "two_link.urdf"


def urdf_dir() -> Path:
    """The folder of pinarm's own URDFs.

    An installed wheel carries them as package data (``pinarm/urdf``); a source checkout (and an
    editable install) has them at the top of the repository (``urdf/``).
    """
    packaged = Path(str(resources.files("pinarm"))) / "urdf"
    if packaged.is_dir():
        return packaged
    checkout = Path(__file__).resolve().parents[3] / "urdf"
    if checkout.is_dir():
        return checkout
    raise PinarmError(
        f"pinarm's URDF folder is missing (looked in {packaged} and {checkout}); reinstall pinarm"
    )


def example_robot_data_share() -> Path | None:
    """The ``share`` folder that holds ``example-robot-data/robots``, or ``None`` if not installed.

    ``package://example-robot-data/...`` mesh paths resolve against it.
    """
    try:
        dist = metadata.distribution("example-robot-data")
    except metadata.PackageNotFoundError:
        return None
    share = Path(str(dist.locate_file("cmeel.prefix/share")))
    return share if (share / "example-robot-data" / "robots").is_dir() else None


def registry_path(name: str) -> tuple[Path, RobotEntry]:
    """The URDF file of a robot of the registry, by name (case-insensitive)."""
    key = name.strip().lower()
    if key not in ROBOTS:
        raise UnknownRobotError(name, robot_names())
    entry = ROBOTS[key]
    share = example_robot_data_share()
    if share is None:
        raise PinarmError(
            f"robot {name!r} comes from example-robot-data, which is not installed: "
            "pip install example-robot-data"
        )
    return share / "example-robot-data" / "robots" / entry.subpath, entry
