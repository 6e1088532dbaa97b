"""Admittance (position-based impedance) control, as in ros2_controllers' admittance controller."""

from __future__ import annotations

from typing import TYPE_CHECKING, Annotated, Any

import numpy as np
from pydantic import Field

from ..plugins import BuildContext, PluginConfig
from ..robot.model import RobotModel
from ..signals import Sample, Target
from ..state import StateField
from .controller import Controller
from .rules import RULES, Rule

if TYPE_CHECKING:
    from ..simulation.context import CompileContext

__all__ = ["AdmittanceController"]

Positive = Annotated[float, Field(gt=0)]
NonNegative = Annotated[float, Field(ge=0)]


class AdmittanceConfig(PluginConfig):
    """An admittance shapes a reference; a stiff joint PD tracks it."""

    M: Positive | list[Positive] = Field(
        description="admittance mass, scalar (every axis) or one per task axis [kg | kg·m²]"
    )
    D: NonNegative | list[NonNegative] = Field(
        description="admittance damping, scalar or one per task axis [N·s/m | N·m·s/rad]"
    )
    K: NonNegative | list[NonNegative] = Field(
        description="admittance stiffness, scalar or one per task axis, 0 along the force [N/m]"
    )
    inner_bandwidth: Positive = Field(
        100.0, description="ω_i of the joint PD: K_p = M_jj ω_i², K_v = 2 M_jj ω_i at q(0) [rad/s]"
    )
    ik_gain: Positive = Field(50.0, description="closed-loop IK gain pulling q_r onto x_r [1/s]")
    integral_rule: Rule = Field(
        "forward",
        description="which force error the exact step z_k = Φ z_{k−1} + Γ u of the admittance "
        "holds over the period before sample k, u = f_d − f_e: forward u_{k−1} (z used at sample "
        "k holds the samples before k; updated after τ_k), backward u_k (updated before τ_k, "
        "sample k included), trapezoid (u_{k−1} + u_k)/2 (updated before τ_k; none at k = 0); "
        "for a pure integrator (Φ = 1, Γ = T_s) these are the sums Σ_{j<k} T_s u_j, "
        "Σ_{j≤k} T_s u_j and Σ_{j<k} T_s (u_j + u_{j+1})/2 [-]",
    )


def _zoh(M: float, D: float, K: float, dt: float) -> tuple[np.ndarray, np.ndarray]:
    """Exact discretization of M ẍ + D ẋ + K x = u with u held over dt: z⁺ = Φ z + Γ u."""
    from scipy.linalg import expm

    big = np.zeros((3, 3))
    big[0, 1] = 1.0
    big[1, 0], big[1, 1], big[1, 2] = -K / M, -D / M, 1.0 / M
    E = expm(big * dt)
    return E[:2, :2], E[:2, 2]


