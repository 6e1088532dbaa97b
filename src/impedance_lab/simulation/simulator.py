"""The fixed-step loop of the paper's experiment (docs/experiment.md, "Timing").

Every control period T_s:

1. sample: exact q, q̇ of the plant; true contact force (eq. 3); the sensor's reading of it;
   task kinematics from the controller's own model;
2. outer loop: desired x_d, f_d and the hybrid impedance target ẍ_t, x_t, ẋ_t (eqs. 4–7);
3. inner controller: τ (DAC eqs. 8–14, IAC eqs. 15–23, baseline);
4. plant: RK4 over T_s with τ held (zero-order hold), ``substeps`` RK4 steps per period.

A user's controller receives its inputs read-only, on both engines: every array of the
:class:`~impedance_lab.signals.Sample` (q and q̇ are views of the plant's state) and of the
:class:`~impedance_lab.signals.Target`; writing into one raises numpy's "assignment destination
is read-only" (exit 4, naming it). A controller that needs to change one copies it first
(``np.array(sample.q)``). The built-in controllers are trusted not to write (a test runs each
with read-only inputs, :data:`READ_ONLY_BUILTINS`), so the paper's runs pay nothing for it.

A run stops early with status ``diverged`` — keeping everything logged so far — when the state
is not finite, a joint speed or torque exceeds its bound, or the task Jacobian's smallest
singular value falls below its bound.
"""

from __future__ import annotations

import time
from collections.abc import Callable

import numpy as np

from ..plugin_guard import is_user_class
from ..signals import Sample, Target
from ..trajectories import DesiredMotion
from .experiment import DivergenceLimits, Experiment, disturbance_columns, run_meta
from .result import Result
from .stop import Stop, StopKind, stop_reason

__all__ = ["READ_ONLY_BUILTINS", "DivergenceLimits", "Experiment", "simulate"]

