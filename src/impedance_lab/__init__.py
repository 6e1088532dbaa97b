"""impedance_lab: simulate and compare force/impedance controllers of robot manipulators.

The core import path holds no plotting or 3-D code; :mod:`impedance_lab.plotting` and
:mod:`impedance_lab.viz` are imported on demand.
"""

from .exceptions import ImpedanceLabError
from .robot import PaperParameterization, RobotModel

__version__ = "0.1.0"

__all__ = ["ImpedanceLabError", "PaperParameterization", "RobotModel", "__version__"]
