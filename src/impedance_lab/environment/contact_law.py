"""The contact-law concept: the force between the tool and the environment, the Python twin
of the compiled engine's ``ContactLaw`` (``_core/include/impedance_lab/contact_law.hpp``).

A contact law knows its geometry (the signed distance s(p) [m] of a tool point p, positive on
the robot's side, and the outward unit normal n(p) at the surface point nearest p), the force
at a tool point and velocity (eq. 3 along n, with Coulomb friction in the tangent plane), and
whether its normal turns with the contact point (a curved surface: the outer loop then takes
S from n(p) every period). The plant, both loops, the run's meta and the viewer use this
interface only:

* :meth:`ContactLaw.contact_at` — the contact the sensor sees (f_n, f_e, δ, n);
* :meth:`ContactLaw.joint_torque` — the generalized force Jᵀ(f_n n + f_t) the arm feels;
* :attr:`ContactLaw.turning`, :attr:`ContactLaw.logs_friction`;
* :meth:`ContactLaw.describe` — its kind, geometry and meta line (the viewer draws it);
* :meth:`ContactLaw.to_compiled` — its C++ law (the default: none, the Python engine runs).

The plane wall (:class:`~impedance_lab.environment.Wall`) is one; the curved surfaces
(:class:`~impedance_lab.environment.surfaces.Surface`: sphere, cylinder, a user's geometry)
are the others. A user plug-in (group ``impedance_lab.surfaces``, or ``environment.surface:
{kind: "pkg.module:Class"}``) subclasses :class:`Surface` to give a geometry only, or this
class to give its own force law too.
"""

from __future__ import annotations

import abc
import copy
from typing import TYPE_CHECKING, Any, ClassVar, NamedTuple

import numpy as np
from pydantic import BaseModel

from ..contract import Contract, any_value, number, vector
from ..plugins import BuildContext, PluginConfig
from .stiffness.profile import StiffnessProfile

if TYPE_CHECKING:
    from ..simulation.context import CompileContext

__all__ = ["ContactForce", "ContactLaw"]


class ContactForce(NamedTuple):
    """The contact at one tool point, velocity and time (what the plant reports).

    Attributes:
        normal_force: f_n along the surface normal, on the environment [N] (eq. 3, ≥ 0).
        on_environment: f_e, the force the tool exerts on the environment, world axes [N],
            shape (3,) (friction included).
        penetration: δ = −s(p) [m]; positive inside the material, −inf over a gap.
        normal: The outward unit normal n(p) at the contact [-], shape (3,).
    """

    normal_force: float
    on_environment: np.ndarray
    penetration: float
    normal: np.ndarray


