"""A second physics: the same arm and wall simulated by MuJoCo (``simulation.plant: mujoco``).

The controllers, outer loop, sensors, actuators and metrics are unchanged: they see the same
measurements from a plant with the interface of :class:`~impedance_lab.simulation.plant.Plant`
(:meth:`MujocoPlant.contact`, :meth:`MujocoPlant.step`).

**The model.** The MJCF is generated from the plant's own Pinocchio model (the URDF after its
locked joints and payload), joint by joint: each joint's placement in its parent, its axis, its
body's mass, centre of mass and inertia about it, the model's gravity and armature, and the
joints' viscous damping (``robot.joint_friction``/the URDF's ``<dynamics damping>``). So in free
space the two plants integrate the same ODE with the same RK4, and agree to rounding
(``tests/test_mujoco_plant.py``, 1e-9). Links carry no collision geometry: the only contact
MuJoCo computes is the tool's (a sphere of radius :data:`TOOL_RADIUS` at the tool frame) with
the wall (a ``plane`` geom moved back by that radius, so that MuJoCo's penetration −dist is
eq. 3's δ = d − nᵀp), or a curved surface (a ``sphere`` or ``cylinder`` geom of the surface's
radius less the tool's, so that −dist is δ = −s(p)).

**The contact** is MuJoCo's soft constraint, not eq. 3. MuJoCo solves for the constraint force
f = (a_ref − a₀)/(A + R) with the reference acceleration a_ref = −b v − k r (``solref`` in its
direct form (−k, −b), both scaled by 1/d here), the regularizer R = (1 − d)/d · Â (Â: MuJoCo's
diagonal estimate of the contact's inverse inertia, ``body_invweight0``, computed once at the
model's reference pose) and d the impedance of ``solimp``. At rest this is f = k r / ((1 − d) Â);
in motion it differs from a spring-damper by the term in A/R = d A / ((1 − d) Â).

- ``contact: matched`` (the default) sets, once a period from the wall's K_e(t_k) and B_e,

      k = K_e (1 − d) Â,   b = B_e (1 − d) Â,   solimp = (d, d, 0.001, 0.5, 2), d = 10⁻⁴,

  so that f = K_e δ + B_e δ̇ exactly at rest and to O(d) in motion (MuJoCo's smallest
  impedance, :data:`MATCHED_IMPEDANCE`; a 1-DOF bounce agrees to 1.5 d relative).
- ``contact: native`` keeps MuJoCo's defaults, or the user's ``solref``/``solimp``.

Friction (``environment.wall.friction`` μ > 0) becomes an elliptic friction cone with MuJoCo's
coefficient μ (condim 3); MuJoCo's friction is a constraint, not eq. 3's regularized Coulomb
law. A wall's retreat r(t) moves the plane once a period. What MuJoCo's plant cannot take yet
is refused when the experiment is built (:func:`unsupported`): a user's surface or contact
law, a sphere or cylinder no larger than the tool sphere, a wall with surface features, Coulomb joint friction, joints other than revolute, prismatic or continuous.

External wrenches (``environment.disturbances``) act through ``xfrc_applied`` on a massless
body at each disturbed frame's origin, once per MuJoCo step at its start time (the Pinocchio
plant takes f(t), m(t) at every RK4 stage's time: the two agree exactly for a constant
wrench, and to O(h) in time otherwise).

The force sensor reads MuJoCo's contact force (``mj_contactForce``, rotated from the contact
frame into the world frame) at the state sampled, with the torque then held.

**The compiled engine** drives this plant from C++ (:mod:`.mujoco_compiled`): the same MuJoCo
calls, in this order, with this arithmetic, on a copy of this plant's model and data.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

import numpy as np
import pinocchio as pin

from ..exceptions import ImpedanceLabError
from .mujoco_model import MATCHED_IMPEDANCE, TOOL_RADIUS, mjcf_from_model, visual_meshes
from .mujoco_setup import MujocoOptions, MujocoUnavailable, unsupported
from .mujoco_setup import import_mujoco as _import_mujoco
from .plant import Contact, JointFriction

if TYPE_CHECKING:
    from ..environment.disturbances import WrenchDisturbance
    from .context import CompileContext

__all__ = [
    "MATCHED_IMPEDANCE",
    "TOOL_RADIUS",
    "MujocoOptions",
    "MujocoPlant",
    "MujocoUnavailable",
    "mjcf_from_model",
    "unsupported",
]


class MujocoPlant:
    """The arm and the wall in MuJoCo: the interface of
    :class:`~impedance_lab.simulation.plant.Plant`, with MuJoCo's contact (see the module).

    The state is Pinocchio's y = (q, q̇) as for the Pinocchio plant (a continuous joint's
    (cos θ, sin θ) is MuJoCo's angle θ inside).

    Args:
        robot: The simulated (true) robot.
        wall: A plane wall, a sphere or cylinder surface, or None for free motion.
        substeps: MuJoCo steps per control period, each of T_s/substeps [s].
        joint_friction: Viscous joint damping (Coulomb parts are refused).
        options: :class:`MujocoOptions`.
        disturbances: External wrenches on frames of the arm
            (:class:`~impedance_lab.environment.disturbances.WrenchDisturbance`), world axes,
            at the frame's origin: MuJoCo's ``xfrc_applied`` on a massless body whose centre
            of mass is that origin (see :func:`mjcf_from_model`), evaluated once per MuJoCo
            step at that step's start time (the Pinocchio plant evaluates f(t), m(t) at every
            RK4 stage's time); the sensor does not see them.
    """

    def __init__(
        self,
        robot,
        wall,
        substeps: int = 1,
        joint_friction: JointFriction | None = None,
        options: MujocoOptions | None = None,
        disturbances: Sequence[WrenchDisturbance] = (),
    ) -> None:
        options = MujocoOptions() if options is None else options
        mujoco = _import_mujoco()
        problem = unsupported(wall, joint_friction)
        if problem is not None:
            raise ImpedanceLabError(f"{problem[0]}: {problem[1]}")
        self.robot, self.wall, self.substeps, self.options = robot, wall, int(substeps), options
        self.joint_friction = joint_friction
        self.disturbances = tuple(disturbances)
        self._mj = mujoco
        self.model = self._compile(robot, wall, joint_friction, options)
        self.model.opt.integrator = getattr(
            mujoco.mjtIntegrator, f"mjINT_{options.integrator.upper()}"
        )
        self.data = mujoco.MjData(self.model)
        self._site = self.model.site("tool").id
        self._tool_body = int(self.model.site_bodyid[self._site])
        self._plane = self.model.geom("wall").id if wall is not None else None
        self._moving_plane = wall is not None and hasattr(wall, "retreat")  # a plane Wall
        #: Â: MuJoCo's estimate of the tool's translational inverse inertia [1/kg].
        self.inverse_weight = float(self.model.body_invweight0[self._tool_body, 0])
        self._contact_time: float | None = None  # the t of the contact settings in the model
        if wall is not None:
            self._init_contact()
        self._coords = self._coordinates(robot.model)
        self._vector_space = all(m == 1 for _, m in self._coords)
        self._tau = np.zeros(robot.nv)
        self._jacp = np.zeros((3, self.model.nv))
        self._wrench = np.zeros(6)  # mj_contactForce's output, contact frame [N, N·m]
        self._force = self._wrench[:3]  # its force, a view [N]
        self._nq = robot.nq
        # views into MuJoCo's arrays, taken once (each attribute access builds a new view)
        data = self.data
        self._qpos, self._qvel, self._qfrc = data.qpos, data.qvel, data.qfrc_applied
        self._site_xpos = data.site_xpos[self._site]
        self._timestep = float(self.model.opt.timestep)
        self._pushes = self._push_bodies()

    def _compile(self, robot, wall, joint_friction, options: MujocoOptions) -> Any:
        """MuJoCo's model of the arm (and wall), with the visual meshes; if MuJoCo refuses a
        mesh, without them (noted in :attr:`skipped_meshes`). Sets :attr:`xml`,
        :attr:`meshes` and :attr:`skipped_meshes`."""
        damping = None if joint_friction is None else joint_friction.viscous
        mu = 0.0 if wall is None else float(wall.friction)
        frames = [push.frame_id for push in self.disturbances]
        visuals, self.skipped_meshes = visual_meshes(robot) if options.meshes else ([], [])
        args = (robot.model, robot.tool_frame_id, wall, damping, mu, frames)
        for attempt in (visuals, []) if visuals else ([],):
            self.xml = mjcf_from_model(*args, attempt)
            try:
                model = self._mj.MjModel.from_xml_string(self.xml)
            except ValueError as exc:
                message = " ".join(str(exc).split())
                if attempt:  # a mesh MuJoCo cannot take: the model without meshes
                    self.skipped_meshes.append(f"all {len(visuals)} meshes (MuJoCo: {message})")
                    continue
                raise ImpedanceLabError(
                    f"simulation.plant: mujoco: MuJoCo refused the model: {message}"
                ) from None
            #: The visual meshes in the model (drawn only: no contact, no mass).
            self.meshes = len(attempt)
            return model
        raise AssertionError("unreachable: the mesh-free attempt returns or raises")

    def _init_contact(self) -> None:
        """The contact pair's constant settings (solimp, a native solref) and K_e(0)."""
        options, model = self.options, self.model
        self._normal = np.asarray(self.wall.normal, float) if self._moving_plane else None
        self._solref = model.pair_solref[0]
        #: (1 − d) Â of the matched contact [1/kg].
        self._scale = (1.0 - MATCHED_IMPEDANCE) * self.inverse_weight
        if options.contact == "matched":
            d = MATCHED_IMPEDANCE
            model.pair_solimp[0] = (d, d, 0.001, 0.5, 2.0)
        else:
            if options.solref is not None:
                self._solref[:] = options.solref
            if options.solimp is not None:
                model.pair_solimp[0] = options.solimp
        self._set_contact(0.0)

    def _push_bodies(self) -> list[tuple[int, list[WrenchDisturbance]]]:
        """(MuJoCo body id, the disturbances on it) per disturbed frame off the fixed base."""
        out: list[tuple[int, list[WrenchDisturbance]]] = []
        for push in self.disturbances:
            if self.robot.model.frames[push.frame_id].parentJoint == 0:
                continue  # on the fixed base: J = 0, it moves nothing (as on Pinocchio's plant)
            body = self.model.body(f"push{push.frame_id}").id
            for b, group in out:
                if b == body:
                    group.append(push)
                    break
            else:
                out.append((body, [push]))
        return out

    @staticmethod
    def _coordinates(model: pin.Model) -> list[tuple[int, int]]:
        """(idx_q, nq) of each joint in Pinocchio's q, in MuJoCo's qpos order (one per joint)."""
        return [(model.joints[i].idx_q, model.joints[i].nq) for i in range(1, model.njoints)]

    def _set_contact(self, t: float) -> None:
        """The pair's solref and the plane's place at time t [s]: K_e(t) (eq. 24) and the
        retreat r(t), once a period (both depend on t alone, so a second call at the same t,
        :meth:`step` after :meth:`contact`, changes nothing and is skipped)."""
        if t == self._contact_time:
            return
        self._contact_time = t
        wall = self.wall
        if self._moving_plane:
            shift, _ = wall.retreat(t)  # [m]
            self.model.geom_pos[self._plane] = (wall.offset - shift - TOOL_RADIUS) * self._normal
        if self.options.contact == "matched":
            scale = self._scale  # [1/kg]
            self._solref[0] = -wall.stiffness(t) * scale
            self._solref[1] = -wall.damping * scale

    def describe(self) -> str:
        """One line for the run's meta (``plant``): MuJoCo's version, contact and integrator,
        and the visual meshes in the model and those skipped, with why."""
        o = self.options
        drawn = f"{self.meshes} visual mesh(es)" if o.meshes else "visual meshes off"
        line = (
            f"MuJoCo {self._mj.__version__}, contact {o.contact}, integrator {o.integrator}, "
            f"{self.substeps} step(s) a period; {drawn}"
        )
        if self.skipped_meshes:
            shown = "; ".join(self.skipped_meshes[:3])
            more = (
                f"; and {len(self.skipped_meshes) - 3} more" if len(self.skipped_meshes) > 3 else ""
            )
            line += f", {len(self.skipped_meshes)} skipped: {shown}{more}"
        return line

    def _push(self, t: float) -> None:
        """xfrc_applied at time t [s]: each disturbed frame's body gets the sum of its
        wrenches (f [N], m [N·m], world axes), applied at its centre of mass, the frame's
        origin."""
        xfrc = self.data.xfrc_applied
        for body, group in self._pushes:
            xfrc[body] = self._total(group, t)

    @staticmethod
    def _total(group: list[WrenchDisturbance], t: float) -> np.ndarray:
        """The sum of a body's wrenches at time t [s]: (f [N], m [N·m]), (6,)."""
        total = group[0].wrench(t)
        for push in group[1:]:
            total = total + push.wrench(t)
        return total

    def _load(self, t: float, q: np.ndarray, dq: np.ndarray) -> None:
        """Put (t [s], q, q̇) into MuJoCo's data (a continuous joint's angle is atan2(s, c))."""
        if self._vector_space:
            self._qpos[:] = q
        else:
            self._qpos[:] = [
                q[i] if m == 1 else np.arctan2(q[i + 1], q[i]) for i, m in self._coords
            ]
        self._qvel[:] = dq
        self.data.time = t

    def _state(self) -> np.ndarray:
        """y = (q, q̇) from MuJoCo's data, in Pinocchio's coordinates (a new array)."""
        qpos = self._qpos
        if not self._vector_space:
            parts = [
                qpos[k : k + 1] if m == 1 else np.array([np.cos(qpos[k]), np.sin(qpos[k])])
                for k, (_, m) in enumerate(self._coords)
            ]
            qpos = np.concatenate(parts)
        return np.concatenate((qpos, self._qvel))

    def contact(self, t: float, q: np.ndarray, dq: np.ndarray) -> Contact:
        """True tool pose and velocity, and MuJoCo's contact force at (t [s], q, q̇) with the
        torque held (the last one :meth:`step` applied) [N], world axes."""
        mj, model, data = self._mj, self.model, self.data
        if self._vector_space:  # _load, inlined: this runs every period
            self._qpos[:] = q
            self._qvel[:] = dq
            data.time = t
        else:
            self._load(t, q, dq)
        # qfrc_applied holds the torque already: only step writes it, with self._tau
        if self._pushes:
            self._push(t)
        wall = self.wall
        if wall is not None and t != self._contact_time:
            self._set_contact(t)
        mj.mj_forward(model, data)
        mj.mj_jacSite(model, data, self._jacp, None, self._site)
        p = self._site_xpos.copy()
        v = self._jacp @ dq
        if wall is None:
            return Contact(p, v, 0.0, np.zeros(3), float("-inf"))
        on_robot = np.zeros(3)
        ncon = data.ncon
        if ncon:
            wrench, force, contacts = self._wrench, self._force, data.contact
            frames, first = contacts.frame, contacts.geom1
            for i in range(ncon):
                mj.mj_contactForce(model, data, i, wrench)
                frame = frames[i].reshape(3, 3)
                # the force on geom2 from geom1, contact frame → world [N], (3,); MuJoCo orders
                # a pair by geom type, so a cylinder's contact has the tool first
                if first[i] == self._plane:
                    on_robot += frame.T @ force
                else:
                    on_robot -= frame.T @ force
        n = self._normal if self._normal is not None else np.asarray(wall.normal_at(p), float)
        fn = max(float(n @ on_robot), 0.0)
        return Contact(p, v, fn, -on_robot, float(wall.penetration(p, t)), n)

    def step(self, t: float, y: np.ndarray, tau: np.ndarray, dt: float) -> np.ndarray:
        """State after ``dt`` [s] with τ [N·m] held: ``substeps`` MuJoCo steps of dt/substeps
        (one ``mj_step`` call of ``substeps`` steps when no disturbance needs its time)."""
        mj, model, data = self._mj, self.model, self.data
        self._tau[:] = tau
        nq = self._nq
        if self._vector_space:  # _load, inlined: this runs every period
            self._qpos[:] = y[:nq]
            self._qvel[:] = y[nq:]
            data.time = t
        else:
            self._load(t, y[:nq], y[nq:])
        if self.wall is not None and t != self._contact_time:
            self._set_contact(t)
        h = dt / self.substeps
        if h != self._timestep:
            model.opt.timestep = self._timestep = h
        self._qfrc[:] = self._tau
        if self._pushes:
            for i in range(self.substeps):
                self._push(t + i * h)  # once per MuJoCo step, at its start time
                mj.mj_step(model, data)
        else:
            mj.mj_step(model, data, self.substeps)
        if self._vector_space:
            return np.concatenate((self._qpos, self._qvel))
        return self._state()

    def to_compiled(self, ctx: CompileContext) -> Any:
        """The compiled engine's ``MujocoPlant``: this plant's calls from C++, on copies of its
        model and data (:func:`~.mujoco_compiled.compile_plant`).

        Raises:
            NotCompilable: The engine cannot drive MuJoCo here (the run takes the Python loop,
                and says why).
        """
        from .mujoco_compiled import compile_plant

        return compile_plant(self, ctx)
