"""Tabulated wall stiffness, linearly interpolated."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Annotated, Any

import numpy as np
from pydantic import Field

from ...exceptions import ShapeError
from .profile import StiffnessConfig, StiffnessProfile

__all__ = ["TabulatedStiffness"]


class TableStiffnessConfig(StiffnessConfig):
    """K_e(t) interpolated in a table, held constant outside it."""

    times: list[float] = Field(min_length=1, description="strictly increasing sample times [s]")
    values: list[Annotated[float, Field(ge=0)]] = Field(
        min_length=1, description="K_e at those times [N/m]"
    )

    def model_post_init(self, __context: Any) -> None:
        if len(self.times) != len(self.values):
            raise ValueError(
                f"times and values must have the same length ({len(self.times)} vs {len(self.values)})"
            )
        if any(b <= a for a, b in zip(self.times, self.times[1:], strict=False)):
            raise ValueError("times must be strictly increasing")


class TabulatedStiffness(StiffnessProfile):
    """K_e(t) linearly interpolated in a table, held constant outside it [N/m].

    Args:
        times: Strictly increasing sample times [s].
        values: Stiffness at those times [N/m], non-negative.
    """

    Config = TableStiffnessConfig

    def __init__(self, times: Sequence[float], values: Sequence[float]) -> None:
        self.times = np.asarray(times, dtype=float)
        self.values = np.asarray(values, dtype=float)
        if self.times.ndim != 1 or self.times.shape != self.values.shape or len(self.times) < 1:
            raise ShapeError("values", self.times.shape, self.values.shape)
        if np.any(np.diff(self.times) <= 0):
            raise ValueError("times must be strictly increasing")

    def __call__(self, t: float) -> float:
        return float(np.interp(t, self.times, self.values))

    def sample(self, times: np.ndarray) -> np.ndarray:
        return np.interp(np.asarray(times, float), self.times, self.values)
