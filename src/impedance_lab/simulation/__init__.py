"""The fixed-step simulation loop, the plant, the integrator and the run's Result."""

from .engines import run
from .experiment import DivergenceLimits, Experiment
from .integrators import rk4_step
from .plant import Contact, JointFriction, Plant
from .result import Result
from .simulator import simulate
from .stop import Stop, StopKind

__all__ = [
    "Contact",
    "DivergenceLimits",
    "Experiment",
    "JointFriction",
    "Plant",
    "Result",
    "Stop",
    "StopKind",
    "rk4_step",
    "run",
    "simulate",
]
