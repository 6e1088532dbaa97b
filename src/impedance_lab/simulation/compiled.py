"""The compiled engine: the loop of :mod:`.simulator` run in C++ over Pinocchio.

:func:`~impedance_lab.simulation.simulator.simulate` (the Python engine) is the readable,
executable specification; ``impedance_lab._engine`` (sources in ``impedance_lab/_core``, bound
with nanobind) runs the same closed loop, step for step, for the built-in parts:

* the plant: RK4 with zero-order hold and ``substeps``, the wall of eq. 3 in every stage
  (plain, moving, stepped, with friction), joint friction;
* sampling: task kinematics (J, J̇, rotational rows included), contact force, the sensor and
  its fault stages (Gaussian noise, bias, low-pass, delay, dropout, quantization, saturation);
* the hybrid impedance outer loop (eqs. 4–7);
* DAC (eqs. 8–14), IAC (eqs. 15–23, paper and base parameterizations), the baseline, and
  the classic controllers (impedance, admittance, parallel, hybrid, Seraji–Colbert);
* the redundant-arm paths (J⁺ᴹ with exact derivatives, null-space posture, damped least
  squares) and the actuator stages (saturation, rate limit, delay);
* the singularity, torque, speed and joint-limit checks; logging into preallocated arrays.

What only depends on time is tabulated here first and handed over: x_d(t), f_d(t), K_e(t) (at
the samples and at the RK4 stage times) and the sensor's noise (drawn from the same seeded
generator, in the same order). So any profile plug-in, a user's included, runs compiled. A
config with any other part (a custom controller, sensor or actuator model, a live observer)
runs on the Python engine;
:func:`unsupported_reason` says why. Both engines return the same :class:`Result`.

Everything is validated here, in Python, before it reaches C++ (shapes, finiteness, kinds):
the C++ side never sees input it could crash on.
"""

from __future__ import annotations

import time
from functools import cache
from types import ModuleType

import numpy as np

from ..exceptions import EngineInputError, SingularConfiguration
from ..robot.model import RobotModel
from .result import Result
from .simulator import Experiment, limit_reason, run_meta, speed_reason, torque_reason

__all__ = ["engine_module", "robot_spec", "simulate_compiled", "unsupported_reason"]

# Pinocchio joint models the compiled engine rebuilds, by their short names.
_JOINT_KINDS = {
    "JointModelRX": 0,
    "JointModelRY": 1,
    "JointModelRZ": 2,
    "JointModelPX": 3,
    "JointModelPY": 4,
    "JointModelPZ": 5,
    "JointModelRevoluteUnaligned": 6,
    "JointModelPrismaticUnaligned": 7,
}
_CONTROLLERS = {
    "dac": 0,
    "iac": 1,
    "baseline": 2,
    "impedance": 3,
    "admittance": 4,
    "parallel": 5,
    "hybrid": 6,
    "seraji_colbert": 7,
}
_KD_SPACE = {"task": 0, "paper": 1, "joint": 2}

# The signals the compiled loop logs, by their Result names.
_LOGGED = ("q", "dq", "tau", "x", "dx", "x_t", "dx_t", "f_measured", "f_e")

# StopCode of engine.hpp.
_OK, _SINGULAR, _TORQUE_NAN, _TORQUE, _STATE_NAN, _SPEED, _LIMIT = range(7)


@cache
def _load() -> tuple[ModuleType | None, str]:
    import pinocchio

    try:
        from .. import _engine
    except ImportError as exc:
        return None, f"the compiled engine is not built or does not load ({exc})"
    if _engine.PINOCCHIO_VERSION != pinocchio.__version__:
        return None, (
            f"the compiled engine was built against pin {_engine.PINOCCHIO_VERSION}, this "
            f"environment has pin {pinocchio.__version__}; reinstall impedance_lab"
        )
    return _engine, ""


def engine_module() -> ModuleType | None:
    """The extension module ``impedance_lab._engine``, or None when it is not usable here."""
    return _load()[0]


def _robot_problem(robot: RobotModel) -> str | None:
    model = robot.model
    for j in range(1, model.njoints):
        kind = model.joints[j].shortname()
        if kind not in _JOINT_KINDS:
            return f"joint {model.names[j]} is a {kind}, which the compiled engine does not build"
    return None


