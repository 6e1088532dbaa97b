"""Inner-loop controllers: one abstract base and one file per controller.

Adding a controller means adding one file: a :class:`Controller` subclass with its ``Config``
model and ``from_config`` builder, registered by an entry point in the group
``impedance_lab.controllers`` or named in YAML by import path.
"""

from .baseline import InverseDynamicsController
from .controller import Controller
from .dac import DirectAdaptiveController
from .iac import PassivityAdaptiveController

__all__ = [
    "Controller",
    "DirectAdaptiveController",
    "InverseDynamicsController",
    "PassivityAdaptiveController",
]
