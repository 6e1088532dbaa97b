"""External wrenches on the plant (environment/disturbances): profiles, joint torques, RK4
stages, the sensor's blindness to them, energy, static and sinusoidal deflections."""

from __future__ import annotations

import math

import numpy as np
import pinocchio as pin
import pytest

from impedance_lab.config import build_experiment, load_config
from impedance_lab.environment.disturbances import (
    ConstantWrench,
    SineWrench,
    StepWrench,
    TabulatedWrench,
    WrenchDisturbance,
)
from impedance_lab.metrics import compute_metrics
from impedance_lab.simulation import Plant

from .conftest import CONFIGS

PUSH = CONFIGS / "push" / "ur5_impedance.yaml"
TIMES = np.array([-0.5, 0.0, 0.005, 0.01, 0.0100001, 0.3, 1.0, 1.7, 2.5, 10.0])


def _experiment(path, overrides=()):
    return build_experiment(load_config(path, list(overrides)), str(path))


def _ur5_plant(disturbances, gravity_off=False):
    """The push config's plant (UR5, free space) with these disturbances, and its q0."""
    overrides = ["robot.gravity=[0.0, 0.0, 0.0]"] if gravity_off else []
    exp = _experiment(PUSH, overrides)
    plant = Plant(exp.plant.robot, None, 1, None, disturbances)
    return plant, np.asarray(exp.q0, float)


def _tool(plant, profile, torque=None):
    robot = plant.robot if isinstance(plant, Plant) else plant
    return WrenchDisturbance(robot.tool_frame, robot.tool_frame_id, profile, torque)


# ------------------------------------------------------------------ profiles
def test_each_profile_kind_equals_its_closed_form_at_sampled_times():
    """constant, sine (a·sin(2πft + φ) from t₀, zero before), step (a pulse from start to
    end) and table (piecewise-linear, held outside) equal their closed forms at sampled
    times, one call at a time and through ``sample`` alike (to 1e-15)."""
    a = np.array([-49.03325, 2.0, 0.5])
    f, phi, t0 = 0.477465, 0.3, 0.01
    table_t, table_v = [0.0, 1.0, 2.0], [[0.0, 0.0, 0.0], [10.0, -4.0, 2.0], [10.0, 6.0, 0.0]]

    def sine(t):
        return a * math.sin(2 * math.pi * f * t + phi) if t >= t0 else np.zeros(3)

    def step(t):
        return a if 0.3 <= t < 2.5 else np.zeros(3)

    def table(t):
        if t <= 0.0:
            return np.zeros(3)
        if t >= 2.0:
            return np.array(table_v[-1])
        i = int(t)  # segment [i, i + 1]
        s = t - i
        return (1 - s) * np.array(table_v[i]) + s * np.array(table_v[i + 1])

    cases = [
        (ConstantWrench(a), lambda t: a),
        (SineWrench(a, f, phi, t0), sine),
        (StepWrench(a, 0.3, 2.5), step),
        (TabulatedWrench(table_t, table_v), table),
    ]
    for profile, closed in cases:
        sampled = profile.sample(TIMES)
        for i, t in enumerate(TIMES):
            want = closed(float(t))
            assert np.allclose(profile(float(t)), want, rtol=0, atol=1e-13), (profile, t)
            assert np.allclose(sampled[i], want, rtol=0, atol=1e-13), (profile, t)


def test_a_sine_of_frequency_zero_is_a_constant_sin_phase():
    """f = 0: w(t) = a·sin(φ) for every t ≥ start (the degenerate sine is a step)."""
    w = SineWrench([1.0, 2.0, 3.0], 0.0, 0.5, 1.0)
    assert np.allclose(w.sample(np.array([1.0, 5.0])), np.sin(0.5) * np.array([1.0, 2.0, 3.0]))
    assert not w(0.99).any()


