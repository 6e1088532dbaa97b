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

from ..plugin_guard import LOOP_CLOCK, is_user_class
from ..signals import Sample, Target
from ..trajectories import DesiredMotion
from .experiment import DivergenceLimits, Experiment
from .log import RunLog, build_result
from .plant import Contact
from .result import Result
from .stop import Stop, StopKind

__all__ = ["READ_ONLY_BUILTINS", "DivergenceLimits", "Experiment", "simulate"]

#: Give a built-in controller read-only inputs too (a user's always gets them); for tests.
READ_ONLY_BUILTINS = False

Observer = Callable[[float, np.ndarray, float], None]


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


_freeze = np.ndarray.setflags  # _freeze(a, write=False): a controller's input is read-only


class _Run:
    """The state of one run of the Python loop: its parts, its log and the signals of the
    current period (``loop.cpp``'s ``Run``, step for step)."""

    def __init__(self, exp: Experiment, observer: Observer | None) -> None:
        self.exp, self.observer = exp, observer
        plant, robot = exp.plant, exp.controller_robot
        self.plant, self.robot, self.ctrl, self.outer = plant, robot, exp.controller, exp.outer_loop
        self.N, self.dt, self.limits = exp.steps, exp.dt, exp.limits
        self.nq, self.n = plant.robot.nq, robot.n_task  # the state is the plant's (q, q̇)
        self.lin = robot.translational_rows
        self.d = np.asarray(exp.push_direction, float)
        wall = plant.wall
        self.rough = wall is not None and wall.logs_friction
        self.turning = self.outer.turning_rows is not None
        self.stiffness = wall.stiffness if wall is not None else None
        self.lower, self.upper = plant.robot.position_limits  # per coordinate of q, (nq,)
        self.limited = plant.robot.bounded_coordinates  # continuous joints never bind
        self.check_limits = self.limits.joint_limits and bool(self.limited.any())
        self.read_only = READ_ONLY_BUILTINS or is_user_class(type(self.ctrl))  # ~2 %: users
        self.rows: list[tuple] = []  # one per sample, in the order of log.ROW
        self.stopped = Stop()  # how the run ended (ok until a check stops it)
        self.applied = exp.actuator is not None
        self.push: np.ndarray | None = None
        self.y = np.concatenate([np.asarray(exp.q0, float), np.asarray(exp.dq0, float)])
        exp.sensor.reset()
        if exp.actuator is not None:
            exp.actuator.reset()

    def stop(self, stop: Stop, last: int) -> bool:
        """End the run with ``stop``, keeping samples 0 … ``last`` (the rows recorded so far:
        a singular J stops before its sample is recorded); False (for the loop)."""
        assert len(self.rows) == last + 1
        self.stopped = stop
        return False

    # 1. measure: the contact force, the sensor's reading, the task kinematics; False when J
    # is near-singular (the run stops before this sample is logged).
    def measure(self, k: int, t: float) -> bool:
        if self.read_only:
            _freeze(self.y, write=False)  # the plant's state: q and q̇ below are read-only views
        q, dq = self.y[: self.nq], self.y[self.nq :]
        self.contact: Contact = self.plant.contact(t, q, dq)
        f_world = self.exp.sensor.measure(self.contact.force_on_environment)
        f_task = np.zeros(self.n)
        f_task[: len(self.lin)] = f_world[self.lin]  # [N], (n,)
        kin = self.robot.kinematics(q, dq)
        if self.read_only:
            for a in (*kin, f_task):  # fresh arrays: read-only for the controller and the log
                _freeze(a, write=False)
        bound = self.limits.min_singular_value
        if bound > 0.0 and _may_be_singular(kin.jacobian, self.limits):
            sigma_min = float(np.linalg.svd(kin.jacobian, compute_uv=False)[-1])
            if sigma_min < bound:
                return self.stop(Stop(StopKind.singular, t, None, sigma_min, q.copy()), k - 1)
        self.sample = Sample(t, q, dq, kin.position, kin.velocity, f_task, kin)
        return True

    # 2–3. control: the outer loop's target (eqs. 4–7), the controller's τ, the actuators.
    def control(self, k: int, t: float) -> None:
        sample, outer = self.sample, self.outer
        desired = self.exp.position_profile(t)
        if self.read_only:  # read-only views: the profile's own arrays stay as they are
            desired = DesiredMotion(
                desired.position.view(), desired.velocity.view(), desired.acceleration.view()
            )
        self.desired, self.f_d = desired, self.exp.force_profile(t)
        if self.turning:  # a curved surface: S and the push direction from the local normal
            self.d = self.push = outer.turn(self.contact.normal)  # n(p) at the tool
        if k == 0:
            outer.reset(sample.x, sample.dx)
        target: Target = outer.step(sample, desired, self.f_d * self.d)
        if self.read_only:  # x_t, ẋ_t, S: the outer loop's, never written in place
            for a in target:
                _freeze(a, write=False)
        if k == 0:
            self.ctrl.reset(sample, target)
        self.target = target
        c0 = time.perf_counter()
        self.tau = self.ctrl.compute(sample, target)
        self.seconds = time.perf_counter() - c0
        actuator = self.exp.actuator
        self.tau_applied = actuator.apply(self.tau) if actuator is not None else self.tau

    # 3. record: row k of the log (one tuple, see log.ROW).
    def record(self, k: int, t: float) -> None:
        sample, desired, target, contact = self.sample, self.desired, self.target, self.contact
        friction = None
        if self.rough:  # a rough surface: the tangential part of the force
            f_env, normal = contact.force_on_environment, contact.normal
            assert normal is not None  # every contact law gives its normal
            friction = float(np.linalg.norm(f_env + contact.normal_force * normal))
        stiffness = self.stiffness(t) if self.stiffness is not None else float("nan")
        self.rows.append(
            (sample.q, sample.dq, self.tau, sample.x, sample.dx, desired.position,
             desired.velocity, target.x, target.dx, sample.force, contact.normal_force,
             self.f_d, stiffness, self.seconds, self.ctrl.state_norms(),
             self.tau_applied if self.applied else None, friction, self.push)
        )  # fmt: skip
        if self.observer is not None:
            self.observer(t, sample.q, contact.normal_force)

    def finish(self, wall_seconds: float) -> RunLog:
        """The run's log: its rows, its stop and its wall time."""
        rows, names = self.rows, list(self.rows[0][14]) if self.rows else []
        log = RunLog.from_rows(rows, self.nq, self.robot.nv, self.n, names)
        log.stop, log.wall_seconds = self.stopped, wall_seconds
        return log

    # 4. advance: the plant over T_s (RK4, τ held) and the divergence checks; False when the
    # run stops. One reduction per check: a NaN fails every comparison, so
    # "not (x <= bound)" catches both a non-finite value and an exceeded bound.
    def advance(self, k: int, t: float) -> bool:
        tau, nq, limits = self.tau, self.nq, self.limits
        if not float(np.abs(tau).max()) <= limits.max_torque:
            if not np.all(np.isfinite(tau)):
                return self.stop(Stop(StopKind.torque_nonfinite, t), k)
            j = int(np.argmax(np.abs(tau)))
            return self.stop(Stop(StopKind.torque_bound, t, j, float(tau[j])), k)
        y = self.y = self.plant.step(t, self.y, self.tau_applied, self.dt)
        speed = float(np.abs(y).max() if not np.isfinite(y[:nq].sum()) else np.abs(y[nq:]).max())
        if not speed <= limits.max_joint_speed:
            if not np.all(np.isfinite(y)):
                return self.stop(Stop(StopKind.state_nonfinite, t), k)
            j = int(np.argmax(np.abs(y[nq:])))
            return self.stop(Stop(StopKind.speed_bound, t, j, float(y[nq + j])), k)
        if self.check_limits:
            q_next = y[:nq]
            out = self.limited & ((q_next < self.lower - 1e-9) | (q_next > self.upper + 1e-9))
            if out.any():
                i = int(np.argmax(out))  # a coordinate of q; the stop names its joint
                j = self.plant.robot.joint_of_coordinate(i)
                return self.stop(
                    Stop(StopKind.joint_limit, t, j, float(q_next[i]), q_next.copy()), k
                )
        return True


def simulate(exp: Experiment, observer: Observer | None = None) -> Result:
    """Run ``exp`` for N = T/T_s periods and return the log (status ``ok`` or ``diverged``):
    every period k, measure, control, record, advance (``_core/src/loop.cpp``, step for step).

    Args:
        exp: The experiment.
        observer: Called as ``observer(t, q, f_e)`` after each sample (e.g. a live viewer).
    """
    run, N, dt = _Run(exp, observer), exp.steps, exp.dt
    start = time.perf_counter()
    with LOOP_CLOCK.running():
        for k in range(N + 1):
            t = k * dt
            LOOP_CLOCK.k, LOOP_CLOCK.t = k, t  # what a user plug-in's failure message names
            if not run.measure(k, t):
                break
            run.control(k, t)
            run.record(k, t)
            if k == N or not run.advance(k, t):
                break
    return build_result(exp, run.finish(time.perf_counter() - start), "python")
