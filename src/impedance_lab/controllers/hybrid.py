"""Hybrid position/force control with explicit PI force control (Raibert & Craig 1981)."""

from __future__ import annotations

from typing import TYPE_CHECKING, Annotated, Any

import numpy as np
from pydantic import Field

from ..plugins import BuildContext, PluginConfig
from ..robot.model import RobotModel
from ..signals import Sample, Target
from .controller import Controller, per_axis
from .rules import INTEGRAL_RULE_DESCRIPTION, DiscreteIntegral, ForceIntegralState, Rule

if TYPE_CHECKING:
    from ..simulation.context import CompileContext

__all__ = ["HybridForcePositionController"]

Positive = Annotated[float, Field(gt=0)]
NonNegative = Annotated[float, Field(ge=0)]


class HybridConfig(PluginConfig):
    """Position PD in I − S, explicit force PI with damping in S (S from the wall normal)."""

    Kp: Positive | list[Positive] = Field(900.0, description="position K_P [1/s²]")
    Kd: Positive | list[Positive] = Field(60.0, description="position K_D [1/s]")
    KF: NonNegative = Field(description="proportional force gain K_F [-]")
    KI: NonNegative = Field(description="integral force gain K_I [1/s]")
    Kv: Positive = Field(description="active damping along the force direction [1/s]")
    integral_rule: Rule = Field(
        "forward", description="∫Δf of f_c (Δf along S): " + INTEGRAL_RULE_DESCRIPTION
    )


class HybridForcePositionController(ForceIntegralState, Controller):
    """Raibert & Craig's hybrid position/force control with the selection S of the wall normal,
    in the operational-space form (Khatib 1987) on the believed model:

        a_p = (I − S)(ẍ_d + K_D (ẋ_d − ẋ) + K_P (x_d − x))                      [m/s²]
        f_c = S (f_d + K_F Δf + K_I ∫Δf dt),  Δf = f_d − f_e                     [N]
        τ   = Jᵀ Λ (a_p − K_v S ẋ − J̇ q̇) + Jᵀ f_c + C q̇ + g,  Λ = (J M⁻¹ Jᵀ)⁻¹

    so that ẍ = a_p − K_v S ẋ + Λ⁻¹(f_c − f_e): position control in I − S, an explicit PI force
    loop with damping K_v in S, and zero steady-state force error on a constant wall.

    Args:
        robot: The believed model.
        dt: Control period [s].
        Kp, Kd: Position gains per task axis [1/s², 1/s].
        KF: K_F [-].  KI: K_I [1/s].  Kv: K_v [1/s].
        integral_rule: How ∫S Δf is summed (:mod:`.rules`; forward: Σ_{j<k} T_s S Δf_j).
    """

    name = "hybrid"
    Config = HybridConfig

    def __init__(
        self, robot: RobotModel, dt: float, Kp, Kd, KF, KI, Kv, integral_rule="forward"
    ) -> None:
        super().__init__(robot, dt)
        self.integral_rule = integral_rule
        self._integral = DiscreteIntegral(integral_rule, self.dt, robot.n_task)
        self.Kp, self.Kd = np.asarray(Kp, float), np.asarray(Kd, float)
        self.KF, self.KI, self.Kv = float(KF), float(KI), float(Kv)
        self.reset(None, None)

    @classmethod
    def from_config(cls, config: Any, ctx: BuildContext) -> HybridForcePositionController:
        ctx.require_square(cls.name)
        Kp, Kd = ctx.per_axis("Kp", config.Kp), ctx.per_axis("Kd", config.Kd)
        ctx.check()
        return cls(ctx.robot, ctx.dt, Kp, Kd, config.KF, config.KI, config.Kv, config.integral_rule)

    def to_compiled(self, ctx: CompileContext) -> Any:
        """The C++ law (``_core/src/controllers/hybrid.cpp``) with these gains."""
        eng, n = ctx.engine.controllers, self.robot.n_task
        o = eng.HybridOptions()
        o.Kp, o.Kd = per_axis(self.Kp, n), per_axis(self.Kd, n)
        o.KF, o.KI, o.Kv = self.KF, self.KI, self.Kv
        o.integral_rule = eng.Rule.__members__[self.integral_rule]
        return eng.Hybrid(ctx.robot(self.robot), self.dt, o)

    def reset(self, sample: Sample | None, target: Target | None) -> None:
        self._integral.reset()

    def compute(self, sample: Sample, target: Target) -> np.ndarray:
        kin = sample.kinematics
        J, S = kin.jacobian, target.selection
        P = np.eye(len(S)) - S
        e = self.robot.task_difference(target.x_d, sample.x)
        a_p = P @ (target.ddx_d + self.Kd * (target.dx_d - sample.dx) + self.Kp * e)
        df = target.f_d - sample.force  # [N]
        sdf = S @ df
        self._integral.before(sdf)  # backward, trapezoid
        f_c = S @ (target.f_d + self.KF * df + self.KI * self.force_integral)
        M = self.robot.mass_matrix(sample.q)
        Lam = np.linalg.inv(J @ np.linalg.solve(M, J.T))  # Λ [kg]
        a = a_p - self.Kv * (S @ sample.dx) - kin.jacobian_dot_times_dq
        tau = J.T @ (Lam @ a + f_c)
        tau = tau + self.robot.coriolis_matrix(sample.q, sample.dq) @ sample.dq
        self._integral.after(sdf)  # forward
        return tau + self.robot.gravity_torque(sample.q)

    def state_norms(self) -> dict[str, float]:
        return {"norm_force_integral": float(np.linalg.norm(self.force_integral))}