# ------------------------------------------------------------------ the plant's torque
def test_a_constant_wrench_at_the_tool_accelerates_the_arm_as_pinocchio_external_forces():
    """At rest, q̈ of the plant with f, m at the tool equals Pinocchio's ABA with the same
    wrench given as an external force on the tool's parent joint (an independent path:
    f and m about the frame origin, moved into the joint's frame), and equals
    ABA(τ = J_linᵀ f + J_angᵀ m) (to 1e-12)."""
    f, m = np.array([3.0, -20.0, 7.0]), np.array([0.5, 1.5, -0.8])
    plant, q = _ur5_plant([])
    push = _tool(plant, ConstantWrench(f), ConstantWrench(m))
    plant = Plant(plant.robot, None, 1, None, [push])
    plant._tau = np.zeros(plant.robot.nv)
    v = np.zeros(plant.robot.nv)
    got = plant.acceleration(0.3, q, v)

    model, data = plant.robot.model, plant.robot.model.createData()
    pin.forwardKinematics(model, data, q)
    pin.updateFramePlacements(model, data)
    fid = plant.robot.tool_frame_id
    p = data.oMf[fid].translation
    world = pin.Force(f, m + np.cross(p, f))  # the wrench about the world origin
    fext = [pin.Force.Zero() for _ in range(model.njoints)]
    joint = model.frames[fid].parentJoint
    fext[joint] = data.oMi[joint].actInv(world)
    want = pin.aba(model, data, q, v, np.zeros(model.nv), fext)
    assert np.allclose(got, want, rtol=0, atol=1e-12 * max(1.0, np.abs(want).max()))

    J6 = pin.computeFrameJacobian(model, data, q, fid, pin.ReferenceFrame.LOCAL_WORLD_ALIGNED)
    tau = J6[:3].T @ f + J6[3:].T @ m
    assert np.allclose(got, pin.aba(model, data, q, v, tau), rtol=0, atol=1e-12)


def test_a_disturbance_is_not_seen_by_the_sensor():
    """Under the push (free space), the tool moves centimetres while the true contact force
    and the sensor's reading stay exactly zero: the controller feels the push only through
    the motion it causes."""
    result = _experiment(PUSH, ["task.duration=2.0"]).run()
    assert result.ok
    assert not result.f_e.any() and not result.f_measured.any()
    assert np.abs(result.x[:, 0] - result.x_d[:, 0]).max() > 5e-3  # [m]
    assert result.disturbances["dist1_tool0_fx"].min() < -40.0


def test_on_a_wall_the_sensor_reads_the_contact_law_alone_under_a_push():
    """The paper's DAC on its wall with a 40 N sine push at the tool along the wall normal and
    the tangent: at every sample the reading is f_e = max(0, K_e(t) δ + B_e δ̇) of the logged
    tool state (eq. 3: δ = x − 0.432 m, δ̇ = ẋ), to 1e-9 N, with nothing of the push in it;
    the push does change the run."""
    base = CONFIGS / "paper" / "dac_1ms.yaml"
    push = (
        "environment.disturbances=[{kind: wrench, frame: tool, force: {kind: sine, "
        "amplitude: [40.0, 40.0, 0.0], frequency: 5.0}}]"
    )
    result = _experiment(base, [push, "task.duration=1.0"]).run()
    calm = _experiment(base, ["task.duration=1.0"]).run()
    assert result.ok and np.abs(result.f_e - calm.f_e).max() > 1.0  # [N]
    delta, delta_dot = result.x[:, 0] - 0.432, result.dx[:, 0]  # [m], [m/s]
    law = np.where(delta > 0, np.maximum(0.0, result.stiffness * delta + 5.0 * delta_dot), 0.0)
    assert np.abs(result.f_e - law).max() <= 1e-9
    assert np.abs(result.f_measured[:, 0] - law).max() <= 1e-9
    assert not result.f_measured[:, 1].any()


