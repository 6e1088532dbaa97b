"""A circular arc at a given angular speed, in a plane of two translational task axes."""

from __future__ import annotations

import math
from typing import Any, Literal

import numpy as np
from pydantic import Field

from ..plugins import BuildContext, PluginConfig
from .profile import DesiredMotion, PositionProfile

__all__ = ["ArcPosition"]


class ArcPositionConfig(PluginConfig):
    """Around ``center`` on a circle of ``radius`` in the plane of two task axes."""

    center: list[float] = Field(
        description="task coordinates of the center, one per task axis (the axes outside "
        "the plane are held there) [m | rad]"
    )
    radius: float = Field(gt=0, description="R [m]")
    plane: list[Literal["x", "y", "z"]] = Field(
        ["x", "y"],
        min_length=2,
        max_length=2,
        description="the two task axes (e₁, e₂) of the circle's plane [-]",
    )
    start_angle: float = Field(0.0, description="θ₀, from e₁ towards e₂ [rad]")
    angular_speed: float = Field(description="ω, + from e₁ towards e₂ [rad/s]")
    ramp: float = Field(
        0.0, ge=0, description="T_r: θ̇ rises from 0 to ω by the cycloidal law over it [s]"
    )


class ArcPosition(PositionProfile):
    """x_d(t) = c + R (cos θ e₁ + sin θ e₂) with θ(t) = θ₀ + ω φ(t), where φ̇ rises from 0 to
    1 over the ramp T_r by the cycloidal law (φ̇ = t/T_r − sin(2πt/T_r)/(2π)), then φ̇ = 1:

        φ = t²/(2T_r) + T_r (cos(2πt/T_r) − 1)/(4π²)   (t < T_r),   φ = t − T_r/2 after;

    ẋ_d = R θ̇ (−sin θ e₁ + cos θ e₂), ẍ_d = R θ̈ (−sin θ e₁ + cos θ e₂) − R θ̇² (cos θ e₁ +
    sin θ e₂). With T_r = 0 the speed ωR starts at once.

    Args:
        center: Task coordinates of c [m | rad], shape (n,).
        radius: R [m].
        axes: Task-row indices of e₁ and e₂.
        start_angle: θ₀ [rad].
        angular_speed: ω [rad/s].
        ramp: T_r [s].
    """

    Config = ArcPositionConfig

    def __init__(
        self,
        center,
        radius: float,
        axes: tuple[int, int],
        start_angle: float,
        angular_speed: float,
        ramp: float = 0.0,
    ) -> None:
        self.center = np.asarray(center, dtype=float)
        self.radius = float(radius)
        self.axes = (int(axes[0]), int(axes[1]))
        self.start_angle = float(start_angle)
        self.angular_speed = float(angular_speed)
        self.ramp = float(ramp)

    @classmethod
    def from_config(cls, config: Any, ctx: BuildContext) -> ArcPosition:
        center = ctx.per_axis("center", config.center)
        axes = list(ctx.robot.task_axes)
        rows = []
        for name in config.plane:
            if name not in axes:
                ctx.problem("plane", f"'{name}' is not a task axis (task axes: {axes})")
            else:
                rows.append(axes.index(name))
        if len(rows) == 2 and rows[0] == rows[1]:
            ctx.problem("plane", "needs two different axes")
        ctx.check()
        return cls(
            center,
            config.radius,
            (rows[0], rows[1]),
            config.start_angle,
            config.angular_speed,
            config.ramp,
        )

    def _phase(self, t: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(φ [s], φ̇ [-], φ̈ [1/s]) at times t [s] (0 before t = 0)."""
        t = np.maximum(np.asarray(t, float), 0.0)
        Tr = self.ramp
        if Tr == 0.0:
            return t, np.ones(t.shape), np.zeros(t.shape)
        w = 2.0 * math.pi / Tr
        inside = t < Tr
        phi = np.where(
            inside, t * t / (2 * Tr) + Tr * (np.cos(w * t) - 1) / (4 * math.pi**2), t - Tr / 2
        )
        dphi = np.where(inside, t / Tr - np.sin(w * t) / (2 * math.pi), 1.0)
        ddphi = np.where(inside, (1.0 - np.cos(w * t)) / Tr, 0.0)
        return phi, dphi, ddphi

    def sample(self, times: np.ndarray) -> DesiredMotion:
        phi, dphi, ddphi = self._phase(times)
        w, R = self.angular_speed, self.radius
        theta, dtheta, ddtheta = self.start_angle + w * phi, w * dphi, w * ddphi
        c, s = np.cos(theta), np.sin(theta)
        m = len(phi)
        x = np.broadcast_to(self.center, (m, len(self.center))).copy()
        dx = np.zeros_like(x)
        ddx = np.zeros_like(x)
        i, j = self.axes
        x[:, i] += R * c
        x[:, j] += R * s
        dx[:, i] = -R * dtheta * s
        dx[:, j] = R * dtheta * c
        ddx[:, i] = -R * ddtheta * s - R * dtheta**2 * c
        ddx[:, j] = R * ddtheta * c - R * dtheta**2 * s
        return DesiredMotion(x, dx, ddx)

    def __call__(self, t: float) -> DesiredMotion:
        # The scalar twin of :meth:`sample` (the Python engine calls it every period).
        t = max(float(t), 0.0)
        Tr, w, R = self.ramp, self.angular_speed, self.radius
        if Tr == 0.0:
            phi, dphi, ddphi = t, 1.0, 0.0
        elif t < Tr:
            k = 2.0 * math.pi / Tr
            phi = t * t / (2 * Tr) + Tr * (math.cos(k * t) - 1) / (4 * math.pi**2)
            dphi = t / Tr - math.sin(k * t) / (2 * math.pi)
            ddphi = (1.0 - math.cos(k * t)) / Tr
        else:
            phi, dphi, ddphi = t - Tr / 2, 1.0, 0.0
        theta, dtheta, ddtheta = self.start_angle + w * phi, w * dphi, w * ddphi
        c, s = math.cos(theta), math.sin(theta)
        x = self.center.copy()
        dx = np.zeros_like(x)
        ddx = np.zeros_like(x)
        i, j = self.axes
        x[i] += R * c
        x[j] += R * s
        dx[i] = -R * dtheta * s
        dx[j] = R * dtheta * c
        ddx[i] = -R * ddtheta * s - R * dtheta**2 * c
        ddx[j] = R * ddtheta * c - R * dtheta**2 * s
        return DesiredMotion(x, dx, ddx)
