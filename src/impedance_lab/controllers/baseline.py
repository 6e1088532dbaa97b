"""Non-adaptive baseline: resolved-acceleration inverse dynamics with the believed model."""

from __future__ import annotations

from typing import Annotated, Any

import numpy as np
from pydantic import Field

from ..plugins import BuildContext, PluginConfig
from ..robot.model import RobotModel
from ..signals import Sample, Target
from .controller import Controller

__all__ = ["InverseDynamicsController"]


Positive = Annotated[float, Field(gt=0)]


class BaselineConfig(PluginConfig):
    """Exact-model inverse dynamics tracking ẍ_t (non-adaptive, not in the paper)."""

    Kp: Positive | list[Positive] = Field(900.0, description="K_p, scalar or per task axis [1/s²]")
    Kv: Positive | list[Positive] = Field(60.0, description="K_v, scalar or per task axis [1/s]")


class InverseDynamicsController(Controller):
    """Computed torque tracking the target acceleration ẍ_t (the reference for adaptation):

        a   = ẍ_t + K_v (ẋ_t − ẋ) + K_p (x_t − x)          [m/s²]
        q̈*  = J⁻¹ (a − J̇ q̇)                              [rad/s²]
        τ   = M(q) q̈* + C(q, q̇) q̇ + g(q) + Jᵀ f_e  (RNEA of the believed model, eq. 1)

    With the exact model the task error obeys ë + K_v ė + K_p e = 0, so this shows what a
    perfect model achieves; with a wrong model (payload) it shows what adaptation buys.

    Args:
        robot: The model the controller believes (kinematics and dynamics).
        dt: Control period [s].
        Kp: Diagonal of K_p [1/s²], shape (n,).
        Kv: Diagonal of K_v [1/s], shape (n,).
    """

    name = "baseline"
    Config = BaselineConfig

    def __init__(self, robot: RobotModel, dt: float, Kp, Kv) -> None:
        super().__init__(robot, dt)
        n = robot.n_task
        self.Kp = np.broadcast_to(np.asarray(Kp, float), (n,)).copy()
        self.Kv = np.broadcast_to(np.asarray(Kv, float), (n,)).copy()

    @classmethod
    def from_config(cls, config: Any, ctx: BuildContext) -> InverseDynamicsController:
        Kp = ctx.per_axis("Kp", config.Kp)
        Kv = ctx.per_axis("Kv", config.Kv)
        ctx.check()
        return cls(ctx.robot, ctx.dt, Kp, Kv)

    def compute(self, sample: Sample, target: Target) -> np.ndarray:
        kin = sample.kinematics
        e = self.robot.task_difference(target.x, sample.x)  # [m | rad]
        a = target.ddx + self.Kv * (target.dx - sample.dx) + self.Kp * e
        ddq = np.linalg.solve(kin.jacobian, a - kin.jacobian_dot_times_dq)  # [rad/s²]
        return self.robot.rnea(sample.q, sample.dq, ddq) + kin.jacobian.T @ sample.force
