"""Torque saturation of the joints' drives."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np
from pydantic import Field

from ..plugins import BuildContext, PluginConfig
from .actuator import ActuatorModel

if TYPE_CHECKING:
    from ..simulation.context import CompileContext

__all__ = ["TorqueSaturation"]


class TorqueSaturationConfig(PluginConfig):
    """applied = clip(τ, −τ_max, τ_max) per joint."""

    limit: float | list[float] = Field(description="τ_max, scalar or one per joint [N·m]")


class TorqueSaturation(ActuatorModel):
    """applied = clip(τ, −τ_max, +τ_max) per joint.

    Args:
        limit: τ_max [N·m], shape (nv,).
    """

    Config = TorqueSaturationConfig

    def __init__(self, limit) -> None:
        self.limit = np.asarray(limit, float)

    @classmethod
    def from_config(cls, config: Any, ctx: BuildContext) -> TorqueSaturation:
        limit = ctx.vector("limit", config.limit, ctx.plant_robot.nv, "one per joint in N·m")
        if limit is not None and not np.all(limit > 0):
            ctx.problem("limit", "must be positive")
        ctx.check()
        return cls(limit)

    def apply(self, tau: np.ndarray) -> np.ndarray:
        return np.clip(tau, -self.limit, self.limit)

    def to_compiled(self, ctx: CompileContext) -> Any:
        """The C++ stage: τ clipped to ±τ_max per joint."""
        o = ctx.engine.stages.TorqueSaturationOptions()
        o.limit = np.broadcast_to(self.limit, (ctx.experiment.plant.robot.nv,)).astype(float)
        return ctx.engine.stages.TorqueSaturation(o)
