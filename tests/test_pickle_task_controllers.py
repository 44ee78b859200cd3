"""The issue-11 controllers and the Cartesian reference pickle and simulate identically (as the
controllers of tests/test_pickle.py do), for process pools and Dask workers."""

from __future__ import annotations

import pickle

import numpy as np

import pinarm

POINTS = {"home": [1.2, 0.0, 0.6], "pick": [1.0, 0.0, -0.8]}


def test_new_controllers_and_the_cartesian_task_roundtrip(paper_arm) -> None:
    task = pinarm.CartesianPickAndPlace(paper_arm, "ee", POINTS, 0.3, 0.05)
    controllers = [
        pinarm.SuperTwistingSMC(paper_arm, lam=5.0, k1=6.0, k2=20.0),
        pinarm.IntegralSMC(paper_arm, lam=10.0, ki=25.0, k=10.0, phi=0.2),
        pinarm.AdaptiveSMC(paper_arm, lam=5.0, gamma=20.0, eps=0.05, phi=0.2, k0=1.0),
        pinarm.OperationalSpaceController(paper_arm, task, kp=100.0, kd=20.0),
    ]
    for controller in controllers:
        expected = pinarm.simulate(paper_arm, controller, task, 0.4, torque_limit=50.0)
        arm2, controller2, task2 = pickle.loads(pickle.dumps((paper_arm, controller, task)))
        got = pinarm.simulate(arm2, controller2, task2, 0.4, torque_limit=50.0)
        for field in ("q", "v", "tau"):
            np.testing.assert_array_equal(getattr(got, field), getattr(expected, field))
