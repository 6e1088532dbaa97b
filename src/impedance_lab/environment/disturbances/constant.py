"""A constant wrench profile."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np
from pydantic import Field

from ...plugins import PluginConfig
from .profile import WrenchProfile

if TYPE_CHECKING:
    from ...simulation.context import CompileContext

__all__ = ["ConstantWrench"]


class ConstantWrenchConfig(PluginConfig):
    """w(t) = value for every t."""

    value: list[float] = Field(
        min_length=3, max_length=3, description="x, y, z in world axes [N | N·m]"
    )


class ConstantWrench(WrenchProfile):
    """w(t) = value [N | N·m], world axes.

    Args:
        value: The vector, shape (3,) [N | N·m].
    """

    Config = ConstantWrenchConfig

    def __init__(self, value) -> None:
        self.value = np.asarray(value, dtype=float).reshape(3)

    def __call__(self, t: float) -> np.ndarray:
        return self.value

    def sample(self, times: np.ndarray) -> np.ndarray:
        t = np.asarray(times, float)
        return np.broadcast_to(self.value, t.shape + (3,)).copy()

    def to_compiled(self, ctx: CompileContext) -> Any:
        """The C++ law (``_core/src/profiles/constant_wrench.cpp``)."""
        o = ctx.engine.stages.ConstantWrenchOptions()
        o.value = self.value
        return ctx.engine.stages.ConstantWrench(o)
