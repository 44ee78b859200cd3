"""``pinarm check``: is an arm's model physically plausible and are its dynamics terms consistent?

:func:`check_arm` runs every check on one arm and returns a :class:`CheckReport`: structure
(:mod:`~pinarm.check.structure`), inertial plausibility per link against its geometry
(:mod:`~pinarm.check.inertial`), dynamics identities at random states
(:mod:`~pinarm.check.dynamics`), actuation against gravity (:mod:`~pinarm.check.actuation`) and,
optionally, MuJoCo as a second engine (:mod:`~pinarm.check.second_engine`).

Examples:
    >>> from pinarm.check import check_arm
    >>> report = check_arm("two_link", samples=4)
    >>> report.verdict
    'pass'
"""

from pinarm.check.result import Check, CheckReport
from pinarm.check.run import check_arm, load_for_check

__all__ = ["Check", "CheckReport", "check_arm", "load_for_check"]
