"""The wrench-profile concept: a 3-vector of time, w(t) [N or N·m], in world axes.

A disturbance's force and torque (:class:`~.wrench.WrenchDisturbance`) are each one such
profile. A plug-in subclass sets ``Config`` (its keys) and implements :meth:`__call__`; the
compiled engine gets the profile tabulated at the RK4 stage times (:meth:`to_compiled`), as
K_e(t) is, so any profile (a user's included) compiles.
"""

from __future__ import annotations

import abc
from typing import Any, ClassVar

import numpy as np
from pydantic import BaseModel

from ...plugins import BuildContext, PluginConfig

__all__ = ["WrenchProfile"]


class WrenchProfile(abc.ABC):
    """w(t): a force [N] or a torque [N·m] in world axes, shape (3,)."""

    Config: ClassVar[type[BaseModel]] = PluginConfig

    @classmethod
    def from_config(cls, config: Any, ctx: BuildContext) -> WrenchProfile:
        """Build from a validated config (``kind`` excluded from the keyword arguments)."""
        return cls(**config.model_dump(exclude={"kind"}))

    @abc.abstractmethod
    def __call__(self, t: float) -> np.ndarray:
        """w at time ``t`` [s], shape (3,) [N | N·m]."""

    def sample(self, times: np.ndarray) -> np.ndarray:
        """w at many times [s] at once, shape ``times.shape + (3,)``.

        This default calls the profile once per time; a profile may override it with array
        arithmetic (the same values to round-off).
        """
        t = np.asarray(times, float)
        rows = [np.asarray(self(v), float) for v in t.ravel().tolist()]
        return np.array(rows, dtype=float).reshape(t.shape + (3,))

    def to_compiled(self, ctx: Any) -> np.ndarray:
        """w at the RK4 stage times t_i, t_i + h/2, t_i + h for the compiled engine,
        shape (N·substeps, 9): the three stages' x, y, z side by side."""
        times = ctx.stage_times
        values = self.sample(times).reshape(len(times), 9)
        return ctx.finite(values, (len(times), 9), "environment.disturbances")
