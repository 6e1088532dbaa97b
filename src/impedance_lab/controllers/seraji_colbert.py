"""Impedance control with an adaptive reference for force tracking in an unknown environment
(after Seraji & Colbert 1997)."""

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

__all__ = ["AdaptiveForceTrackingImpedance"]

Positive = Annotated[float, Field(gt=0)]
NonNegative = Annotated[float, Field(ge=0)]


class SerajiColbertConfig(PluginConfig):
    """Impedance control whose reference adapts on line so that f_e tracks f_d."""

    K: NonNegative | list[NonNegative] = Field(
        description="impedance stiffness, scalar or one per task axis [N/m]"
    )
    D: NonNegative | list[NonNegative] = Field(
        description="impedance damping, scalar or one per task axis [N·s/m]"
    )
    kp: NonNegative = Field(0.0, description="proportional reference gain k_p [m/N]")
    ki: Positive = Field(description="adaptation rate of the reference k_i [m/(N·s)]")
    integral_rule: Rule = Field(
        "forward", description="∫Δf of the reference (Δf along S): " + INTEGRAL_RULE_DESCRIPTION
    )


class AdaptiveForceTrackingImpedance(ForceIntegralState, Controller):
    """Force tracking in impedance control with an on-line reference, after Seraji & Colbert
    (1997, "Force tracking in impedance control", IJRR 16(1)): neither the stiffness K_e nor
    the location of the environment is known; along the force direction S the impedance's
    reference is generated from the force error,

        r = x_d + S (k_p Δf + k_i ∫Δf dt),  Δf = f_d − f_e              [m]
        τ = g + C q̇ + Jᵀ (K (r − x) + D (ẋ_d − ẋ))

    (the PI member of their adaptive reference-generation family; their adaptive laws for the
    PI gains themselves are not reproduced). At rest f_e = K (r − x) and ṙ = k_i Δf, so the
    reference moves until f_e = f_d, whatever K_e is. Without inertia shaping, like
    :class:`~impedance_lab.controllers.impedance.ImpedanceController`.

    Args:
        robot: The believed model.
        dt: Control period [s].
        K, D: Impedance per task axis.
        kp: k_p [m/N].  ki: k_i [m/(N·s)].
        integral_rule: How ∫Δf is summed (:mod:`.rules`; forward: Σ_{j<k} T_s Δf_j).
    """

    name = "seraji_colbert"
    Config = SerajiColbertConfig

    def __init__(
        self, robot: RobotModel, dt: float, K, D, kp: float, ki: float, integral_rule="forward"
    ) -> None:
        super().__init__(robot, dt)
        self.integral_rule = integral_rule
        self._integral = DiscreteIntegral(integral_rule, self.dt, robot.n_task)
        self.K, self.D = np.asarray(K, float), np.asarray(D, float)
        self.kp, self.ki = float(kp), float(ki)
        self.reset(None, None)

    @classmethod
    def from_config(cls, config: Any, ctx: BuildContext) -> AdaptiveForceTrackingImpedance:
        ctx.require_square(cls.name)
        K, D = ctx.per_axis("K", config.K), ctx.per_axis("D", config.D)
        ctx.check()
        return cls(ctx.robot, ctx.dt, K, D, config.kp, config.ki, config.integral_rule)

    def to_compiled(self, ctx: CompileContext) -> Any:
        """The C++ law (``_core/src/controllers/seraji_colbert.cpp``) with these gains."""
        eng, n = ctx.engine.controllers, self.robot.n_task
        o = eng.SerajiColbertOptions()
        o.K, o.D = per_axis(self.K, n), per_axis(self.D, n)
        o.kp, o.ki = self.kp, self.ki
        o.integral_rule = eng.Rule.__members__[self.integral_rule]
        return eng.SerajiColbert(ctx.robot(self.robot), self.dt, o)

    def reset(self, sample: Sample | None, target: Target | None) -> None:
        self._integral.reset()

    def compute(self, sample: Sample, target: Target) -> np.ndarray:
        S = target.selection
        df = S @ (target.f_d - sample.force)  # [N]
        self._integral.before(df)  # backward, trapezoid
        shift = self.kp * df + self.ki * self.force_integral  # r − x_d [m]
        e = self.robot.task_difference(target.x_d, sample.x) + shift
        f = self.K * e + self.D * (target.dx_d - sample.dx)  # [N]
        J = sample.kinematics.jacobian
        tau = self.robot.gravity_torque(sample.q) + J.T @ f
        tau = tau + self.robot.coriolis_matrix(sample.q, sample.dq) @ sample.dq
        self._integral.after(df)  # forward
        return tau

    def state_norms(self) -> dict[str, float]:
        return {"reference_shift": float(np.linalg.norm(self.ki * self.force_integral))}
