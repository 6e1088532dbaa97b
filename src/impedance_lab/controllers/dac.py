"""Direct adaptive controller, DAC (Colbaugh et al. 1995; paper Section 4.1, eqs. 8–14)."""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Annotated, Any

import numpy as np
from pydantic import Field

from ..plugins import BuildContext, PluginConfig
from ..robot.model import RobotModel
from ..robot.redundancy import moore_penrose
from ..signals import Sample, Target
from ..state import StateField
from .controller import Controller, compiled_null_space
from .rules import ADAPTATION_RULE_DESCRIPTION, RULES, Rule

if TYPE_CHECKING:
    from ..simulation.context import CompileContext

__all__ = ["DirectAdaptiveController"]


def _per_gain(name: str, value, count: int = 4) -> np.ndarray:
    arr = np.broadcast_to(np.asarray(value, dtype=float), (count,)).copy()
    if np.any(arr < 0):
        raise ValueError(f"{name} must be non-negative")
    return arr


NonNegative = Annotated[float, Field(ge=0)]
Positive = Annotated[float, Field(gt=0)]
_PER_GAIN = "one value, or one per gain f_a, A, B, K_a"


class DACConfig(PluginConfig):
    """Direct adaptive controller (eqs. 8–14), gains of the paper's Section 5."""

    K1: Positive | list[Positive] = Field(
        description="diag K₁, scalar (every axis) or one per task axis [N·s/m]"
    )
    Lambda: Positive = Field(description="Λ (eqs. 8, 9) [1/s]")
    alpha0: NonNegative | list[NonNegative] = Field(
        0.001, description="α_i0 of eqs. 11–14, scalar or 4 (f_a, A, B, K_a) [1/s]"
    )
    alpha1: NonNegative | list[NonNegative] = Field(
        0.0, description="α_i1 of eqs. 11–14, scalar or 4 [1/m]"
    )
    beta: Positive | list[Positive] = Field(
        1.0, description="β_i of eqs. 11–14, scalar or 4 [units make each update consistent]"
    )
    adaptation_rule: Rule = Field(
        "forward",
        description="f_a, A, B, K_a of eqs. 11–14 (r = −α_i X + β_i u): "
        + ADAPTATION_RULE_DESCRIPTION,
    )


