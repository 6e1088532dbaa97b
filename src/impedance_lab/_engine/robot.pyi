"""Pinocchio's model of a robot, its task and probes."""

from collections.abc import Mapping, Sequence
from typing import Annotated

import numpy
from numpy.typing import NDArray


class RobotSpec:
    """
    A robot as Pinocchio's model field by field, its tool frame and task rows (RobotModel.compiled_spec).
    """

    def __init__(self) -> None: ...

    @property
    def name(self) -> str: ...

    @name.setter
    def name(self, arg: str, /) -> None: ...

    @property
    def joint_names(self) -> list[str]: ...

    @joint_names.setter
    def joint_names(self, arg: Sequence[str], /) -> None: ...

    @property
    def joint_types(self) -> list[str]: ...

    @joint_types.setter
    def joint_types(self, arg: Sequence[str], /) -> None: ...

    @property
    def parents(self) -> Annotated[NDArray[numpy.int32], dict(shape=(None,), order='C')]: ...

    @parents.setter
    def parents(self, arg: Annotated[NDArray[numpy.int32], dict(shape=(None,), order='C')], /) -> None: ...

    @property
    def joint_axes(self) -> Annotated[NDArray[numpy.float64], dict(shape=(None, None), order='C')]: ...

    @joint_axes.setter
    def joint_axes(self, arg: Annotated[NDArray[numpy.float64], dict(shape=(None, None), order='C')], /) -> None: ...

    @property
    def joint_placements(self) -> Annotated[NDArray[numpy.float64], dict(shape=(None, None), order='C')]: ...

    @joint_placements.setter
    def joint_placements(self, arg: Annotated[NDArray[numpy.float64], dict(shape=(None, None), order='C')], /) -> None: ...

    @property
    def inertias(self) -> Annotated[NDArray[numpy.float64], dict(shape=(None, None), order='C')]: ...

    @inertias.setter
    def inertias(self, arg: Annotated[NDArray[numpy.float64], dict(shape=(None, None), order='C')], /) -> None: ...

    @property
    def nbodies(self) -> int: ...

    @nbodies.setter
    def nbodies(self, arg: int, /) -> None: ...

    @property
    def vectors(self) -> dict[str, Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')]]: ...

    @vectors.setter
    def vectors(self, arg: Mapping[str, Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')]], /) -> None: ...

    @property
    def gravity(self) -> Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')]: ...

    @gravity.setter
    def gravity(self, arg: Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')], /) -> None: ...

    @property
    def frame_names(self) -> list[str]: ...

    @frame_names.setter
    def frame_names(self, arg: Sequence[str], /) -> None: ...

    @property
    def frame_types(self) -> Annotated[NDArray[numpy.int32], dict(shape=(None,), order='C')]: ...

    @frame_types.setter
    def frame_types(self, arg: Annotated[NDArray[numpy.int32], dict(shape=(None,), order='C')], /) -> None: ...

    @property
    def frame_parent_joints(self) -> Annotated[NDArray[numpy.int32], dict(shape=(None,), order='C')]: ...

    @frame_parent_joints.setter
    def frame_parent_joints(self, arg: Annotated[NDArray[numpy.int32], dict(shape=(None,), order='C')], /) -> None: ...

    @property
    def frame_parent_frames(self) -> Annotated[NDArray[numpy.int32], dict(shape=(None,), order='C')]: ...

    @frame_parent_frames.setter
    def frame_parent_frames(self, arg: Annotated[NDArray[numpy.int32], dict(shape=(None,), order='C')], /) -> None: ...

    @property
    def frame_placements(self) -> Annotated[NDArray[numpy.float64], dict(shape=(None, None), order='C')]: ...

    @frame_placements.setter
    def frame_placements(self, arg: Annotated[NDArray[numpy.float64], dict(shape=(None, None), order='C')], /) -> None: ...

    @property
    def frame_inertias(self) -> Annotated[NDArray[numpy.float64], dict(shape=(None, None), order='C')]: ...

    @frame_inertias.setter
    def frame_inertias(self, arg: Annotated[NDArray[numpy.float64], dict(shape=(None, None), order='C')], /) -> None: ...

    @property
    def tool_frame(self) -> int: ...

    @tool_frame.setter
    def tool_frame(self, arg: int, /) -> None: ...

    @property
    def lin_rows(self) -> Annotated[NDArray[numpy.int32], dict(shape=(None,), order='C')]: ...

    @lin_rows.setter
    def lin_rows(self, arg: Annotated[NDArray[numpy.int32], dict(shape=(None,), order='C')], /) -> None: ...

    @property
    def ang_rows(self) -> Annotated[NDArray[numpy.int32], dict(shape=(None,), order='C')]: ...

    @ang_rows.setter
    def ang_rows(self, arg: Annotated[NDArray[numpy.int32], dict(shape=(None,), order='C')], /) -> None: ...

    @property
    def rotation_reference(self) -> Annotated[NDArray[numpy.float64], dict(shape=(None, None), order='C')]: ...

    @rotation_reference.setter
    def rotation_reference(self, arg: Annotated[NDArray[numpy.float64], dict(shape=(None, None), order='C')], /) -> None: ...

class Robot:
    """Pinocchio's model rebuilt from a RobotSpec (SI units)."""

    def __init__(self, spec: RobotSpec) -> None: ...

    def copy(self) -> Robot:
        """
        An independent robot of the same model (the model copied, its data fresh), as Robot(spec) of the spec it was built from gives.
        """

    @property
    def nq(self) -> int: ...

    @property
    def nv(self) -> int: ...

    @property
    def n(self) -> int:
        """task dimension"""

    def kinematics(self, q: Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')], dq: Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')]) -> tuple[Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')], Annotated[NDArray[numpy.float64], dict(shape=(None, None), order='F')], Annotated[NDArray[numpy.float64], dict(shape=(None, None), order='F')]]:
        """Task x, J, J̇ at (q, q̇)."""

    def aba(self, q: Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')], v: Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')], tau: Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')]) -> Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')]:
        """q̈ [rad/s²]."""

    def rnea(self, q: Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')], dq: Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')], ddq: Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')]) -> Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')]:
        """τ [N·m]."""

    def mass_matrix(self, q: Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')]) -> Annotated[NDArray[numpy.float64], dict(shape=(None, None), order='F')]: ...

    def coriolis_matrix(self, q: Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')], dq: Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')]) -> Annotated[NDArray[numpy.float64], dict(shape=(None, None), order='F')]: ...

    def gravity_torque(self, q: Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')]) -> Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')]: ...

    def inertial_regressor(self, q: Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')], v: Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')], w: Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')], a: Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')]) -> Annotated[NDArray[numpy.float64], dict(shape=(None, None), order='F')]:
        """M a + C(q, v) w as a regressor, gravity off."""

    def gravity_regressor(self, q: Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')]) -> Annotated[NDArray[numpy.float64], dict(shape=(None, None), order='F')]: ...

    def difference(self, a: Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')], b: Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')]) -> Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')]:
        """a ⊖ b in task space."""

    def model_spec(self) -> RobotSpec:
        """The C++ model read back field by field (for the tests' comparison)."""

    def model_structure(self) -> dict[str, list[list[int]]]:
        """
        What Model::addJoint derived (idx_qs, children, supports, …; a scalar as [[n]]).
        """
