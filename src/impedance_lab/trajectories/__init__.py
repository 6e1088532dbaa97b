"""Desired position and force profiles of a task: the bases and one file per profile.

A position profile returns (x_d, ẋ_d, ẍ_d) in task coordinates; a force profile returns the
desired normal force f_d [N] (pushing into the wall). Profiles are plug-ins registered by
``kind`` (entry-point groups ``impedance_lab.position_profiles`` and
``impedance_lab.force_profiles``).
"""

from .arc_position import ArcPosition
from .constant_force import ConstantForce
from .constant_position import ConstantPosition
from .cycloidal_force import CycloidalForce
from .cycloidal_position import CycloidalPosition
from .profile import DesiredMotion, ForceProfile, PositionProfile, cycloid

__all__ = [
    "ArcPosition",
    "ConstantForce",
    "ConstantPosition",
    "CycloidalForce",
    "CycloidalPosition",
    "DesiredMotion",
    "ForceProfile",
    "PositionProfile",
    "cycloid",
]
