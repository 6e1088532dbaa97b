"""Fixed-step integrators for the plant.

The paper integrates the robot with the classic 4th-order Runge–Kutta method at the control
period (Section 5); the torque is held constant over the step (zero-order hold).
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

__all__ = ["rk4_step"]


def rk4_step(
    f: Callable[[float, np.ndarray], np.ndarray], t: float, y: np.ndarray, h: float
) -> np.ndarray:
    """One classic Runge–Kutta 4 step of ẏ = f(t, y).

    y(t + h) ≈ y + h/6 (k₁ + 2k₂ + 2k₃ + k₄), local error O(h⁵).

    Args:
        f: Right-hand side, returning ẏ with y's shape.
        t: Time at the start of the step [s].
        y: State at t.
        h: Step [s].
    """
    k1 = f(t, y)
    k2 = f(t + 0.5 * h, y + 0.5 * h * k1)
    k3 = f(t + 0.5 * h, y + 0.5 * h * k2)
    k4 = f(t + h, y + h * k3)
    return y + (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4)
