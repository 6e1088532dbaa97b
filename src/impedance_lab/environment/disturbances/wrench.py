"""An external wrench on a frame of the plant (a push, a pull, a shove): environment.disturbances.

The plant alone feels it: the force sensor keeps measuring the contact force, and the
controller learns of the disturbance only through the motion it causes.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np
import pinocchio as pin

from .profile import WrenchProfile

if TYPE_CHECKING:
    from ...simulation.context import CompileContext

__all__ = ["WrenchDisturbance"]

_LWA = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED


class WrenchDisturbance:
    """A force f(t) [N] and a torque m(t) [N·m], both in world axes, applied at the origin of
    a frame of the simulated robot. At (t, q) the joints feel

        τ_w = J_linᵀ f(t) + J_angᵀ m(t)      [N·m]

    with J the frame's 6-D Jacobian in LOCAL_WORLD_ALIGNED axes (Pinocchio), evaluated by the
    plant at every RK4 stage at that stage's time and configuration.

    Args:
        frame: Name of the frame (any URDF frame).
        frame_id: Its index in the plant's model.
        force: f(t) [N].
        torque: m(t) [N·m]; None: zero.
    """

    def __init__(
        self, frame: str, frame_id: int, force: WrenchProfile | None, torque: WrenchProfile | None
    ) -> None:
        self.frame = frame
        self.frame_id = int(frame_id)
        self.force = force
        self.torque = torque

    def wrench(self, t: float) -> np.ndarray:
        """(f, m) at ``t`` [s], shape (6,) [N, N·m]."""
        out = np.zeros(6)
        if self.force is not None:
            out[:3] = self.force(t)
        if self.torque is not None:
            out[3:] = self.torque(t)
        return out

    def sample(self, times: np.ndarray) -> np.ndarray:
        """(f, m) at many times [s], shape (len(times), 6) [N, N·m]."""
        t = np.asarray(times, float)
        out = np.zeros((len(t), 6))
        if self.force is not None:
            out[:, :3] = self.force.sample(t)
        if self.torque is not None:
            out[:, 3:] = self.torque.sample(t)
        return out

    def joint_torque(self, model: Any, data: Any, t: float, q: np.ndarray) -> np.ndarray:
        """τ_w = J_linᵀ f + J_angᵀ m at (t [s], q [rad]) [N·m], shape (nv,)."""
        J6 = pin.computeFrameJacobian(model, data, q, self.frame_id, _LWA)  # (6, nv)
        return J6.T @ self.wrench(t)

    def describe(self) -> str:
        """One line for the run's meta: the frame and the kinds of f(t) and m(t)."""
        force = self.force.describe() if self.force is not None else "none"
        torque = self.torque.describe() if self.torque is not None else "none"
        return f"wrench at {self.frame!r}, force {force}, torque {torque}"

    def to_compiled(self, ctx: CompileContext) -> Any:
        """The compiled ``FrameWrench`` law with the compiled f(t) and m(t) profiles."""
        o = ctx.engine.stages.FrameWrenchOptions()
        o.frame = self.frame_id
        if self.force is not None:
            o.force = ctx.compile(self.force, "disturbance force profile")
        if self.torque is not None:
            o.torque = ctx.compile(self.torque, "disturbance torque profile")
        return ctx.engine.stages.FrameWrench(o)
