"""Regressors of a robot model, linear in the standard inertial parameters π (10 per moving
body, Pinocchio's order): the joint-torque regressor, the inertial and gravity parts, and the
Slotine–Li regressor the adaptive controllers use.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from .base import RobotBase, _as_vector


class Regressors(RobotBase):
    """Regressor part of :class:`~impedance_lab.robot.model.RobotModel`."""

    @property
    def n_standard_parameters(self) -> int:
        """10 inertial parameters per moving body."""
        return 10 * (self.model.njoints - 1)

    @property
    def standard_parameter_names(self) -> list[str]:
        """Names ``<joint>.<param>`` in Pinocchio's order m, mc_x, mc_y, mc_z, Ixx, Ixy, Iyy,
        Ixz, Iyz, Izz (first moments [kg·m], inertias [kg·m²] about the joint frame)."""
        names = ("m", "mcx", "mcy", "mcz", "Ixx", "Ixy", "Iyy", "Ixz", "Iyz", "Izz")
        return [f"{j}.{p}" for j in self.joint_names for p in names]

    def standard_parameters(self) -> np.ndarray:
        """Standard inertial parameters π of every body, shape (10·nb,) (see the names)."""
        return np.concatenate(
            [self.model.inertias[i].toDynamicParameters() for i in range(1, self.model.njoints)]
        )

    def torque_regressor(self, q, dq, ddq) -> np.ndarray:
        """Joint-torque regressor Y with Y(q, q̇, q̈) π = RNEA(q, q̇, q̈), shape (nv, 10·nb)."""
        q = self.check_q(q)
        return pin.computeJointTorqueRegressor(
            self.model, self.data, q, _as_vector("dq", dq, self.nv), _as_vector("ddq", ddq, self.nv)
        ).copy()

    def inertial_regressor(self, q, dq, dq_r, ddq_r) -> np.ndarray:
        """Regressor of M(q) q̈_r + C(q, q̇) q̇_r (gravity off), shape (nv, 10·nb).

        C(q, v) w is bilinear and symmetric in (v, w) (Christoffel form), so with gravity off
        Y₀(q, v+w, 2a) − Y₀(q, v−w, −2a) = 4 M a + 4 C(q, v) w: two Pinocchio regressor calls.
        """
        q = self.check_q(q)
        v = _as_vector("dq", dq, self.nv)
        w = _as_vector("dq_r", dq_r, self.nv)
        a = _as_vector("ddq_r", ddq_r, self.nv)
        return self._inertial_regressor(q, v, w, a)

    def _inertial_regressor(self, q, v, w, a) -> np.ndarray:
        """:meth:`inertial_regressor` without argument checks (hot loops)."""
        m0, d0 = self._model_no_gravity, self._data_no_gravity
        Yp = pin.computeJointTorqueRegressor(m0, d0, q, v + w, 2.0 * a).copy()
        Ym = pin.computeJointTorqueRegressor(m0, d0, q, v - w, -2.0 * a)
        Yp -= Ym
        Yp *= 0.25
        return Yp

    def gravity_regressor(self, q) -> np.ndarray:
        """Regressor of the gravity torque g(q), shape (nv, 10·nb)."""
        return self._gravity_regressor(self.check_q(q))

    def _gravity_regressor(self, q) -> np.ndarray:
        """:meth:`gravity_regressor` without argument checks (hot loops)."""
        z = np.zeros(self.nv)
        return pin.computeJointTorqueRegressor(self.model, self.data, q, z, z).copy()

    def slotine_li_regressor(self, q, dq, dq_r, ddq_r) -> np.ndarray:
        """Slotine–Li regressor: Y(q, q̇, q̇_r, q̈_r) π = M q̈_r + C(q, q̇) q̇_r + g, shape (nv, 10·nb)."""
        return self.inertial_regressor(q, dq, dq_r, ddq_r) + self.gravity_regressor(q)
