"""Lost samples: the reading holds its last value."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np
from pydantic import Field

from ...plugins import PluginConfig
from ...state import StateField
from .sensor import ForceSensorModel

if TYPE_CHECKING:
    from ...simulation.context import CompileContext

__all__ = ["Dropout"]


class DropoutConfig(PluginConfig):
    """Each sample is lost with probability p (independently, seeded)."""

    probability: float = Field(ge=0, le=1, description="p, chance that a sample is lost [-]")
    seed: int = Field(0, ge=0, description="seed of the loss sequence, ≥ 0 [-]")


class Dropout(ForceSensorModel):
    """With probability p a sample is lost and the previous reading is held; the first sample
    always arrives.

    Args:
        probability: p in [0, 1] [-].
        seed: Seed of the generator (runs are repeatable).
    """

    Config = DropoutConfig

    def __init__(self, probability: float, seed: int = 0) -> None:
        self.probability = float(probability)
        self.seed = int(seed)
        self.reset()

    def reset(self) -> None:
        self._rng: Any = np.random.default_rng(self.seed)  # or the run's draws (seek)
        self._last: np.ndarray | None = None
        self.lost = 0

    def uniform_table(self, samples: int) -> np.ndarray:
        """The uniform draws that ``samples`` readings after :meth:`reset` make, shape
        (samples,): a reading is lost where its draw is below the probability (the compiled
        engine is handed this table; one draw of ``samples`` is the same sequence)."""
        return np.random.default_rng(self.seed).uniform(size=samples)

    def state_fields(self) -> tuple[StateField, ...]:
        """The reading held [N] (``held``, (3,); empty before the first sample). The lost
        count is a statistic, not state; the draws are the period's input (:meth:`seek`)."""
        return (StateField("held", (3,), "delays", flag="held"),)

    def state_values(self) -> list:
        return [self._last]

    def put_state_values(self, values: list) -> None:
        self._last = values[0]

    def seek(self, k: int) -> None:
        """The next reading uses the run's draw of sample ``k``."""
        self._rng = _Draws(uniform=float(self.uniform_table(k + 1)[k]))

    def measure(self, force: np.ndarray) -> np.ndarray:
        lost = self._rng.uniform() < self.probability
        if self._last is None or not lost:
            self._last = np.array(force, float)
        else:
            self.lost += 1
        return self._last.copy()

    def to_compiled(self, ctx: CompileContext) -> Any:
        """The C++ stage with this stage's uniform draws for the run; after the run
        :attr:`lost` holds the compiled stage's count."""
        o = ctx.engine.stages.DropoutOptions()
        o.probability = self.probability
        o.uniform = self.uniform_table(ctx.samples)
        stage = ctx.engine.stages.Dropout(o)
        ctx.after_run(lambda: setattr(self, "lost", int(stage.lost)))
        return stage


class _Draws:
    """A generator that gives one prepared draw (a stage put at sample k by ``seek``)."""

    def __init__(self, uniform: float = 0.0, normal: np.ndarray | None = None) -> None:
        self._uniform, self._normal = uniform, normal

    def uniform(self) -> float:
        return self._uniform

    def normal(self, loc: float, scale: float, size) -> np.ndarray:
        assert self._normal is not None
        return self._normal
