"""Joint-space dynamics of a robot model (paper eq. 1, without friction), all by Pinocchio:

    M(q) q̈ + C(q, q̇) q̇ + g(q) = τ − Jᵀ(q) f_e

CRBA for M, the Christoffel-form Coriolis matrix, RNEA, ABA and the energies.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from .base import _LWA, RobotBase, _as_vector


class Dynamics(RobotBase):
    """Dynamics part of :class:`~impedance_lab.robot.model.RobotModel`."""

    def mass_matrix(self, q) -> np.ndarray:
        """Joint-space inertia matrix M(q) [kg·m²], symmetric, shape (nv, nv) (CRBA)."""
        q = self.check_q(q)
        M = pin.crba(self.model, self.data, q)
        return np.triu(M) + np.triu(M, 1).T

    def coriolis_matrix(self, q, dq) -> np.ndarray:
        """Coriolis/centrifugal matrix C(q, q̇) [N·m·s], shape (nv, nv).

        Pinocchio's matrix equals the Christoffel-symbol form (the tests check it against the
        closed form and against the polarization of RNEA), so Ṁ − 2C is skew-symmetric.
        """
        q = self.check_q(q)
        dq = _as_vector("dq", dq, self.nv)
        return pin.computeCoriolisMatrix(self.model, self.data, q, dq).copy()

    def gravity_torque(self, q) -> np.ndarray:
        """Gravity torque g(q) [N·m], shape (nv,)."""
        q = self.check_q(q)
        return pin.computeGeneralizedGravity(self.model, self.data, q).copy()

    def rnea(self, q, dq, ddq) -> np.ndarray:
        """Inverse dynamics τ = M q̈ + C q̇ + g [N·m], shape (nv,)."""
        q = self.check_q(q)
        return pin.rnea(
            self.model, self.data, q, _as_vector("dq", dq, self.nv), _as_vector("ddq", ddq, self.nv)
        ).copy()

    def forward_dynamics(self, q, dq, tau, force_on_environment=None) -> np.ndarray:
        """Joint acceleration q̈ [rad/s²] from eq. 1: M q̈ + C q̇ + g = τ − Jᵀ f_e (ABA).

        Args:
            q: Joint positions [rad], shape (nq,).
            dq: Joint velocities [rad/s], shape (nv,).
            tau: Joint torques [N·m], shape (nv,).
            force_on_environment: Force f_e that the tool exerts on the environment, in world
                axes [N], shape (3,); the robot feels −f_e at the tool origin. None for free motion.
        """
        q = self.check_q(q)
        dq = _as_vector("dq", dq, self.nv)
        tau = _as_vector("tau", tau, self.nv)
        if force_on_environment is not None:
            f = _as_vector("force_on_environment", force_on_environment, 3)
            J6 = pin.computeFrameJacobian(self.model, self.data, q, self.tool_frame_id, _LWA)
            J6 = np.reshape(J6, (6, self.nv))  # eigenpy gives a 1-D (6,) when nv = 1
            tau = tau - J6[:3].T @ f
        return pin.aba(self.model, self.data, q, dq, tau).copy()

    def kinetic_energy(self, q, dq) -> float:
        """Kinetic energy ½ q̇ᵀ M q̇ [J]."""
        return float(pin.computeKineticEnergy(self.model, self.data, self.check_q(q), dq))

    def potential_energy(self, q) -> float:
        """Gravitational potential energy [J] (zero at the world origin height)."""
        return float(pin.computePotentialEnergy(self.model, self.data, self.check_q(q)))
