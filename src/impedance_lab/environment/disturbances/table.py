"""A tabulated wrench profile, linearly interpolated in time."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np
from pydantic import Field

from ...plugins import PluginConfig
from .profile import WrenchProfile

if TYPE_CHECKING:
    from ...simulation.context import CompileContext

__all__ = ["TabulatedWrench"]


class TableWrenchConfig(PluginConfig):
    """w(t) piecewise-linear through (times, values), held at the end values outside."""

    times: list[float] = Field(min_length=1, description="strictly increasing sample times [s]")
    values: list[list[float]] = Field(
        min_length=1, description="one x, y, z vector per time, world axes [N | N·m]"
    )

    def model_post_init(self, __context: Any) -> None:
        if len(self.times) != len(self.values):
            raise ValueError(
                f"times and values need equal lengths ({len(self.times)} vs {len(self.values)})"
            )
        for i, row in enumerate(self.values):
            if len(row) != 3:
                raise ValueError(f"values[{i}] needs 3 numbers (x, y, z), got {len(row)}")
        for i, (a, b) in enumerate(zip(self.times, self.times[1:], strict=False)):
            if not b > a:
                raise ValueError(
                    f"times must be strictly increasing (times[{i + 1}] = {b:g} s after "
                    f"times[{i}] = {a:g} s)"
                )


class TabulatedWrench(WrenchProfile):
    """w(t) linearly interpolated between (tᵢ, wᵢ), held at w₀ before t₀ and at the last
    value after the last time [N | N·m].

    Args:
        times: Strictly increasing times [s], shape (m,).
        values: Vectors at those times [N | N·m], shape (m, 3).
    """

    Config = TableWrenchConfig

    def __init__(self, times, values) -> None:
        self.times = np.asarray(times, dtype=float)
        self.values = np.asarray(values, dtype=float).reshape(len(self.times), 3)
        if np.any(np.diff(self.times) <= 0):
            raise ValueError("times must be strictly increasing")

    def __call__(self, t: float) -> np.ndarray:
        return np.array([np.interp(t, self.times, self.values[:, i]) for i in range(3)])

    def sample(self, times: np.ndarray) -> np.ndarray:
        t = np.asarray(times, float)
        return np.stack([np.interp(t, self.times, self.values[:, i]) for i in range(3)], axis=-1)

    def to_compiled(self, ctx: CompileContext) -> Any:
        """The C++ law (``_core/src/profiles/table_wrench.cpp``: numpy.interp per axis)."""
        o = ctx.engine.stages.TableWrenchOptions()
        o.times = self.times
        o.values = np.ascontiguousarray(self.values)
        return ctx.engine.stages.TableWrench(o)
