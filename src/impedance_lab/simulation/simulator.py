"""The fixed-step loop of the paper's experiment (spec "Timing").

Every control period T_s:

1. sample: exact q, q̇ of the plant; true contact force (eq. 3); the sensor's reading of it;
   task kinematics from the controller's own model;
2. outer loop: desired x_d, f_d and the hybrid impedance target ẍ_t, x_t, ẋ_t (eqs. 4–7);
3. inner controller: τ (DAC eqs. 8–14, IAC eqs. 15–23, baseline);
4. plant: RK4 over T_s with τ held (zero-order hold), ``substeps`` RK4 steps per period.

A run stops early with status ``diverged`` — keeping everything logged so far — when the state
is not finite, a joint speed or torque exceeds its bound, or the task Jacobian's smallest
singular value falls below its bound.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..controllers.controller import Controller
from ..environment import ForceSensorModel
from ..exceptions import SingularConfiguration
from ..outer_loop import HybridImpedance
from ..robot.model import RobotModel
from ..signals import Sample, Target
from ..trajectories import ForceProfile, PositionProfile
from .plant import Plant
from .result import Result

__all__ = ["DivergenceLimits", "Experiment", "simulate"]


# Why a run stopped: one sentence each, shared by both engines (compiled.py formats the
# compiled loop's stop records with these, so the two engines give the same reason text).
def torque_reason(t: float, j: int | None, value: float, limits: DivergenceLimits) -> str:
    """Joint ``j``'s torque ``value`` [N·m] at t [s] beyond the bound (j None: non-finite)."""
    if j is None:
        return f"non-finite torque at t = {t:.4f} s"
    return (
        f"torque of joint {j + 1} reached {value:.4g} N·m at t = {t:.4f} s, beyond "
        f"max_torque {limits.max_torque:g} N·m"
    )


def speed_reason(t: float, dt: float, j: int | None, value: float, limits: DivergenceLimits) -> str:
    """Joint ``j``'s speed ``value`` [rad/s] at t + T_s beyond the bound (j None: non-finite)."""
    if j is None:
        return f"state became non-finite between t = {t:.4f} s and {t + dt:.4f} s"
    return (
        f"speed of joint {j + 1} reached {value:.4g} rad/s at t = {t + dt:.4f} s, "
        f"beyond max_joint_speed {limits.max_joint_speed:g} rad/s"
    )


def limit_reason(
    t: float, dt: float, j: int, q_next: np.ndarray, lower: np.ndarray, upper: np.ndarray, names
) -> str:
    """Joint ``j`` left its URDF range [rad] in the period from t [s]: which side, where."""
    side = "lower" if q_next[j] < lower[j] else "upper"
    bound = lower[j] if side == "lower" else upper[j]
    qs = ", ".join(f"{v:+.4f}" for v in q_next)
    return (
        f"joint {names[j]} crossed its {side} limit {bound:+.4f} at t = {t + dt:.4f} s "
        f"(q_{j + 1} = {q_next[j]:+.4f}; q = [{qs}]); simulation.joint_limits: ignore "
        "lets it pass"
    )


@dataclass(frozen=True)
class DivergenceLimits:
    """Bounds beyond which a run is declared diverged.

    Attributes:
        max_joint_speed: Largest |q̇_i| allowed [rad/s].
        max_torque: Largest |τ_i| allowed [N·m].
        min_singular_value: Smallest singular value of J allowed [m/rad]; 0 disables the check.
        joint_limits: Stop (status ``stopped``) when a joint leaves its URDF range.
    """

    max_joint_speed: float = 50.0
    max_torque: float = 1.0e5
    min_singular_value: float = 1.0e-3
    joint_limits: bool = True


