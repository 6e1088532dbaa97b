"""The paper's time-varying wall stiffness (eq. 24)."""

from __future__ import annotations

import math

import numpy as np
from pydantic import Field

from .profile import StiffnessConfig, StiffnessProfile

__all__ = ["PaperStiffness"]


class PaperStiffnessConfig(StiffnessConfig):
    """Eq. 24: a sine bump until the switch time, then an exponential decay."""

    base: float = Field(10000.0, ge=0, description="K₀ [N/m]")
    amplitude: float = Field(1000.0, description="ΔK [N/m]")
    switch_time: float = Field(2.0, ge=0, description="t_s [s]")
    decay_rate: float = Field(0.25, ge=0, description="r [1/s]")


class PaperStiffness(StiffnessProfile):
    """The paper's time-varying stiffness (eq. 24) [N/m]:

    K_e(t) = K₀ + ΔK sin(πt/2)          for 0 ≤ t < t_s
    K_e(t) = K₀ e^(−r (t − t_s))         for t ≥ t_s

    with K₀ = 10000 N/m, ΔK = 1000 N/m, t_s = 2 s, r = 0.25 1/s.
    """

    Config = PaperStiffnessConfig

    def __init__(
        self,
        base: float = 10000.0,
        amplitude: float = 1000.0,
        switch_time: float = 2.0,
        decay_rate: float = 0.25,
    ) -> None:
        self.base = float(base)
        self.amplitude = float(amplitude)
        self.switch_time = float(switch_time)
        self.decay_rate = float(decay_rate)

    def __call__(self, t: float) -> float:
        if t < self.switch_time:
            return self.base + self.amplitude * math.sin(math.pi * t / 2.0)
        return self.base * math.exp(-self.decay_rate * (t - self.switch_time))

    def sample(self, times: np.ndarray) -> np.ndarray:
        t = np.asarray(times, float)
        rise = self.base + self.amplitude * np.sin(np.pi * t / 2.0)
        decay = self.base * np.exp(-self.decay_rate * (t - self.switch_time))
        return np.where(t < self.switch_time, rise, decay)
