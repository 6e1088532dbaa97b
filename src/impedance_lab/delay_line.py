"""A delay line of whole samples, shared by the sensor and actuator delay models."""

from __future__ import annotations

from collections import deque

import numpy as np

__all__ = ["DelayLine"]


class DelayLine:
    """out_k = in_{k−d}; before d inputs have arrived, the first input is repeated.

    Args:
        samples: d [-].
    """

    def __init__(self, samples: int) -> None:
        self.samples = int(samples)
        self.reset()

    def reset(self) -> None:
        """Forget everything (the next input fills the line)."""
        self._line: deque[np.ndarray] = deque()

    def push(self, value: np.ndarray) -> np.ndarray:
        """Add this sample's input; return the one d samples old."""
        if not self._line:
            self._line.extend(np.array(value, float) for _ in range(self.samples))
        self._line.append(np.array(value, float))
        return self._line.popleft()