class ContactLaw(abc.ABC):
    """A rigid environment with a unilateral contact law (eq. 3 along its normal).

    Attributes:
        stiffness: K_e(t) [N/m] (None on a bare geometry, until :meth:`with_contact`).
        damping: B_e [N·s/m].
        friction: Coulomb coefficient μ [-].
        slip_speed: Regularization speed v_s of the friction law [m/s].
        turning: True when the normal depends on the contact point (the outer loop then
            recomputes S every control period); False for a plane.
    """

    Config: ClassVar[type[BaseModel]] = PluginConfig
    #: Its hooks and what each returns (read by the plug-in guard).
    contract: ClassVar[Contract] = Contract(
        3,
        {"signed_distance": number("s(p) [m]: one finite real number"),
         "normal_at": vector("the unit outward normal n(p) [-]"),
         "distance_and_normal": any_value("(s(p) [m], n(p) [-])"),
         "force_on_robot": vector("the force on the robot, world axes [N]")},
    )  # fmt: skip
    turning: ClassVar[bool] = True

    #: K_e(t) [N/m]; a bare geometry (``from_config``, before :meth:`with_contact`) has none.
    stiffness: StiffnessProfile = None  # type: ignore[assignment]
    damping: float = 0.0
    friction: float = 0.0
    slip_speed: float = 1e-3

    @classmethod
    def from_config(cls, config: Any, ctx: BuildContext) -> ContactLaw:
        """The bare geometry from a validated config (``kind`` excluded)."""
        return cls(**config.model_dump(exclude={"kind"}))

    def with_contact(
        self,
        stiffness: StiffnessProfile,
        damping: float,
        friction: float = 0.0,
        slip_speed: float = 1e-3,
    ) -> Any:
        """A copy of this law with the environment's K_e(t) [N/m], B_e [N·s/m], μ [-] and
        v_s [m/s] attached (``environment.stiffness``, ``damping``, ``friction``)."""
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
        """A point of the surface [m], shape (3,) (for messages and the viewer's marker)."""

    @abc.abstractmethod
    def signed_distance(self, position) -> float:
        """s(p) [m]: positive outside the material (the robot's side), negative inside."""

    @abc.abstractmethod
    def normal_at(self, position) -> np.ndarray:
        """Outward unit normal n(p) at the surface point nearest ``position`` [m], shape (3,)."""

    def penetration(self, position, t: float = 0.0) -> float:
        """δ = −s(p) [m] at time t [s]; positive when the tool is inside the material."""
        return -self.signed_distance(position)

    # ---------------------------------------------------------------- forces
    @abc.abstractmethod
    def force_on_robot(self, t: float, position, velocity) -> np.ndarray:
        """f_n n + f_t, what the environment applies to the robot at the tool position [m]
        and velocity [m/s] at time t [s], world axes [N], shape (3,)."""

    def normal_force(self, t: float, position, velocity) -> float:
        """f_n [N], the magnitude along −n on the environment (eq. 3, unilateral)."""
        n = self.normal_at(position)
        return max(0.0, float(np.asarray(self.force_on_robot(t, position, velocity)) @ n))

    def force_on_environment(self, t: float, position, velocity) -> np.ndarray:
        """f_e = −(f_n n + f_t), the force the tool exerts on the environment [N], (3,)."""
        return -self.force_on_robot(t, position, velocity)

    def contact_at(self, t: float, position, velocity) -> ContactForce:
        """The contact at the tool position [m] and velocity [m/s] at time t [s]: f_n [N],
        f_e [N] (3,), δ [m] and n(p) (3,). A law may override it to share the work."""
        return ContactForce(
            self.normal_force(t, position, velocity),
            self.force_on_environment(t, position, velocity),
            self.penetration(position, t),
            np.asarray(self.normal_at(position), float),
        )

    def joint_torque(self, t: float, position, jacobian, dq) -> np.ndarray | None:
        """J_linᵀ (f_n n + f_t) [N·m], shape (nv,), the contact's generalized force on the arm
        with the tool at ``position`` [m], linear Jacobian J_lin ``jacobian`` (3, nv) [m/rad]
        and joint velocity q̇ ``dq`` [rad/s] at time t [s]; None without contact."""
        force = self.force_on_robot(t, position, jacobian @ dq)  # [N], (3,)
        if not force.any():
            return None
        return jacobian.T @ force

    @property
    def logs_friction(self) -> bool:
        """Whether runs log the tangential force (``f_friction``): True but for a plain wall."""
        return True

    # ---------------------------------------------------------------- outputs
    def describe(self) -> dict:
        """What this law is, for the run's meta and the viewer (JSON-able):

        * ``kind``: ``"plane"``, ``"sphere"``, ``"cylinder"``, or the class name of another
          law (the viewer draws a plane, a sphere or a cylinder from the keys below, and a
          marker at ``point`` for any other kind);
        * the geometry: ``point`` [m] always; ``normal`` (plane), ``center`` and ``radius``
          [m] (sphere), ``axis`` and ``radius`` (cylinder, ``point`` on its axis);
        * ``meta``: the entries it adds to the run's meta, ``{"surface": line}``,
          ``{"faults": [line]}`` or ``{}``.
        """
        turning = ", S turning" if self.turning else ""
        return {
            "kind": type(self).__name__,
            "point": [float(c) for c in self.point],
            "meta": {"surface": f"{type(self).__name__}: friction mu {self.friction:g}{turning}"},
        }

    # ---------------------------------------------------------------- compiled
    def to_compiled(self, ctx: CompileContext) -> Any:
        """This law's compiled ``ContactLaw``; by default there is none, and the run takes the
        Python engine with the reason printed.

        Raises:
            NotCompilable: Always, unless a subclass gives its C++ law.
        """
        from ..exceptions import NotCompilable

        raise NotCompilable(f"surface {type(self).__name__}", "it has no C++ contact law")
