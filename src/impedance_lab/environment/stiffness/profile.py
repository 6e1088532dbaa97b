"""The stiffness-profile concept: K_e(t) [N/m] of the wall (eq. 3)."""

from __future__ import annotations

import abc
from typing import TYPE_CHECKING, Any, ClassVar

import numpy as np
from pydantic import BaseModel, Field

from ...contract import TIMES, Contract, number, vector
from ...plugins import BuildContext, PluginConfig

if TYPE_CHECKING:
    from ...simulation.context import CompileContext

__all__ = ["ScaledStiffness", "StiffnessConfig", "StiffnessProfile"]


class StiffnessConfig(PluginConfig):
    """Keys every built-in stiffness profile has."""

    scale: float = Field(1.0, gt=0, description="multiplies K_e(t), for sweeps [-]")


class StiffnessProfile(abc.ABC):
    """Environment stiffness K_e(t) [N/m].

    A plug-in subclass sets ``Config`` (its keys) and implements :meth:`__call__`; the default
    :meth:`from_config` passes the config's keys to the constructor.
    """

    Config: ClassVar[type[BaseModel]] = PluginConfig
    #: Its hooks and what each returns (read by the plug-in guard).
    contract: ClassVar[Contract] = Contract(
        3,
        {"__call__": number("K_e [N/m]: one finite real number"),
         "sample": vector("", TIMES, words="K_e [N/m]: a float array shaped like times, finite")},
    )  # fmt: skip

    @classmethod
    def from_config(cls, config: Any, ctx: BuildContext) -> StiffnessProfile:
        """Build from a validated config: the keys other than ``kind`` and ``scale`` go to the
        constructor; ``scale`` (if the config has it) multiplies the profile."""
        profile = cls(**config.model_dump(exclude={"kind", "scale"}))
        return profile.scaled(getattr(config, "scale", 1.0))

    def scaled(self, factor: float) -> StiffnessProfile:
        """This profile times ``factor`` [-] (itself when the factor is 1)."""
        return self if factor == 1.0 else ScaledStiffness(self, factor)

    @abc.abstractmethod
    def __call__(self, t: float) -> float:
        """K_e at time ``t`` [s], in N/m."""

    def sample(self, times: np.ndarray) -> np.ndarray:
        """K_e at many times [s] at once [N/m], shaped like ``times``.

        The compiled engine tabulates K_e(t) with it (at the samples and the RK4 stage times).
        This default calls the profile once per time; a profile may override it with array
        arithmetic (the same values to round-off).
        """
        t = np.asarray(times, float)
        return np.array([float(self(v)) for v in t.ravel().tolist()]).reshape(t.shape)

    def describe(self) -> str:
        """One line for the run's outputs: by default the class's name (the profile's kind)."""
        return type(self).__name__

    def to_compiled(self, ctx: CompileContext) -> tuple[np.ndarray, np.ndarray]:
        """K_e(t) tabulated for the compiled engine [N/m]: at the samples (N + 1,) and at the
        RK4 stage times (N·substeps, 3), through :meth:`sample` (so any profile compiles);
        once per group of cells sharing this profile (the loop copies the tables)."""

        def tables() -> tuple[np.ndarray, np.ndarray]:
            at_samples = ctx.finite(
                self.sample(ctx.sample_times), (ctx.samples,), "environment.stiffness"
            )
            times = ctx.stage_times
            at_stages = ctx.finite(self.sample(times), times.shape, "environment.stiffness")
            return at_samples, at_stages

        return ctx.cached_for(self, "stiffness tables", tables)


class ScaledStiffness(StiffnessProfile):
    """K_e(t) = factor · inner(t) [N/m].

    Args:
        inner: The profile scaled.
        factor: The factor [-].
    """

    def __init__(self, inner: StiffnessProfile, factor: float) -> None:
        self.inner = inner
        self.factor = float(factor)

    def __call__(self, t: float) -> float:
        return self.factor * self.inner(t)

    def sample(self, times: np.ndarray) -> np.ndarray:
        return self.factor * self.inner.sample(times)
