"""A sinusoidal wrench profile that starts at a given time."""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Any

import numpy as np
from pydantic import Field

from ...plugins import BuildContext, PluginConfig
from .profile import WrenchProfile

if TYPE_CHECKING:
    from ...simulation.context import CompileContext

__all__ = ["SineWrench"]


class SineWrenchConfig(PluginConfig):
    """w(t) = amplitude · sin(2π·frequency·t + phase) for t ≥ start, zero before."""

    amplitude: list[float] = Field(
        min_length=3, max_length=3, description="x, y, z in world axes [N | N·m]"
    )
    frequency: float = Field(ge=0, description="f [Hz]")
    phase: float = Field(0.0, description="φ at t = 0 (absolute time, not from start) [rad]")
    start: float = Field(0.0, description="zero before this time [s]")


class SineWrench(WrenchProfile):
    """w(t) = a · sin(2π f t + φ) for t ≥ t₀, 0 before [N | N·m] (t absolute).

    Args:
        amplitude: a, shape (3,) [N | N·m].
        frequency: f ≥ 0 [Hz].
        phase: φ [rad].
        start: t₀ [s].
    """

    Config = SineWrenchConfig

    def __init__(self, amplitude, frequency: float, phase: float = 0.0, start: float = 0.0):
        self.amplitude = np.asarray(amplitude, dtype=float).reshape(3)
        self.frequency = float(frequency)
        self.phase = float(phase)
        self.start = float(start)
        if self.frequency < 0:
            raise ValueError("frequency must be >= 0")
        self._omega = 2.0 * math.pi * self.frequency  # [rad/s]
        self._zero = np.zeros(3)

    @classmethod
    def from_config(cls, config: Any, ctx: BuildContext) -> SineWrench:
        """Build it; a frequency above the Nyquist frequency 1/(2 T_s) of the control period
        is refused: sampled every T_s (the log, the loop) it would alias to a slower sine
        (1 GHz at T_s = 1 ms shows as about 0 Hz)."""
        nyquist = 0.5 / ctx.dt  # [Hz]
        if config.frequency > nyquist:
            ctx.problem(
                "frequency",
                f"{config.frequency:g} Hz is above the Nyquist frequency 1/(2 T_s) = "
                f"{nyquist:g} Hz of simulation.dt = {ctx.dt:g} s: sampled every period it would "
                "alias to a slower sine; use a lower frequency or a smaller simulation.dt",
            )
            ctx.check()
        return cls(**config.model_dump(exclude={"kind"}))

    def __call__(self, t: float) -> np.ndarray:
        if t < self.start:
            return self._zero
        return self.amplitude * math.sin(self._omega * t + self.phase)

    def sample(self, times: np.ndarray) -> np.ndarray:
        t = np.asarray(times, float)
        s = np.where(t >= self.start, np.sin(self._omega * t + self.phase), 0.0)
        return s[..., None] * self.amplitude

    def to_compiled(self, ctx: CompileContext) -> Any:
        """The C++ law (``_core/src/profiles/sine_wrench.cpp``), with this ω = 2πf."""
        o = ctx.engine.stages.SineWrenchOptions()
        o.amplitude, o.omega, o.phase, o.start = self.amplitude, self._omega, self.phase, self.start
        return ctx.engine.stages.SineWrench(o)
