"""Passivity-based adaptive controller, IAC (Siciliano & Villani 1996; paper Section 4.2)."""

from __future__ import annotations

from typing import TYPE_CHECKING, Annotated, Any, Literal

import numpy as np
from pydantic import Field

from ..exceptions import ControllerError, ImpedanceLabError, NotCompilable
from ..plugins import BuildContext, PluginConfig
from ..robot.model import RobotModel
from ..robot.parameters import BaseParameterization, PaperParameterization, Parameterization
from ..robot.redundancy import dynamically_consistent
from ..signals import Sample, Target
from ..state import StateField
from .controller import Controller, compiled_null_space
from .rules import (
    ADAPTATION_RULE_DESCRIPTION,
    INTEGRAL_RULE_DESCRIPTION,
    RULES,
    DiscreteIntegral,
    Rule,
)

if TYPE_CHECKING:
    from ..simulation.context import CompileContext

__all__ = ["PassivityAdaptiveController"]


Positive = Annotated[float, Field(gt=0)]


class IACConfig(PluginConfig):
    """Passivity-based adaptive controller (eqs. 15–23), gains of the paper's Section 5."""

    K_D: Positive | list[Positive] = Field(
        description="diag K_D (eq. 22), scalar (every axis) or one per task axis [N·s/m]"
    )
    gamma: Positive | list[Positive] = Field(
        description="diag Γ (eq. 23), scalar or one per parameter [p² per N·m·rad]"
    )
    parameters: Literal["paper", "base"] = Field(
        "paper",
        description="paper: Spong's 5-parameter set (2R arms); base: identified base parameters [-]",
    )
    p0: list[float] | None = Field(None, description="p̂(0), one per parameter [units of p]")
    p0_scale: float | list[float] | None = Field(
        None, description="p̂(0) = scale · p_true instead of p0 [-]"
    )
    lambda1: Positive = Field(description="λ₁ (eqs. 20, 21) [1/s]")
    lambda2: float = Field(ge=0, description="λ₂ (eqs. 20, 21) [m/(N·s²) = 1/kg]")
    adapt: bool = Field(True, description="false freezes p̂ (eq. 23 off) [-]")
    kd_space: Literal["task", "paper", "joint"] = Field(
        "task",
        description="where K_D acts in eq. 22: task = Jᵀ K_D J (units work), paper = K_D Jᵀ J "
        "(as printed), joint = K_D on q̇_r − q̇ directly (K_D read as N·m·s/rad per joint) [-]",
    )
    integral_scale: float = Field(
        1.0,
        ge=0,
        description="multiplies λ₂ on ∫Δf in eq. 20 only (0 drops the integral; eq. 21 keeps "
        "λ₂ Δf) [-]",
    )
    integral_hold_below: float = Field(
        0.0,
        ge=0,
        description="freeze ∫Δf while the measured force along S is at or below this "
        "(conditional integration, anti-wind-up when contact is lost; 0: never) [N]",
    )
    integral_leak: float = Field(
        0.0,
        ge=0,
        description="leak of ∫Δf, d/dt ∫ = Δf − leak·∫ (anti-wind-up when contact is lost; "
        "0: the paper's pure integral) [1/s]",
    )
    integral_rule: Rule = Field(
        "forward", description="∫Δf of eq. 20 (Δf = S(f_d − f_e)): " + INTEGRAL_RULE_DESCRIPTION
    )
    adaptation_rule: Rule = Field(
        "forward",
        description="p̂ of eq. 23 (r = Γ⁻¹ Wᵀ (q̇_r − q̇), no leak): " + ADAPTATION_RULE_DESCRIPTION,
    )

    def model_post_init(self, __context: Any) -> None:
        if (self.p0 is None) == (self.p0_scale is None):
            raise ValueError("give exactly one of p0 or p0_scale")


