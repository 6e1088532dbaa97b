"""How a run ended: one typed record, filled alike by both engines, and its one-line reason.

Both the Python loop (:mod:`.simulator`) and the compiled one (:mod:`.compiled`) end a run with
a :class:`Stop`; :attr:`Result.status <impedance_lab.simulation.result.Result.status>` is
derived from its kind, and :func:`stop_reason` is the only place the stop messages are built.
"""

from __future__ import annotations

import enum
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..exceptions import SingularConfiguration

__all__ = ["Stop", "StopKind", "stop_reason"]


class StopKind(str, enum.Enum):
    """Why a run ended (the same names as the compiled engine's ``StopKind``)."""

    ok = "ok"  #: it reached its duration
    singular = "singular"  #: σ_min(J) fell below ``min_singular_value`` at a sample
    torque_nonfinite = "torque_nonfinite"  #: the controller's τ was not finite
    torque_bound = "torque_bound"  #: a |τ_j| exceeded ``max_torque``
    state_nonfinite = "state_nonfinite"  #: q or q̇ became non-finite in a plant step
    speed_bound = "speed_bound"  #: a |q̇_j| exceeded ``max_joint_speed``
    joint_limit = "joint_limit"  #: a joint left its URDF range
    interrupted = "interrupted"  #: a signal (Ctrl-C, SIGTERM) arrived

    @property
    def status(self) -> str:
        """``ok``, ``stopped`` (a joint limit) or ``diverged`` (any other stop)."""
        if self is StopKind.ok:
            return "ok"
        return "stopped" if self in (StopKind.joint_limit, StopKind.interrupted) else "diverged"


@dataclass(frozen=True)
class Stop:
    """How a run ended.

    Attributes:
        kind: Why.
        t: Start of the control period in which the run stopped, t_k = k T_s [s] (the sample
            time for a singular Jacobian; the state checks look at t_k + T_s).
        joint: The joint at fault, 0-based (None: none, or a non-finite value).
        value: The torque [N·m], speed [rad/s], σ_min [m/rad] or position [rad] at fault.
        q: Joint configuration when it stopped (the state not logged; Pinocchio's q, nq
            entries: a continuous joint is (cos θ, sin θ)), or None.
    """

    kind: StopKind = StopKind.ok
    t: float = 0.0
    joint: int | None = None
    value: float = float("nan")
    q: np.ndarray | None = None

    @property
    def status(self) -> str:
        """The :class:`Result`'s status: ``ok``, ``stopped`` or ``diverged``."""
        return self.kind.status


def stop_reason(stop: Stop, exp: Any) -> str:
    """The one sentence that says why ``stop`` ended a run of ``exp`` ("" when it did not).

    Args:
        stop: The stop record.
        exp: The :class:`~impedance_lab.simulation.experiment.Experiment` (its limits, T_s and
            the plant's joint names and ranges).
    """
    limits, dt, t, j = exp.limits, float(exp.dt), stop.t, stop.joint
    kind = stop.kind
    if kind is StopKind.ok:
        return ""
    if kind is StopKind.singular:
        q = np.asarray(stop.q, float)
        return str(SingularConfiguration(t, q, stop.value, limits.min_singular_value))
    if kind is StopKind.torque_nonfinite:
        return f"non-finite torque at t = {t:.4f} s"
    if kind is StopKind.state_nonfinite:
        return f"state became non-finite between t = {t:.4f} s and {t + dt:.4f} s"
    if kind is StopKind.interrupted or j is None:
        return f"interrupted at t = {t:.4f} s"
    if kind is StopKind.torque_bound:
        return (
            f"torque of joint {j + 1} reached {stop.value:.4g} N·m at t = {t:.4f} s, beyond "
            f"max_torque {limits.max_torque:g} N·m"
        )
    if kind is StopKind.speed_bound:
        return (
            f"speed of joint {j + 1} reached {stop.value:.4g} rad/s at t = {t + dt:.4f} s, "
            f"beyond max_joint_speed {limits.max_joint_speed:g} rad/s"
        )
    if kind is StopKind.joint_limit:
        robot = exp.plant.robot
        lower, upper = robot.position_limits
        q_next = np.asarray(stop.q, float)
        theta = robot.joint_angles(q_next)  # the user's joint angles (nv)
        i = int(robot.model.joints[robot.model.getJointId(robot.joint_names[j])].idx_q)
        side = "lower" if q_next[i] < lower[i] else "upper"
        bound = lower[i] if side == "lower" else upper[i]
        qs = ", ".join(f"{v:+.4f}" for v in theta)
        return (
            f"joint {robot.joint_names[j]} crossed its {side} limit {bound:+.4f} at "
            f"t = {t + dt:.4f} s (q_{j + 1} = {theta[j]:+.4f}; q = [{qs}]); "
            "simulation.joint_limits: ignore lets it pass"
        )
    return f"stopped at t = {t:.4f} s ({kind.value})"
