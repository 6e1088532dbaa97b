"""What flows through one control period: a measured sample and the outer loop's target.

Controllers see only these (and their own robot model), never the simulator's internals, so
the same controller object could drive a real arm.
"""

from __future__ import annotations

from typing import Any, NamedTuple

import numpy as np

from .robot.model import TaskKinematics

__all__ = ["NullSpaceTask", "Sample", "Target"]


class Sample(NamedTuple):
    """Measurements at one sample instant, with the task kinematics computed from them.

    Attributes:
        t: Time [s].
        q: Joint configuration [rad | m], Pinocchio's q, shape (nq,) (a continuous joint as
            (cos θ, sin θ); ``robot.joint_angles(q)`` gives θ).
        dq: Joint velocities [rad/s], shape (nv,).
        x: Task position [m | rad], shape (n,).
        dx: Task velocity [m/s | rad/s], shape (n,).
        force: Measured force the tool exerts on the environment, task coordinates [N]
            (zero on rotational rows), shape (n,).
        kinematics: J, J̇, J̇q̇ and the tool pose at (q, q̇).
    """

    t: float
    q: np.ndarray
    dq: np.ndarray
    x: np.ndarray
    dx: np.ndarray
    force: np.ndarray
    kinematics: TaskKinematics


class Target(NamedTuple):
    """Outer-loop output: the target trajectory and the desired one it came from.

    Attributes:
        x: Target position x_t [m | rad], shape (n,).
        dx: Target velocity ẋ_t [m/s | rad/s], shape (n,).
        ddx: Target acceleration ẍ_t = [ẍ_tf ẍ_ti] (eqs. 5, 7) [m/s² | rad/s²], shape (n,).
        x_d: Desired position [m | rad], shape (n,).
        dx_d: Desired velocity [m/s | rad/s], shape (n,).
        ddx_d: Desired acceleration [m/s² | rad/s²], shape (n,).
        f_d: Desired force on the environment in task coordinates [N], shape (n,).
        selection: S, projector on the force-controlled subspace, shape (n, n).
    """

    x: np.ndarray
    dx: np.ndarray
    ddx: np.ndarray
    x_d: np.ndarray
    dx_d: np.ndarray
    ddx_d: np.ndarray
    f_d: np.ndarray
    selection: np.ndarray


class NullSpaceTask(NamedTuple):
    """The joint posture a redundant arm holds in the null space of its task.

    Attributes:
        posture: q₀, a configuration [rad] (Pinocchio's q, shape (nq,); equal to the joint
            angles for revolute arms).
        stiffness: K_n per joint [N·m/rad], shape (nv,).
        damping: D_n per joint [N·m·s/rad], shape (nv,).
    """

    posture: np.ndarray
    stiffness: np.ndarray
    damping: np.ndarray

    def offset(self, q: np.ndarray, robot: Any = None) -> np.ndarray:
        """q₀ ⊖ q [rad], shape (nv,): q₀ − q, or ``robot.difference(q, q₀)`` when given (a
        :class:`~impedance_lab.robot.RobotModel`; needed with continuous joints)."""
        return self.posture - q if robot is None else robot.difference(q, self.posture)

    def torque(self, q: np.ndarray, dq: np.ndarray, robot: Any = None) -> np.ndarray:
        """τ₀ = K_n (q₀ ⊖ q) − D_n q̇ [N·m], shape (nv,) (see :meth:`offset`)."""
        return self.stiffness * self.offset(q, robot) - self.damping * dq