def unsupported_reason(exp: Experiment, observer=None) -> str | None:
    """Why ``exp`` cannot run on the compiled engine, in one phrase (None: it can)."""
    from ..controllers.baseline import InverseDynamicsController
    from ..controllers.dac import DirectAdaptiveController
    from ..controllers.iac import PassivityAdaptiveController
    from ..robot.parameters import BaseParameterization, PaperParameterization

    module, why = _load()
    if module is None:
        return why
    if observer is not None:
        return "a live observer is called from the Python loop"
    ctrl = exp.controller
    builtin = (
        DirectAdaptiveController,
        PassivityAdaptiveController,
        InverseDynamicsController,
        *_classic_controllers(),
    )
    if type(ctrl) not in builtin:
        return (
            f"controller {ctrl.name!r} ({type(ctrl).__name__}) is not built in "
            f"({', '.join(_CONTROLLERS)})"
        )
    if ctrl.robot is not exp.controller_robot:
        return "the controller's model is not the experiment's controller_robot"
    robot = exp.controller_robot
    if isinstance(ctrl, PassivityAdaptiveController):
        if type(ctrl.parameterization) not in (PaperParameterization, BaseParameterization):
            return f"parameterization {type(ctrl.parameterization).__name__} is not built in"
        if getattr(ctrl.parameterization, "robot", None) is not robot:
            return "the parameterization belongs to another robot model"
    if isinstance(ctrl, DirectAdaptiveController) and any(np.any(v) for v in ctrl._initial):
        return "non-zero initial DAC gains are Python-only"
    for stage in _stages(exp.sensor):
        if type(stage) not in _sensor_kinds():
            return f"sensor stage {type(stage).__name__} is not built in"
    for stage in _stages(exp.actuator):
        if type(stage) not in _actuator_kinds():
            return f"actuator stage {type(stage).__name__} is not built in"
        if getattr(stage, "dt", exp.dt) != exp.dt:
            return "an actuator stage with its own period"
    for r in (exp.plant.robot, robot):
        problem = _robot_problem(r)
        if problem:
            return problem
    return None


def _classic_controllers() -> tuple[type, ...]:
    from ..controllers.admittance import AdmittanceController
    from ..controllers.hybrid import HybridForcePositionController
    from ..controllers.impedance import ImpedanceController
    from ..controllers.parallel import ParallelForcePositionController
    from ..controllers.seraji_colbert import AdaptiveForceTrackingImpedance

    return (
        ImpedanceController,
        AdmittanceController,
        ParallelForcePositionController,
        HybridForcePositionController,
        AdaptiveForceTrackingImpedance,
    )


def _classic_settings(s, ctrl, exp: Experiment) -> None:
    """The gains of a classic controller (impedance … seraji_colbert) into ``s``."""
    name, n = ctrl.name, exp.controller_robot.n_task
    if name in ("impedance", "seraji_colbert"):
        s.K_task = np.broadcast_to(np.asarray(ctrl.K, float), (n,)).copy()
        s.D_task = np.broadcast_to(np.asarray(ctrl.D, float), (n,)).copy()
    if name == "impedance":
        s.coriolis, s.force_feedforward = ctrl.coriolis, ctrl.force_feedforward
    elif name == "seraji_colbert":
        s.KF, s.KI = ctrl.kp, ctrl.ki
    elif name in ("parallel", "hybrid"):
        s.Kp = np.broadcast_to(np.asarray(ctrl.Kp, float), (n,)).copy()
        s.Kd = np.broadcast_to(np.asarray(ctrl.Kd, float), (n,)).copy()
        s.KF, s.KI = ctrl.KF, ctrl.KI
        if name == "hybrid":
            s.Kv_force = ctrl.Kv
    else:  # admittance: the inner gains as its reset() sets them, at the run's start
        m_jj = np.diag(exp.controller_robot.mass_matrix(np.asarray(exp.q0, float)))
        s.Kp_joint = m_jj * ctrl.inner_bandwidth**2  # [N·m/rad]
        s.Kv_joint = 2.0 * m_jj * ctrl.inner_bandwidth  # [N·m·s/rad]
        s.admittance_zoh = np.array(
            [np.concatenate([Phi.ravel(), Gamma]) for Phi, Gamma in ctrl.steps], float
        ).reshape(n, 6)
        s.ik_gain = ctrl.ik_gain


