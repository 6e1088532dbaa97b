"""Force-sensor models: the base and one file per model."""

from .gaussian import ForceSensor, GaussianSensor
from .sensor import ForceSensorModel

__all__ = ["ForceSensor", "ForceSensorModel", "GaussianSensor"]
