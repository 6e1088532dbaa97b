"""Non-adaptive baseline: resolved-acceleration inverse dynamics with the believed model."""

from __future__ import annotations

from typing import TYPE_CHECKING, Annotated, Any

import numpy as np
from pydantic import Field

from ..plugins import BuildContext, PluginConfig
from ..robot.model import RobotModel
from ..robot.redundancy import dynamically_consistent
from ..signals import Sample, Target
from .controller import Controller, compiled_null_space

if TYPE_CHECKING:
    from ..simulation.context import CompileContext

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

    For a redundant arm (fewer task axes than joints) the dynamically consistent inverse
    J⁺ᴹ = M⁻¹Jᵀ(J M⁻¹ Jᵀ)⁻¹ replaces J⁻¹ and the posture task acts through N = I − J⁺ᴹ J:

        q̈* = J⁺ᴹ (a − J̇ q̇) + N M⁻¹ τ₀,   τ₀ = K_n (q₀ − q) − D_n q̇
        τ  = RNEA(q, q̇, q̈*) + Jᵀ f_e = … + Nᵀ τ₀        (since M N M⁻¹ = Nᵀ)

    so the task acceleration is exactly a and the posture torque Nᵀ τ₀ adds none (Khatib).

    Args:
        robot: The model the controller believes (kinematics and dynamics).
        dt: Control period [s].
        Kp: Diagonal of K_p [1/s²], shape (n,).
        Kv: Diagonal of K_v [1/s], shape (n,).
    """

    name = "baseline"
    Config = BaselineConfig

    def __init__(
        self, robot: RobotModel, dt: float, Kp, Kv, null_space=None, damping: float = 0.0
    ) -> None:
        super().__init__(robot, dt)
        n = robot.n_task
        self.Kp = np.broadcast_to(np.asarray(Kp, float), (n,)).copy()
        self.Kv = np.broadcast_to(np.asarray(Kv, float), (n,)).copy()
        self.null_space = null_space  # NullSpaceTask, for a redundant arm
        self.damping = float(damping)  # λ of damped least squares [m]

    @classmethod
    def from_config(cls, config: Any, ctx: BuildContext) -> InverseDynamicsController:
        Kp = ctx.per_axis("Kp", config.Kp)
        Kv = ctx.per_axis("Kv", config.Kv)
        ctx.check()
        return cls(ctx.robot, ctx.dt, Kp, Kv, ctx.null_space, ctx.singularity_damping)

    def to_compiled(self, ctx: CompileContext) -> Any:
        """The C++ law (``_core/src/controllers/baseline.cpp``) with these gains."""
        eng = ctx.engine.controllers
        o = eng.BaselineOptions()
        o.Kp, o.Kv = self.Kp, self.Kv
        o.null_space = compiled_null_space(ctx, self.null_space, self.robot.nv)
        o.damping = self.damping
        return eng.Baseline(ctx.robot(self.robot), self.dt, o)

    def compute(self, sample: Sample, target: Target) -> np.ndarray:
        kin = sample.kinematics
        e = self.robot.task_difference(target.x, sample.x)  # [m | rad]
        a = target.ddx + self.Kv * (target.dx - sample.dx) + self.Kp * e
        if self.null_space is None and self.damping == 0.0:
            try:
                ddq = np.linalg.solve(kin.jacobian, a - kin.jacobian_dot_times_dq)  # [rad/s²]
            except np.linalg.LinAlgError:  # exactly singular with the σ_min check off: the
                ddq = np.full(self.robot.nv, np.nan)  # run stops on the non-finite torque
        else:
            M = self.robot.mass_matrix(sample.q)
            P = dynamically_consistent(kin.jacobian, M, damping=self.damping)
            ddq = P.inverse @ (a - kin.jacobian_dot_times_dq)
            if self.null_space is not None:
                tau0 = self.null_space.torque(sample.q, sample.dq, self.robot)  # τ₀ [N·m]
                ddq = ddq + P.null @ np.linalg.solve(M, tau0)
        return self.robot.rnea(sample.q, sample.dq, ddq) + kin.jacobian.T @ sample.force
