"""Desired joint trajectories ``t -> RefSample(q_d, qd_d, qdd_d)`` with analytic derivatives."""

from pinarm.references.base import Reference, RefSample
from pinarm.references.cartesian import CartesianPickAndPlace
from pinarm.references.fourier import FourierSeries
from pinarm.references.function import FunctionReference
from pinarm.references.pick_and_place import PickAndPlace
from pinarm.references.quintic import Quintic
from pinarm.references.sinusoid import Sinusoid
from pinarm.references.step import Step

__all__ = [
    "CartesianPickAndPlace",
    "FourierSeries",
    "FunctionReference",
    "PickAndPlace",
    "Quintic",
    "RefSample",
    "Reference",
    "Sinusoid",
    "Step",
]
