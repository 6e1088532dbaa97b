"""The paper's cycloidal force profile (Section 5; F = 50 N reconstructed: docs/experiment.md)."""

from __future__ import annotations

from typing import Any

import numpy as np
from pydantic import Field

from ..plugins import BuildContext, PluginConfig
from .profile import ForceProfile, cycloid, cycloid_array

__all__ = ["CycloidalForce"]


class CycloidalForceConfig(PluginConfig):
    """From 0 to the magnitude along the cycloidal law s(t)."""

    magnitude: float = Field(description="F, the final desired normal force [N]")
    duration: float | None = Field(None, gt=0, description="[s]; default task.duration")
    start_time: float = Field(0.0, ge=0, description="when the ramp starts [s]")


class CycloidalForce(ForceProfile):
    """f_d(t) = F·s(t − t₀), from 0 to F [N] over ``duration`` [s] (F = 50 N, T = 3 s).

    Args:
        magnitude: F [N].
        duration: Length of the ramp [s].
        start_time: t₀ [s].
    """

    Config = CycloidalForceConfig

    def __init__(self, magnitude: float, duration: float, start_time: float = 0.0) -> None:
        self.magnitude = float(magnitude)
        self.duration = float(duration)
        self.start_time = float(start_time)

    @classmethod
    def from_config(cls, config: Any, ctx: BuildContext) -> CycloidalForce:
        return cls(config.magnitude, config.duration or ctx.duration, config.start_time)

    def __call__(self, t: float) -> float:
        return self.magnitude * cycloid(t - self.start_time, self.duration)[0]

    def sample(self, times: np.ndarray) -> np.ndarray:
        s = cycloid_array(np.asarray(times, float) - self.start_time, self.duration)[0]
        return self.magnitude * s
