"""The surface concept: the geometry a contact law acts on (a plane, a sphere, a cylinder).

A surface plug-in gives the signed distance s(p) [m] of a tool point p (positive outside the
material, on the robot's side) and the outward unit normal n(p) at the surface point nearest
p (the gradient of s). The contact law is eq. 3 along that local normal:

    δ = −s(p),   δ̇ = −n(p)·ṗ,   f_n = max(0, K_e(t) δ + B_e δ̇) for δ > 0, else 0

(δ̇ = −∇s·ṗ holds exactly since n = ∇s), with regularized Coulomb friction in the tangent
plane at p, f_t = −μ f_n v_t / sqrt(|v_t|² + v_s²), v_t = ṗ − (n·ṗ) n, as on the plane wall.
The robot feels f_n n + f_t; the environment −(f_n n + f_t).

A surface is a :class:`~impedance_lab.environment.contact_law.ContactLaw` (the interface the
plant, the loops, the run's meta and the viewer use) whose force law is the one above: a
plug-in gives the geometry only. Its ``from_config`` returns the bare geometry;
:meth:`~impedance_lab.environment.contact_law.ContactLaw.with_contact` attaches the
environment's K_e(t), B_e and friction (``environment.stiffness``, ``damping``,
``friction``), and the result is what the plant simulates.
"""

from __future__ import annotations

from typing import Any, ClassVar

import numpy as np

from ..contact_law import ContactForce, ContactLaw
from ..wall import regularized_friction

__all__ = ["Surface"]


class Surface(ContactLaw):
    """A rigid surface with a unilateral spring–damper contact along its local normal (eq. 3).

    A subclass gives ``point``, :meth:`signed_distance` and :meth:`normal_at` (and
    :meth:`distance_and_normal` to share their work); the shipped kinds also give their C++
    law (``to_compiled``), a user's runs on the Python engine.

    Attributes:
        turning: True (the default) when the normal depends on the contact point (the outer
            loop then recomputes S every control period).
    """

    turning: ClassVar[bool] = True

    def distance_and_normal(self, position) -> tuple[float, np.ndarray]:
        """(s(p) [m], n(p)) at once; a kind may override it to share the work."""
        return self.signed_distance(position), self.normal_at(position)

    # ---------------------------------------------------------------- forces
    def normal_force(self, t: float, position, velocity) -> float:
        """f_n [N] along −n(p) on the environment (eq. 3 along the local normal, unilateral),
        for the tool position [m] and velocity [m/s] at time t [s]."""
        s, n = self.distance_and_normal(position)
        return self._normal_force(t, s, n, velocity)

    def _normal_force(self, t: float, s: float, n: np.ndarray, velocity) -> float:
        """f_n [N] from s(p) [m] and n(p) already known (see :meth:`normal_force`)."""
        delta = -s
        if delta <= 0.0:
            return 0.0
        assert self.stiffness is not None
        delta_dot = -(n[0] * velocity[0] + n[1] * velocity[1] + n[2] * velocity[2])  # [m/s]
        force = self.stiffness(t) * delta + self.damping * delta_dot
        return force if force > 0.0 else 0.0

    def friction_on_robot(self, normal_force: float, velocity, normal=None) -> np.ndarray:
        """f_t [N], world axes, shape (3,): regularized Coulomb friction against the slip
        velocity in the tangent plane of ``normal`` (the local n(p))."""
        return regularized_friction(self.friction, self.slip_speed, normal_force, velocity, normal)

    def contact(self, t: float, position, velocity) -> tuple[float, float, np.ndarray, np.ndarray]:
        """The contact at the tool position [m] and velocity [m/s] at time t [s], in one pass:
        (s(p) [m], f_n [N], f_n n(p) + f_t on the robot [N] (3,), n(p) [-] (3,))."""
        s, n = self.distance_and_normal(position)
        fn = self._normal_force(t, s, n, velocity)
        if fn == 0.0:
            return s, fn, np.zeros(3), n
        return s, fn, fn * n + self.friction_on_robot(fn, velocity, n), n

    def contact_at(self, t: float, position, velocity) -> ContactForce:
        """f_n [N], f_e [N] (3,), δ = −s(p) [m] and n(p), from one :meth:`contact` pass."""
        s, fn, force, n = self.contact(t, position, velocity)
        return ContactForce(fn, -force if fn > 0.0 else force, -s, n)

    def force_on_robot(self, t: float, position, velocity) -> np.ndarray:
        """f_n n(p) + f_t, what the surface applies to the robot, world axes [N], shape (3,)."""
        return self.contact(t, position, velocity)[2]

    # ---------------------------------------------------------------- compiled
    def _contact_options(self, options: Any, ctx: Any) -> Any:
        """Fill the contact-law fields every curved law shares (K_e tables, B_e, μ, v_s).

        Raises:
            NotCompilable: A user's subclass changes the geometry (``signed_distance``,
                ``normal_at`` or ``distance_and_normal``): the built-in C++ law would not be
                its geometry, so the run takes the Python engine.
        """
        from ...exceptions import NotCompilable
        from ...plugin_guard import GUARDED, is_user_class

        mro = [c for c in type(self).__mro__ if GUARDED not in vars(c)]
        for name in ("signed_distance", "normal_at", "distance_and_normal"):
            owner = next((c for c in mro if name in vars(c)), None)
            if owner is not None and is_user_class(owner):
                raise NotCompilable(
                    f"surface {type(self).__name__}",
                    f"its own {name} has no C++ law (the built-in one would differ)",
                )
        options.stiffness_sample, options.stiffness_stage = ctx.compile(
            self.stiffness, "stiffness profile"
        )
        options.damping, options.friction = self.damping, self.friction
        options.slip_speed = self.slip_speed
        return options
