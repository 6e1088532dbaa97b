"""The profile concepts (x_d(t), f_d(t)) and the paper's cycloidal law.

The paper uses a cycloidal law (Section 5), spec reconstruction:

    s(t) = t/T − sin(2πt/T)/(2π),  clipped to [0, 1]
    ṡ(t) = (1 − cos(2πt/T))/T,     s̈(t) = 2π sin(2πt/T)/T²
"""

from __future__ import annotations

import abc
import math
from typing import Any, ClassVar, NamedTuple

import numpy as np
from pydantic import BaseModel

from ..plugins import BuildContext, PluginConfig

__all__ = ["DesiredMotion", "ForceProfile", "PositionProfile", "cycloid"]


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

    @classmethod
    def from_config(cls, config: Any, ctx: BuildContext) -> PositionProfile:
        """Build from a validated config (``kind`` excluded from the keyword arguments)."""
        return cls(**config.model_dump(exclude={"kind"}))

    @abc.abstractmethod
    def __call__(self, t: float) -> DesiredMotion:
        """Desired position, velocity and acceleration at ``t`` [s]."""


class ForceProfile(abc.ABC):
    """f_d(t): desired normal contact force [N]; a plug-in sets ``Config`` and ``from_config``."""

    Config: ClassVar[type[BaseModel]] = PluginConfig

    @classmethod
    def from_config(cls, config: Any, ctx: BuildContext) -> ForceProfile:
        """Build from a validated config (``kind`` excluded from the keyword arguments)."""
        return cls(**config.model_dump(exclude={"kind"}))

    @abc.abstractmethod
    def __call__(self, t: float) -> float:
        """Desired force at ``t`` [s], in N."""
