"""RobotModel: a URDF arm seen through Pinocchio, with a chosen tool frame and task space.

Everything is computed by Pinocchio (kinematics, Jacobians and their time variation, CRBA,
RNEA, ABA, Coriolis matrix, joint-torque regressor); nothing is hand-derived. The closed-form
2-link formulas live in the tests as the oracle.

This module is the facade: :class:`RobotModel` builds the model (from URDF, with locked joints
or a payload) and takes its roles from one module each — :mod:`.manifold` (q ⊕ v, θ ↔ q),
:mod:`.kinematics` (task coordinates, J, J̇), :mod:`.dynamics` (eq. 1:
M(q) q̈ + C(q, q̇) q̇ + g(q) = τ − Jᵀ(q) f_e) and :mod:`.regressors` (Y π).

Task coordinates are a subset of the tool's 6-D coordinates ``x y z rx ry rz`` in the world
frame. Translational ones are the tool position [m]; rotational ones are components of the
rotation vector log(R · R_refᵀ) [rad] of the tool orientation relative to a reference
orientation ``R_ref`` (identity unless set).
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
import pinocchio as pin

from ..exceptions import FrameNotFound, TaskSpaceError, URDFError
from .base import TASK_AXES, _as_vector, _is_continuous
from .dynamics import Dynamics
from .kinematics import (
    Kinematics,
    TaskKinematics,
    ToolPose,
    _jl_inv,  # noqa: F401  (importable here, as before the split)
)
from .loading import package_dirs_for, stock_robot_urdf
from .manifold import Manifold
from .regressors import Regressors

if TYPE_CHECKING:
    from ..simulation.context import CompileContext

__all__ = ["TASK_AXES", "RobotModel", "TaskKinematics", "ToolPose"]


class RobotModel(Manifold, Kinematics, Dynamics, Regressors):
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

    def _rebuild_data(self) -> None:
        """Fresh Pinocchio data, and the gravity-free twin used by the inertial regressor."""
        self.data = self.model.createData()
        self._model_no_gravity = pin.Model(self.model)
        self._model_no_gravity.gravity = pin.Motion.Zero()
        self._data_no_gravity = self._model_no_gravity.createData()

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

    def compiled_spec(self, engine: Any) -> Any:
        """The compiled engine's ``RobotSpec`` of this robot: the Pinocchio model field by
        field (every joint type and axis, placement, inertia [kg, m, kg·m²], armature, limit,
        frame and the gravity [m/s²], as Pinocchio holds them: the C++ model equals this one
        bit for bit), the tool frame and the task rows."""
        spec = engine.robot.RobotSpec()
        for name, value in model_fields(self.model).items():
            setattr(spec, name, value)
        spec.tool_frame = int(self.tool_frame_id)
        spec.lin_rows = np.asarray(self.translational_rows, dtype=np.int32)
        spec.ang_rows = np.asarray(self.rotational_rows, dtype=np.int32)
        spec.rotation_reference = np.asarray(self.rotation_reference, float)
        return spec

    def to_compiled(self, ctx: CompileContext) -> Any:
        """This robot as the compiled engine's ``Robot`` (Pinocchio's model rebuilt in C++;
        continuous joints integrate there with ``pinocchio::integrate`` too; in a group of
        cells, a copy of the group's, see :meth:`CompileContext.new_robot`)."""
        return ctx.new_robot(self)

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


# The model's vectors over q or v that the compiled engine's RobotSpec carries (the C++ list
# is robot_load.cpp's kVectors), by Pinocchio's names.
MODEL_VECTORS = (
    "armature",
    "rotorInertia",
    "rotorGearRatio",
    "lowerDryFrictionLimit",
    "upperDryFrictionLimit",
    "damping",
    "lowerEffortLimit",
    "upperEffortLimit",
    "lowerVelocityLimit",
    "upperVelocityLimit",
    "lowerPositionLimit",
    "upperPositionLimit",
    "positionLimitMargin",
)


def _se3_rows(placements) -> np.ndarray:
    """Each SE3 as the 12 numbers of its [R | p] row by row, (n, 12)."""
    return np.array([M.homogeneous[:3].reshape(12) for M in placements], float).reshape(-1, 12)


def _inertia_rows(inertias) -> np.ndarray:
    """Each inertia as mass [kg], lever [m], I_xx I_xy I_yy I_xz I_yz I_zz [kg·m²], (n, 10)."""
    rows = []
    for Y in inertias:
        I = Y.inertia
        sym = (I[0, 0], I[1, 0], I[1, 1], I[2, 0], I[2, 1], I[2, 2])
        rows.append((Y.mass, *Y.lever, *sym))
    return np.array(rows, float).reshape(-1, 10)


def model_fields(model: pin.Model) -> dict[str, Any]:
    """A Pinocchio model as the compiled engine's ``RobotSpec`` fields: numbers copied as they
    are (the C++ model rebuilt from them equals ``model`` bit for bit)."""
    joints = list(model.joints)
    frames = list(model.frames)
    axes = np.zeros((len(joints), 3))
    for i, joint in enumerate(joints):
        axis = getattr(joint.extract(), "axis", None) if "Unaligned" in joint.shortname() else None
        if axis is not None:
            axes[i] = axis
    return {
        "name": model.name,
        "joint_names": list(model.names),
        "joint_types": [j.shortname() for j in joints],
        "parents": np.asarray(list(model.parents), dtype=np.int32),
        "joint_axes": axes,
        "joint_placements": _se3_rows(model.jointPlacements),
        "inertias": _inertia_rows(model.inertias),
        "nbodies": int(model.nbodies),
        "vectors": {name: np.asarray(getattr(model, name), float) for name in MODEL_VECTORS},
        "gravity": np.asarray(model.gravity.vector, float),
        "frame_names": [f.name for f in frames],
        "frame_types": np.asarray([int(f.type) for f in frames], dtype=np.int32),
        "frame_parent_joints": np.asarray([f.parentJoint for f in frames], dtype=np.int32),
        "frame_parent_frames": np.asarray([f.parentFrame for f in frames], dtype=np.int32),
        "frame_placements": _se3_rows(f.placement for f in frames),
        "frame_inertias": _inertia_rows(f.inertia for f in frames),
    }