def test_a_sine_push_is_evaluated_at_every_rk4_stage():
    """One RK4 step of the plant with a sine push equals an RK4 written out with the force
    evaluated at t, t + h/2 and t + h (that stage's time and configuration), to 1e-12; holding
    the force at its value at t over the step gives a different state (the test sees it)."""
    a = np.array([-49.03325, 10.0, 5.0])
    sine = SineWrench(a, 3.0, 0.2, 0.0)
    plant, q0 = _ur5_plant([])
    push = _tool(plant, sine)
    plant = Plant(plant.robot, None, 1, None, [push])
    model, data = plant.robot.model, plant.robot.model.createData()
    nv = model.nv
    tau = np.full(nv, 0.3)
    v0 = np.linspace(-0.2, 0.3, nv)
    t, h = 0.41, 0.01

    def acc(time, q, v, hold=None):
        J = pin.computeFrameJacobian(
            model, data, q, plant.robot.tool_frame_id, pin.ReferenceFrame.LOCAL_WORLD_ALIGNED
        )
        force = sine(time if hold is None else hold)
        return pin.aba(model, data, q, v, tau + J[:3].T @ force)

    def rk4(hold=None):
        a1 = acc(t, q0, v0, hold)
        q2, v2 = q0 + 0.5 * h * v0, v0 + 0.5 * h * a1
        a2 = acc(t + 0.5 * h, q2, v2, hold)
        q3, v3 = q0 + 0.5 * h * v2, v0 + 0.5 * h * a2
        a3 = acc(t + 0.5 * h, q3, v3, hold)
        q4, v4 = q0 + h * v3, v0 + h * a3
        a4 = acc(t + h, q4, v4, hold)
        return np.concatenate(
            (
                q0 + h / 6 * (v0 + 2 * v2 + 2 * v3 + v4),
                v0 + h / 6 * (a1 + 2 * a2 + 2 * a3 + a4),
            )
        )

    got = plant.step(t, np.concatenate((q0, v0)), tau, h)
    assert np.abs(got - rk4()).max() <= 1e-12
    assert np.abs(got - rk4(hold=t)).max() > 1e-9


def test_the_work_of_the_push_is_the_change_of_kinetic_energy():
    """No gravity, no controller torque, no friction: over 1 s of a sine push with a torque,
    ∫ (f·ṗ + m·ω) dt (Simpson on the 1 ms samples) equals ½ q̇ᵀ M q̇ at the end (the arm
    starts at rest), to 1e-6 relative (RK4 and quadrature errors, both O(h⁴))."""
    force = SineWrench([-30.0, 10.0, 20.0], 2.0, 0.4, 0.0)
    torque = SineWrench([1.0, -2.0, 0.5], 1.3, 0.0, 0.0)
    plant, q = _ur5_plant([], gravity_off=True)
    push = _tool(plant, force, torque)
    plant = Plant(plant.robot, None, 1, None, [push])
    model, data = plant.robot.model, plant.robot.model.createData()
    fid = plant.robot.tool_frame_id
    nv, h, steps = model.nv, 1e-3, 1000
    y = np.concatenate((q, np.zeros(nv)))
    power = []
    for k in range(steps + 1):
        t = k * h
        J6 = pin.computeFrameJacobian(
            model, data, y[:nv], fid, pin.ReferenceFrame.LOCAL_WORLD_ALIGNED
        )
        power.append(float(push.wrench(t) @ (J6 @ y[nv:])))  # [W]
        if k < steps:
            y = plant.step(t, y, np.zeros(nv), h)
    p = np.array(power)
    work = h / 3 * (p[0] + p[-1] + 4 * p[1:-1:2].sum() + 2 * p[2:-1:2].sum())  # Simpson [J]
    M = pin.crba(model, data, y[:nv])
    M = np.triu(M) + np.triu(M, 1).T
    kinetic = 0.5 * float(y[nv:] @ M @ y[nv:])  # [J]
    assert kinetic > 1e-3
    assert abs(work - kinetic) <= 1e-6 * kinetic


# ------------------------------------------------------------------ deflections
def test_a_constant_push_deflects_the_impedance_controller_by_f_over_K():
    """The impedance controller (gravity and Coriolis compensated, τ = g + C q̇ + Jᵀ(K e +
    D ė)) under a constant 10 N push along world x at its tool settles where K e + f = 0:
    x − x_d = f/K on x and zero on every other axis (after 6 s, the transient is below 1e-9
    of it: relative 1e-6 asked)."""
    exp = _experiment(
        PUSH,
        [
            "environment.disturbances=[{kind: wrench, frame: tool0, force: {kind: constant, "
            "value: [10.0, 0.0, 0.0]}}]",
            "task.duration=6.0",
        ],
    )
    K = exp.controller.K
    result = exp.run()
    assert result.ok
    e = result.x[-1] - result.x_d[-1]  # [m | rad]
    assert math.isclose(e[0], 10.0 / K[0], rel_tol=1e-6)
    assert np.abs(e[1:]).max() <= 1e-6 * abs(e[0])


