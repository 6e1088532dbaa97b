"""Torque commands that reach the drives a whole number of periods late."""

from __future__ import annotations

from collections import deque

import numpy as np
from pydantic import Field

from ..plugins import PluginConfig
from .actuator import ActuatorModel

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

    def __init__(self, samples: int) -> None:
        self.samples = int(samples)
        self.reset()

    def reset(self) -> None:
        self._line: deque[np.ndarray] = deque()

    def apply(self, tau: np.ndarray) -> np.ndarray:
        if not self._line:
            self._line.extend(np.array(tau, float) for _ in range(self.samples))
        self._line.append(np.array(tau, float))
        return self._line.popleft()
