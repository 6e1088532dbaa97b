"""Pinocchio's model of a robot, its task and probes."""

from typing import Annotated

import numpy
from numpy.typing import NDArray


class RobotSpec:
    """A robot as Pinocchio's serialized model, its tool frame and task rows."""

    def __init__(self) -> None: ...

    @property
    def model(self) -> str: ...

    @model.setter
    def model(self, arg: str, /) -> None: ...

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
