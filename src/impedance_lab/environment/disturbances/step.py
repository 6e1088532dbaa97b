"""A step wrench profile."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np
from pydantic import Field

from ...plugins import PluginConfig
from .profile import WrenchProfile

if TYPE_CHECKING:
    from ...simulation.context import CompileContext

__all__ = ["StepWrench"]


class StepWrenchConfig(PluginConfig):
    """w(t) = value for t ≥ start (until ``end``, if given), zero otherwise."""

    value: list[float] = Field(
        min_length=3, max_length=3, description="x, y, z in world axes [N | N·m]"
    )
    start: float = Field(0.0, description="the step's time [s]")
    end: float | None = Field(None, description="back to zero from this time; null: never [s]")

    def model_post_init(self, __context) -> None:
        if self.end is not None and not self.end > self.start:
            raise ValueError(f"end ({self.end}) must be greater than start ({self.start})")


class StepWrench(WrenchProfile):
    """w(t) = value for start ≤ t < end, 0 otherwise [N | N·m] (a pulse when ``end`` is set).

    Args:
        value: The vector, shape (3,) [N | N·m].
        start: The step's time [s].
        end: When it returns to zero [s]; None: never.
    """

    Config = StepWrenchConfig

    def __init__(self, value, start: float = 0.0, end: float | None = None) -> None:
        self.value = np.asarray(value, dtype=float).reshape(3)
        self.start = float(start)
        self.end = float("inf") if end is None else float(end)
        self._zero = np.zeros(3)

    def __call__(self, t: float) -> np.ndarray:
        return self.value if self.start <= t < self.end else self._zero

    def sample(self, times: np.ndarray) -> np.ndarray:
        t = np.asarray(times, float)
        on = (t >= self.start) & (t < self.end)
        return np.where(on[..., None], self.value, 0.0)

    def to_compiled(self, ctx: CompileContext) -> Any:
        """The C++ law (``_core/src/profiles/step_wrench.cpp``)."""
        o = ctx.engine.stages.StepWrenchOptions()
        o.value, o.start, o.end = self.value, self.start, self.end
        return ctx.engine.stages.StepWrench(o)
