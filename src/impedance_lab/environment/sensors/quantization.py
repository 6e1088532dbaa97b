"""A reading rounded to the sensor's resolution."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np
from pydantic import Field

from ...plugins import PluginConfig
from .sensor import ForceSensorModel

if TYPE_CHECKING:
    from ...simulation.context import CompileContext

__all__ = ["Quantization"]


class QuantizationConfig(PluginConfig):
    """reading = q · round(force / q)."""

    step: float = Field(gt=0, description="q, the resolution [N]")


class Quantization(ForceSensorModel):
    """reading = q · round(force / q), per axis (round half to even).

    Args:
        step: q [N].
    """

    Config = QuantizationConfig

    def __init__(self, step: float) -> None:
        self.step = float(step)

    def measure(self, force: np.ndarray) -> np.ndarray:
        return self.step * np.round(np.asarray(force, float) / self.step)

    def to_compiled(self, ctx: CompileContext) -> Any:
        """The C++ stage: q round(f / q), half to even."""
        o = ctx.engine.stages.QuantizationOptions()
        o.step = self.step
        return ctx.engine.stages.Quantization(o)