class PassivityAdaptiveController(Controller):
    """Model-based adaptive controller on a linear parameterization W p (eq. 16).

    With Δx = x_t − x, Δẋ = ẋ_t − ẋ and Δf = S (f_d − f_e) (force subspace only):

        ẋ_r = ẋ_t + λ₁ Δx + λ₂ ∫Δf dt                                 (eq. 20)
        ẍ_r = ẍ_t + λ₁ Δẋ + λ₂ Δf                                      (eq. 21)
        q̇_r = J⁻¹ ẋ_r,   q̈_r = J⁻¹ (ẍ_r − J̇ q̇_r)
        τ = W(q, q̇, q̇_r, q̈_r) p̂ + Jᵀ K_D J (q̇_r − q̇) + Jᵀ f_e          (eq. 22)
        dp̂/dt = Γ⁻¹ Wᵀ (q̇_r − q̇)                                      (eq. 23)

    K_D is placed between Jᵀ and J so that it is a task-space gain [N·s/m] (the printed eq. 22
    has K_D Jᵀ J, whose units do not work). ∫Δf and p̂ are sampled by ``integral_rule`` and
    ``adaptation_rule`` (:mod:`.rules`): forward (the default) uses at sample k the sums over the
    samples before k, I_k = Σ_{j<k} T_s Δf_j and p̂_k = p̂(0) + Σ_{j<k} T_s Γ⁻¹ Wⱼᵀ sⱼ (updated
    after τ_k); backward includes sample k (Σ_{j≤k}, updated before τ_k); trapezoid uses
    Σ_{j<k} T_s (u_j + u_{j+1})/2 (updated before τ_k).

    **Redundant arms.** With fewer task axes than joints, J⁻¹ becomes the dynamically
    consistent J⁺ᴹ = M⁻¹Jᵀ(J M⁻¹ Jᵀ)⁻¹ of the believed model, N = I − J⁺ᴹ J, and a posture
    reference q̇_n = (K_n/D_n)(q₀ − q) acts in the null space:

        q̇_r = J⁺ᴹ ẋ_r + N q̇_n
        q̈_r = J̇⁺ᴹ ẋ_r + J⁺ᴹ ẍ_r + Ṅ q̇_n + N q̈_n,   q̈_n = −(K_n/D_n) q̇
        τ   = W(q, q̇, q̇_r, q̈_r) p̂ + (Jᵀ K_D J + Nᵀ D_n N)(q̇_r − q̇) + Jᵀ f_e

    with J̇⁺ᴹ and Ṅ exact (Ṁ = C + Cᵀ), so q̈_r is the time derivative of q̇_r. Passivity
    holds as before: with s = q̇_r − q̇ the closed loop is M ṡ + C s + K_s s = −W p̃ with
    K_s = Jᵀ K_D J + Nᵀ D_n N ⪰ 0, and V = ½ sᵀ M s + ½ p̃ᵀ Γ p̃ has V̇ = −sᵀ K_s s ≤ 0 by the
    skew symmetry of Ṁ − 2C and the adaptation law (eq. 23), whatever the (smooth) reference;
    J s = ẋ_r − ẋ gives the task error dynamics of the square case, N s the posture's.

    Args:
        robot: The model the controller believes (kinematics).
        dt: Control period [s].
        parameterization: Gives W and the parameter order (paper's 5-set or base parameters).
        K_D: Diagonal of K_D [N·s/m], shape (n,) (per joint [N·m·s/rad] for kd_space joint).
        gamma: Diagonal of Γ, shape (m,) or scalar (units: those of p² per (N·m·rad/s·s)).
        p0: Initial estimate p̂(0), shape (m,).
        lambda1: λ₁ [1/s].
        lambda2: λ₂ [m/(N·s²) = 1/kg]: λ₂ Δf is an acceleration in eq. 21.
        adapt: False freezes p̂ (a non-adaptive passivity-based controller).
        kd_space: ``task`` (Jᵀ K_D J, the default), ``paper`` (K_D Jᵀ J as printed in eq. 22) or
            ``joint`` (K_D on q̇_r − q̇).
        integral_scale: Multiplies λ₂ on ∫Δf in eq. 20 [-] (1 reproduces the paper).
        integral_leak: Leak of ∫Δf [1/s]: d/dt ∫ = Δf − leak·∫. While contact is lost
            f_e = 0 and Δf = f_d, so the pure integral (leak 0, the paper's) winds up by f_d per
            second and pushes the tool into the wall when it returns; a leak bounds it by
            f_d/leak and forgets it with time constant 1/leak.
        integral_hold_below: Conditional integration [N]: ∫Δf is held while the measured force
            along S is at or below this, i.e. while contact is lost (0: never held).
        integral_rule: ``forward`` | ``backward`` | ``trapezoid``, the sum giving ∫Δf.
        adaptation_rule: ``forward`` | ``backward`` | ``trapezoid``, the sum giving p̂.
    """

    name = "iac"
    Config = IACConfig

    def __init__(
        self,
        robot: RobotModel,
        dt: float,
        parameterization: Parameterization,
        K_D,
        gamma,
        p0,
        lambda1: float,
        lambda2: float,
        adapt: bool = True,
        kd_space: str = "task",
        integral_scale: float = 1.0,
        integral_leak: float = 0.0,
        integral_hold_below: float = 0.0,
        integral_rule: str = "forward",
        adaptation_rule: str = "forward",
        null_space=None,
        damping: float = 0.0,
    ) -> None:
        super().__init__(robot, dt)
        n, m = robot.n_task, parameterization.size
        self.parameterization = parameterization
        self.K_D = np.diag(np.broadcast_to(np.asarray(K_D, float), (n,)))
        gamma = np.broadcast_to(np.asarray(gamma, float), (m,)).copy()
        if np.any(gamma <= 0):
            raise ControllerError("every entry of gamma (Γ) must be positive")
        self.gamma_inv = 1.0 / gamma
        self.p0 = np.asarray(p0, dtype=float)
        if self.p0.shape != (m,):
            raise ControllerError(
                f"p0 has {self.p0.size} entries, the parameterization has {m}: "
                + "; ".join(parameterization.names)
            )
        self.lambda1 = float(lambda1)
        self.lambda2 = float(lambda2)
        self.adapt = bool(adapt)
        self.kd_space = kd_space
        self.integral_scale = float(integral_scale)
        self._lambda2_integral = self.lambda2 * self.integral_scale
        self.integral_leak = float(integral_leak)
        self.integral_hold_below = float(integral_hold_below)
        self.integral_rule, self.adaptation_rule = integral_rule, adaptation_rule
        self._integral = DiscreteIntegral(integral_rule, self.dt, robot.n_task, self.integral_leak)
        if adaptation_rule not in RULES:
            raise ControllerError(f"unknown adaptation_rule {adaptation_rule!r}")
        self.null_space = null_space  # NullSpaceTask, for a redundant arm
        self.damping = float(damping)  # λ of damped least squares [m]
        self.reset(None, None)

    @classmethod
    def from_config(cls, config: Any, ctx: BuildContext) -> PassivityAdaptiveController:
        try:
            cache = ctx.robot_cache
            if config.parameters == "paper":
                param = (
                    PaperParameterization(ctx.robot)
                    if cache is None or not hasattr(cache, "paper_parameterization")
                    else cache.paper_parameterization(ctx.robot)
                )
            else:
                param = (
                    BaseParameterization(ctx.robot)
                    if cache is None
                    else cache.base_parameterization(ctx.robot)
                )
        except ImpedanceLabError as exc:
            ctx.problem("parameters", f"{exc} (use parameters: base for other arms)")
            ctx.check()
            raise  # unreachable: check() raised
        m = param.size
        what = f"one per parameter: {'; '.join(param.names)}"
        K_D = ctx.per_axis("K_D", config.K_D)
        gamma = ctx.vector("gamma", config.gamma, m, what)
        if config.p0 is not None:
            p0 = ctx.vector("p0", config.p0, m, what)
        else:
            scale = ctx.vector("p0_scale", config.p0_scale, m, what)
            p0 = scale * param.true_parameters() if scale is not None else None
        if config.kd_space == "joint" and ctx.robot.nv != ctx.robot.n_task:
            ctx.problem("kd_space", "joint needs as many task axes as joints")
        ctx.check()
        return cls(
            ctx.robot,
            ctx.dt,
            param,
            K_D,
            gamma,
            p0,
            config.lambda1,
            config.lambda2,
            config.adapt,
            kd_space=config.kd_space,
            integral_scale=config.integral_scale,
            integral_leak=config.integral_leak,
            integral_hold_below=config.integral_hold_below,
            integral_rule=config.integral_rule,
            adaptation_rule=config.adaptation_rule,
            null_space=ctx.null_space,
            damping=ctx.singularity_damping,
        )

    def to_compiled(self, ctx: CompileContext) -> Any:
        """The C++ law (``_core/src/controllers/iac.cpp``) with these gains and the compiled
        form of its parameterization."""
        eng = ctx.engine.controllers
        param = self.parameterization
        if getattr(param, "robot", self.robot) is not self.robot:
            raise NotCompilable("controller iac", "the parameterization belongs to another robot")
        o = eng.IACOptions()
        o.parameterization = ctx.compile(param, "parameterization")
        o.K_D = np.diag(self.K_D).copy()
        o.gamma_inv, o.p0 = self.gamma_inv, self.p0
        o.lambda1, o.lambda2, o.adapt = self.lambda1, self.lambda2, self.adapt
        o.kd_space = eng.DampingSpace.__members__[self.kd_space]
        o.integral_scale = self.integral_scale
        o.integral_leak = self.integral_leak
        o.integral_hold_below = self.integral_hold_below
        o.integral_rule = eng.Rule.__members__[self.integral_rule]
        o.adaptation_rule = eng.Rule.__members__[self.adaptation_rule]
        o.null_space = compiled_null_space(ctx, self.null_space, self.robot.nv)
        o.damping = self.damping
        return eng.IAC(ctx.robot(self.robot), self.dt, o)

    def reset(self, sample: Sample | None, target: Target | None) -> None:
        self.p_hat = self.p0.copy()
        self._integral.reset()
        self._prev_rate: np.ndarray | None = None  # Γ⁻¹ Wᵀ s of the previous sample

    def state_fields(self) -> tuple[StateField, ...]:
        """p̂ (eq. 23, the parameterization's units) (m,); ∫Δf [N·s] (eq. 20,
        ``force_integral``) (n,) with, for the trapezoid ``integral_rule``, its previous Δf [N];
        for the trapezoid ``adaptation_rule``, the previous Γ⁻¹ Wᵀ s (``prev_rate``, (m,))."""
        m = len(self.p0)
        fields = [StateField("p_hat", (m,), "adaptation")]
        fields += self._integral.state_fields("force_integral")
        if self.adaptation_rule == "trapezoid":
            fields.append(StateField("prev_rate", (m,), "adaptation", flag="prev_rate"))
        return tuple(fields)

    def state_values(self) -> list:
        values = [self.p_hat, *self._integral.state_values()]
        if self.adaptation_rule == "trapezoid":
            values.append(self._prev_rate)
        return values

    def put_state_values(self, values: list) -> None:
        self.p_hat = values[0]
        k = 1 + len(self._integral.state_values())
        self._integral.put_state_values(values[1:k])
        if self.adaptation_rule == "trapezoid":
            self._prev_rate = values[k]

    @property
    def force_integral(self) -> np.ndarray:
        """∫Δf dt as used at the current sample [N·s], (n,)."""
        return self._integral.value

    def _reference_joint_motion(self, sample: Sample, dx_r, ddx_r):
        """(q̇_r [rad/s], q̈_r [rad/s²], the null-space damping torque [N·m] or None) from the
        task reference ẋ_r, ẍ_r (eqs. 20–21): J⁻¹ on a square arm, else the dynamically
        consistent inverse with the null-space motion."""
        kin = sample.kinematics
        J = kin.jacobian
        null_damping = None
        if self.null_space is None and self.damping == 0.0:
            try:
                J_inv = np.linalg.inv(J)  # non-singular: the simulator checks σ_min(J)
            except np.linalg.LinAlgError:  # exactly singular with the check off: τ is NaN and
                J_inv = np.full_like(J, np.nan)  # the run stops there ("non-finite torque")
            dq_r = J_inv @ dx_r  # [rad/s]
            ddq_r = J_inv @ (ddx_r - kin.jacobian_dot @ dq_r)  # [rad/s²]
        else:
            q, dq = sample.q, sample.dq
            M = self.robot.mass_matrix(q)
            C = self.robot.coriolis_matrix(q, dq)
            P = dynamically_consistent(J, M, kin.jacobian_dot, C + C.T, self.damping)
            dq_r = P.inverse @ dx_r
            ddq_r = P.inverse_dot @ dx_r + P.inverse @ ddx_r
            if self.null_space is not None:
                ns = self.null_space
                rate = ns.stiffness / ns.damping  # K_n / D_n [1/s]
                dq_n, ddq_n = rate * ns.offset(q, self.robot), -rate * dq  # [rad/s], [rad/s²]
                dq_r = dq_r + P.null @ dq_n
                ddq_r = ddq_r + P.null_dot @ dq_n + P.null @ ddq_n
                null_damping = P.null.T @ (ns.damping * (P.null @ (dq_r - dq)))
        return dq_r, ddq_r, null_damping

    def compute(self, sample: Sample, target: Target) -> np.ndarray:
        kin = sample.kinematics
        J = kin.jacobian
        dx_err = self.robot.task_difference(target.x, sample.x)  # Δx [m | rad]
        ddx_err = target.dx - sample.dx  # Δẋ [m/s]
        df = target.selection @ (target.f_d - sample.force)  # Δf [N]
        held = (
            self.integral_hold_below > 0.0
            and float(np.linalg.norm(target.selection @ sample.force)) <= self.integral_hold_below
        )  # no contact measured: hold ∫Δf (conditional integration)
        self._integral.before(df, held)  # backward, trapezoid: sample k included
        dx_r = (
            target.dx + self.lambda1 * dx_err + self._lambda2_integral * self.force_integral
        )  # eq. 20
        ddx_r = target.ddx + self.lambda1 * ddx_err + self.lambda2 * df  # eq. 21
        dq_r, ddq_r, null_damping = self._reference_joint_motion(sample, dx_r, ddx_r)
        W = self.parameterization.regressor(sample.q, sample.dq, dq_r, ddq_r)  # (nv, m)
        s = dq_r - sample.dq  # [rad/s]
        if self.kd_space == "task":
            damping = J.T @ (self.K_D @ (J @ s))  # Jᵀ K_D J (q̇_r − q̇) [N·m]
        elif self.kd_space == "paper":
            damping = self.K_D @ (J.T @ (J @ s))  # K_D Jᵀ J (q̇_r − q̇), as printed
        else:
            damping = self.K_D @ s  # K_D (q̇_r − q̇), K_D per joint
        if null_damping is not None:
            damping = damping + null_damping  # Nᵀ D_n N (q̇_r − q̇) [N·m]
        if self.adapt and self.adaptation_rule != "forward":  # eq. 23, sample k included
            rate = self.gamma_inv * (W.T @ s)
            if self.adaptation_rule == "backward":
                self.p_hat = self.p_hat + self.dt * rate
            else:
                if self._prev_rate is not None:
                    self.p_hat = self.p_hat + (0.5 * self.dt) * (self._prev_rate + rate)
                self._prev_rate = rate
        tau = W @ self.p_hat + damping + J.T @ sample.force  # eq. 22
        if self.adapt and self.adaptation_rule == "forward":
            self.p_hat = self.p_hat + self.dt * self.gamma_inv * (W.T @ s)  # eq. 23
        # Forward: ∫Δf of the samples up to k for sample k + 1. A leak bounds it by |Δf|/leak
        # while contact is lost (f_e = 0, Δf = f_d).
        self._integral.after(df, held)
        return tau

    def state_norms(self) -> dict[str, float]:
        out = {
            "norm_p_hat_error": float(np.linalg.norm(self.p_hat - self.p0)),
            "norm_force_integral": float(np.linalg.norm(self.force_integral)),
        }
        for i, v in enumerate(self.p_hat):
            out[f"p_hat_{i + 1}"] = float(v)
        return out
