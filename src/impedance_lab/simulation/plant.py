"""The simulated plant: the arm of eq. 1 pushing on the wall of eq. 3, integrated by RK4."""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING, Any, NamedTuple

import numpy as np
import pinocchio as pin

from ..environment import ContactLaw
from ..robot.model import RobotModel

if TYPE_CHECKING:
    from ..environment.disturbances import WrenchDisturbance
    from .context import CompileContext

__all__ = ["Contact", "JointFriction", "Plant"]

_LWA = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED


class Contact(NamedTuple):
    """True contact state at one instant.

    Attributes:
        position_tool_in_world: Tool origin [m], shape (3,).
        velocity_tool_in_world: Tool linear velocity [m/s], shape (3,).
        normal_force: |f_e| along the push direction −n [N] (eq. 3).
        force_on_environment: f_e in world axes [N], shape (3,) (friction included).
        penetration: δ [m] (see :class:`~impedance_lab.environment.ContactLaw`).
        normal: The surface's outward unit normal at the contact point [-], shape (3,) (a
            wall's constant normal; on a curved surface where it turns); None in free space.
    """

    position_tool_in_world: np.ndarray
    velocity_tool_in_world: np.ndarray
    normal_force: float
    force_on_environment: np.ndarray
    penetration: float
    normal: np.ndarray | None = None


class JointFriction(NamedTuple):
    """Viscous and Coulomb friction in the joints of the plant (the controllers do not know it):

        τ_f = −b ∘ q̇ − τ_c ∘ q̇ / sqrt(q̇² + ω_s²)      [N·m]

    the Coulomb part regularized below the slip speed ω_s, like the wall's friction. Not in
    the paper (its arm is frictionless, eq. 1); the controllers do not know it.

    Attributes:
        viscous: b per joint [N·m·s/rad, N·s/m for a prismatic joint], shape (nv,).
        coulomb: τ_c per joint [N·m, N for a prismatic joint], shape (nv,).
        slip_speed: ω_s [rad/s].
        sources: Where each joint's values came from, per velocity coordinate: ``config``
            (``robot.joint_friction``), ``urdf`` (the URDF's ``<dynamics>``) or ``none``;
            empty: all ``config``.
    """

    viscous: np.ndarray
    coulomb: np.ndarray
    slip_speed: float
    sources: tuple[str, ...] = ()

    def to_compiled(self, ctx: CompileContext) -> Any:
        """The compiled engine's ``JointFriction`` law."""
        o = ctx.engine.stages.JointFrictionOptions()
        o.viscous = np.asarray(self.viscous, float)
        o.coulomb = np.asarray(self.coulomb, float)
        o.slip_speed = float(self.slip_speed)
        return ctx.engine.stages.JointFriction(o)

    def torque(self, dq: np.ndarray) -> np.ndarray:
        """τ_f at joint velocity q̇ [rad/s], shape (nv,)."""
        return -self.viscous * dq - self.coulomb * dq / np.sqrt(dq * dq + self.slip_speed**2)