class AdmittanceController(Controller):
    """Admittance control: the measured force shapes a reference offset x_a::

        M ẍ_a + D ẋ_a + K x_a = f_d − f_e          (the ros2 form F_ext − F_ref, with the force
                                                     on the robot F_ext = −f_e, F_ref = −f_d)
        x_r = x_d + x_a

    integrated exactly for a force held over each period (which one: ``integral_rule`` —
    forward holds f_d − f_e of sample k over the period after it, the default; backward over
    the period before it, so x_a at sample k includes sample k; trapezoid holds the mean of
    samples k − 1 and k over the period between them); a closed-loop IK follows it in joint
    space, q̇_r = J(q_r)⁻¹ (ẋ_r + k_ik (x_r − x(q_r))), q_r ← q_r + T_s q̇_r; and a high-gain
    joint PD with gravity compensation tracks q_r::

        τ = K_p (q_r − q) + K_v (q̇_r − q̇) + g(q)

    With K = 0 along the force direction the force error vanishes at rest on any wall. The
    inner loop's bandwidth is ω_i (``inner_bandwidth``), reported in :meth:`info`.

    Args:
        robot: The believed model.
        dt: Control period [s].
        M, D, K: Admittance per task axis, shape (n,).
        inner_bandwidth: ω_i [rad/s].
        ik_gain: k_ik [1/s].
        q0: Joint positions the inner gains are computed at [rad].
        integral_rule: ``forward`` | ``backward`` | ``trapezoid`` (see above).
    """

    name = "admittance"
    Config = AdmittanceConfig

    def __init__(
        self,
        robot: RobotModel,
        dt: float,
        M,
        D,
        K,
        inner_bandwidth,
        ik_gain,
        q0,
        integral_rule: str = "forward",
    ):
        super().__init__(robot, dt)
        if integral_rule not in RULES:
            raise ValueError(f"unknown integral_rule {integral_rule!r}")
        self.integral_rule = integral_rule
        self.M, self.D, self.K = (np.asarray(v, float) for v in (M, D, K))
        self.steps = [
            _zoh(m, d, k, self.dt) for m, d, k in zip(self.M, self.D, self.K, strict=True)
        ]
        self.inner_bandwidth = float(inner_bandwidth)
        self.ik_gain = float(ik_gain)
        m_jj = np.diag(robot.mass_matrix(np.asarray(q0, float)))  # [kg·m²]
        self.Kp = m_jj * self.inner_bandwidth**2  # [N·m/rad]
        self.Kv = 2.0 * m_jj * self.inner_bandwidth  # [N·m·s/rad]
        self.reset(None, None)

    @classmethod
    def from_config(cls, config: Any, ctx: BuildContext) -> AdmittanceController:
        ctx.require_square(cls.name)
        M, D, K = (ctx.per_axis(k, getattr(config, k)) for k in ("M", "D", "K"))
        ctx.check()
        q0 = ctx.robot.neutral()
        return cls(
            ctx.robot,
            ctx.dt,
            M,
            D,
            K,
            config.inner_bandwidth,
            config.ik_gain,
            q0,
            config.integral_rule,
        )

    def to_compiled(self, ctx: CompileContext) -> Any:
        """The C++ law (``_core/src/controllers/admittance.cpp``): the exact ZOH of each axis'
        admittance and the inner bandwidth (its gains come from M(q) at the run's start)."""
        eng, n = ctx.engine.controllers, self.robot.n_task
        o = eng.AdmittanceOptions()
        o.inner_bandwidth, o.ik_gain = self.inner_bandwidth, self.ik_gain
        o.integral_rule = eng.Rule.__members__[self.integral_rule]
        o.zoh = np.array(
            [np.concatenate([Phi.ravel(), Gamma]) for Phi, Gamma in self.steps], float
        ).reshape(n, 6)
        return eng.Admittance(ctx.robot(self.robot), self.dt, o)

    def reset(self, sample: Sample | None, target: Target | None) -> None:
        n = self.robot.n_task
        self.x_a = np.zeros(n)  # [m | rad]
        self.dx_a = np.zeros(n)  # [m/s | rad/s]
        self._prev_error: np.ndarray | None = None  # f_d − f_e of the previous sample (trapezoid)
        self.q_r = None if sample is None else np.array(sample.q, float)
        if sample is not None:
            m_jj = np.diag(self.robot.mass_matrix(sample.q))  # gains at the run's start
            self.Kp = m_jj * self.inner_bandwidth**2
            self.Kv = 2.0 * m_jj * self.inner_bandwidth

    def state_fields(self) -> tuple[StateField, ...]:
        """The admittance's reference state x_a [m | rad], ẋ_a [m/s | rad/s] (n,); the
        reference configuration q_r (Pinocchio's q, (nq,); empty before the first sample);
        for the trapezoid, the previous f_d − f_e [N] (``prev_error``). The inner gains K_p,
        K_v are fixed at the run's start (not state)."""
        n, nq = self.robot.n_task, self.robot.nq
        fields = [
            StateField("x_a", (n,), "integrals"),
            StateField("dx_a", (n,), "integrals"),
            StateField("q_r", (nq,), "integrals", flag="q_r"),
        ]
        if self.integral_rule == "trapezoid":
            fields.append(StateField("prev_error", (n,), "integrals", flag="prev_error"))
        return tuple(fields)

    def state_values(self) -> list:
        values = [self.x_a, self.dx_a, self.q_r]
        if self.integral_rule == "trapezoid":
            values.append(self._prev_error)
        return values

    def put_state_values(self, values: list) -> None:
        self.x_a, self.dx_a, self.q_r = values[:3]
        if self.integral_rule == "trapezoid":
            self._prev_error = values[3]

    def admittance_step(self, force_error: np.ndarray) -> None:
        """Advance x_a, ẋ_a by one period with f_d − f_e [N] held."""
        for i, (Phi, Gamma) in enumerate(self.steps):
            z = Phi @ np.array([self.x_a[i], self.dx_a[i]]) + Gamma * force_error[i]
            self.x_a[i], self.dx_a[i] = z

    def compute(self, sample: Sample, target: Target) -> np.ndarray:
        if self.q_r is None:
            self.q_r = np.array(sample.q, float)
        force_error = target.f_d - sample.force  # [N]
        if self.integral_rule == "backward":
            self.admittance_step(force_error)
        elif self.integral_rule == "trapezoid":
            if self._prev_error is not None:
                self.admittance_step(0.5 * (self._prev_error + force_error))
            self._prev_error = force_error
        x_r = target.x_d + self.x_a  # [m | rad]
        dx_r = target.dx_d + self.dx_a
        kin_r = self.robot.kinematics(self.q_r, np.zeros(self.robot.nv))
        correction = self.ik_gain * self.robot.task_difference(x_r, kin_r.position)
        dq_r = np.linalg.solve(kin_r.jacobian, dx_r + correction)  # [rad/s]
        tau = self.Kp * self.robot.difference(sample.q, self.q_r) + self.Kv * (dq_r - sample.dq)
        tau = tau + self.robot.gravity_torque(sample.q)
        self.q_r = self.robot.integrate(self.q_r, self.dt * dq_r)  # q_r ⊕ T_s q̇_r
        if self.integral_rule == "forward":
            self.admittance_step(force_error)
        return tau

    def info(self) -> dict[str, float | list[float]]:
        return {
            "inner_bandwidth_rad_s": self.inner_bandwidth,
            "inner_bandwidth_hz": self.inner_bandwidth / (2 * np.pi),
            "inner_Kp": self.Kp.tolist(),
            "inner_Kv": self.Kv.tolist(),
        }

    def state_norms(self) -> dict[str, float]:
        return {"norm_x_a": float(np.linalg.norm(self.x_a))}
