"""The environment: a frictionless plane wall with a unilateral spring–damper (paper eq. 3).

For a wall through ``point`` with outward unit normal n (pointing out of the wall, towards the
robot), the penetration of the tool origin p is δ = n·(point − p) [m]. The force the tool
exerts on the environment is, along −n only (frictionless):

    f_e = (K_e(t) δ + B_e δ̇) · (−n)   for δ > 0,      f_e = 0   for δ ≤ 0      (eq. 3)

with stiffness K_e(t) [N/m] from a pluggable profile (constant, the paper's eq. 24, tabulated)
and damping B_e [N·s/m] acting on the normal velocity. The measured force is a sensor reading
of the true force (exact unless noise is configured), kept apart from it.
"""

from __future__ import annotations

import abc
import math
from collections.abc import Sequence

import numpy as np

from .exceptions import ShapeError

__all__ = [
    "ConstantStiffness",
    "ForceSensor",
    "PaperStiffness",
    "StiffnessProfile",
    "TabulatedStiffness",
    "Wall",
]


class StiffnessProfile(abc.ABC):
    """Environment stiffness K_e(t) [N/m]."""

    @abc.abstractmethod
    def __call__(self, t: float) -> float:
        """K_e at time ``t`` [s], in N/m."""


class ConstantStiffness(StiffnessProfile):
    """K_e(t) = value [N/m]."""

    def __init__(self, value: float) -> None:
        self.value = float(value)

    def __call__(self, t: float) -> float:
        return self.value


class PaperStiffness(StiffnessProfile):
    """The paper's time-varying stiffness (eq. 24) [N/m]:

    K_e(t) = K₀ + ΔK sin(πt/2)          for 0 ≤ t < t_s
    K_e(t) = K₀ e^(−r (t − t_s))         for t ≥ t_s

    with K₀ = 10000 N/m, ΔK = 1000 N/m, t_s = 2 s, r = 0.25 1/s.
    """

    def __init__(
        self,
        base: float = 10000.0,
        amplitude: float = 1000.0,
        switch_time: float = 2.0,
        decay_rate: float = 0.25,
    ) -> None:
        self.base = float(base)
        self.amplitude = float(amplitude)
        self.switch_time = float(switch_time)
        self.decay_rate = float(decay_rate)

    def __call__(self, t: float) -> float:
        if t < self.switch_time:
            return self.base + self.amplitude * math.sin(math.pi * t / 2.0)
        return self.base * math.exp(-self.decay_rate * (t - self.switch_time))


class TabulatedStiffness(StiffnessProfile):
    """K_e(t) linearly interpolated in a table, held constant outside it [N/m].

    Args:
        times: Strictly increasing sample times [s].
        values: Stiffness at those times [N/m], non-negative.
    """

    def __init__(self, times: Sequence[float], values: Sequence[float]) -> None:
        self.times = np.asarray(times, dtype=float)
        self.values = np.asarray(values, dtype=float)
        if self.times.ndim != 1 or self.times.shape != self.values.shape or len(self.times) < 1:
            raise ShapeError("values", self.times.shape, self.values.shape)
        if np.any(np.diff(self.times) <= 0):
            raise ValueError("times must be strictly increasing")

    def __call__(self, t: float) -> float:
        return float(np.interp(t, self.times, self.values))


class Wall:
    """A frictionless plane wall with a unilateral spring–damper contact (eq. 3).

    Args:
        point: A point of the wall surface in the world [m], shape (3,).
        normal: Outward normal (towards the robot), normalised here, shape (3,).
        stiffness: Profile K_e(t) [N/m].
        damping: B_e [N·s/m] on the normal velocity.
    """

    def __init__(self, point, normal, stiffness: StiffnessProfile, damping: float) -> None:
        point = np.asarray(point, dtype=float)
        normal = np.asarray(normal, dtype=float)
        if point.shape != (3,):
            raise ShapeError("wall.point", (3,), point.shape)
        if normal.shape != (3,):
            raise ShapeError("wall.normal", (3,), normal.shape)
        norm = float(np.linalg.norm(normal))
        if norm == 0.0:
            raise ValueError("wall normal must be non-zero")
        self.point = point
        self.normal = normal / norm
        self.stiffness = stiffness
        self.damping = float(damping)
        self._n0, self._n1, self._n2 = (float(c) for c in self.normal)
        #: n·point [m]: the penetration of a point p is δ = offset − n·p.
        self.offset = float(self.normal @ self.point)

    def penetration(self, position) -> float:
        """δ = n·(point − p) [m]; positive when the tool is inside the wall."""
        return self.offset - float(self.normal @ np.asarray(position, float))

    def normal_force(self, t: float, position, velocity) -> float:
        """Magnitude of f_e along −n [N] for tool position [m] and velocity [m/s] (eq. 3)."""
        n0, n1, n2 = self._n0, self._n1, self._n2
        delta = self.offset - (n0 * position[0] + n1 * position[1] + n2 * position[2])
        if delta <= 0.0:
            return 0.0
        delta_dot = -(n0 * velocity[0] + n1 * velocity[1] + n2 * velocity[2])  # [m/s]
        return self.stiffness(t) * delta + self.damping * delta_dot

    def force_on_environment(self, t: float, position, velocity) -> np.ndarray:
        """f_e, the force the tool exerts on the wall, in world axes [N], shape (3,)."""
        return -self.normal_force(t, position, velocity) * self.normal


class ForceSensor:
    """Wrist force sensor: measured = true + zero-mean Gaussian noise (σ in N), seeded.

    Args:
        noise_std: Standard deviation of the noise per axis [N]; 0 gives exact readings.
        seed: Seed of the noise generator (runs are repeatable).
    """

    def __init__(self, noise_std: float = 0.0, seed: int = 0) -> None:
        self.noise_std = float(noise_std)
        self.seed = int(seed)
        self.reset()

    def reset(self) -> None:
        """Restart the noise sequence."""
        self._rng = np.random.default_rng(self.seed)

    def measure(self, force: np.ndarray) -> np.ndarray:
        """A reading of ``force`` [N]."""
        if self.noise_std == 0.0:
            return force
        return force + self._rng.normal(0.0, self.noise_std, size=force.shape)
