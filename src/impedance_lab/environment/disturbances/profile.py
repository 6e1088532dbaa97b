"""The wrench-profile concept: a 3-vector of time, w(t) [N or N·m], in world axes.

A disturbance's force and torque (:class:`~.wrench.WrenchDisturbance`) are each one such
profile. A plug-in subclass sets ``Config`` (its keys) and implements :meth:`__call__`. For the
compiled engine, each built-in profile overrides :meth:`to_compiled` with its C++ law
(``_core/src/profiles/``), evaluated at every RK4 stage's time; any other profile (a user's)
compiles through this base class's :meth:`to_compiled`, tabulated at the RK4 stage times, as
K_e(t) is.
"""

from __future__ import annotations

import abc
from typing import TYPE_CHECKING, Any, ClassVar

import numpy as np
from pydantic import BaseModel

from ...contract import TIMES, Contract, vector
from ...plugins import BuildContext, PluginConfig

if TYPE_CHECKING:
    from ...simulation.context import CompileContext

__all__ = ["WrenchProfile"]


class WrenchProfile(abc.ABC):
    """w(t): a force [N] or a torque [N·m] in world axes, shape (3,)."""

    Config: ClassVar[type[BaseModel]] = PluginConfig
    #: Its hooks and what each returns (read by the plug-in guard).
    contract: ClassVar[Contract] = Contract(
        3,
        {"__call__": vector("a force [N] or torque [N·m] in world axes"),
         "sample": vector("", TIMES, 3,
                          words="a float array of shape (len(times), 3) [N | N·m], finite")},
    )  # fmt: skip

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

    def describe(self) -> str:
        """One line for the run's outputs: by default the class's name (the profile's kind)."""
        return type(self).__name__

    def to_compiled(self, ctx: CompileContext) -> Any:
        """The compiled ``TabulatedWrench``: w at the RK4 stage times t_i, t_i + h/2, t_i + h,
        shape (N·substeps, 9) (the three stages' x, y, z side by side), through
        :meth:`sample` (so any profile compiles)."""
        times = ctx.stage_times
        values = self.sample(times).reshape(len(times), 9)
        o = ctx.engine.stages.TabulatedWrenchOptions()
        o.stage = ctx.finite(values, (len(times), 9), "environment.disturbances")
        return ctx.engine.stages.TabulatedWrench(o)
