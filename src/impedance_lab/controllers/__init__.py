"""Inner-loop controllers: one abstract base and one file per controller.

Adding a controller means adding a file with a :class:`Controller` subclass (and, to use it
from YAML, a config model in :mod:`impedance_lab.config`).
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