@cache
def _sensor_kinds() -> dict[type, int]:
    from ..environment.sensors.bias import Bias
    from ..environment.sensors.delay import Delay
    from ..environment.sensors.dropout import Dropout
    from ..environment.sensors.gaussian import GaussianSensor
    from ..environment.sensors.lowpass import LowPass
    from ..environment.sensors.quantization import Quantization
    from ..environment.sensors.saturation import Saturation

    kinds = (GaussianSensor, Bias, LowPass, Delay, Dropout, Quantization, Saturation)
    return {kind: i for i, kind in enumerate(kinds)}  # SensorKind of engine.hpp


@cache
def _actuator_kinds() -> dict[type, int]:
    from ..actuators.delay import CommandDelay
    from ..actuators.rate_limit import RateLimit
    from ..actuators.saturation import TorqueSaturation

    return {TorqueSaturation: 0, RateLimit: 1, CommandDelay: 2}  # ActuatorKind of engine.hpp


def _stages(model) -> list:
    """The stages of a sensor or actuator model: a chain's, itself alone, or none for None."""
    if model is None:
        return []
    return list(getattr(model, "stages", [model]))


def _chains(s, exp: Experiment, samples: int, nv: int) -> None:
    """The sensor and actuator stages into ``s``: kinds, parameters and their random draws
    (each stage's own seeded generator, the draws the Python engine makes, in its order)."""
    kinds, params, noise, uniform = [], [], [], []
    for stage in _stages(exp.sensor):
        kind = _sensor_kinds()[type(stage)]
        kinds.append(kind)
        row = np.zeros(3)
        if kind == 0:  # Gaussian: σ ≠ 0 adds its noise
            row[0] = float(stage.noise_std != 0.0)
            noise.append(stage.noise_table(samples))
        elif kind == 1:
            row[:] = stage.value
        elif kind == 2:
            row[0] = stage.a
        elif kind == 3:
            row[0] = stage.samples
        elif kind == 4:
            row[0] = stage.probability
            uniform.append(stage.uniform_table(samples))
        elif kind == 5:
            row[0] = stage.step
        else:
            row[0] = stage.limit
        params.append(row)
    s.sensor_kinds = np.array(kinds, dtype=np.int32)
    s.sensor_params = np.array(params, float).reshape(-1, 3)
    s.sensor_noise = np.concatenate(noise) if noise else np.zeros((0, 3))
    s.sensor_uniform = np.array(uniform, float).reshape(-1, samples)
    kinds, params = [], []
    for stage in _stages(exp.actuator):
        kind = _actuator_kinds()[type(stage)]
        kinds.append(kind)
        if kind == 0:
            params.append(np.broadcast_to(np.asarray(stage.limit, float), (nv,)))
        elif kind == 1:
            params.append(np.broadcast_to(np.asarray(stage.rate, float), (nv,)))
        else:
            params.append(np.full(nv, float(stage.samples)))
    s.actuator_kinds = np.array(kinds, dtype=np.int32)
    s.actuator_params = np.array(params, float).reshape(-1, nv)


def _finite(values, shape: tuple, what: str) -> np.ndarray:
    """``values`` as a float array of ``shape``, all finite (else an EngineInputError naming ``what``)."""
    out = np.asarray(values, dtype=float)
    if out.shape != shape:
        raise EngineInputError(f"{what} tabulated to shape {out.shape}, expected {shape}")
    if not np.all(np.isfinite(out)):
        k = int(np.argmax(~np.isfinite(out).reshape(len(out), -1).all(axis=1)))
        raise EngineInputError(f"{what} is not finite at tabulated row {k}")
    return np.ascontiguousarray(out)


