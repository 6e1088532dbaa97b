"""The profile concepts (x_d(t), f_d(t)) and the paper's cycloidal law.

The paper uses a cycloidal law (Section 5); the law is our reconstruction (docs/experiment.md):

    s(t) = t/T − sin(2πt/T)/(2π),  clipped to [0, 1]
    ṡ(t) = (1 − cos(2πt/T))/T,     s̈(t) = 2π sin(2πt/T)/T²
"""

from __future__ import annotations

import abc
import math
from typing import TYPE_CHECKING, Any, ClassVar, NamedTuple

import numpy as np
from pydantic import BaseModel

from ..contract import SIZE, TIMES, VECTOR, Contract, motion, number, vector
from ..plugins import BuildContext, PluginConfig

if TYPE_CHECKING:
    from ..simulation.context import CompileContext

__all__ = ["DesiredMotion", "ForceProfile", "PositionProfile", "cycloid", "cycloid_array"]


def cycloid(t: float, duration: float) -> tuple[float, float, float]:
    """Cycloidal law (s, ṡ [1/s], s̈ [1/s²]) at ``t`` [s] over ``duration`` [s], clipped."""
    if t <= 0.0:
        return 0.0, 0.0, 0.0
    if t >= duration:
        return 1.0, 0.0, 0.0
    w = 2.0 * math.pi / duration
    return (
        t / duration - math.sin(w * t) / (2.0 * math.pi),
        (1.0 - math.cos(w * t)) / duration,
        w * math.sin(w * t) / duration,
    )


def cycloid_array(t: np.ndarray, duration: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """:func:`cycloid` at many times ``t`` [s] at once (numpy), each result shaped like ``t``."""
    t = np.asarray(t, dtype=float)
    w = 2.0 * math.pi / duration
    inside = (t > 0.0) & (t < duration)
    sin, cos = np.sin(w * t), np.cos(w * t)
    s = np.where(inside, t / duration - sin / (2.0 * math.pi), np.where(t <= 0.0, 0.0, 1.0))
    ds = np.where(inside, (1.0 - cos) / duration, 0.0)
    dds = np.where(inside, w * sin / duration, 0.0)
    return s, ds, dds


class DesiredMotion(NamedTuple):
    """Desired task motion at one instant.

    Attributes:
        position: x_d [m | rad], shape (n,).
        velocity: ẋ_d [m/s | rad/s], shape (n,).
        acceleration: ẍ_d [m/s² | rad/s²], shape (n,).
    """

    position: np.ndarray
    velocity: np.ndarray
    acceleration: np.ndarray


class PositionProfile(abc.ABC):
    """x_d(t) in task coordinates; a plug-in sets ``Config`` and ``from_config``."""

    Config: ClassVar[type[BaseModel]] = PluginConfig
    #: Its hooks and what each returns (read by the plug-in guard).
    contract: ClassVar[Contract] = Contract(
        "robot.n_task",
        {"__call__": motion("a DesiredMotion(position, velocity, acceleration) "
                            "[m | rad, /s, /s²], each " + VECTOR, SIZE),
         "sample": motion("a DesiredMotion of arrays of shape (len(times), {size}), finite",
                          TIMES, SIZE)},
    )  # fmt: skip

    @classmethod
    def from_config(cls, config: Any, ctx: BuildContext) -> PositionProfile:
        """Build from a validated config (``kind`` excluded from the keyword arguments)."""
        return cls(**config.model_dump(exclude={"kind"}))

    @abc.abstractmethod
    def __call__(self, t: float) -> DesiredMotion:
        """Desired position, velocity and acceleration at ``t`` [s]."""

    def sample(self, times: np.ndarray) -> DesiredMotion:
        """The profile at many times [s] at once: each field of shape (len(times), n).

        The compiled engine tabulates x_d(t) with it. This default calls the profile once per
        time; a profile may override it with array arithmetic (same values to round-off).
        """
        rows = [self(t) for t in np.asarray(times, float).tolist()]
        return DesiredMotion(
            np.array([r.position for r in rows], dtype=float),
            np.array([r.velocity for r in rows], dtype=float),
            np.array([r.acceleration for r in rows], dtype=float),
        )

    def describe(self) -> str:
        """One line for the run's outputs: by default the class's name (the profile's kind)."""
        return type(self).__name__

    def to_compiled(self, ctx: CompileContext) -> DesiredMotion:
        """x_d, ẋ_d, ẍ_d tabulated at the samples for the compiled engine, each (N + 1, n),
        through :meth:`sample` (so any profile compiles)."""
        return self.sample(ctx.sample_times)


class ForceProfile(abc.ABC):
    """f_d(t): desired normal contact force [N]; a plug-in sets ``Config`` and ``from_config``."""

    Config: ClassVar[type[BaseModel]] = PluginConfig
    #: Its hooks and what each returns (read by the plug-in guard).
    contract: ClassVar[Contract] = Contract(
        3,
        {"__call__": number("f_d [N]: one finite real number"),
         "sample": vector("", TIMES, words="f_d [N]: a float array shaped like times, finite")},
    )  # fmt: skip

    @classmethod
    def from_config(cls, config: Any, ctx: BuildContext) -> ForceProfile:
        """Build from a validated config (``kind`` excluded from the keyword arguments)."""
        return cls(**config.model_dump(exclude={"kind"}))

    @abc.abstractmethod
    def __call__(self, t: float) -> float:
        """Desired force at ``t`` [s], in N."""

    def sample(self, times: np.ndarray) -> np.ndarray:
        """f_d at many times [s] at once [N], shape (len(times),) (default: one call each)."""
        return np.array([float(self(t)) for t in np.asarray(times, float).tolist()])

    def describe(self) -> str:
        """One line for the run's outputs: by default the class's name (the profile's kind)."""
        return type(self).__name__

    def to_compiled(self, ctx: CompileContext) -> np.ndarray:
        """f_d tabulated at the samples for the compiled engine [N], (N + 1,)."""
        return self.sample(ctx.sample_times)
