"""The paper's cycloidal position profile (Section 5; the law reconstructed: docs/experiment.md)."""

from __future__ import annotations

from typing import Any

import numpy as np
from pydantic import Field

from ..plugins import BuildContext, PluginConfig
from .profile import DesiredMotion, PositionProfile, cycloid, cycloid_array

__all__ = ["CycloidalPosition"]


class CycloidalPositionConfig(PluginConfig):
    """From start to goal along the cycloidal law s(t)."""

    start: list[float] = Field(description="task coordinates at t = 0, one per task axis [m | rad]")
    goal: list[float] = Field(
        description="task coordinates at the end, one per task axis [m | rad]"
    )
    duration: float | None = Field(None, gt=0, description="[s]; default task.duration")
    start_time: float = Field(0.0, ge=0, description="when the motion starts [s]")


class CycloidalPosition(PositionProfile):
    """x_d(t) = start + (goal − start)·s(t − t₀) with the cycloidal s over ``duration`` [s].

    Args:
        start: Task coordinates at t₀ [m | rad], shape (n,).
        goal: Task coordinates at t₀ + duration [m | rad], shape (n,).
        duration: Length of the motion [s].
        start_time: t₀ [s].
    """

    Config = CycloidalPositionConfig

    def __init__(self, start, goal, duration: float, start_time: float = 0.0) -> None:
        self.start = np.asarray(start, dtype=float)
        self.goal = np.asarray(goal, dtype=float)
        self.duration = float(duration)
        self.start_time = float(start_time)
        self._delta = self.goal - self.start

    @classmethod
    def from_config(cls, config: Any, ctx: BuildContext) -> CycloidalPosition:
        start = ctx.per_axis("start", config.start)
        goal = ctx.per_axis("goal", config.goal)
        ctx.check()
        return cls(start, goal, config.duration or ctx.duration, config.start_time)

    def __call__(self, t: float) -> DesiredMotion:
        s, ds, dds = cycloid(t - self.start_time, self.duration)
        d = self._delta
        return DesiredMotion(self.start + s * d, ds * d, dds * d)

    def sample(self, times: np.ndarray) -> DesiredMotion:
        s, ds, dds = cycloid_array(np.asarray(times, float) - self.start_time, self.duration)
        d = self._delta
        return DesiredMotion(self.start + s[:, None] * d, ds[:, None] * d, dds[:, None] * d)
