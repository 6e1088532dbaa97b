"""Inner-loop controllers: one abstract base and one file per controller.

Adding a controller means adding one file: a :class:`Controller` subclass with its ``Config``
model and ``from_config`` builder, registered by an entry point in the group
``impedance_lab.controllers`` or named in YAML by import path.
"""

from .admittance import AdmittanceController
from .baseline import InverseDynamicsController
from .controller import Controller
from .dac import DirectAdaptiveController
from .hybrid import HybridForcePositionController
from .iac import PassivityAdaptiveController
from .impedance import ImpedanceController
from .parallel import ParallelForcePositionController
from .seraji_colbert import AdaptiveForceTrackingImpedance

__all__ = [
    "AdaptiveForceTrackingImpedance",
    "AdmittanceController",
    "Controller",
    "DirectAdaptiveController",
    "HybridForcePositionController",
    "ImpedanceController",
    "InverseDynamicsController",
    "ParallelForcePositionController",
    "PassivityAdaptiveController",
]
