"""The configuration manifold of a robot model: joints whose q is a vector space (revolute,
prismatic) and continuous joints whose q is (cos θ, sin θ) (nq ≠ nv); ``integrate`` and
``difference`` on it, and the user's joint coordinates θ ↔ q.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from ..exceptions import ShapeError
from .base import RobotBase, _is_continuous


class Manifold(RobotBase):
    """Configuration-space part of :class:`~impedance_lab.robot.model.RobotModel`."""

    def _index_coordinates(self) -> None:
        """Where each joint's coordinates sit in q (nq) and in q̇ / θ (nv)."""
        model = self.model
        plain_q: list[int] = []
        plain_v: list[int] = []
        cont_q: list[int] = []
        cont_v: list[int] = []
        coordinate_joint = np.zeros(model.nq, dtype=int)
        for j in range(1, model.njoints):
            joint = model.joints[j]
            if _is_continuous(joint):
                cont_q.append(joint.idx_q)
                cont_v.append(joint.idx_v)
                coordinate_joint[joint.idx_q : joint.idx_q + 2] = joint.idx_v
            else:
                plain_q.extend(range(joint.idx_q, joint.idx_q + joint.nq))
                plain_v.extend(range(joint.idx_v, joint.idx_v + joint.nv))
                coordinate_joint[joint.idx_q : joint.idx_q + joint.nq] = range(
                    joint.idx_v, joint.idx_v + joint.nv
                )
        #: True when every joint's q is a vector space (nq == nv): q ⊕ v is q + v exactly.
        self.vector_space = not cont_q
        self._plain_q, self._plain_v = np.array(plain_q, int), np.array(plain_v, int)
        self._cont_q, self._cont_v = np.array(cont_q, int), np.array(cont_v, int)
        self._coordinate_joint = coordinate_joint

    @property
    def position_limits(self) -> tuple[np.ndarray, np.ndarray]:
        """Lower and upper limits of each coordinate of q from the URDF [rad | m], each shape
        (nq,) (Pinocchio's; see :attr:`bounded_coordinates` for those that bind)."""
        return self.model.lowerPositionLimit.copy(), self.model.upperPositionLimit.copy()

    @property
    def continuous_joints(self) -> list[str]:
        """Names of the continuous (unbounded revolute) joints, whose q is (cos θ, sin θ)."""
        return [
            name
            for j, name in enumerate(self.joint_names, start=1)
            if _is_continuous(self.model.joints[j])
        ]

    @property
    def bounded_coordinates(self) -> np.ndarray:
        """Which coordinates of q have a range that binds, shape (nq,) bool: finite limits
        with upper > lower on a revolute or prismatic joint; a continuous joint's (cos, sin)
        never binds (it is unbounded)."""
        lower, upper = self.position_limits
        bounded = np.isfinite(lower) & np.isfinite(upper) & (upper > lower)
        bounded[self._cont_q] = False
        bounded[self._cont_q + 1] = False
        return bounded

    def joint_of_coordinate(self, i: int) -> int:
        """The velocity index (0 … nv−1) of the joint that coordinate ``i`` of q belongs to."""
        return int(self._coordinate_joint[i])

    def integrate(self, q: np.ndarray, v: np.ndarray) -> np.ndarray:
        """q ⊕ v on the configuration manifold (Pinocchio's ``integrate``), shape (nq,).

        ``q`` [rad | m] (nq,), ``v`` a joint displacement [rad | m] (nv,). For an arm of
        revolute and prismatic joints only this is q + v exactly (no Pinocchio call)."""
        if self.vector_space:
            return q + v
        return pin.integrate(self.model, q, v)

    def difference(self, q0: np.ndarray, q1: np.ndarray) -> np.ndarray:
        """q1 ⊖ q0: the displacement v [rad | m] (nv,) with q0 ⊕ v = q1 (Pinocchio's
        ``difference``; q1 − q0 for revolute/prismatic arms, the wrapped angle in (−π, π]
        for a continuous joint)."""
        if self.vector_space:
            return q1 - q0
        return pin.difference(self.model, q0, q1)

    def neutral(self) -> np.ndarray:
        """The neutral configuration (θ = 0 for every joint), shape (nq,)."""
        return pin.neutral(self.model)

    def joint_angles(self, q: np.ndarray) -> np.ndarray:
        """The user's joint coordinates θ [rad | m] of configuration(s) q: shape (nq,) →
        (nv,) or (N, nq) → (N, nv). Revolute and prismatic joints: θ = q; a continuous joint:
        θ = atan2(sin, cos) ∈ (−π, π]. For an all-vector-space arm ``q`` itself is returned."""
        if self.vector_space:
            return q
        q = np.asarray(q, float)
        theta = np.empty(q.shape[:-1] + (self.nv,))
        theta[..., self._plain_v] = q[..., self._plain_q]
        theta[..., self._cont_v] = np.arctan2(q[..., self._cont_q + 1], q[..., self._cont_q])
        return theta

    def joint_path(self, q: np.ndarray) -> np.ndarray:
        """θ(t) [rad | m] of a sampled configuration path q, shape (N, nq) → (N, nv):
        :meth:`joint_angles` with each continuous joint's angle unwrapped along the path (it
        starts in (−π, π] and then moves continuously, turns counted)."""
        if self.vector_space:
            return q
        theta = self.joint_angles(q)
        if len(theta):
            theta[:, self._cont_v] = np.unwrap(theta[:, self._cont_v], axis=0)
        return theta

    def configuration(self, theta) -> np.ndarray:
        """The configuration q (nq,) of joint coordinates θ [rad | m] (nv,) (also (N, nv) →
        (N, nq)): a continuous joint's angle becomes (cos θ, sin θ).

        Raises:
            ShapeError: ``theta`` does not have nv entries.
        """
        theta = np.asarray(theta, float)
        if theta.shape[-1:] != (self.nv,):
            raise ShapeError("theta", (self.nv,), tuple(theta.shape))
        if self.vector_space:
            return theta.copy()
        q = np.empty(theta.shape[:-1] + (self.nq,))
        q[..., self._plain_q] = theta[..., self._plain_v]
        q[..., self._cont_q] = np.cos(theta[..., self._cont_v])
        q[..., self._cont_q + 1] = np.sin(theta[..., self._cont_v])
        return q
