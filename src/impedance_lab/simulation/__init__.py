"""The fixed-step simulation loop, the plant, the integrator and the run's Result."""

from .engines import run
from .experiment import DivergenceLimits, Experiment
from .integrators import rk4_step
from .period_map import GROUPS, PeriodMap, StateSamples, period_map
from .plant import Contact, JointFriction, Plant
from .result import Result
from .simulator import simulate
from .stop import Stop, StopKind

__all__ = [
    "GROUPS",
    "Contact",
    "DivergenceLimits",
    "Experiment",
    "JointFriction",
    "PeriodMap",
    "Plant",
    "Result",
    "StateSamples",
    "Stop",
    "StopKind",
    "period_map",
    "rk4_step",
    "run",
    "simulate",
]
