"""A reading clipped to the sensor's range."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np
from pydantic import Field

from ...plugins import PluginConfig
from .sensor import ForceSensorModel

if TYPE_CHECKING:
    from ...simulation.context import CompileContext

__all__ = ["Saturation"]


class SaturationConfig(PluginConfig):
    """reading = clip(force, −limit, limit) per axis."""

    limit: float = Field(gt=0, description="the range ±limit per axis [N]")


class Saturation(ForceSensorModel):
    """reading = clip(force, −limit, +limit) per axis.

    Args:
        limit: [N].
    """

    Config = SaturationConfig

    def __init__(self, limit: float) -> None:
        self.limit = float(limit)

    def measure(self, force: np.ndarray) -> np.ndarray:
        return np.clip(np.asarray(force, float), -self.limit, self.limit)

    def to_compiled(self, ctx: CompileContext) -> Any:
        """The C++ stage: f clipped to ±limit."""
        o = ctx.engine.stages.SensorSaturationOptions()
        o.limit = self.limit
        return ctx.engine.stages.SensorSaturation(o)
