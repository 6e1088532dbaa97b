"""A bound on how fast the drives' torque can change."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np
from pydantic import Field

from ..plugins import BuildContext, PluginConfig
from ..state import StateField
from .actuator import ActuatorModel

if TYPE_CHECKING:
    from ..simulation.context import CompileContext

__all__ = ["RateLimit"]


class RateLimitConfig(PluginConfig):
    """|τ_k − τ_{k−1}| ≤ ρ T_s per joint."""

    rate: float | list[float] = Field(description="ρ, scalar or one per joint [N·m/s]")


class RateLimit(ActuatorModel):
    """applied_k = applied_{k−1} + clip(τ_k − applied_{k−1}, −ρ T_s, ρ T_s); the first command
    passes unchanged.

    Args:
        rate: ρ [N·m/s], shape (nv,).
        dt: T_s [s].
    """

    Config = RateLimitConfig

    def __init__(self, rate, dt: float) -> None:
        self.rate = np.asarray(rate, float)
        self.dt = float(dt)
        self.reset()

    @classmethod
    def from_config(cls, config: Any, ctx: BuildContext) -> RateLimit:
        rate = ctx.vector("rate", config.rate, ctx.plant_robot.nv, "one per joint in N·m/s")
        if rate is not None and not np.all(rate > 0):
            ctx.problem("rate", "must be positive")
        ctx.check()
        return cls(rate, ctx.dt)

    def reset(self) -> None:
        self._last: np.ndarray | None = None

    def state_fields(self) -> tuple[StateField, ...]:
        """The torque applied last [N·m] (``last``, (nv,); empty before the first command)."""
        width = self.state_width if self.state_width is not None else self.rate.size
        return (StateField("last", (int(width),), "filters", flag="last"),)

    def state_values(self) -> list:
        return [self._last]

    def put_state_values(self, values: list) -> None:
        self._last = values[0]

    def apply(self, tau: np.ndarray) -> np.ndarray:
        if self._last is None:
            self._last = np.array(tau, float)
        else:
            step = self.rate * self.dt
            self._last = self._last + np.clip(tau - self._last, -step, step)
        return self._last.copy()

    def to_compiled(self, ctx: CompileContext) -> Any:
        """The C++ stage: |Δτ| ≤ ρ T_s per period, at this stage's own period."""
        o = ctx.engine.stages.RateLimitOptions()
        o.rate = np.broadcast_to(self.rate, (ctx.experiment.plant.robot.nv,)).astype(float)
        o.dt = self.dt
        return ctx.engine.stages.RateLimit(o)
