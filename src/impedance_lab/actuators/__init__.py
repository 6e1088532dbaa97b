"""Actuator models (faults of the drives, in the plant only): the base and one file each."""

from .actuator import ActuatorChain, ActuatorModel
from .delay import CommandDelay
from .rate_limit import RateLimit
from .saturation import TorqueSaturation

__all__ = ["ActuatorChain", "ActuatorModel", "CommandDelay", "RateLimit", "TorqueSaturation"]
