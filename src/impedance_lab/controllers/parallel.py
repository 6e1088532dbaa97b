"""Parallel force/position control (Chiaverini & Sciavicco 1993)."""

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

__all__ = ["ParallelForcePositionController"]

Positive = Annotated[float, Field(gt=0)]
NonNegative = Annotated[float, Field(ge=0)]


class ParallelConfig(PluginConfig):
    """PD on position and PI on force in parallel, on an inverse-dynamics inner loop."""

    Kp: Positive | list[Positive] = Field(
        900.0, description="position K_P, scalar or per axis [1/s²]"
    )
    Kd: Positive | list[Positive] = Field(
        60.0, description="position K_D, scalar or per axis [1/s]"
    )
    KF: NonNegative = Field(0.0, description="proportional force compliance K_F [m/N]")
    KI: Positive = Field(description="integral force compliance K_I [m/(N·s)]")
    integral_rule: Rule = Field("forward", description="∫Δf of x_F: " + INTEGRAL_RULE_DESCRIPTION)


class ParallelForcePositionController(ForceIntegralState, Controller):
    """Parallel force/position control (Chiaverini & Sciavicco 1993; Siciliano & Villani's
    book, Sec. 4.4): the force error acts through a PI compliance in parallel with the
    position loop,

        x_F = K_F Δf + K_I ∫Δf dt,  Δf = f_d − f_e          [m]
        a   = ẍ_d + K_D (ẋ_d − ẋ) + K_P (x_d + x_F − x)     [m/s²]
        τ   = M J⁻¹ (a − J̇ q̇) + C q̇ + g + Jᵀ f_e            (believed model)

    The integral makes the force dominate along the constrained direction: at rest on a wall
    Δf → 0 there, while along the (frictionless) tangent Δf = 0 and position tracking is
    unchanged.

    Args:
        robot: The believed model.
        dt: Control period [s].
        Kp, Kd: Position gains per task axis [1/s², 1/s].
        KF: K_F [m/N].
        KI: K_I [m/(N·s)].
        integral_rule: How ∫Δf is summed (:mod:`.rules`; forward: Σ_{j<k} T_s Δf_j).
    """

    name = "parallel"
    Config = ParallelConfig

    def __init__(
        self, robot: RobotModel, dt: float, Kp, Kd, KF: float, KI: float, integral_rule="forward"
    ) -> None:
        super().__init__(robot, dt)
        self.integral_rule = integral_rule
        self._integral = DiscreteIntegral(integral_rule, self.dt, robot.n_task)
        self.Kp, self.Kd = np.asarray(Kp, float), np.asarray(Kd, float)
        self.KF, self.KI = float(KF), float(KI)
        self.reset(None, None)

    @classmethod
    def from_config(cls, config: Any, ctx: BuildContext) -> ParallelForcePositionController:
        ctx.require_square(cls.name)
        Kp, Kd = ctx.per_axis("Kp", config.Kp), ctx.per_axis("Kd", config.Kd)
        ctx.check()
        return cls(ctx.robot, ctx.dt, Kp, Kd, config.KF, config.KI, config.integral_rule)

    def to_compiled(self, ctx: CompileContext) -> Any:
        """The C++ law (``_core/src/controllers/parallel.cpp``) with these gains."""
        eng, n = ctx.engine.controllers, self.robot.n_task
        o = eng.ParallelOptions()
        o.Kp, o.Kd = per_axis(self.Kp, n), per_axis(self.Kd, n)
        o.KF, o.KI = self.KF, self.KI
        o.integral_rule = eng.Rule.__members__[self.integral_rule]
        return eng.Parallel(ctx.robot(self.robot), self.dt, o)

    def reset(self, sample: Sample | None, target: Target | None) -> None:
        self._integral.reset()

    def compute(self, sample: Sample, target: Target) -> np.ndarray:
        kin = sample.kinematics
        df = target.f_d - sample.force  # Δf [N]
        self._integral.before(df)  # backward, trapezoid
        x_F = self.KF * df + self.KI * self.force_integral  # [m]
        e = self.robot.task_difference(target.x_d, sample.x) + x_F
        a = target.ddx_d + self.Kd * (target.dx_d - sample.dx) + self.Kp * e
        ddq = np.linalg.solve(kin.jacobian, a - kin.jacobian_dot_times_dq)  # [rad/s²]
        self._integral.after(df)  # forward
        return self.robot.rnea(sample.q, sample.dq, ddq) + kin.jacobian.T @ sample.force

    def state_norms(self) -> dict[str, float]:
        return {"norm_force_integral": float(np.linalg.norm(self.force_integral))}
