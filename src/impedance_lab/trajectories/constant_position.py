"""A desired position at rest."""

from __future__ import annotations

from typing import Any

import numpy as np
from pydantic import Field

from ..plugins import BuildContext, PluginConfig
from .profile import DesiredMotion, PositionProfile

__all__ = ["ConstantPosition"]


class ConstantPositionConfig(PluginConfig):
    """x_d(t) = position, ẋ_d = ẍ_d = 0."""

    position: list[float] = Field(description="task coordinates, one per task axis [m | rad]")


class ConstantPosition(PositionProfile):
    """x_d(t) = position, at rest.

    Args:
        position: Task coordinates [m | rad], shape (n,).
    """

    Config = ConstantPositionConfig

    def __init__(self, position) -> None:
        self.position = np.asarray(position, dtype=float)
        self._zero = np.zeros_like(self.position)

    @classmethod
    def from_config(cls, config: Any, ctx: BuildContext) -> ConstantPosition:
        position = ctx.per_axis("position", config.position)
        ctx.check()
        return cls(position)

    def __call__(self, t: float) -> DesiredMotion:
        return DesiredMotion(self.position, self._zero, self._zero)

    def sample(self, times: np.ndarray) -> DesiredMotion:
        shape = (len(times), len(self.position))
        zero = np.zeros(shape)
        return DesiredMotion(np.broadcast_to(self.position, shape).copy(), zero, zero.copy())