class Plant:
    """Rigid arm + contact law: ẏ = (q̇, ABA(q, q̇, τ + Jᵀ n f_n)), y = (q, q̇), τ held over a period.

    The state is y = (q ∈ R^nq, q̇ ∈ R^nv): q is Pinocchio's configuration (a continuous joint
    is (cos θ, sin θ)), q̇ the joint velocities.

    The robot feels −f_e = f_n·n at the tool origin (eq. 1 with eq. 3).

    Args:
        robot: The simulated (true) robot.
        wall: The environment's contact law (a plane wall, a curved surface, a user's law:
            the plant uses the :class:`~impedance_lab.environment.ContactLaw` interface
            only), or None for free motion.
        substeps: RK4 steps per control period (1 reproduces the paper).
        joint_friction: Friction in the joints (None: frictionless, the paper's arm).
        disturbances: External wrenches on frames of the arm, τ += J_linᵀ f(t) + J_angᵀ m(t)
            at every RK4 stage (the sensor does not see them); none by default.
    """

    def __init__(
        self,
        robot: RobotModel,
        wall: ContactLaw | None,
        substeps: int = 1,
        joint_friction: JointFriction | None = None,
        disturbances: Sequence[WrenchDisturbance] = (),
    ) -> None:
        self.robot = robot
        self.wall = wall
        self.substeps = int(substeps)
        self.joint_friction = joint_friction
        self.disturbances = tuple(disturbances)
        self._model = robot.model
        self._data = robot.model.createData()
        self._fid = robot.tool_frame_id
        self._nv = robot.nv
        self._nq = robot.nq
        self._tau = np.zeros(robot.nv)

    def contact(self, t: float, q: np.ndarray, dq: np.ndarray) -> Contact:
        """True tool pose, velocity and contact force at (t [s], q [rad], q̇ [rad/s])."""
        J6 = pin.computeFrameJacobian(self._model, self._data, q, self._fid, _LWA)
        J6 = np.reshape(J6, (6, self._model.nv))  # eigenpy gives a 1-D (6,) when nv = 1
        p = self._data.oMf[self._fid].translation.copy()
        v = J6[:3] @ dq
        if self.wall is None:
            return Contact(p, v, 0.0, np.zeros(3), float("-inf"))
        fn, f_env, delta, n = self.wall.contact_at(t, p, v)
        return Contact(p, v, fn, f_env, delta, n)

    def acceleration(self, t: float, q: np.ndarray, v: np.ndarray) -> np.ndarray:
        """q̈ [rad/s²] at (t, q, q̇) with the torque held by :meth:`step` (eq. 1 with eq. 3)."""
        tau = self._tau
        wall = self.wall
        if self.joint_friction is not None:
            tau = tau + self.joint_friction.torque(v)  # [N·m], (nv,)
        if wall is not None:  # the contact's J_linᵀ (f_n n + f_t), from its law [N·m]
            J6 = pin.computeFrameJacobian(self._model, self._data, q, self._fid, _LWA)
            J6 = np.reshape(J6, (6, self._model.nv))  # (6,) when nv = 1
            pushed = wall.joint_torque(t, self._data.oMf[self._fid].translation, J6[:3], v)
            if pushed is not None:
                tau = tau + pushed  # [N·m], (nv,)
        for push in self.disturbances:  # J_linᵀ f(t) + J_angᵀ m(t) at this stage [N·m]
            tau = tau + push.joint_torque(self._model, self._data, t, q)
        return pin.aba(self._model, self._data, q, v, tau)

    def derivative(self, t: float, y: np.ndarray) -> np.ndarray:
        """The state's rate (q̇, q̈) at (t, y = (q, q̇)) with the torque held by :meth:`step`,
        shape (2 nv,) (a tangent vector: with continuous joints q has nq > nv entries)."""
        nq = self._nq
        return np.concatenate((y[nq:], self.acceleration(t, y[:nq], y[nq:])))

    def step(self, t: float, y: np.ndarray, tau: np.ndarray, dt: float) -> np.ndarray:
        """State after ``dt`` [s] with τ [N·m] held constant (zero-order hold), by RK4.

        The classic RK4 of :func:`~impedance_lab.simulation.integrators.rk4_step` on
        y = (q, q̇), written out on q and q̇ so that no stage builds a stacked vector (the same
        arithmetic, to the last bit; a test checks it).

        With continuous joints (nq > nv) every stage moves q on the configuration manifold,
        q_i = q ⊕ c·h·v_j, and the update is q ← q ⊕ h/6 (v₁ + 2v₂ + 2v₃ + v₄) (Pinocchio's
        ``integrate``); for revolute/prismatic arms ⊕ is the plain addition above.
        """
        self._tau = tau
        nq = self._nq
        q, v = y[:nq], y[nq:]
        h = dt / self.substeps
        acc = self.acceleration
        if not self.robot.vector_space:
            return self._step_manifold(t, q, v, h)
        for i in range(self.substeps):
            ti = t + i * h
            a1 = acc(ti, q, v)
            q2, v2 = q + 0.5 * h * v, v + 0.5 * h * a1
            a2 = acc(ti + 0.5 * h, q2, v2)
            q3, v3 = q + 0.5 * h * v2, v + 0.5 * h * a2
            a3 = acc(ti + 0.5 * h, q3, v3)
            q4, v4 = q + h * v3, v + h * a3
            a4 = acc(ti + h, q4, v4)
            q = q + (h / 6.0) * (v + 2.0 * v2 + 2.0 * v3 + v4)
            v = v + (h / 6.0) * (a1 + 2.0 * a2 + 2.0 * a3 + a4)
        return np.concatenate((q, v))

    def _step_manifold(self, t: float, q: np.ndarray, v: np.ndarray, h: float) -> np.ndarray:
        """:meth:`step`'s RK4 with q ⊕ δ = ``pin.integrate(model, q, δ)`` (continuous joints)."""
        acc, model, integrate = self.acceleration, self._model, pin.integrate
        for i in range(self.substeps):
            ti = t + i * h
            a1 = acc(ti, q, v)
            q2, v2 = integrate(model, q, 0.5 * h * v), v + 0.5 * h * a1
            a2 = acc(ti + 0.5 * h, q2, v2)
            q3, v3 = integrate(model, q, 0.5 * h * v2), v + 0.5 * h * a2
            a3 = acc(ti + 0.5 * h, q3, v3)
            q4, v4 = integrate(model, q, h * v3), v + h * a3
            a4 = acc(ti + h, q4, v4)
            q = integrate(model, q, (h / 6.0) * (v + 2.0 * v2 + 2.0 * v3 + v4))
            v = v + (h / 6.0) * (a1 + 2.0 * a2 + 2.0 * a3 + a4)
        return np.concatenate((q, v))

    def to_compiled(self, ctx: CompileContext) -> Any:
        """The compiled plant: this robot, the wall's contact law, the joint friction and the
        external wrenches."""
        contact = None if self.wall is None else ctx.compile(self.wall, "wall")
        forces = (
            []
            if self.joint_friction is None
            else [ctx.compile(self.joint_friction, "joint friction")]
        )
        options = ctx.engine.loop.PlantOptions()
        options.substeps = self.substeps
        wrenches = [ctx.compile(push, "disturbance") for push in self.disturbances]
        return ctx.engine.loop.Plant(ctx.robot(self.robot), contact, forces, options, wrenches)