def robot_spec(robot: RobotModel):
    """The :class:`impedance_lab._engine.RobotSpec` of ``robot``: its Pinocchio model joint by
    joint (placements, inertias [kg, m, kg·m²], armature, gravity [m/s²]) and its task rows."""
    module = engine_module()
    assert module is not None
    model = robot.model
    nj = model.njoints - 1
    spec = module.RobotSpec()
    spec.parents = np.array([model.parents[j] for j in range(1, nj + 1)], dtype=np.int32)
    spec.kinds = np.array(
        [_JOINT_KINDS[model.joints[j].shortname()] for j in range(1, nj + 1)], dtype=np.int32
    )
    axes = np.zeros((nj, 3))
    for j in range(1, nj + 1):
        joint = model.joints[j]
        if hasattr(joint, "axis"):
            axes[j - 1] = np.asarray(joint.axis, float)
    spec.axes = axes
    spec.rotations = np.vstack([model.jointPlacements[j].rotation for j in range(1, nj + 1)])
    spec.translations = np.array([model.jointPlacements[j].translation for j in range(1, nj + 1)])
    spec.masses = np.array([model.inertias[j].mass for j in range(1, nj + 1)])
    spec.levers = np.array([model.inertias[j].lever for j in range(1, nj + 1)])
    spec.inertias = np.vstack([model.inertias[j].inertia for j in range(1, nj + 1)])
    spec.armature = np.asarray(model.armature, float)
    spec.gravity = np.asarray(robot.gravity, float)
    frame = model.frames[robot.tool_frame_id]
    spec.tool_joint = int(frame.parentJoint)
    spec.tool_rotation = np.asarray(frame.placement.rotation, float)
    spec.tool_translation = np.asarray(frame.placement.translation, float)
    spec.lin_rows = np.asarray(robot.translational_rows, dtype=np.int32)
    spec.ang_rows = np.asarray(robot.rotational_rows, dtype=np.int32)
    spec.rotation_reference = np.asarray(robot.rotation_reference, float)
    return spec


