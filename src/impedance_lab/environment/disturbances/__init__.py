"""External disturbances on the plant: a wrench on a frame, its force and torque each a
profile of time (plug-ins registered by ``kind``, one file each)."""

from .constant import ConstantWrench
from .profile import WrenchProfile
from .sine import SineWrench
from .step import StepWrench
from .table import TabulatedWrench
from .wrench import WrenchDisturbance

__all__ = [
    "ConstantWrench",
    "SineWrench",
    "StepWrench",
    "TabulatedWrench",
    "WrenchDisturbance",
    "WrenchProfile",
]
