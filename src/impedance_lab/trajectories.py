"""Desired position and force profiles of a task.

The paper uses a cycloidal law (Section 5), spec reconstruction:

    s(t) = t/T − sin(2πt/T)/(2π),  clipped to [0, 1]
    ṡ(t) = (1 − cos(2πt/T))/T,     s̈(t) = 2π sin(2πt/T)/T²

A position profile returns (x_d, ẋ_d, ẍ_d) in task coordinates; a force profile returns the
desired normal force f_d [N] (pushing into the wall). Adding a profile means subclassing one
of the two bases.
"""

from __future__ import annotations

import abc
import math
from typing import NamedTuple

import numpy as np

__all__ = [
    "ConstantForce",
    "ConstantPosition",
    "CycloidalForce",
    "CycloidalPosition",
    "DesiredMotion",
    "ForceProfile",
    "PositionProfile",
    "cycloid",
]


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
    """x_d(t) in task coordinates."""

    @abc.abstractmethod
    def __call__(self, t: float) -> DesiredMotion:
        """Desired position, velocity and acceleration at ``t`` [s]."""


class ConstantPosition(PositionProfile):
    """x_d(t) = position, at rest."""

    def __init__(self, position) -> None:
        self.position = np.asarray(position, dtype=float)
        self._zero = np.zeros_like(self.position)

    def __call__(self, t: float) -> DesiredMotion:
        return DesiredMotion(self.position, self._zero, self._zero)


class CycloidalPosition(PositionProfile):
    """x_d(t) = start + (goal − start)·s(t − t₀) with the cycloidal s over ``duration`` [s]."""

    def __init__(self, start, goal, duration: float, start_time: float = 0.0) -> None:
        self.start = np.asarray(start, dtype=float)
        self.goal = np.asarray(goal, dtype=float)
        self.duration = float(duration)
        self.start_time = float(start_time)
        self._delta = self.goal - self.start

    def __call__(self, t: float) -> DesiredMotion:
        s, ds, dds = cycloid(t - self.start_time, self.duration)
        d = self._delta
        return DesiredMotion(self.start + s * d, ds * d, dds * d)


class ForceProfile(abc.ABC):
    """f_d(t): desired normal contact force [N]."""

    @abc.abstractmethod
    def __call__(self, t: float) -> float:
        """Desired force at ``t`` [s], in N."""


class ConstantForce(ForceProfile):
    """f_d(t) = value [N]."""

    def __init__(self, value: float) -> None:
        self.value = float(value)

    def __call__(self, t: float) -> float:
        return self.value


class CycloidalForce(ForceProfile):
    """f_d(t) = F·s(t − t₀), from 0 to F [N] over ``duration`` [s] (spec: F = 50 N, T = 3 s)."""

    def __init__(self, magnitude: float, duration: float, start_time: float = 0.0) -> None:
        self.magnitude = float(magnitude)
        self.duration = float(duration)
        self.start_time = float(start_time)

    def __call__(self, t: float) -> float:
        return self.magnitude * cycloid(t - self.start_time, self.duration)[0]