def _settings(exp: Experiment):
    """The :class:`impedance_lab._engine.Settings` of ``exp``: tables, gains and bounds."""
    from ..controllers.baseline import InverseDynamicsController
    from ..controllers.dac import DirectAdaptiveController
    from ..controllers.iac import PassivityAdaptiveController
    from ..robot.parameters import BaseParameterization, PaperParameterization

    module = engine_module()
    assert module is not None
    robot, plant, ctrl, outer = exp.controller_robot, exp.plant, exp.controller, exp.outer_loop
    N, dt, n, nv = exp.steps, float(exp.dt), robot.n_task, robot.nv
    s = module.Settings()
    s.steps, s.dt, s.substeps = N, dt, plant.substeps
    s.q0 = np.asarray(exp.q0, float)
    s.dq0 = np.asarray(exp.dq0, float)

    # Times exactly as the Python loop computes them: t_k = k·T_s, t_i = t_k + i·h.
    t = np.arange(N + 1) * dt
    wall = plant.wall
    s.has_wall = wall is not None
    if wall is not None:
        s.normal, s.offset, s.wall_damping = wall.normal, wall.offset, wall.damping
        K = wall.stiffness
        s.stiffness_sample = _finite(K.sample(t), (N + 1,), "environment.stiffness")
        h = dt / plant.substeps
        t_i = (t[:N, None] + np.arange(plant.substeps) * h).ravel()  # t_k + i·h, (N·substeps,)
        stage_times = np.stack([t_i, t_i + 0.5 * h, t_i + h], axis=1)  # (N·substeps, 3)
        s.stiffness_stage = _finite(
            K.sample(stage_times), stage_times.shape, "environment.stiffness"
        )
        s.wall_plain = wall.plain
        if not wall.plain:  # moving, stepped or with friction: the general law
            s.point, s.friction, s.slip_speed = wall.point, wall.friction, wall.slip_speed
            features = wall.features
            s.feature_along = np.array([f.along for f in features], float).reshape(-1, 3)
            s.feature_start = np.array([f.start for f in features], float)
            s.feature_end = np.array([f.end for f in features], float)
            # A gap (no surface) is NaN here: the only non-finite value the engine accepts.
            s.feature_depth = np.array(
                [np.nan if f.depth is None else f.depth for f in features], float
            )
            if wall._times is not None:
                r, rate = wall.retreat_sample(t)
                s.retreat_sample = np.stack([r, rate], axis=1)
                r, rate = wall.retreat_sample(stage_times)
                s.retreat_stage = np.stack([r, rate], axis=2).reshape(len(stage_times), 6)
    else:
        s.normal, s.stiffness_sample, s.stiffness_stage = (
            np.zeros(3),
            np.zeros(N + 1),
            np.zeros((N, 3)),
        )
    jf = plant.joint_friction
    s.has_joint_friction = jf is not None
    if jf is not None:
        s.friction_viscous = np.asarray(jf.viscous, float)
        s.friction_coulomb = np.asarray(jf.coulomb, float)
        s.friction_slip_speed = float(jf.slip_speed)

    _chains(s, exp, N + 1, nv)

    desired = exp.position_profile.sample(t)
    s.x_d = _finite(desired.position, (N + 1, n), "task.position")
    s.dx_d = _finite(desired.velocity, (N + 1, n), "task.position")
    s.ddx_d = _finite(desired.acceleration, (N + 1, n), "task.position")
    s.f_d = _finite(exp.force_profile.sample(t), (N + 1,), "task.force")
    s.push_direction = np.asarray(exp.push_direction, float)
    s.M_d, s.B_d, s.K_d = outer.M_d, outer.B_d, outer.K_d
    s.selection = outer.S

    s.controller = _CONTROLLERS[ctrl.name]
    if isinstance(ctrl, DirectAdaptiveController):
        s.K1 = np.diag(ctrl.K1).copy()
        s.Lambda = ctrl.Lambda
        s.alpha0, s.alpha1, s.beta = ctrl.alpha0, ctrl.alpha1, ctrl.beta
    elif isinstance(ctrl, PassivityAdaptiveController):
        param = ctrl.parameterization
        if isinstance(param, PaperParameterization):
            s.regressor = 0
            s.map_inertial, s.map_gravity = param._R_i, param._R_g
        else:
            assert isinstance(param, BaseParameterization)
            s.regressor = 1
            s.columns = np.asarray(param.independent, dtype=np.int32)
        s.K_D = np.diag(ctrl.K_D).copy()
        s.gamma_inv, s.p0 = ctrl.gamma_inv, ctrl.p0
        s.lambda1, s.lambda2, s.adapt = ctrl.lambda1, ctrl.lambda2, ctrl.adapt
        s.kd_space = _KD_SPACE[ctrl.kd_space]
        s.integral_scale = ctrl.integral_scale
        s.integral_leak = ctrl.integral_leak
        s.integral_hold_below = ctrl.integral_hold_below
    elif isinstance(ctrl, InverseDynamicsController):
        s.Kp, s.Kv = ctrl.Kp, ctrl.Kv
    else:
        _classic_settings(s, ctrl, exp)
    ns = getattr(ctrl, "null_space", None)  # the posture task of a redundant arm
    s.has_null_space = ns is not None
    if ns is not None:
        s.posture = np.broadcast_to(np.asarray(ns.posture, float), (nv,)).copy()
        s.null_stiffness = np.broadcast_to(np.asarray(ns.stiffness, float), (nv,)).copy()
        s.null_damping = np.broadcast_to(np.asarray(ns.damping, float), (nv,)).copy()
    s.singularity_damping = float(getattr(ctrl, "damping", 0.0))

    limits = exp.limits
    s.max_joint_speed, s.max_torque = limits.max_joint_speed, limits.max_torque
    s.min_singular_value = limits.min_singular_value
    lower, upper = plant.robot.position_limits
    limited = np.isfinite(lower) & np.isfinite(upper) & (upper > lower)
    s.check_limits = bool(limits.joint_limits and limited.any())
    s.lower, s.upper = lower, upper
    s.limited = limited.astype(np.int32)
    _check_finite(s, nv)
    return s


def _check_finite(s, nv: int) -> None:
    """Refuse non-finite inputs before they reach C++ (the config layer already did; this is
    the engine's own guard for experiments built in Python)."""
    # The tabulated profiles were checked by _finite() as they were made.
    for name in (
        "q0",
        "dq0",
        "sensor_noise",
        "sensor_params",
        "actuator_params",
        "M_d",
        "B_d",
        "K_d",
        "selection",
        "push_direction",
    ):
        value = np.asarray(getattr(s, name))
        if not np.all(np.isfinite(value)):
            raise EngineInputError(f"the compiled engine was given a non-finite {name}")
    if np.asarray(s.q0).shape != (nv,) or np.asarray(s.dq0).shape != (nv,):
        raise EngineInputError(f"q0 and dq0 must have shape ({nv},)")
    if not (np.asarray(s.M_d) > 0).all():
        raise EngineInputError("M_d must be positive")