#: Give a built-in controller read-only inputs too (a user's always gets them); for tests.
READ_ONLY_BUILTINS = False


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
    nv, nq, n = robot.nv, plant.robot.nq, robot.n_task  # the state is the plant's (q, q̇)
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
    rough = wall is not None and wall.logs_friction
    turning = outer.turning_rows is not None
    push_log: list[np.ndarray] = []
    lower, upper = plant.robot.position_limits  # per coordinate of q, (nq,)
    limited = plant.robot.bounded_coordinates  # continuous joints never bind
    check_limits = limits.joint_limits and bool(limited.any())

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
    freeze = np.ndarray.setflags  # freeze(a, write=False): a controller's input is read-only
    read_only = READ_ONLY_BUILTINS or is_user_class(type(ctrl))  # ~2 % of a period: users only
    stop, last = Stop(), N
    stiffness = plant.wall.stiffness if plant.wall is not None else None
    perf = time.perf_counter
    wall_start = perf()
    for k in range(N + 1):
        t = k * dt
        if read_only:
            freeze(y, write=False)  # the plant's state: q and q̇ below are read-only views
        q, dq = y[:nq], y[nq:]
        contact = plant.contact(t, q, dq)
        f_meas_world = exp.sensor.measure(contact.force_on_environment)
        f_task = np.zeros(n)
        f_task[:nl] = f_meas_world[lin]  # [N], (n,)
        kin = robot.kinematics(q, dq)
        if read_only:
            for a in (*kin, f_task):  # fresh arrays: read-only for the controller and the log
                freeze(a, write=False)
        if limits.min_singular_value > 0.0 and _may_be_singular(kin.jacobian, limits):
            sigma_min = float(np.linalg.svd(kin.jacobian, compute_uv=False)[-1])
            if sigma_min < limits.min_singular_value:
                stop, last = Stop(StopKind.singular, t, None, sigma_min, q.copy()), k - 1
                break
        sample = Sample(t, q, dq, kin.position, kin.velocity, f_task, kin)
        desired = exp.position_profile(t)
        if read_only:  # read-only views: the profile's own arrays stay as they are
            desired = DesiredMotion(
                desired.position.view(), desired.velocity.view(), desired.acceleration.view()
            )
        f_d = exp.force_profile(t)
        if turning:  # a curved surface: S and the push direction from the local normal
            d = outer.turn(contact.normal)  # n(p) at the tool, from the plant's contact
            push_log.append(d)
        if k == 0:
            outer.reset(kin.position, kin.velocity)
        target: Target = outer.step(sample, desired, f_d * d)
        if read_only:  # x_t, ẋ_t, S: the outer loop's, never written in place; x_d …: views
            for a in target:
                freeze(a, write=False)
        if k == 0:
            ctrl.reset(sample, target)
        c0 = perf()
        tau = ctrl.compute(sample, target)
        ctrl_s.append(perf() - c0)
        tau_applied = actuator.apply(tau) if actuator is not None else tau  # [N·m], (nv,)
        applied_log.append(tau_applied)
        if rough:
            f_env, normal = contact.force_on_environment, contact.normal
            assert normal is not None  # every contact law gives its normal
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
            last = k
            if not np.all(np.isfinite(tau)):
                stop = Stop(StopKind.torque_nonfinite, t)
            else:
                j = int(np.argmax(np.abs(tau)))
                stop = Stop(StopKind.torque_bound, t, j, float(tau[j]))
            break
        y = plant.step(t, y, tau_applied, dt)
        speed = float(np.abs(y).max() if not np.isfinite(y[:nq].sum()) else np.abs(y[nq:]).max())
        if not speed <= limits.max_joint_speed:
            last = k
            if not np.all(np.isfinite(y)):
                stop = Stop(StopKind.state_nonfinite, t)
            else:
                j = int(np.argmax(np.abs(y[nq:])))
                stop = Stop(StopKind.speed_bound, t, j, float(y[nq + j]))
            break
        if check_limits:
            q_next = y[:nq]
            out = limited & ((q_next < lower - 1e-9) | (q_next > upper + 1e-9))
            if out.any():
                i = int(np.argmax(out))  # a coordinate of q; the stop names its joint
                j = plant.robot.joint_of_coordinate(i)
                stop, last = Stop(StopKind.joint_limit, t, j, float(q_next[i]), q_next.copy()), k
                break
    sim_wall = perf() - wall_start

    K = max(last, -1) + 1  # samples 0 … last are kept

    def stack(values: list, width: int) -> np.ndarray:
        return np.array(values[:K], dtype=float).reshape(K, width)

    widths = {"q": nq, "dq": nv, "tau": nv, "f_measured": n}
    state_names = list(state_log[0]) if state_log else []
    meta = run_meta(exp)
    t_samples = np.arange(K) * dt
    return Result(
        t=t_samples,
        **{key: stack(log[key], widths.get(key, n)) for key in keys if key != "q"},
        # The log holds Pinocchio's q (nq); the result the joint angles θ (nv, see RobotModel).
        q=plant.robot.joint_path(stack(log["q"], nq)),
        f_e=np.array(f_e_log[:K], dtype=float),
        f_d=np.array(f_d_log[:K], dtype=float),
        stiffness=np.array(k_log[:K], dtype=float),
        states={name: np.array([row[name] for row in state_log[:K]]) for name in state_names},
        controller_seconds=np.array(ctrl_s[:K], dtype=float),
        stop=stop,
        reason=stop_reason(stop, exp),
        dt=dt,
        controller=ctrl.name,
        task_axes=robot.task_axes,
        push_direction=np.asarray(exp.push_direction, float),
        selection=outer.initial_selection if turning else outer.S,
        sim_wall_s=sim_wall,
        meta=meta,
        tau_applied=stack(applied_log, nv) if actuator is not None else None,
        f_friction=np.array(friction_log[:K], dtype=float) if rough else None,
        push=stack(push_log, n) if turning else None,
        free_space=wall is None,
        disturbances=disturbance_columns(exp, t_samples),
    )