class DirectAdaptiveController(Controller):
    """Non-model-based Cartesian adaptive controller.

    With e_t = x_t − x and ė_t = ẋ_t − ẋ:

        σ = ė_t + Λ e_t                                              (eq. 8)
        ẋ_r = ẋ_t + Λ e_t,   ẍ_r = ẍ_t + Λ ė_t                        (eq. 9)
        f_c = A ẍ_r + B ẋ_r + f_a + f_e + (K₁ + K_a) σ,  τ = Jᵀ f_c   (eq. 10)
        ḟ_a = −α₁ f_a + β₁ σ                                         (eq. 11)
        Ȧ  = −α₂ A + β₂ σ ẍ_rᵀ                                       (eq. 12)
        Ḃ  = −α₃ B + β₃ σ ẋ_rᵀ                                       (eq. 13)
        K̇_a = −α₄ K_a + β₄ σ σᵀ                                      (eq. 14)

    with α_i = α_i0 + α_i1 ‖ẋ‖ (of the sample), sampled by ``adaptation_rule``
    (:mod:`.rules`), for each gain X with rate r_k = −α_k X + β u_k (u: σ, σ ẍ_rᵀ, σ ẋ_rᵀ, σ σᵀ)::

        forward    X_{k+1} = (1 − T_s α_k) X_k + T_s β u_k, after τ_k (the default)
        backward   X_k = (X_{k−1} + T_s β u_k) / (1 + T_s α_k), before τ_k
        trapezoid  X_k = ((1 − T_s α_{k−1}/2) X_{k−1} + T_s β (u_{k−1} + u_k)/2)
                         / (1 + T_s α_k/2), before τ_k (k ≥ 1; X_0 the initial gain)

    For a redundant arm, τ = Jᵀ f_c + Nᵀ τ₀ with the posture torque τ₀ = K_n (q₀ − q) − D_n q̇
    and N = I − J⁺ J from the Moore–Penrose inverse J⁺ = Jᵀ(J Jᵀ)⁻¹: the DAC has no model, so
    the dynamically consistent projector (which needs M) is out of reach; Nᵀ τ₀ then does no
    work on task velocities (J N = 0), and the acceleration it leaks into the task is an
    unmodelled disturbance that the adaptive terms absorb like any other.

    Args:
        robot: Model for the Jacobian (no dynamics are used).
        dt: Control period [s].
        K1: Diagonal of K₁ [N·s/m], shape (n,).
        Lambda: Λ [1/s], a positive scalar.
        alpha0: α_i0 [1/s], scalar or (4,) for (f_a, A, B, K_a).
        alpha1: α_i1 [1/m], scalar or (4,).
        beta: β_i, scalar or (4,) (units make each update consistent).
        f_a0, A0, B0, K_a0: Initial adaptive gains (default zero).
        adaptation_rule: ``forward`` | ``backward`` | ``trapezoid``.
    """

    name = "dac"
    Config = DACConfig

    def __init__(
        self,
        robot: RobotModel,
        dt: float,
        K1,
        Lambda: float,
        alpha0=0.001,
        alpha1=0.0,
        beta=1.0,
        f_a0=None,
        A0=None,
        B0=None,
        K_a0=None,
        null_space=None,
        damping: float = 0.0,
        adaptation_rule: str = "forward",
    ) -> None:
        super().__init__(robot, dt)
        if adaptation_rule not in RULES:
            raise ValueError(f"unknown adaptation_rule {adaptation_rule!r}")
        self.adaptation_rule = adaptation_rule
        self.null_space = null_space  # NullSpaceTask, for a redundant arm
        self.damping = float(damping)  # λ of damped least squares [m]
        n = robot.n_task
        self.K1 = np.diag(np.broadcast_to(np.asarray(K1, float), (n,)))
        self.Lambda = float(Lambda)
        self.alpha0 = _per_gain("alpha0", alpha0)
        self.alpha1 = _per_gain("alpha1", alpha1)
        self.beta = _per_gain("beta", beta)
        # Plain floats for the per-step update.
        self._alpha_pairs = [
            (float(a), float(b)) for a, b in zip(self.alpha0, self.alpha1, strict=True)
        ]
        self._alpha_constant = not np.any(self.alpha1)
        self._keep = [1.0 - self.dt * a for a, _ in self._alpha_pairs]
        self._dt_beta = [self.dt * float(b) for b in self.beta]
        zero_v, zero_m = np.zeros(n), np.zeros((n, n))
        self._initial = tuple(
            np.array(v if v is not None else z, dtype=float)
            for v, z in ((f_a0, zero_v), (A0, zero_m), (B0, zero_m), (K_a0, zero_m))
        )
        self.reset(None, None)

    @classmethod
    def from_config(cls, config: Any, ctx: BuildContext) -> DirectAdaptiveController:
        K1 = ctx.per_axis("K1", config.K1)
        for key in ("alpha0", "alpha1", "beta"):
            ctx.vector(key, getattr(config, key), 4, _PER_GAIN)
        ctx.check()
        return cls(
            ctx.robot,
            ctx.dt,
            K1,
            config.Lambda,
            config.alpha0,
            config.alpha1,
            config.beta,
            null_space=ctx.null_space,
            damping=ctx.singularity_damping,
            adaptation_rule=config.adaptation_rule,
        )

    def to_compiled(self, ctx: CompileContext) -> Any:
        """The C++ law (``_core/src/controllers/dac.cpp``) with these gains."""
        eng, n = ctx.engine.controllers, self.robot.n_task
        o = eng.DACOptions()
        o.K1 = np.diag(self.K1).copy()
        o.Lambda = self.Lambda
        o.alpha0, o.alpha1, o.beta = self.alpha0, self.alpha1, self.beta
        o.f_a0, o.A0, o.B0, o.K_a0 = (
            np.asarray(v, float).reshape(shape)
            for v, shape in zip(self._initial, ((n,), (n, n), (n, n), (n, n)), strict=True)
        )
        o.null_space = compiled_null_space(ctx, self.null_space, self.robot.nv)
        o.damping = self.damping
        o.adaptation_rule = eng.Rule.__members__[self.adaptation_rule]
        return eng.DAC(ctx.robot(self.robot), self.dt, o)

    def reset(self, sample: Sample | None, target: Target | None) -> None:
        self.f_a, self.A, self.B, self.K_a = (v.copy() for v in self._initial)
        self._prev: tuple | None = None  # σ, ẋ_r, ẍ_r, α of the previous sample (trapezoid)

    def state_fields(self) -> tuple[StateField, ...]:
        """The adaptive gains f_a [N] (n,), A [kg] (n, n), B [kg/s] (n, n), K_a [N·s/m] (n, n)
        (eqs. 11–14), and for the trapezoid the previous sample's σ [m/s], ẋ_r [m/s],
        ẍ_r [m/s²] (n,) and α [1/s] (4,) (``prev``, empty before the first sample)."""
        n = self.robot.n_task
        fields = [
            StateField("f_a", (n,), "adaptation"),
            StateField("A", (n, n), "adaptation"),
            StateField("B", (n, n), "adaptation"),
            StateField("K_a", (n, n), "adaptation"),
        ]
        if self.adaptation_rule == "trapezoid":
            fields += [
                StateField("prev_sigma", (n,), "adaptation", flag="prev"),
                StateField("prev_dx_r", (n,), "adaptation", flag="prev"),
                StateField("prev_ddx_r", (n,), "adaptation", flag="prev"),
                StateField("prev_alpha", (4,), "adaptation", flag="prev"),
            ]
        return tuple(fields)

    def state_values(self) -> list:
        values: list = [self.f_a, self.A, self.B, self.K_a]
        if self.adaptation_rule == "trapezoid":
            values += list(self._prev) if self._prev is not None else [None] * 4
        return values

    def put_state_values(self, values: list) -> None:
        self.f_a, self.A, self.B, self.K_a = values[:4]
        if self.adaptation_rule == "trapezoid":
            sigma, dx_r, ddx_r, alpha = values[4:]
            self._prev = None if sigma is None else (sigma, dx_r, ddx_r, [float(a) for a in alpha])

    def _alphas(self, sample: Sample) -> list[float]:
        """α_i = α_i0 + α_i1 ‖ẋ‖ of this sample [1/s], (f_a, A, B, K_a)."""
        if self._alpha_constant:
            return [a0 for a0, _ in self._alpha_pairs]
        speed = float(np.sqrt(sample.dx @ sample.dx))  # ‖ẋ‖ [m/s]
        return [a0 + a1 * speed for a0, a1 in self._alpha_pairs]

    def _adapt_before(self, sample: Sample, sigma, dx_r, ddx_r) -> None:
        """Eqs. 11–14 by the backward or trapezoid rule: the gains include sample k."""
        alpha = self._alphas(sample)
        g = self._dt_beta
        col = sigma[:, None]
        if self.adaptation_rule == "backward":
            inv = [1.0 / (1.0 + self.dt * a) for a in alpha]
            self.f_a = inv[0] * (self.f_a + g[0] * sigma)
            self.A = inv[1] * (self.A + g[1] * (col * ddx_r))
            self.B = inv[2] * (self.B + g[2] * (col * dx_r))
            self.K_a = inv[3] * (self.K_a + g[3] * (col * sigma))
            return
        if self._prev is not None:
            ps, pdx, pddx, palpha = self._prev
            pcol = ps[:, None]
            a = [1.0 - 0.5 * self.dt * x for x in palpha]
            b = [1.0 / (1.0 + 0.5 * self.dt * x) for x in alpha]
            h = [0.5 * x for x in g]
            self.f_a = b[0] * (a[0] * self.f_a + h[0] * (ps + sigma))
            self.A = b[1] * (a[1] * self.A + h[1] * (pcol * pddx + col * ddx_r))
            self.B = b[2] * (a[2] * self.B + h[2] * (pcol * pdx + col * dx_r))
            self.K_a = b[3] * (a[3] * self.K_a + h[3] * (pcol * ps + col * sigma))
        self._prev = (sigma, dx_r, ddx_r, alpha)

    def compute(self, sample: Sample, target: Target) -> np.ndarray:
        lam = self.Lambda
        e = self.robot.task_difference(target.x, sample.x)  # e_t [m | rad], (n,)
        de = target.dx - sample.dx  # ė_t [m/s], (n,)
        sigma = de + lam * e  # eq. 8 [m/s]
        dx_r = target.dx + lam * e  # eq. 9 [m/s]
        ddx_r = target.ddx + lam * de  # [m/s²]
        if self.adaptation_rule != "forward":
            self._adapt_before(sample, sigma, dx_r, ddx_r)
        f_c = (
            self.A @ ddx_r + self.B @ dx_r + self.f_a + sample.force + (self.K1 + self.K_a) @ sigma
        )  # eq. 10 [N], (n,)
        J = sample.kinematics.jacobian
        tau = J.T @ f_c  # [N·m], (nv,)
        if self.null_space is not None:
            N = moore_penrose(J, self.damping).null
            tau = tau + N.T @ self.null_space.torque(sample.q, sample.dq, self.robot)
        if self.adaptation_rule != "forward":
            return tau
        # Adaptation, eqs. 11–14 (forward Euler at T_s): X ← (1 − T_s α) X + T_s β (…).
        if self._alpha_constant:
            keep = self._keep
        else:
            speed = float(np.sqrt(sample.dx @ sample.dx))  # ‖ẋ‖ [m/s]
            keep = [1.0 - self.dt * (a0 + a1 * speed) for a0, a1 in self._alpha_pairs]
        g1, g2, g3, g4 = self._dt_beta
        col = sigma[:, None]
        self.f_a = keep[0] * self.f_a + g1 * sigma
        self.A = keep[1] * self.A + g2 * (col * ddx_r)
        self.B = keep[2] * self.B + g3 * (col * dx_r)
        self.K_a = keep[3] * self.K_a + g4 * (col * sigma)
        return tau

    def state_norms(self) -> dict[str, float]:
        return {
            "norm_f_a": math.sqrt(float((self.f_a * self.f_a).sum())),
            "norm_A": math.sqrt(float((self.A * self.A).sum())),
            "norm_B": math.sqrt(float((self.B * self.B).sum())),
            "norm_K_a": math.sqrt(float((self.K_a * self.K_a).sum())),
        }
