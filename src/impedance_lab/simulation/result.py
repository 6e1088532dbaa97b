"""The log of one run, kept even when the run stops early."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..exceptions import SimulationDiverged
from .stop import Stop

__all__ = ["Result"]


@dataclass
class Result:
    """Everything logged at the samples k = 0 … K of a run (K = N when it finished).

    Array fields have one row per sample. Units: time [s], joints [rad, rad/s], torques [N·m],
    task coordinates [m | rad] and [m/s | rad/s], forces [N], stiffness [N/m].

    Attributes:
        t: Sample times, shape (K+1,).
        q, dq, tau: Joint positions [rad | m], velocities, torques, shape (K+1, nv); q holds
            one angle θ per joint (a continuous joint's unwrapped angle, not its cos/sin: see
            :meth:`~impedance_lab.robot.RobotModel.joint_path`).
        x, dx: Task position and velocity, shape (K+1, n).
        x_d, dx_d: Desired task position and velocity, shape (K+1, n).
        x_t, dx_t: Target (outer loop) position and velocity, shape (K+1, n).
        f_e: True normal contact force on the environment [N], shape (K+1,).
        f_measured: Measured force in task coordinates [N], shape (K+1, n).
        f_d: Desired normal force [N], shape (K+1,).
        stiffness: K_e(t) [N/m], shape (K+1,).
        states: Adaptive-state norms by name, each shape (K+1,).
        controller_seconds: Wall time of each ``compute`` call [s], shape (K+1,).
        stop: How the run ended (kind, time, joint, value, q), filled alike by both engines.
        reason: Why the run stopped early, one sentence ("" when ok; see
            :func:`~impedance_lab.simulation.stop.stop_reason`).
        dt: Control period [s].
        controller: Controller name.
        task_axes: Names of the task coordinates.
        push_direction: d, unit direction of f_e in task coordinates, shape (n,).
        selection: S, force-subspace projector, shape (n, n).
        sim_wall_s: Wall time of the simulation loop alone [s].
        meta: ``name`` and, when any, ``faults`` (one line per sensor, actuator, friction model).
        tau_applied: Torque the actuators applied [N·m], (K+1, nv); None when ideal (= tau).
        f_friction: Magnitude of the wall's friction force [N], (K+1,); None on a plain wall.
        push: d_k, the push direction of each sample when S turns with a curved surface's
            normal, (K+1, n) [-]; None when S is fixed (then ``push_direction`` holds).
        free_space: True when there is no wall (no contact: force metrics are left out).
        disturbances: The external wrenches applied at the samples, by column name
            (``dist1_<frame>_fx`` … ``dist1_<frame>_mz``, in N and N·m), each (K+1,); empty when
            there are none.
    """

    t: np.ndarray
    q: np.ndarray
    dq: np.ndarray
    tau: np.ndarray
    x: np.ndarray
    dx: np.ndarray
    x_d: np.ndarray
    dx_d: np.ndarray
    x_t: np.ndarray
    dx_t: np.ndarray
    f_e: np.ndarray
    f_measured: np.ndarray
    f_d: np.ndarray
    stiffness: np.ndarray
    states: dict[str, np.ndarray]
    controller_seconds: np.ndarray
    stop: Stop
    reason: str
    dt: float
    controller: str
    task_axes: tuple[str, ...]
    push_direction: np.ndarray
    selection: np.ndarray
    sim_wall_s: float = 0.0
    meta: dict = field(default_factory=dict)
    tau_applied: np.ndarray | None = None
    f_friction: np.ndarray | None = None
    push: np.ndarray | None = None
    free_space: bool = False
    disturbances: dict[str, np.ndarray] = field(default_factory=dict)

    def __repr__(self) -> str:
        """One line: controller, status, samples, duration and size (not the arrays)."""
        stop = "" if self.ok else f", reason={self.reason!r}"
        return (
            f"Result({self.controller}, {self.status}, steps={self.steps}, "
            f"t_end={float(self.t[-1]) if len(self.t) else 0.0:g} s, dt={self.dt:g} s, "
            f"nq={self.q.shape[1] if self.q.ndim == 2 else 0}, task_axes={list(self.task_axes)}{stop})"
        )

    @property
    def steps(self) -> int:
        """Number of samples logged (K + 1)."""
        return len(self.t)

    @property
    def status(self) -> str:
        """``"ok"``, ``"stopped"`` (a joint limit) or ``"diverged"``, from :attr:`stop`."""
        return self.stop.status

    @property
    def ok(self) -> bool:
        """True when the run reached its duration."""
        return self.status == "ok"

    def raise_for_status(self) -> Result:
        """Raise :class:`SimulationDiverged` (holding this result) unless the run is ok."""
        if not self.ok:
            raise SimulationDiverged(float(self.t[-1]), self.reason, self)
        return self

    def columns(self) -> dict[str, np.ndarray]:
        """Flat, named columns for ``trajectory.csv`` (one per scalar signal)."""
        cols: dict[str, np.ndarray] = {"t": self.t}
        nv = self.q.shape[1]
        for j in range(nv):
            cols[f"q{j + 1}"] = self.q[:, j]
        for j in range(nv):
            cols[f"dq{j + 1}"] = self.dq[:, j]
        for j in range(nv):
            cols[f"tau{j + 1}"] = self.tau[:, j]
        if self.tau_applied is not None:
            for j in range(nv):
                cols[f"tau_applied{j + 1}"] = self.tau_applied[:, j]
        names = self.task_axes
        for label, arr in (
            ("{}", self.x),
            ("d{}", self.dx),
            ("{}_d", self.x_d),
            ("d{}_d", self.dx_d),
            ("{}_t", self.x_t),
            ("d{}_t", self.dx_t),
        ):
            for i, a in enumerate(names):
                cols[label.format(a)] = arr[:, i]
        cols["f_e"] = self.f_e
        cols["f_d"] = self.f_d
        if self.f_friction is not None:
            cols["f_friction"] = self.f_friction
        for i, a in enumerate(names):
            cols[f"f_meas_{a}"] = self.f_measured[:, i]
        if self.push is not None:
            for i, a in enumerate(names):
                cols[f"push_{a}"] = self.push[:, i]
        cols["K_e"] = self.stiffness
        cols.update(self.disturbances)
        cols.update(self.states)
        cols["controller_us"] = self.controller_seconds * 1e6
        return cols
