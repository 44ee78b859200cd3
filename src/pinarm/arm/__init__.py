"""From a URDF to an :class:`Arm`: parsing, checks, meshes, Pinocchio's parsers, named robots."""

from pinarm.arm.arm import Arm
from pinarm.arm.describe import arm_summary, format_summary
from pinarm.arm.guard import Limits, limits
from pinarm.arm.load import arm_from_document, load_arm
from pinarm.arm.robots import default_urdf, robot_names
from pinarm.arm.urdf import URDFDocument, parse_urdf
from pinarm.arm.xacro_budget import XacroLimits, xacro_limits

__all__ = [
    "Arm",
    "Limits",
    "URDFDocument",
    "XacroLimits",
    "arm_from_document",
    "arm_summary",
    "default_urdf",
    "format_summary",
    "limits",
    "load_arm",
    "parse_urdf",
    "robot_names",
    "xacro_limits",
]
