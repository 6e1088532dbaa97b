"""A reading delayed by a whole number of samples."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np
from pydantic import Field

from ...delay_line import DelayLine
from ...plugins import PluginConfig
from .sensor import ForceSensorModel

if TYPE_CHECKING:
    from ...simulation.context import CompileContext

__all__ = ["Delay"]


class DelayConfig(PluginConfig):
    """reading_k = force_{k−d}."""

    samples: int = Field(ge=0, le=100_000, description="d, the delay in sample periods [-]")


class Delay(ForceSensorModel):
    """reading_k = force_{k−d}; the first d readings repeat the first force.

    Args:
        samples: d [-].
    """

    Config = DelayConfig
    delay_key = "samples"

    def __init__(self, samples: int) -> None:
        self.samples = int(samples)
        self._delay = DelayLine(self.samples)

    def reset(self) -> None:
        self._delay.reset()

    def state_fields(self):
        """The d forces waiting [N], oldest first (``line``, (d, 3))."""
        return self._delay.state_fields(3)

    def state_values(self) -> list:
        return self._delay.state_values()

    def put_state_values(self, values: list) -> None:
        self._delay.put_state_values(values)

    def measure(self, force: np.ndarray) -> np.ndarray:
        return self._delay.push(force)

    def to_compiled(self, ctx: CompileContext) -> Any:
        """The C++ stage: the reading of ``samples`` periods ago."""
        o = ctx.engine.stages.SensorDelayOptions()
        o.samples = self.samples
        return ctx.engine.stages.SensorDelay(o)
