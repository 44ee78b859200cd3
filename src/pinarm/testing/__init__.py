"""``pinarm.testing``: assertions for a user's own pytest suite about their arm's model.

The pytest plugin (:mod:`pinarm.testing.plugin`, registered by pinarm's entry point) gives a
``pinarm_arm`` fixture parametrised by ``--pinarm-arm PATH_OR_NAME`` (repeatable) or the ini
option ``pinarm_arm``; ``pytest --pyargs pinarm.testing.suite --pinarm-arm my_arm.urdf`` runs
the ready-made suite on an arm.

Examples:
    >>> import pinarm
    >>> from pinarm.testing import assert_matches_closed_form
    >>> arm = pinarm.load_arm()  # point masses m = 0.5 kg at l1 = 1 m, l2 = 0.8 m
    >>> def M(q):
    ...     c2 = __import__("math").cos(q[1])
    ...     return [[0.5 + 0.5 * (1 + 0.64 + 1.6 * c2), 0.5 * (0.64 + 0.8 * c2)],
    ...             [0.5 * (0.64 + 0.8 * c2), 0.5 * 0.64]]
    >>> assert_matches_closed_form(arm, M=M)
"""

from pinarm.testing.assertions import (
    assert_dynamics_consistent,
    assert_inertias_plausible,
    assert_matches_closed_form,
    assert_same_dynamics,
)

__all__ = [
    "assert_dynamics_consistent",
    "assert_inertias_plausible",
    "assert_matches_closed_form",
    "assert_same_dynamics",
]
