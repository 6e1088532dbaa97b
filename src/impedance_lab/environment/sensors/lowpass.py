"""A first-order low-pass filter on the force reading."""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Any

import numpy as np
from pydantic import Field

from ...plugins import BuildContext, PluginConfig
from ...state import StateField
from .sensor import ForceSensorModel

if TYPE_CHECKING:
    from ...simulation.context import CompileContext

__all__ = ["LowPass"]


class LowPassConfig(PluginConfig):
    """First-order low-pass, τ = 1/(2π f_c), exact for a signal held over each period."""

    cutoff: float = Field(gt=0, description="f_c, below the Nyquist frequency 1/(2 T_s) [Hz]")


class LowPass(ForceSensorModel):
    """y_k = a y_{k−1} + (1 − a) u_{k−1},  a = exp(−T_s/τ),  τ = 1/(2π f_c).

    The exact discretization of τ ẏ + y = u for u held over each period (zero-order hold), so
    a step of the input at t₀ reads 1 − exp(−(t − t₀)/τ) at every later sample instant. The
    filter starts settled on its first input (no start-up transient).

    Args:
        cutoff: f_c [Hz].
        dt: Sample period T_s [s].
    """

    Config = LowPassConfig

    def __init__(self, cutoff: float, dt: float) -> None:
        self.cutoff = float(cutoff)
        self.tau = 1.0 / (2.0 * math.pi * self.cutoff)  # [s]
        self.a = math.exp(-float(dt) / self.tau)
        self.reset()

    @classmethod
    def from_config(cls, config: Any, ctx: BuildContext) -> LowPass:
        nyquist = 0.5 / ctx.dt
        if config.cutoff >= nyquist:
            ctx.problem(
                "cutoff",
                f"{config.cutoff:g} Hz is not below the Nyquist frequency {nyquist:g} Hz of "
                f"T_s = {ctx.dt:g} s: refused (the filter would pass everything it can see)",
            )
        ctx.check()
        return cls(config.cutoff, ctx.dt)

    def reset(self) -> None:
        self._y: np.ndarray | None = None
        self._u: np.ndarray | None = None

    def state_fields(self) -> tuple[StateField, ...]:
        """The filter's output y and its last input u [N] ((3,) each, sharing the flag
        ``primed``: empty before the first sample)."""
        return (
            StateField("y", (3,), "filters", flag="primed"),
            StateField("u", (3,), "filters", flag="primed"),
        )

    def state_values(self) -> list:
        return [self._y, self._u]

    def put_state_values(self, values: list) -> None:
        self._y, self._u = values

    def measure(self, force: np.ndarray) -> np.ndarray:
        if self._y is None or self._u is None:
            self._y, self._u = np.array(force, float), np.array(force, float)
            return self._y.copy()
        self._y = self.a * self._y + (1.0 - self.a) * self._u
        self._u = np.array(force, float)
        return self._y.copy()

    def to_compiled(self, ctx: CompileContext) -> Any:
        """The C++ stage with this filter's pole a = exp(−T_s/τ)."""
        o = ctx.engine.stages.LowPassOptions()
        o.a = self.a
        return ctx.engine.stages.LowPass(o)
