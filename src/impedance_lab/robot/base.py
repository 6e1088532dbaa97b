"""What every part of :class:`~impedance_lab.robot.model.RobotModel` shares: the state its
constructor sets (the Pinocchio model and data, the tool frame, the task rows) and the argument
checks. The roles (configuration manifold, kinematics, dynamics, regressors) are mix-ins over it.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import pinocchio as pin

from ..exceptions import ShapeError

#: The names of the tool's world coordinates that a task space may select.
TASK_AXES: tuple[str, ...] = ("x", "y", "z", "rx", "ry", "rz")

_LWA = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED


def _as_vector(name: str, value, size: int) -> np.ndarray:
    arr = np.asarray(value, dtype=float)
    if arr.shape != (size,):
        raise ShapeError(name, (size,), tuple(arr.shape))
    return arr


def _is_continuous(joint: Any) -> bool:
    """A continuous (unbounded revolute) joint: Pinocchio stores (cos θ, sin θ), nq = 2, nv = 1."""
    name = joint.shortname()
    return joint.nq == 2 and joint.nv == 1 and ("RUB" in name or "RevoluteUnbounded" in name)


class RobotBase:
    """The state a robot model's roles read (set by ``RobotModel.__init__``) and its checks."""

    model: Any  # pin.Model
    data: Any  # pin.Data
    source: str
    package_dirs: list[str]
    urdf_xml: str | None
    tool_frame: str
    tool_frame_id: int
    task_axes: tuple[str, ...]
    gravity: np.ndarray
    rotation_reference: np.ndarray
    vector_space: bool
    _rows: np.ndarray
    _lin: np.ndarray
    _ang: np.ndarray
    _lin_index: slice | np.ndarray
    _plain_q: np.ndarray
    _plain_v: np.ndarray
    _cont_q: np.ndarray
    _cont_v: np.ndarray
    _coordinate_joint: np.ndarray
    _model_no_gravity: Any
    _data_no_gravity: Any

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
    def effort_limits(self) -> np.ndarray:
        """Joint effort limits from the URDF [N·m], shape (nv,)."""
        return self.model.effortLimit.copy()

    def check_q(self, q) -> np.ndarray:
        """``q`` as a float vector of shape (nq,); raises :class:`ShapeError` otherwise."""
        return _as_vector("q", q, self.nq)
