"""Torque commands that reach the drives a whole number of periods late."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np
from pydantic import Field

from ..delay_line import DelayLine
from ..plugins import PluginConfig
from .actuator import ActuatorModel

if TYPE_CHECKING:
    from ..simulation.context import CompileContext

__all__ = ["CommandDelay"]


class CommandDelayConfig(PluginConfig):
    """applied_k = τ_{k−d}."""

    samples: int = Field(ge=0, le=100_000, description="d, the delay in control periods [-]")


class CommandDelay(ActuatorModel):
    """applied_k = τ_{k−d}; the first d periods apply the first command.

    Args:
        samples: d [-].
    """

    Config = CommandDelayConfig
    delay_key = "samples"

    def __init__(self, samples: int) -> None:
        self.samples = int(samples)
        self._delay = DelayLine(self.samples)

    def reset(self) -> None:
        self._delay.reset()

    def _width(self) -> int:
        if self.state_width is not None:
            return int(self.state_width)
        line = self._delay.state_values()
        if line and line[0] is not None:
            return int(line[0].shape[1])
        raise ValueError("CommandDelay: state_width (nv) is not set and no command arrived yet")

    def state_fields(self):
        """The d commands waiting [N·m], oldest first (``line``, (d, nv))."""
        return self._delay.state_fields(self._width()) if self.samples else ()

    def state_values(self) -> list:
        return self._delay.state_values()

    def put_state_values(self, values: list) -> None:
        self._delay.put_state_values(values)

    def apply(self, tau: np.ndarray) -> np.ndarray:
        return self._delay.push(tau)

    def to_compiled(self, ctx: CompileContext) -> Any:
        """The C++ stage: the command of ``samples`` periods ago."""
        o = ctx.engine.stages.CommandDelayOptions()
        o.samples = self.samples
        return ctx.engine.stages.CommandDelay(o)
