"""A constant offset on the force reading."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np
from pydantic import Field

from ...plugins import BuildContext, PluginConfig
from .sensor import ForceSensorModel

if TYPE_CHECKING:
    from ...simulation.context import CompileContext

__all__ = ["Bias"]


class BiasConfig(PluginConfig):
    """reading = force + b."""

    value: list[float] = Field(description="b in world axes, 3 numbers [N]")


class Bias(ForceSensorModel):
    """reading = force + b, a constant offset in world axes [N].

    Args:
        value: b [N], shape (3,).
    """

    Config = BiasConfig

    def __init__(self, value) -> None:
        self.value = np.asarray(value, float)

    @classmethod
    def from_config(cls, config: Any, ctx: BuildContext) -> Bias:
        value = ctx.vector("value", config.value, 3, "x, y, z in N")
        ctx.check()
        return cls(value)

    def measure(self, force: np.ndarray) -> np.ndarray:
        return force + self.value

    def to_compiled(self, ctx: CompileContext) -> Any:
        """The C++ stage: f + b."""
        o = ctx.engine.stages.BiasOptions()
        o.value = np.broadcast_to(self.value, (3,)).astype(float)
        return ctx.engine.stages.Bias(o)
