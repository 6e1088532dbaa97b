"""Constant wall stiffness."""

from __future__ import annotations

import numpy as np
from pydantic import Field

from .profile import StiffnessConfig, StiffnessProfile

__all__ = ["ConstantStiffness"]


class ConstantStiffnessConfig(StiffnessConfig):
    """K_e(t) = value."""

    value: float = Field(ge=0, description="K_e [N/m]")


class ConstantStiffness(StiffnessProfile):
    """K_e(t) = value [N/m].

    Args:
        value: Stiffness [N/m].
    """

    Config = ConstantStiffnessConfig

    def __init__(self, value: float) -> None:
        self.value = float(value)

    def __call__(self, t: float) -> float:
        return self.value

    def sample(self, times: np.ndarray) -> np.ndarray:
        return np.full(np.shape(times), float(self.value))
