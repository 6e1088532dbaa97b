"""A delay line of whole samples, shared by the sensor and actuator delay models."""

from __future__ import annotations

from collections import deque

import numpy as np

from .state import StateField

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

    def state_fields(self, width: int) -> tuple[StateField, ...]:
        """Its memory: the d inputs waiting, oldest first (``line``, (d, width); empty before
        the first input); none for d = 0."""
        if self.samples == 0:
            return ()
        return (StateField("line", (self.samples, int(width)), "delays", flag="line"),)

    def state_values(self) -> list:
        if self.samples == 0:
            return []
        return [np.array(list(self._line)) if self._line else None]

    def put_state_values(self, values: list) -> None:
        if self.samples == 0:
            return
        line = values[0]
        self._line = deque() if line is None else deque(np.array(row) for row in line)

    def push(self, value: np.ndarray) -> np.ndarray:
        """Add this sample's input; return the one d samples old."""
        if not self._line:
            self._line.extend(np.array(value, float) for _ in range(self.samples))
        self._line.append(np.array(value, float))
        return self._line.popleft()
