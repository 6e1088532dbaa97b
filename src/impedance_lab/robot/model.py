"""RobotModel: a URDF arm seen through Pinocchio, with a chosen tool frame and task space.

Everything here is computed by Pinocchio (kinematics, Jacobians and their time variation,
CRBA, RNEA, ABA, Coriolis matrix, joint-torque regressor); nothing is hand-derived. The
closed-form 2-link formulas live in the tests as the oracle.

Joint-space dynamics (paper eq. 1, without friction):

    M(q) q̈ + C(q, q̇) q̇ + g(q) = τ − Jᵀ(q) f_e

Task coordinates are a subset of the tool's 6-D coordinates ``x y z rx ry rz`` in the world
frame. Translational ones are the tool position [m]; rotational ones are components of the
rotation vector log(R · R_refᵀ) [rad] of the tool orientation relative to a reference
orientation ``R_ref`` (identity unless set), whose Jacobian is the world-aligned angular
Jacobian mapped through the inverse left Jacobian of SO(3).
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any, NamedTuple

import numpy as np
import pinocchio as pin

from ..exceptions import FrameNotFound, ShapeError, TaskSpaceError, URDFError
from .loading import package_dirs_for, stock_robot_urdf

if TYPE_CHECKING:
    from ..simulation.context import CompileContext

__all__ = ["TASK_AXES", "RobotModel", "TaskKinematics", "ToolPose"]

#: The names of the tool's world coordinates that a task space may select.
TASK_AXES: tuple[str, ...] = ("x", "y", "z", "rx", "ry", "rz")

_LWA = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED


class ToolPose(NamedTuple):
    """Pose of the tool frame in the world.

    Attributes:
        position_tool_in_world: Tool origin [m], shape (3,).
        rotation_tool_in_world: Tool orientation, rotation matrix, shape (3, 3).
    """

    position_tool_in_world: np.ndarray
    rotation_tool_in_world: np.ndarray


class TaskKinematics(NamedTuple):
    """Task-space kinematics at one state (q, q̇).

    Attributes:
        position: Task coordinates x [m | rad], shape (n,).
        velocity: Task velocity ẋ = J q̇ [m/s | rad/s], shape (n,).
        jacobian: Task Jacobian J(q) [m/rad | -], shape (n, nv).
        jacobian_dot: Time derivative J̇(q, q̇), shape (n, nv).
        jacobian_dot_times_dq: J̇ q̇ [m/s² | rad/s²], shape (n,).
        position_tool_in_world: Tool origin [m], shape (3,).
        rotation_tool_in_world: Tool orientation, shape (3, 3).
        velocity_tool_in_world: Linear velocity of the tool origin [m/s], shape (3,).
        jacobian_world_aligned: Full 6-D tool Jacobian (linear; angular) in the world-aligned
            frame, shape (6, nv).
    """

    position: np.ndarray
    velocity: np.ndarray
    jacobian: np.ndarray
    jacobian_dot: np.ndarray
    jacobian_dot_times_dq: np.ndarray
    position_tool_in_world: np.ndarray
    rotation_tool_in_world: np.ndarray
    velocity_tool_in_world: np.ndarray
    jacobian_world_aligned: np.ndarray


def _as_vector(name: str, value, size: int) -> np.ndarray:
    arr = np.asarray(value, dtype=float)
    if arr.shape != (size,):
        raise ShapeError(name, (size,), tuple(arr.shape))
    return arr


def _is_continuous(joint: Any) -> bool:
    """A continuous (unbounded revolute) joint: Pinocchio stores (cos θ, sin θ), nq = 2, nv = 1."""
    name = joint.shortname()
    return joint.nq == 2 and joint.nv == 1 and ("RUB" in name or "RevoluteUnbounded" in name)


def _jl_inv(phi: np.ndarray) -> np.ndarray:
    """Inverse left Jacobian of SO(3) at rotation vector φ: ω_world = Jl(φ) φ̇."""
    return pin.Jlog3(pin.exp3(phi)).T


class RobotModel:
    """A fixed-base arm from URDF, its tool frame, task space and gravity.

    Args:
        model: A Pinocchio model (usually built by one of the ``from_*`` constructors).
        tool_frame: Name of the end-effector frame.
        task_axes: Task coordinates, a subset of ``TASK_AXES`` in that order, e.g. ``("x", "y")``.
        gravity: Gravity acceleration in the world frame [m/s²], shape (3,).
        source: Where the model came from (for messages and the viewer).
        package_dirs: Folders resolving ``package://`` URIs of the URDF (for the viewer).
        urdf_xml: The URDF text, kept so the viewer can draw the same robot.

    Raises:
        FrameNotFound: ``tool_frame`` is not a frame of the model (the error lists them).
        ShapeError: ``gravity`` is not a 3-vector.
    """

    def __init__(
        self,
        model: pin.Model,
        tool_frame: str,
        task_axes: Sequence[str] = ("x", "y"),
        gravity: Sequence[float] | np.ndarray = (0.0, -9.81, 0.0),
        *,
        source: str = "<model>",
        package_dirs: Sequence[str] = (),
        urdf_xml: str | None = None,
    ) -> None:
        self.model = model
        self.source = source
        self.package_dirs = list(package_dirs)
        self.urdf_xml = urdf_xml
        if not model.existFrame(tool_frame):
            raise FrameNotFound(tool_frame, self.frame_names)
        self.tool_frame = tool_frame
        self.tool_frame_id = model.getFrameId(tool_frame)
        axes = tuple(task_axes)
        bad = [a for a in axes if a not in TASK_AXES]
        if bad or len(set(axes)) != len(axes) or not axes:
            raise TaskSpaceError(axes, TASK_AXES)
        self.task_axes = tuple(a for a in TASK_AXES if a in axes)
        self._rows = np.array([TASK_AXES.index(a) for a in self.task_axes])
        self._lin = np.array([TASK_AXES.index(a) for a in self.task_axes if a in ("x", "y", "z")])
        self._ang = np.array(
            [TASK_AXES.index(a) - 3 for a in self.task_axes if a in ("rx", "ry", "rz")], dtype=int
        )
        # Contiguous translational rows (the usual case) are sliced, not fancy-indexed.
        lin = self._lin
        if len(lin) and np.array_equal(lin, np.arange(lin[0], lin[0] + len(lin))):
            self._lin_index: slice | np.ndarray = slice(int(lin[0]), int(lin[0]) + len(lin))
        else:
            self._lin_index = lin
        self.rotation_reference = np.eye(3)
        self.gravity = _as_vector("gravity", gravity, 3)
        model.gravity = pin.Motion(self.gravity, np.zeros(3))
        self._index_coordinates()
        self._rebuild_data()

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

    def _rebuild_data(self) -> None:
        """Fresh Pinocchio data, and the gravity-free twin used by the inertial regressor."""
        self.data = self.model.createData()
        self._model_no_gravity = pin.Model(self.model)
        self._model_no_gravity.gravity = pin.Motion.Zero()
        self._data_no_gravity = self._model_no_gravity.createData()

    # ------------------------------------------------------------------ construction
    @classmethod
    def from_urdf(
        cls,
        path: str | Path,
        tool_frame: str,
        task_axes: Sequence[str] = ("x", "y"),
        gravity: Sequence[float] | np.ndarray = (0.0, -9.81, 0.0),
    ) -> RobotModel:
        """Build from a URDF file.

        Raises:
            URDFError: The file is missing or not valid URDF.
            FrameNotFound: ``tool_frame`` is not in the file.
        """
        path = Path(path)
        if not path.is_file():
            raise URDFError(str(path), "no such file")
        try:
            xml = path.read_text()
        except (OSError, UnicodeDecodeError) as exc:
            raise URDFError(str(path), str(exc)) from None
        return cls._from_xml(
            xml, tool_frame, task_axes, gravity, str(path), package_dirs_for(path), path.parent
        )

    @classmethod
    def from_urdf_string(
        cls,
        xml: str,
        tool_frame: str,
        task_axes: Sequence[str] = ("x", "y"),
        gravity: Sequence[float] | np.ndarray = (0.0, -9.81, 0.0),
        package_dirs: Sequence[str] = (),
    ) -> RobotModel:
        """Build from URDF text.

        Raises:
            URDFError: The text is not valid URDF.
        """
        return cls._from_xml(
            xml, tool_frame, task_axes, gravity, "<string>", list(package_dirs), None
        )

    @classmethod
    def from_example_robot_data(
        cls,
        name: str,
        tool_frame: str,
        task_axes: Sequence[str] = ("x", "y"),
        gravity: Sequence[float] | np.ndarray = (0.0, 0.0, -9.81),
    ) -> RobotModel:
        """Build a stock robot of example-robot-data by URDF name (e.g. ``"ur5"``).

        Raises:
            RobotNotFound: The name is unknown (the error lists the names).
        """
        return cls.from_urdf(stock_robot_urdf(name), tool_frame, task_axes, gravity)

    @classmethod
    def _from_xml(
        cls, xml, tool_frame, task_axes, gravity, source, package_dirs, urdf_dir
    ) -> RobotModel:
        import xml.etree.ElementTree as ET

        from .inspection import check_inertias, check_joints, check_mesh_paths
        from .loading import captured_stderr

        try:
            root = ET.fromstring(xml)
        except ET.ParseError as exc:
            raise URDFError(source, f"malformed XML: {exc}") from None
        if root.tag != "robot":
            raise URDFError(source, f"root element is <{root.tag}>, expected <robot>")
        check_joints(xml, source)  # first: the inertia reader would compute with a NaN origin
        check_inertias(xml, source)
        check_mesh_paths(xml, source, list(package_dirs), urdf_dir)
        try:
            with captured_stderr() as parser_output:  # the C++ parser's own lines: kept quiet
                model = pin.buildModelFromXML(xml)
        except (RuntimeError, ValueError) as exc:
            said = [
                line.strip().removeprefix("Error:").strip()
                for line in parser_output
                if line.strip().startswith("Error:")
            ]
            detail = str(exc).strip().splitlines()[0] if str(exc).strip() else "not valid URDF"
            raise URDFError(
                source, detail + (f" (parser: {'; '.join(said[:2])})" if said else "")
            ) from None
        if model.nv == 0:
            raise URDFError(source, "the robot has no movable joint")
        for j in range(1, model.njoints):
            joint = model.joints[j]
            if joint.nq != joint.nv and not _is_continuous(joint):
                raise URDFError(
                    source,
                    f"joint {model.names[j]!r} is a {joint.shortname()} (nq={joint.nq}, "
                    f"nv={joint.nv}); supported joints are revolute, prismatic and continuous",
                )
        for j in range(1, model.njoints):
            if not model.inertias[j].mass > 0:
                bodies = [f.name for f in model.frames if f.parentJoint == j and f.type == pin.BODY]
                raise URDFError(
                    source,
                    f"joint {model.names[j]!r} moves no mass (links {', '.join(bodies) or '?'}): "
                    "every moving body needs a positive mass",
                )
        return cls(
            model,
            tool_frame,
            task_axes,
            gravity,
            source=source,
            package_dirs=package_dirs,
            urdf_xml=xml,
        )

    def copy(self) -> RobotModel:
        """An independent model (own Pinocchio data) with the same settings."""
        other = RobotModel(
            pin.Model(self.model),
            self.tool_frame,
            self.task_axes,
            self.gravity,
            source=self.source,
            package_dirs=self.package_dirs,
            urdf_xml=self.urdf_xml,
        )
        other.rotation_reference = self.rotation_reference.copy()
        return other

    # ------------------------------------------------------------------ description
    @property
    def nq(self) -> int:
        """Number of joint coordinates."""
        return self.model.nq

    @property
    def nv(self) -> int:
        """Number of joint velocities (= joints for revolute arms)."""
        return self.model.nv

    @property
    def n_task(self) -> int:
        """Dimension of the task space."""
        return len(self.task_axes)

    @property
    def frame_names(self) -> list[str]:
        """Names of every frame in the model."""
        return [f.name for f in self.model.frames]

    @property
    def joint_names(self) -> list[str]:
        """Names of the movable joints, in q order."""
        return list(self.model.names)[1:]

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

    # ------------------------------------------------------------------ configuration space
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

    @property
    def effort_limits(self) -> np.ndarray:
        """Joint effort limits from the URDF [N·m], shape (nv,)."""
        return self.model.effortLimit.copy()

    @property
    def translational_rows(self) -> np.ndarray:
        """Indices (into x y z) of the task's translational coordinates."""
        return self._lin

    @property
    def rotational_rows(self) -> np.ndarray:
        """Indices (into rx ry rz) of the task's rotational coordinates."""
        return self._ang

    def check_q(self, q) -> np.ndarray:
        """``q`` as a float vector of shape (nq,); raises :class:`ShapeError` otherwise."""
        return _as_vector("q", q, self.nq)

    # ------------------------------------------------------------------ kinematics
    def tool_pose(self, q) -> ToolPose:
        """Pose of the tool frame in the world at joint positions ``q`` [rad]."""
        q = self.check_q(q)
        pin.framesForwardKinematics(self.model, self.data, q)
        oMf = self.data.oMf[self.tool_frame_id]
        return ToolPose(oMf.translation.copy(), oMf.rotation.copy())

    def jacobian_world_aligned(self, q) -> np.ndarray:
        """6-D tool Jacobian (linear rows first) in the world-aligned frame, shape (6, nv)."""
        q = self.check_q(q)
        return pin.computeFrameJacobian(self.model, self.data, q, self.tool_frame_id, _LWA).copy()

    def _orientation_coordinates(self, R: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Rotation vector φ = log(R R_refᵀ) [rad] and the inverse left Jacobian Jl(φ)⁻¹."""
        R_rel = R @ self.rotation_reference.T
        phi = pin.log3(R_rel)
        # ω_world = Jl(φ) φ̇ and Jl(φ)⁻¹ = Jr(φ)⁻ᵀ = Jlog3(R_rel)ᵀ.
        return phi, pin.Jlog3(R_rel).T

    def task_position(self, q) -> np.ndarray:
        """Task coordinates x(q) [m | rad], shape (n,)."""
        pose = self.tool_pose(q)
        x = np.empty(self.n_task)
        nl = len(self._lin)
        x[:nl] = pose.position_tool_in_world[self._lin]
        if len(self._ang):
            x[nl:] = self._orientation_coordinates(pose.rotation_tool_in_world)[0][self._ang]
        return x

    def task_jacobian(self, q) -> np.ndarray:
        """Task Jacobian J(q), shape (n, nv)."""
        return self.kinematics(q, np.zeros(self.nv)).jacobian

    def kinematics(self, q, dq) -> TaskKinematics:
        """Task position, velocity, J, J̇ and J̇ q̇ at (q [rad], q̇ [rad/s]) in one Pinocchio pass.

        Rotational rows use φ = log(R R_refᵀ): J_φ = Jl(φ)⁻¹ J_ω and
        J̇_φ = d/dt[Jl(φ)⁻¹] J_ω + Jl(φ)⁻¹ J̇_ω, the first term by a central difference of
        Jl⁻¹ along φ̇ (step 1e-6 s).
        """
        q = self.check_q(q)
        dq = _as_vector("dq", dq, self.nv)
        model, data, fid = self.model, self.data, self.tool_frame_id
        pin.computeJointJacobiansTimeVariation(model, data, q, dq)
        pin.updateFramePlacement(model, data, fid)
        J6 = pin.getFrameJacobian(model, data, fid, _LWA)  # (6, nv)
        dJ6 = pin.getFrameJacobianTimeVariation(model, data, fid, _LWA)  # (6, nv)
        oMf = data.oMf[fid]
        p = oMf.translation.copy()  # [m], (3,)
        R = oMf.rotation.copy()
        lin = self._lin_index
        if len(self._ang) == 0:
            J = J6[lin]
            dJ = dJ6[lin]
            x = p[lin]
        else:
            phi, jl_inv = self._orientation_coordinates(R)
            Jw = J6[3:]
            dphi = jl_inv @ (Jw @ dq)  # φ̇ [rad/s]
            h = 1e-6
            djl_inv = (_jl_inv(phi + h * dphi) - _jl_inv(phi - h * dphi)) / (2 * h)
            ang = self._ang
            J = np.vstack([J6[lin], (jl_inv @ Jw)[ang]])
            dJ = np.vstack([dJ6[lin], (djl_inv @ Jw + jl_inv @ dJ6[3:])[ang]])
            x = np.concatenate([p[lin], phi[ang]])
        return TaskKinematics(
            position=x,
            velocity=J @ dq,
            jacobian=J,
            jacobian_dot=dJ,
            jacobian_dot_times_dq=dJ @ dq,
            position_tool_in_world=p,
            rotation_tool_in_world=R,
            velocity_tool_in_world=J6[:3] @ dq,
            jacobian_world_aligned=J6,
        )

    def task_difference(self, a, b) -> np.ndarray:
        """Task error a ⊖ b [m | rad], shape (n,).

        Translational rows: a − b. Rotational rows: with all three of rx, ry, rz the error is
        geodesic, Jl(φ_b)⁻¹ log(R_a R_bᵀ) with R = exp(φ) R_ref (equal to φ_a − φ_b to first
        order, and the true rotation between the two orientations); with a subset (planar
        arms, rotation about one fixed axis) it is φ_a − φ_b, exact there.
        """
        d = a - b
        if len(self._ang) == 3:
            nl = len(self._lin)
            Ra, Rb = pin.exp3(a[nl:]), pin.exp3(b[nl:])
            d[nl:] = _jl_inv(b[nl:]) @ pin.log3(Ra @ Rb.T)
        return d

    def compiled_spec(self, engine: Any) -> Any:
        """The compiled engine's ``RobotSpec`` of this robot: the Pinocchio model as Pinocchio
        serializes it (``saveToString``: every joint type, placement, inertia, armature, limit
        and the gravity, exactly), the tool frame and the task rows."""
        spec = engine.robot.RobotSpec()
        spec.model = self.model.saveToString()
        spec.tool_frame = int(self.tool_frame_id)
        spec.lin_rows = np.asarray(self.translational_rows, dtype=np.int32)
        spec.ang_rows = np.asarray(self.rotational_rows, dtype=np.int32)
        spec.rotation_reference = np.asarray(self.rotation_reference, float)
        return spec

    def to_compiled(self, ctx: CompileContext) -> Any:
        """This robot as the compiled engine's ``Robot`` (Pinocchio's model rebuilt in C++;
        continuous joints integrate there with ``pinocchio::integrate`` too)."""
        return ctx.engine.robot.Robot(self.compiled_spec(ctx.engine))

    def set_rotation_reference(self, rotation) -> None:
        """Make ``rotation`` (3×3) the orientation at which the rotational coordinates are 0."""
        R = np.asarray(rotation, dtype=float)
        if R.shape != (3, 3):
            raise ShapeError("rotation_reference", (3, 3), R.shape)
        self.rotation_reference = R.copy()

    # ------------------------------------------------------------------ dynamics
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
            tau = tau - J6[:3].T @ f
        return pin.aba(self.model, self.data, q, dq, tau).copy()

    def kinetic_energy(self, q, dq) -> float:
        """Kinetic energy ½ q̇ᵀ M q̇ [J]."""
        return float(pin.computeKineticEnergy(self.model, self.data, self.check_q(q), dq))

    def potential_energy(self, q) -> float:
        """Gravitational potential energy [J] (zero at the world origin height)."""
        return float(pin.computePotentialEnergy(self.model, self.data, self.check_q(q)))

    # ------------------------------------------------------------------ regressors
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

    # ------------------------------------------------------------------ misc
    def with_locked_joints(
        self, names: Sequence[str], positions: Sequence[float] | None = None
    ) -> RobotModel:
        """A model with the named joints locked (Pinocchio's ``buildReducedModel``), e.g. a
        gripper's fingers, at ``positions`` [rad | m] (default the neutral configuration).

        Raises:
            KeyError: A name that is not a joint of the model (the message lists the joints).
        """
        unknown = [n for n in names if not self.model.existJointName(n)]
        if unknown:
            raise KeyError(f"no joint {unknown[0]!r}; joints are: {', '.join(self.joint_names)}")
        ids = [self.model.getJointId(n) for n in names]
        q_ref = pin.neutral(self.model)
        for n, value in zip(names, positions or [], strict=False):
            joint = self.model.joints[self.model.getJointId(n)]
            if _is_continuous(joint):  # θ [rad] as (cos θ, sin θ)
                q_ref[joint.idx_q : joint.idx_q + 2] = np.cos(float(value)), np.sin(float(value))
            else:
                q_ref[joint.idx_q] = float(value)
        reduced = pin.buildReducedModel(self.model, ids, q_ref)
        other = RobotModel(
            reduced,
            self.tool_frame,
            self.task_axes,
            self.gravity,
            source=f"{self.source} with {', '.join(names)} locked",
            package_dirs=self.package_dirs,
            urdf_xml=self.urdf_xml,
        )
        other.rotation_reference = self.rotation_reference.copy()
        return other

    def with_payload(self, mass: float, offset_in_tool=(0.0, 0.0, 0.0)) -> RobotModel:
        """A copy with a point mass [kg] rigidly attached at ``offset_in_tool`` [m] of the tool."""
        other = self.copy()
        frame = other.model.frames[other.tool_frame_id]
        joint = frame.parentJoint
        placement = frame.placement * pin.SE3(np.eye(3), np.asarray(offset_in_tool, float))
        # A point mass: no rotational inertia about its own centre.
        inertia = pin.Inertia(float(mass), placement.translation, np.zeros((3, 3)))
        other.model.inertias[joint] = other.model.inertias[joint] + inertia
        other._rebuild_data()
        other.source = f"{self.source} + {mass:g} kg payload"
        return other

    def __repr__(self) -> str:
        return (
            f"RobotModel({self.source!r}, nv={self.nv}, tool={self.tool_frame!r}, "
            f"task={self.task_axes}, gravity={self.gravity.tolist()})"
        )
