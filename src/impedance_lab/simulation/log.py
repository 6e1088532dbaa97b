"""The log of one run, and the one builder that turns it into a :class:`~.result.Result`.

Both engines fill a :class:`RunLog`: the Python loop (:mod:`.simulator`) row by row as it runs,
the compiled loop (:mod:`.compiled`) from the C++ ``Log`` and its tables once it has run. Then
:func:`build_result` makes the :class:`~.result.Result` of either, the same way: the same
fields, the same run meta, the same joint-angle conversion, the same disturbance columns.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .experiment import Experiment, disturbance_columns, run_meta
from .result import Result
from .stop import Stop, stop_reason

__all__ = ["RunLog", "build_result"]

#: The (rows, width) signals of a log, and the width each has: the plant's nq or nv, or n.
_WIDE = ("q", "dq", "tau", "x", "dx", "x_d", "dx_d", "x_t", "dx_t", "f_measured")


@dataclass
class RunLog:
    """Every signal of a run, one row per sample k = 0 … N (rows ``last + 1`` … are unused).

    Attributes:
        q: Pinocchio's configuration of the plant [rad | m], (N + 1, nq).
        dq, tau: Joint velocities [rad/s] and the controller's torques [N·m], (N + 1, nv).
        x, dx, x_d, dx_d, x_t, dx_t: Task position, velocity, desired and target
            [m | rad, m/s | rad/s], (N + 1, n).
        f_measured: The sensor's reading in task coordinates [N], (N + 1, n).
        f_e, f_d, stiffness: Normal contact force [N], desired force [N], K_e [N/m], (N + 1,).
        controller_seconds: Wall time of each ``compute`` [s], (N + 1,).
        states: The adaptive-state norms, (N + 1, len(state_names)).
        state_names: Their names, in column order.
        tau_applied: Torque after the actuator stages [N·m], (N + 1, nv); None when ideal.
        f_friction: Magnitude of the surface's friction force [N], (N + 1,); None when none.
        push: The push direction of each sample when S turns [-], (N + 1, n); None when fixed.
        last: The last sample kept (−1: none).
        stop: How the run ended.
        wall_seconds: Wall time of the loop [s].
    """

    q: np.ndarray
    dq: np.ndarray
    tau: np.ndarray
    x: np.ndarray
    dx: np.ndarray
    x_d: np.ndarray
    dx_d: np.ndarray
    x_t: np.ndarray
    dx_t: np.ndarray
    f_measured: np.ndarray
    f_e: np.ndarray
    f_d: np.ndarray
    stiffness: np.ndarray
    controller_seconds: np.ndarray
    states: np.ndarray
    state_names: list[str] = field(default_factory=list)
    tau_applied: np.ndarray | None = None
    f_friction: np.ndarray | None = None
    push: np.ndarray | None = None
    last: int = -1
    stop: Stop = field(default_factory=Stop)
    wall_seconds: float = 0.0

    @classmethod
    def empty(
        cls, samples: int, nq: int, nv: int, n: int, *, applied: bool, friction: bool, push: bool
    ) -> RunLog:
        """A log of ``samples`` rows, to be filled (the states' columns come with row 0)."""

        def task() -> np.ndarray:
            return np.empty((samples, n))

        return cls(
            q=np.empty((samples, nq)),
            dq=np.empty((samples, nv)),
            tau=np.empty((samples, nv)),
            x=task(), dx=task(), x_d=task(), dx_d=task(), x_t=task(), dx_t=task(),
            f_measured=task(),
            f_e=np.empty(samples),
            f_d=np.empty(samples),
            stiffness=np.empty(samples),
            controller_seconds=np.empty(samples),
            states=np.empty((samples, 0)),
            tau_applied=np.empty((samples, nv)) if applied else None,
            f_friction=np.empty(samples) if friction else None,
            push=np.empty((samples, n)) if push else None,
        )  # fmt: skip

    def record_states(self, k: int, norms: dict[str, float]) -> None:
        """Row ``k`` of the adaptive-state norms (row 0 fixes their names and columns)."""
        if k == 0:
            self.state_names = list(norms)
            self.states = np.empty((len(self.f_e), len(norms)))
        self.states[k] = [norms[name] for name in self.state_names]


def _rows(values: np.ndarray | None, K: int) -> np.ndarray | None:
    """The first K rows, as their own array (None stays None)."""
    return None if values is None else np.array(values[:K], dtype=float)


def build_result(exp: Experiment, log: RunLog, engine: str) -> Result:
    """The :class:`Result` of ``exp``'s run logged in ``log`` (samples 0 … ``log.last``), its
    ``meta["engine"]`` set to ``engine``; the same for both engines."""
    K = max(log.last, -1) + 1
    robot, outer = exp.controller_robot, exp.outer_loop
    t = np.arange(K) * exp.dt
    meta = run_meta(exp)
    meta["engine"] = engine
    rows: dict[str, np.ndarray] = {k: np.array(getattr(log, k)[:K], float) for k in _WIDE[1:]}
    return Result(
        t=t,
        **rows,
        # The log holds Pinocchio's q (nq); the result the joint angles θ (nv, see RobotModel).
        q=exp.plant.robot.joint_path(np.array(log.q[:K], float)),
        f_e=np.array(log.f_e[:K], float),
        f_d=np.array(log.f_d[:K], float),
        stiffness=np.array(log.stiffness[:K], float),
        states={name: log.states[:K, i].copy() for i, name in enumerate(log.state_names)},
        controller_seconds=np.array(log.controller_seconds[:K], float),
        stop=log.stop,
        reason=stop_reason(log.stop, exp),
        dt=exp.dt,
        controller=exp.controller.name,
        task_axes=robot.task_axes,
        push_direction=np.asarray(exp.push_direction, float),
        selection=outer.initial_selection,
        sim_wall_s=log.wall_seconds,
        meta=meta,
        tau_applied=_rows(log.tau_applied, K),
        f_friction=_rows(log.f_friction, K),
        push=_rows(log.push, K),
        free_space=exp.plant.wall is None,
        disturbances=disturbance_columns(exp, t),
    )
