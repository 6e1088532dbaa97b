"""A reading delayed by a whole number of samples."""

from __future__ import annotations

from collections import deque

import numpy as np
from pydantic import Field

from ...plugins import PluginConfig
from .sensor import ForceSensorModel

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

    def __init__(self, samples: int) -> None:
        self.samples = int(samples)
        self.reset()

    def reset(self) -> None:
        self._line: deque[np.ndarray] = deque()

    def measure(self, force: np.ndarray) -> np.ndarray:
        if not self._line:
            self._line.extend(np.array(force, float) for _ in range(self.samples))
        self._line.append(np.array(force, float))
        return self._line.popleft()
