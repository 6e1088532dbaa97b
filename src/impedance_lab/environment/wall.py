"""A frictionless plane wall with a unilateral spring–damper contact (paper eq. 3).

For a wall through ``point`` with outward unit normal n (pointing out of the wall, towards the
robot), the penetration of the tool origin p is δ = n·(point − p) [m]. The force the tool
exerts on the environment is, along −n only (frictionless):

    f_e = (K_e(t) δ + B_e δ̇) · (−n)   for δ > 0,      f_e = 0   for δ ≤ 0      (eq. 3)

with stiffness K_e(t) [N/m] from a stiffness-profile plug-in and damping B_e [N·s/m] acting on
the normal velocity.
"""

from __future__ import annotations

import numpy as np

from ..exceptions import ShapeError
from .stiffness.profile import StiffnessProfile

__all__ = ["Wall"]


class Wall:
    """A frictionless plane wall with a unilateral spring–damper contact (eq. 3).

    Args:
        point: A point of the wall surface in the world [m], shape (3,).
        normal: Outward normal (towards the robot), normalised here, shape (3,).
        stiffness: Profile K_e(t) [N/m].
        damping: B_e [N·s/m] on the normal velocity.
    """

    def __init__(self, point, normal, stiffness: StiffnessProfile, damping: float) -> None:
        point = np.asarray(point, dtype=float)
        normal = np.asarray(normal, dtype=float)
        if point.shape != (3,):
            raise ShapeError("wall.point", (3,), point.shape)
        if normal.shape != (3,):
            raise ShapeError("wall.normal", (3,), normal.shape)
        norm = float(np.linalg.norm(normal))
        if norm == 0.0:
            raise ValueError("wall normal must be non-zero")
        self.point = point
        self.normal = normal / norm
        self.stiffness = stiffness
        self.damping = float(damping)
        self._n0, self._n1, self._n2 = (float(c) for c in self.normal)
        #: n·point [m]: the penetration of a point p is δ = offset − n·p.
        self.offset = float(self.normal @ self.point)

    def penetration(self, position) -> float:
        """δ = n·(point − p) [m]; positive when the tool is inside the wall."""
        return self.offset - float(self.normal @ np.asarray(position, float))

    def normal_force(self, t: float, position, velocity) -> float:
        """Magnitude of f_e along −n [N] for tool position [m] and velocity [m/s] (eq. 3)."""
        n0, n1, n2 = self._n0, self._n1, self._n2
        delta = self.offset - (n0 * position[0] + n1 * position[1] + n2 * position[2])
        if delta <= 0.0:
            return 0.0
        delta_dot = -(n0 * velocity[0] + n1 * velocity[1] + n2 * velocity[2])  # [m/s]
        return self.stiffness(t) * delta + self.damping * delta_dot

    def force_on_environment(self, t: float, position, velocity) -> np.ndarray:
        """f_e, the force the tool exerts on the wall, in world axes [N], shape (3,)."""
        return -self.normal_force(t, position, velocity) * self.normal
