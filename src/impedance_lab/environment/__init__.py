"""The environment: the contact law between the tool and the environment (a plane wall or a
curved surface, with a unilateral spring–damper contact, paper eq. 3), its stiffness profile
K_e(t) and the force sensor that measures the contact force.

Contact laws (surfaces), stiffness profiles and sensor models are plug-ins (one file each,
registered by ``kind``); :class:`ContactLaw` is the interface the plant uses.
"""

from .contact_law import ContactForce, ContactLaw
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
    "ContactForce",
    "ContactLaw",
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