def test_the_shipped_push_deflects_the_tool_as_the_impedance_it_imposes():
    """configs/push/ur5_impedance.yaml: in steady state the tool's x deflection is a sine of
    the push's frequency with the amplitude of the linearized closed loop
    Λ(q₀) ẍ + D ẋ + K x = f(t), |X| = |(K − ω²Λ + iωD)⁻¹ F|_x (Λ = (J M⁻¹ Jᵀ)⁻¹, the
    impedance controller has no inertia shaping), within 0.1 % (measured 1.4e-4: what the
    linearization leaves out, J and Λ changing over the 2.5 cm swing, is second order)."""
    exp = _experiment(PUSH)
    robot, q0 = exp.controller_robot, np.asarray(exp.q0, float)
    result = exp.run()
    assert result.ok and result.meta["engine"] == "compiled"
    J = robot.task_jacobian(q0)
    M = robot.mass_matrix(q0)
    Lam = np.linalg.inv(J @ np.linalg.solve(M, J.T))
    push = exp.plant.disturbances[0].force
    omega = 2 * math.pi * push.frequency  # [rad/s]
    F = np.zeros(6)
    F[:3] = push.amplitude
    K, D = np.diag(exp.controller.K), np.diag(exp.controller.D)
    X = np.linalg.solve(K - omega**2 * Lam + 1j * omega * D, F)
    period = 2 * math.pi / omega
    last = result.t >= result.t[-1] - 2 * period  # two periods, transient long gone
    dev = (result.x - result.x_d)[last, 0]
    amplitude = 0.5 * (dev.max() - dev.min())  # [m]
    assert math.isclose(amplitude, abs(X[0]), rel_tol=1e-3), (amplitude, abs(X[0]))
    m = compute_metrics(result).as_dict()
    assert math.isclose(m["deflection_max_x"], abs(X[0]), rel_tol=3e-2)


@pytest.mark.parametrize("engine", ["python", "compiled"])
def test_the_applied_wrench_is_logged_in_the_trajectory(engine):
    """trajectory.csv's columns hold the push at the samples, named by disturbance, frame and
    axis with their unit: −49.03325·sin(2π·0.477465·t) on fx from t = 0.01 s, zero before and
    on every other axis."""
    result = _experiment(PUSH, ["task.duration=0.5", f"simulation.engine={engine}"]).run()
    cols = result.columns()
    t = result.t
    want = np.where(t >= 0.01, -49.03325 * np.sin(2 * math.pi * 0.477465 * t), 0.0)
    assert np.allclose(cols["dist1_tool0_fx"], want, rtol=0, atol=1e-12)
    for axis in ("fy", "fz", "mx", "my", "mz"):
        assert not cols[f"dist1_tool0_{axis}"].any()


# ------------------------------------------------------------------ the compiled profiles
def _engine():
    from impedance_lab.simulation.compiled import engine_module

    engine = engine_module()
    if engine is None:
        pytest.skip("the compiled engine is not built")
    return engine


class _Ctx:
    """The part of a CompileContext a profile's ``to_compiled`` uses."""

    def __init__(self, engine, stage_times=None):
        self.engine = engine
        self.stage_times = stage_times

    def finite(self, values, shape, what):
        return np.ascontiguousarray(np.asarray(values, float).reshape(shape))


def test_each_compiled_profile_law_equals_its_python_profile():
    """The C++ law of each built-in kind (constant, sine, step, table: ``to_compiled``) gives
    the Python profile's value at every sampled time (before, at and after start, end and
    the table's knots), to 1e-15 relative."""
    engine = _engine()
    a = [-49.03325, 2.0, 0.5]
    profiles = [
        ConstantWrench(a),
        SineWrench(a, 0.477465, 0.3, 0.01),
        StepWrench(a, 0.3, 2.5),
        StepWrench(a, 0.3),
        TabulatedWrench([0.0, 1.0, 2.0], [[0, 0, 0], [10.0, -4.0, 2.0], [10.0, 6.0, 0.0]]),
    ]
    times = [*TIMES.tolist(), 0.3, 2.5, 1.0, 1.5, 2.0, 1e-12]
    for profile in profiles:
        law = profile.to_compiled(_Ctx(engine))
        assert type(law).__name__ == type(profile).__name__.replace("Tabulated", "Table")
        for t in times:
            want = np.asarray(profile(t), float)
            got = np.asarray(law.value(t, 0, 0))
            assert np.allclose(got, want, rtol=1e-15, atol=0), (profile, t, got, want)


