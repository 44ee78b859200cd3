"""From a URDF to an :class:`Arm`: parsing, checks, meshes, Pinocchio's parsers, named robots."""

from pinarm.arm.arm import Arm
from pinarm.arm.describe import arm_summary, format_summary
from pinarm.arm.load import arm_from_document, load_arm
from pinarm.arm.robots import robot_names

__all__ = ["Arm", "arm_from_document", "arm_summary", "format_summary", "load_arm", "robot_names"]
