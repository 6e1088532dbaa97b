"""A constant desired force."""

from __future__ import annotations

import numpy as np
from pydantic import Field

from ..plugins import PluginConfig
from .profile import ForceProfile

__all__ = ["ConstantForce"]


class ConstantForceConfig(PluginConfig):
    """f_d(t) = value."""

    value: float = Field(description="desired normal force [N]")


class ConstantForce(ForceProfile):
    """f_d(t) = value [N].

    Args:
        value: Desired normal force [N].
    """

    Config = ConstantForceConfig

    def __init__(self, value: float) -> None:
        self.value = float(value)

    def __call__(self, t: float) -> float:
        return self.value

    def sample(self, times: np.ndarray) -> np.ndarray:
        return np.full(len(times), float(self.value))
