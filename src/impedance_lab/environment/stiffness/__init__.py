"""Stiffness profiles K_e(t) [N/m]: the base and one file per profile."""

from .constant import ConstantStiffness
from .paper import PaperStiffness
from .profile import StiffnessProfile
from .table import TabulatedStiffness

__all__ = ["ConstantStiffness", "PaperStiffness", "StiffnessProfile", "TabulatedStiffness"]