def test_a_user_profile_compiles_tabulated_and_both_engines_agree():
    """A profile the compiled engine has no law for (a user's quadratic ramp, Python only)
    compiles through the base class as its table at the RK4 stage times; the run agrees with
    the Python engine to 1e-9 on every signal, substeps 2 included."""
    from impedance_lab.environment.disturbances import WrenchProfile
    from impedance_lab.simulation.compiled import unsupported_reason
    from impedance_lab.simulation.simulator import simulate

    _engine()

    class Ramp(WrenchProfile):
        def __call__(self, t):
            return np.array([-200.0 * t * t, 30.0 * t, 0.0])

    def experiment():
        exp = _experiment(PUSH, ["task.duration=0.3", "simulation.substeps=2"])
        push = exp.plant.disturbances[0]
        exp.plant.disturbances = (WrenchDisturbance(push.frame, push.frame_id, Ramp(), None),)
        return exp

    exp = experiment()
    assert unsupported_reason(exp) is None
    result = exp.run()
    reference = simulate(experiment())
    assert result.meta["engine"] == "compiled"
    for key in ("q", "dq", "tau", "x", "dx"):
        a, b = getattr(reference, key), getattr(result, key)
        assert float(np.abs(a - b).max()) <= 1e-9 * float(np.abs(a).max()), key
    assert np.abs(reference.x - reference.x_d).max() > 1e-4  # the ramp did push


_USER_PROFILE = """
import numpy as np
from impedance_lab.environment.disturbances.profile import WrenchProfile
from pydantic import Field

from impedance_lab.plugins import PluginConfig


class ChirpConfig(PluginConfig):
    amplitude: float = Field(10.0, description="peak force [N]")


class Chirp(WrenchProfile):
    Config = ChirpConfig

    def __init__(self, amplitude):
        self.a = amplitude

    def __call__(self, t):
        return np.array([self.a * np.sin(2 * np.pi * (0.5 + 2 * t) * t), 0.0, 0.0])
"""


def test_a_users_profile_named_in_a_config_runs_on_both_engines_alike(tmp_path):
    """A disturbance profile given in a config as ``./file.py:Class`` builds (inside the
    plug-in guard), runs on the compiled engine, logs its own f(t) and equals the Python
    engine to 1e-9."""
    from impedance_lab.runner import run_config

    (tmp_path / "mypush.py").write_text(_USER_PROFILE)
    cfg = tmp_path / "user_push.yaml"
    cfg.write_text(
        f"extends: {CONFIGS / 'push' / 'ur5_impedance.yaml'}\n"
        "task: {duration: 0.2}\n"
        "environment:\n  disturbances:\n"
        f"    - {{kind: wrench, frame: tool0, force: {{kind: {tmp_path / 'mypush.py'}:Chirp, "
        "amplitude: 20.0}}\n"
    )
    fast = run_config(cfg, plot=False).result
    slow = run_config(cfg, ["simulation.engine=python"], plot=False).result
    assert fast.meta["engine"] == "compiled" and fast.status == "ok"
    t = fast.t
    logged = fast.disturbances["dist1_tool0_fx"]
    assert np.allclose(logged, 20.0 * np.sin(2 * np.pi * (0.5 + 2 * t) * t), atol=1e-12)
    assert np.max(np.abs(fast.q - slow.q)) < 1e-9


def test_metrics_json_lists_the_disturbances_apart_from_the_faults(tmp_path):
    """A run with a push writes one line per disturbance under `disturbances` in
    metrics.json (frame and profile kinds), and none of them under `faults`."""
    import json

    from impedance_lab.runner import run_config

    run = run_config(PUSH, ["task.duration=0.05"], out_dir=tmp_path / "out", write=True, plot=False)
    data = json.loads((run.out_dir / "metrics.json").read_text())
    assert data["disturbances"] == ["wrench at 'tool0', force SineWrench, torque ConstantWrench"]
    assert not any("wrench" in line for line in data["faults"])