@dataclass
class Experiment:
    """Everything one run needs; usually built from YAML by :mod:`impedance_lab.config`.

    Attributes:
        plant: The simulated arm and wall.
        controller_robot: The model the controller believes (kinematics for the loop).
        controller: The inner-loop controller.
        outer_loop: The hybrid impedance target generator.
        position_profile: x_d(t).
        force_profile: f_d(t) [N].
        push_direction: d, direction of f_e in task coordinates, shape (n,).
        sensor: Force sensor.
        q0: Initial joint positions [rad], shape (nq,).
        dq0: Initial joint velocities [rad/s], shape (nv,).
        dt: Control period T_s [s].
        duration: Length of the run T [s].
        limits: Divergence bounds.
        name: Label of the run.
        actuator: Actuator model between the controller's τ and the plant (None: ideal).
        engine: ``compiled`` (the C++ loop of :mod:`.compiled` when every part is built in,
            else this module's loop) or ``python`` (always this module's loop).
    """

    plant: Plant
    controller_robot: RobotModel
    controller: Controller
    outer_loop: HybridImpedance
    position_profile: PositionProfile
    force_profile: ForceProfile
    push_direction: np.ndarray
    sensor: ForceSensorModel
    q0: np.ndarray
    dq0: np.ndarray
    dt: float
    duration: float
    limits: DivergenceLimits = DivergenceLimits()
    name: str = "run"
    actuator: Any = None
    engine: str = "compiled"

    @property
    def steps(self) -> int:
        """N = T / T_s control periods (N + 1 samples)."""
        return round(self.duration / self.dt)

    def run(self, observer: Callable[[float, np.ndarray, float], None] | None = None) -> Result:
        """Simulate on the chosen engine; see :func:`simulate` (the specification) and
        :func:`~impedance_lab.simulation.compiled.simulate_compiled`.

        ``result.meta["engine"]`` records which loop ran, and why Python when compiled was
        asked for but a part of the experiment is not built in.
        """
        if self.engine == "compiled":
            from .compiled import simulate_compiled, unsupported_reason

            why = unsupported_reason(self, observer)
            if why is None:
                return simulate_compiled(self)
            result = simulate(self, observer)
            result.meta["engine"] = f"python ({why})"
            return result
        result = simulate(self, observer)
        result.meta["engine"] = "python"
        return result


def _may_be_singular(J: np.ndarray, limits: DivergenceLimits) -> bool:
    """False when the cheap bound σ_min ≥ |det J| / ‖J‖_F^(n−1) already clears the limit."""
    n = J.shape[0]
    if n != J.shape[1]:
        return True
    if n == 2:
        det = abs(J[0, 0] * J[1, 1] - J[0, 1] * J[1, 0])
    else:
        det = abs(float(np.linalg.det(J)))
    fro = float(np.sqrt((J * J).sum()))
    return det < limits.min_singular_value * fro ** (n - 1)


def run_meta(exp: Experiment) -> dict:
    """The Result's ``meta`` of a run of ``exp``: its name, the faults and friction models in
    it (one line each) and the controller's facts; the same whichever engine runs it."""
    plant, wall = exp.plant, exp.plant.wall
    meta: dict = {"name": exp.name}
    faults = []
    if hasattr(exp.sensor, "stages"):
        faults.append(f"sensor: {exp.sensor.describe()}")
    if exp.actuator is not None:
        faults.append(f"actuator: {exp.actuator.describe()}")
    if plant.joint_friction is not None:
        jf = plant.joint_friction
        faults.append(
            f"joint friction: viscous {jf.viscous.tolist()} N·m·s/rad, coulomb "
            f"{jf.coulomb.tolist()} N·m"
        )
    if wall is not None and not wall.plain:
        faults.append(
            f"wall: friction mu {wall.friction:g}, {len(wall.features)} surface features, "
            f"{'moving' if wall._times is not None else 'fixed'}"
        )
    if faults:
        meta["faults"] = faults
    info = exp.controller.info()
    if info:
        meta["controller_info"] = info
    return meta


