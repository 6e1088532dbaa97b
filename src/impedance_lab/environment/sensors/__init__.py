"""Force-sensor models and faults: the base, the chain, and one file per model."""

from .bias import Bias
from .delay import Delay
from .dropout import Dropout
from .gaussian import ForceSensor, GaussianSensor
from .lowpass import LowPass
from .quantization import Quantization
from .saturation import Saturation
from .sensor import ForceSensorModel, SensorChain

__all__ = [
    "Bias",
    "Delay",
    "Dropout",
    "ForceSensor",
    "ForceSensorModel",
    "GaussianSensor",
    "LowPass",
    "Quantization",
    "Saturation",
    "SensorChain",
]
