"""The surface concept: the geometry a contact law acts on (a plane, a sphere, a cylinder).

A surface plug-in gives the signed distance s(p) [m] of a tool point p (positive outside the
material, on the robot's side) and the outward unit normal n(p) at the surface point nearest
p (the gradient of s). The contact law is eq. 3 along that local normal:

    δ = −s(p),   δ̇ = −n(p)·ṗ,   f_n = max(0, K_e(t) δ + B_e δ̇) for δ > 0, else 0

(δ̇ = −∇s·ṗ holds exactly since n = ∇s), with regularized Coulomb friction in the tangent
plane at p, f_t = −μ f_n v_t / sqrt(|v_t|² + v_s²), v_t = ṗ − (n·ṗ) n, as on the plane wall.
The robot feels f_n n + f_t; the environment −(f_n n + f_t).

A plug-in's ``from_config`` returns the bare geometry; :meth:`Surface.with_contact` attaches
the environment's K_e(t), B_e and friction (``environment.stiffness``, ``damping``,
``friction``), and the result is what the plant simulates.
"""

from __future__ import annotations

import abc
import copy
from typing import TYPE_CHECKING, Any, ClassVar

import numpy as np
from pydantic import BaseModel

from ...contract import Contract, any_value, number, vector
from ...plugins import BuildContext, PluginConfig
from ..stiffness.profile import StiffnessProfile
from ..wall import regularized_friction

if TYPE_CHECKING:
    from ...simulation.context import CompileContext

__all__ = ["Surface"]


class Surface(abc.ABC):
    """A rigid surface with a unilateral spring–damper contact along its local normal (eq. 3).

    Attributes:
        stiffness: K_e(t) [N/m] (None until :meth:`with_contact`).
        damping: B_e [N·s/m].
        friction: Coulomb coefficient μ [-].
        slip_speed: Regularization speed v_s of the friction law [m/s].
        plain: False: the plant takes the general path (local normal, friction).
        turning: True when the normal depends on the contact point (the outer loop then
            recomputes S every control period).
    """

    Config: ClassVar[type[BaseModel]] = PluginConfig
    #: Its hooks and what each returns (read by the plug-in guard).
    contract: ClassVar[Contract] = Contract(
        3,
        {"signed_distance": number("s(p) [m]: one finite real number"),
         "normal_at": vector("the unit outward normal n(p) [-]"),
         "distance_and_normal": any_value("(s(p) [m], n(p) [-])")},
    )  # fmt: skip
    plain: ClassVar[bool] = False
    turning: ClassVar[bool] = True

    stiffness: StiffnessProfile | None = None
    damping: float = 0.0
    friction: float = 0.0
    slip_speed: float = 1e-3

    @classmethod
    def from_config(cls, config: Any, ctx: BuildContext) -> Surface:
        """The bare geometry from a validated config (``kind`` excluded)."""
        return cls(**config.model_dump(exclude={"kind"}))

    def with_contact(
        self,
        stiffness: StiffnessProfile,
        damping: float,
        friction: float = 0.0,
        slip_speed: float = 1e-3,
    ) -> Any:
        """A copy of this surface with the contact law's K_e(t) [N/m], B_e [N·s/m], μ [-] and
        v_s [m/s] attached."""
        out = copy.copy(self)
        out.stiffness = stiffness
        out.damping = float(damping)
        out.friction = float(friction)
        out.slip_speed = float(slip_speed)
        return out

    # ---------------------------------------------------------------- geometry
    @property
    @abc.abstractmethod
    def point(self) -> np.ndarray:
        """A point of the surface [m], shape (3,) (for messages)."""

    @abc.abstractmethod
    def signed_distance(self, position) -> float:
        """s(p) [m]: positive outside the material (the robot's side), negative inside."""

    @abc.abstractmethod
    def normal_at(self, position) -> np.ndarray:
        """Outward unit normal n(p) at the surface point nearest ``position`` [m], shape (3,)."""

    def distance_and_normal(self, position) -> tuple[float, np.ndarray]:
        """(s(p) [m], n(p)) at once; a kind may override it to share the work."""
        return self.signed_distance(position), self.normal_at(position)

    def penetration(self, position, t: float = 0.0) -> float:
        """δ = −s(p) [m]; positive when the tool is inside the material."""
        return -self.signed_distance(position)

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

    def force_on_robot(self, t: float, position, velocity) -> np.ndarray:
        """f_n n(p) + f_t, what the surface applies to the robot, world axes [N], shape (3,)."""
        return self.contact(t, position, velocity)[2]

    def force_on_environment(self, t: float, position, velocity) -> np.ndarray:
        """f_e = −(f_n n + f_t), the force the tool exerts on the surface [N], shape (3,)."""
        return -self.force_on_robot(t, position, velocity)

    # ---------------------------------------------------------------- compiled
    def _contact_options(self, options: Any, ctx: CompileContext) -> Any:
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

    @abc.abstractmethod
    def to_compiled(self, ctx: CompileContext) -> Any:
        """This surface's compiled contact law."""
