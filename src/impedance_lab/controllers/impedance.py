"""Cartesian impedance control (Hogan 1985), as in Ott's and franka_ros' examples."""

from __future__ import annotations

from typing import TYPE_CHECKING, Annotated, Any

import numpy as np
from pydantic import Field

from ..plugins import BuildContext, PluginConfig
from ..robot.model import RobotModel
from ..signals import Sample, Target
from .controller import Controller, per_axis

if TYPE_CHECKING:
    from ..simulation.context import CompileContext

__all__ = ["ImpedanceController"]

NonNegative = Annotated[float, Field(ge=0)]


class ImpedanceConfig(PluginConfig):
    """τ = g(q) [+ C q̇] + Jᵀ(K e + D ė) + Jᵀ f_d, no inertia shaping."""

    K: NonNegative | list[NonNegative] = Field(
        description="diag K, scalar (every axis) or one per task axis [N/m | N·m/rad]"
    )
    D: NonNegative | list[NonNegative] = Field(
        description="diag D, scalar (every axis) or one per task axis [N·s/m | N·m·s/rad]"
    )
    coriolis: bool = Field(True, description="add the believed C(q, q̇) q̇ [-]")
    force_feedforward: bool = Field(True, description="add Jᵀ f_d [-]")


class ImpedanceController(Controller):
    """Hogan's impedance control in its Cartesian form without inertia shaping:

        τ = g(q) + C(q, q̇) q̇ + Jᵀ (K (x_d − x) + D (ẋ_d − ẋ)) + Jᵀ f_d

    (Hogan 1985, Part I, the stiffness/damping law; Ott 2008, Cartesian impedance control,
    "without inertia shaping"). It tracks the desired motion x_d, not the outer loop's target,
    and has no force feedback: on a wall of stiffness K_e a commanded penetration δ_c gives,
    at rest, f_e = K_e K δ_c / (K_e + K) along the normal (and f_d adds K_e f_d/(K_e + K)).

    Args:
        robot: The believed model (gravity, Coriolis, Jacobian).
        dt: Control period [s].
        K: Diagonal stiffness [N/m | N·m/rad], shape (n,).
        D: Diagonal damping [N·s/m | N·m·s/rad], shape (n,).
        coriolis: Compensate C q̇.
        force_feedforward: Add Jᵀ f_d.
    """

    name = "impedance"
    Config = ImpedanceConfig

    def __init__(self, robot: RobotModel, dt: float, K, D, coriolis=True, force_feedforward=True):
        super().__init__(robot, dt)
        self.K = np.asarray(K, float)
        self.D = np.asarray(D, float)
        self.coriolis = bool(coriolis)
        self.force_feedforward = bool(force_feedforward)

    @classmethod
    def from_config(cls, config: Any, ctx: BuildContext) -> ImpedanceController:
        ctx.require_square(cls.name)
        K, D = ctx.per_axis("K", config.K), ctx.per_axis("D", config.D)
        ctx.check()
        return cls(ctx.robot, ctx.dt, K, D, config.coriolis, config.force_feedforward)

    def to_compiled(self, ctx: CompileContext) -> Any:
        """The C++ law (``_core/src/controllers/impedance.cpp``) with these gains."""
        eng, n = ctx.engine.controllers, self.robot.n_task
        o = eng.ImpedanceOptions()
        o.K, o.D = per_axis(self.K, n), per_axis(self.D, n)
        o.coriolis, o.force_feedforward = self.coriolis, self.force_feedforward
        return eng.Impedance(ctx.robot(self.robot), self.dt, o)

    def compute(self, sample: Sample, target: Target) -> np.ndarray:
        J = sample.kinematics.jacobian
        e = self.robot.task_difference(target.x_d, sample.x)  # [m | rad]
        f = self.K * e + self.D * (target.dx_d - sample.dx)  # [N | N·m]
        if self.force_feedforward:
            f = f + target.f_d
        tau = self.robot.gravity_torque(sample.q) + J.T @ f
        if self.coriolis:
            tau = tau + self.robot.coriolis_matrix(sample.q, sample.dq) @ sample.dq
        return tau