def simulate(
    exp: Experiment, observer: Callable[[float, np.ndarray, float], None] | None = None
) -> Result:
    """Run ``exp`` for N = T/T_s periods and return the log (status ``ok`` or ``diverged``).

    Args:
        exp: The experiment.
        observer: Called as ``observer(t, q, f_e)`` after each sample (e.g. a live viewer).
    """
    plant, robot, ctrl, outer = exp.plant, exp.controller_robot, exp.controller, exp.outer_loop
    N, dt = exp.steps, exp.dt
    nv, n = robot.nv, robot.n_task
    lin = robot.translational_rows
    nl = len(lin)
    d = np.asarray(exp.push_direction, float)
    limits = exp.limits
    exp.sensor.reset()
    actuator = exp.actuator
    if actuator is not None:
        actuator.reset()
    applied_log: list[np.ndarray] = []
    friction_log: list[float] = []
    wall = plant.wall
    rough = wall is not None and not wall.plain
    normal = wall.normal if wall is not None else np.zeros(3)
    lower, upper = plant.robot.position_limits
    limited = np.isfinite(lower) & np.isfinite(upper) & (upper > lower)
    check_limits = limits.joint_limits and bool(limited.any())
    names = plant.robot.joint_names

    # One list per signal, appended each sample (cheap) and stacked once at the end.
    keys = ("q", "dq", "tau", "x", "dx", "x_d", "dx_d", "x_t", "dx_t", "f_measured")
    log: dict[str, list] = {key: [] for key in keys}
    f_e_log: list[float] = []
    f_d_log: list[float] = []
    k_log: list[float] = []
    ctrl_s: list[float] = []
    state_log: list[dict[str, float]] = []
    append = {key: log[key].append for key in keys}

    y = np.concatenate([np.asarray(exp.q0, float), np.asarray(exp.dq0, float)])
    status, reason, last = "ok", "", N
    stiffness = plant.wall.stiffness if plant.wall is not None else None
    perf = time.perf_counter
    wall_start = perf()
    for k in range(N + 1):
        t = k * dt
        q, dq = y[:nv], y[nv:]
        contact = plant.contact(t, q, dq)
        f_meas_world = exp.sensor.measure(contact.force_on_environment)
        f_task = np.zeros(n)
        f_task[:nl] = f_meas_world[lin]  # [N], (n,)
        kin = robot.kinematics(q, dq)
        if limits.min_singular_value > 0.0 and _may_be_singular(kin.jacobian, limits):
            sigma_min = float(np.linalg.svd(kin.jacobian, compute_uv=False)[-1])
            if sigma_min < limits.min_singular_value:
                status, last = "diverged", k - 1
                reason = str(SingularConfiguration(t, q, sigma_min, limits.min_singular_value))
                break
        sample = Sample(t, q, dq, kin.position, kin.velocity, f_task, kin)
        desired = exp.position_profile(t)
        f_d = exp.force_profile(t)
        if k == 0:
            outer.reset(kin.position, kin.velocity)
        target: Target = outer.step(sample, desired, f_d * d)
        if k == 0:
            ctrl.reset(sample, target)
        c0 = perf()
        tau = ctrl.compute(sample, target)
        ctrl_s.append(perf() - c0)
        tau_applied = actuator.apply(tau) if actuator is not None else tau  # [N·m], (nv,)
        applied_log.append(tau_applied)
        if rough:
            f_env = contact.force_on_environment
            friction_log.append(float(np.linalg.norm(f_env + contact.normal_force * normal)))

        append["q"](q), append["dq"](dq), append["tau"](tau)
        append["x"](kin.position), append["dx"](kin.velocity)
        append["x_d"](desired.position), append["dx_d"](desired.velocity)
        append["x_t"](target.x), append["dx_t"](target.dx)
        append["f_measured"](f_task)
        f_e_log.append(contact.normal_force)
        f_d_log.append(f_d)
        k_log.append(stiffness(t) if stiffness is not None else float("nan"))
        state_log.append(ctrl.state_norms())
        if observer is not None:
            observer(t, q, contact.normal_force)

        if k == N:
            break
        # One reduction per check: a NaN fails every comparison, so "not (x <= bound)"
        # catches both a non-finite value and an exceeded bound.
        peak = float(np.abs(tau).max())
        if not peak <= limits.max_torque:
            status, last = "diverged", k
            if not np.all(np.isfinite(tau)):
                reason = torque_reason(t, None, float("nan"), limits)
            else:
                j = int(np.argmax(np.abs(tau)))
                reason = torque_reason(t, j, float(tau[j]), limits)
            break
        y = plant.step(t, y, tau_applied, dt)
        speed = float(np.abs(y).max() if not np.isfinite(y[:nv].sum()) else np.abs(y[nv:]).max())
        if not speed <= limits.max_joint_speed:
            status, last = "diverged", k
            if not np.all(np.isfinite(y)):
                reason = speed_reason(t, dt, None, float("nan"), limits)
            else:
                j = int(np.argmax(np.abs(y[nv:])))
                reason = speed_reason(t, dt, j, float(y[nv + j]), limits)
            break
        if check_limits:
            q_next = y[:nv]
            out = limited & ((q_next < lower - 1e-9) | (q_next > upper + 1e-9))
            if out.any():
                j = int(np.argmax(out))
                status, last = "stopped", k
                reason = limit_reason(t, dt, j, q_next, lower, upper, names)
                break
    sim_wall = perf() - wall_start

    K = max(last, -1) + 1  # samples 0 … last are kept

    def stack(values: list, width: int) -> np.ndarray:
        return np.array(values[:K], dtype=float).reshape(K, width)

    widths = {"q": nv, "dq": nv, "tau": nv, "f_measured": n}
    state_names = list(state_log[0]) if state_log else []
    meta = run_meta(exp)
    return Result(
        t=np.arange(K) * dt,
        **{key: stack(log[key], widths.get(key, n)) for key in keys},
        f_e=np.array(f_e_log[:K], dtype=float),
        f_d=np.array(f_d_log[:K], dtype=float),
        stiffness=np.array(k_log[:K], dtype=float),
        states={name: np.array([row[name] for row in state_log[:K]]) for name in state_names},
        controller_seconds=np.array(ctrl_s[:K], dtype=float),
        status=status,
        reason=reason,
        dt=dt,
        controller=ctrl.name,
        task_axes=robot.task_axes,
        push_direction=d,
        selection=outer.S,
        sim_wall_s=sim_wall,
        meta=meta,
        tau_applied=stack(applied_log, nv) if actuator is not None else None,
        f_friction=np.array(friction_log[:K], dtype=float) if rough else None,
    )
