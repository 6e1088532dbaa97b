"""Exact force readings plus optional zero-mean Gaussian noise."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np
from pydantic import Field

from ...plugins import PluginConfig
from .sensor import ForceSensorModel

if TYPE_CHECKING:
    from ...simulation.context import CompileContext

__all__ = ["ForceSensor", "GaussianSensor"]


class GaussianSensorConfig(PluginConfig):
    """Measured = true + N(0, σ²) per axis, seeded (σ = 0: exact readings)."""

    noise_std: float = Field(0.0, ge=0, description="σ per axis [N]")
    seed: int = Field(0, ge=0, description="seed of the noise generator, ≥ 0 [-]")


class GaussianSensor(ForceSensorModel):
    """Wrist force sensor: measured = true + zero-mean Gaussian noise (σ in N), seeded.

    Args:
        noise_std: Standard deviation of the noise per axis [N]; 0 gives exact readings.
        seed: Seed of the noise generator (runs are repeatable).
    """

    Config = GaussianSensorConfig

    def __init__(self, noise_std: float = 0.0, seed: int = 0) -> None:
        self.noise_std = float(noise_std)
        self.seed = int(seed)
        self.reset()

    def reset(self) -> None:
        """Restart the noise sequence."""
        self._rng: Any = np.random.default_rng(self.seed)  # or the run's draws (seek)

    def noise_table(self, samples: int) -> np.ndarray:
        """The noise that ``samples`` readings after :meth:`reset` add [N], shape (samples, 3).

        One draw of (samples, 3) from a fresh generator is the sequence that ``samples`` calls
        of :meth:`measure` on 3-vectors draw (the compiled engine is handed this table).
        """
        if self.noise_std == 0.0:
            return np.zeros((samples, 3))
        return np.random.default_rng(self.seed).normal(0.0, self.noise_std, size=(samples, 3))

    def seek(self, k: int) -> None:
        """The next reading adds the run's noise of sample ``k`` (the noise is the period's
        input, not state)."""
        from .dropout import _Draws

        if self.noise_std != 0.0:
            self._rng = _Draws(normal=self.noise_table(k + 1)[k].copy())

    def measure(self, force: np.ndarray) -> np.ndarray:
        """A reading of ``force`` [N]."""
        if self.noise_std == 0.0:
            return force
        return force + self._rng.normal(0.0, self.noise_std, size=force.shape)

    def to_compiled(self, ctx: CompileContext) -> Any:
        """The C++ stage, with this stage's draws for the run tabulated (the same seeded
        generator, the same order as :meth:`measure` makes them)."""
        o = ctx.engine.stages.GaussianNoiseOptions()
        o.active = self.noise_std != 0.0
        o.noise = np.ascontiguousarray(self.noise_table(ctx.samples), dtype=float)
        return ctx.engine.stages.GaussianNoise(o)


#: The historical name of :class:`GaussianSensor`.
ForceSensor = GaussianSensor
