"""The environment: a plane wall with a unilateral spring–damper contact (paper eq. 3), its
stiffness profile K_e(t) and the force sensor that measures the contact force.

Stiffness profiles and sensor models are plug-ins (one file each, registered by ``kind``).
"""

from .sensors import (
    Bias,
    Delay,
    Dropout,
    ForceSensor,
    ForceSensorModel,
    GaussianSensor,
    LowPass,
    Quantization,
    Saturation,
    SensorChain,
)
from .stiffness import (
    ConstantStiffness,
    PaperStiffness,
    StiffnessProfile,
    TabulatedStiffness,
)
from .wall import SurfaceFeature, Wall

__all__ = [
    "Bias",
    "ConstantStiffness",
    "Delay",
    "Dropout",
    "ForceSensor",
    "ForceSensorModel",
    "GaussianSensor",
    "LowPass",
    "PaperStiffness",
    "Quantization",
    "Saturation",
    "SensorChain",
    "StiffnessProfile",
    "SurfaceFeature",
    "TabulatedStiffness",
    "Wall",
]
