"""The log of one run, and the one builder that turns it into a :class:`~.result.Result`.

Both engines fill a :class:`RunLog`: the Python loop (:mod:`.simulator`) from the row it keeps
per sample, the compiled loop (:mod:`.compiled`) from the C++ ``Log`` and its tables once it has
run. Then
:func:`build_result` makes the :class:`~.result.Result` of either, the same way: the same
fields, the same run meta, the same joint-angle conversion, the same disturbance columns.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from .experiment import Experiment, disturbance_columns, run_meta
from .result import Result
from .stop import Stop, stop_reason

__all__ = ["ROW", "RunLog", "build_result"]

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
    def from_rows(
        cls, rows: list[tuple], nq: int, nv: int, n: int, state_names: list[str]
    ) -> RunLog:
        """The log of the samples ``rows``, one tuple per sample in the order of :data:`ROW`
        (the Python loop appends one each period: one append is cheaper than a row write per
        signal); an optional signal's entries are None when the run has none."""
        K = len(rows)
        columns = list(zip(*rows, strict=True)) if rows else [()] * len(ROW)
        col = dict(zip(ROW, columns, strict=True))
        widths = {"q": nq, "dq": nv, "tau": nv, "tau_applied": nv}

        def stack(name: str) -> np.ndarray:
            return np.array(col[name], dtype=float).reshape(K, widths.get(name, n))

        def flat(name: str) -> np.ndarray:
            return np.array(col[name], dtype=float)

        def optional(name: str, values: Callable[[str], np.ndarray]) -> np.ndarray | None:
            return None if K and col[name][0] is None else values(name) if K else None

        norms = col["states"]
        return cls(
            q=stack("q"), dq=stack("dq"), tau=stack("tau"), x=stack("x"), dx=stack("dx"),
            x_d=stack("x_d"), dx_d=stack("dx_d"), x_t=stack("x_t"), dx_t=stack("dx_t"),
            f_measured=stack("f_measured"),
            f_e=flat("f_e"), f_d=flat("f_d"), stiffness=flat("stiffness"),
            controller_seconds=flat("controller_seconds"),
            states=np.array([[row[k] for k in state_names] for row in norms], float).reshape(
                K, len(state_names)
            ),
            state_names=list(state_names),
            tau_applied=optional("tau_applied", stack),
            f_friction=optional("f_friction", flat),
            push=optional("push", stack),
            last=K - 1,
        )  # fmt: skip


#: The entries of one sample's row, in order (see :meth:`RunLog.from_rows`).
ROW = (
    *_WIDE, "f_e", "f_d", "stiffness", "controller_seconds", "states",
    "tau_applied", "f_friction", "push",
)  # fmt: skip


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
