"""The fixed-step simulation loop, the plant, the integrator and the run's Result."""

from .integrators import rk4_step
from .plant import Contact, JointFriction, Plant
from .result import Result
from .simulator import DivergenceLimits, Experiment, simulate

__all__ = [
    "Contact",
    "DivergenceLimits",
    "Experiment",
    "JointFriction",
    "Plant",
    "Result",
    "rk4_step",
    "simulate",
]