def simulate_compiled(exp: Experiment) -> Result:
    """Run ``exp`` on the compiled engine; the same :class:`Result` as the Python engine.

    Raises:
        RuntimeError: ``exp`` has a part the compiled engine does not run (see
            :func:`unsupported_reason`, which callers check first).
        EngineInputError: A tabulated profile, the initial state or a gain is not finite or
            has the wrong shape (the message names it).
    """
    reason = unsupported_reason(exp)
    if reason is not None:
        raise RuntimeError(f"the compiled engine cannot run this experiment: {reason}")
    module = engine_module()
    assert module is not None
    start = time.perf_counter()
    robot, ctrl, dt = exp.controller_robot, exp.controller, float(exp.dt)
    settings = _settings(exp)
    log = module.simulate(robot_spec(exp.plant.robot), robot_spec(robot), settings)
    sim_wall = time.perf_counter() - start

    K = log.last + 1  # samples 0 … last are kept
    limits = exp.limits
    status, reason = "ok", ""
    t_stop = log.step * dt
    if log.code == _SINGULAR:
        status = "diverged"
        # σ_min as the Python engine computes it (LAPACK's SVD of the same J): near a
        # singularity it is round-off, which two SVD codes round differently.
        q_stop = np.array(log.q_stop)
        jac = robot.task_jacobian(q_stop)
        sigma = float(np.linalg.svd(jac, compute_uv=False)[-1])
        reason = str(SingularConfiguration(t_stop, q_stop, sigma, limits.min_singular_value))
    elif log.code in (_TORQUE_NAN, _TORQUE):
        status = "diverged"
        j = None if log.code == _TORQUE_NAN else log.joint
        reason = torque_reason(t_stop, j, log.value, limits)
    elif log.code in (_STATE_NAN, _SPEED):
        status = "diverged"
        j = None if log.code == _STATE_NAN else log.joint
        reason = speed_reason(t_stop, dt, j, log.value, limits)
    elif log.code == _LIMIT:
        status = "stopped"
        lower, upper = exp.plant.robot.position_limits
        reason = limit_reason(
            t_stop, dt, log.joint, np.array(log.q_stop), lower, upper, exp.plant.robot.joint_names
        )

    # What a stage reports of its run (Dropout.lost): the Python engine's count of the readings
    # lost after the first, over the samples measured (one more than kept after a singular stop).
    measured = K + (1 if log.code == _SINGULAR else 0)
    dropouts = [st for st in _stages(exp.sensor) if _sensor_kinds()[type(st)] == 4]
    for i, stage in enumerate(dropouts):
        stage.lost = int(np.sum(settings.sensor_uniform[i, 1:measured] < stage.probability))
    state_names = list(ctrl.state_norms()) if K > 0 else []
    states_arr = np.array(log.states[:K])
    meta = run_meta(exp)
    meta["engine"] = "compiled"
    wall = exp.plant.wall
    return Result(
        t=np.arange(K) * dt,
        **{key: np.array(getattr(log, key)[:K]) for key in _LOGGED},
        **{key: np.array(getattr(settings, key)[:K]) for key in ("x_d", "dx_d", "f_d")},
        stiffness=np.array(settings.stiffness_sample[:K])
        if wall is not None
        else np.full(K, np.nan),
        states={name: states_arr[:, i].copy() for i, name in enumerate(state_names)},
        controller_seconds=np.array(log.controller_seconds[:K]),
        status=status,
        reason=reason,
        dt=dt,
        controller=ctrl.name,
        task_axes=robot.task_axes,
        push_direction=np.asarray(exp.push_direction, float),
        selection=exp.outer_loop.S,
        sim_wall_s=sim_wall,
        meta=meta,
        tau_applied=np.array(log.tau_applied[:K]) if exp.actuator is not None else None,
        f_friction=np.array(log.f_friction[:K]) if wall is not None and not wall.plain else None,
    )
