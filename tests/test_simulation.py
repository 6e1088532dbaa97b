"""The plant and the fixed-step loop: integrator identity, energy balance, divergence."""

from __future__ import annotations

import numpy as np
import pytest

from impedance_lab.environment import ConstantStiffness, Wall
from impedance_lab.simulation import Plant, rk4_step

from .conftest import CONFIGS


def test_plant_step_is_classic_rk4_to_the_last_bit(paper_robot, rng):
    """Plant.step (RK4 written on q, q̇) equals rk4_step on ẏ = (q̇, q̈) exactly, in and out
    of contact, with 1 and 3 substeps."""
    wall = Wall([0.432, 0, 0], [-1, 0, 0], ConstantStiffness(1e4), 5.0)
    plant = Plant(paper_robot, wall)
    for _ in range(10):
        q = np.array([-np.pi / 2, np.pi / 2]) + rng.normal(0, 0.05, 2)
        y = np.concatenate([q, rng.normal(0, 0.3, 2)])
        tau = rng.normal(0, 20, 2)
        for substeps in (1, 3):
            plant.substeps = substeps
            got = plant.step(0.2, y, tau, 1e-3)
            plant._tau = tau
            expected, h = y, 1e-3 / substeps
            for i in range(substeps):
                expected = rk4_step(plant.derivative, 0.2 + i * h, expected, h)
            np.testing.assert_array_equal(got, expected)


def test_contact_energy_balance(paper_robot):
    """Free arm (τ = 0) falling onto a stiff wall: kinetic + potential + spring energy at the
    end equals the start minus the energy the contact dissipated, to 2e-4 of the energy
    exchanged. The dissipation rate is f_n δ̇ − K δ δ̇ (= B_e δ̇² while the unilateral law does
    not clamp; −K δ δ̇ ≥ 0 while it does, the spring energy the wall does not give back as the
    tool leaves faster than the wall recovers). RK4 at 0.1 ms, trapezoidal integral; the
    force switches on discontinuously at touch-down, which bounds the accuracy."""
    Be, Ke = 20.0, 2e4
    wall = Wall([0.5, 0, 0], [-1, 0, 0], ConstantStiffness(Ke), Be)
    plant = Plant(paper_robot, wall)
    h = 1e-4
    y = np.array([-1.3, 1.2, 1.5, 0.0])

    def energy(y):
        c = plant.contact(0.0, y[:2], y[2:])
        spring = 0.5 * Ke * max(c.penetration, 0.0) ** 2
        return (
            paper_robot.kinetic_energy(y[:2], y[2:]) + paper_robot.potential_energy(y[:2]) + spring
        )

    def dissipation_rate(y):
        c = plant.contact(0.0, y[:2], y[2:])
        if c.penetration <= 0:
            return 0.0
        rate = -float(wall.normal @ c.velocity_tool_in_world)  # δ̇ [m/s]
        return c.normal_force * rate - Ke * c.penetration * rate

    e0, dissipated, touched, exchanged = energy(y), 0.0, False, 0.0
    p_prev = dissipation_rate(y)
    for k in range(5000):
        y = plant.step(k * h, y, np.zeros(2), h)
        p = dissipation_rate(y)
        dissipated += 0.5 * h * (p + p_prev)
        p_prev = p
        c = plant.contact(0.0, y[:2], y[2:])
        touched |= c.penetration > 0
        exchanged = max(exchanged, 0.5 * Ke * max(c.penetration, 0.0) ** 2)
    assert touched and dissipated > 0.01
    assert energy(y) + dissipated == pytest.approx(e0, abs=2e-4 * max(exchanged, dissipated))


def test_torque_bound_stops_the_run_and_keeps_the_log():
    """A torque bound below what the task needs stops at the first sample, naming the joint."""
    from impedance_lab.runner import run_config

    run = run_config(CONFIGS / "paper" / "iac_1ms.yaml", ["simulation.max_torque=1.0"])
    assert run.metrics.status == "diverged"
    assert "max_torque" in run.metrics.reason and "joint" in run.metrics.reason
    assert run.result.steps == 1 and np.all(np.isfinite(run.result.tau))


def test_raise_for_status_carries_the_partial_log():
    """From Python, a diverged Result raises SimulationDiverged with the time, the reason and
    the log up to the stop; an ok Result returns itself."""
    from impedance_lab.exceptions import SimulationDiverged
    from impedance_lab.runner import run_config

    bad = run_config(CONFIGS / "paper" / "dac_4ms.yaml").result
    with pytest.raises(SimulationDiverged, match="max_joint_speed") as info:
        bad.raise_for_status()
    assert info.value.result is bad and info.value.t == pytest.approx(bad.t[-1])
    assert 1 < bad.steps < 751 and np.all(np.isfinite(bad.q))
    ok = run_config(CONFIGS / "paper" / "iac_4ms.yaml").result
    assert ok.raise_for_status() is ok


# ------------------------------------------------------------------ continuous joints (nq ≠ nv)
def _twin_config(tmp_path, kind: str, engine: str, urdf=None):
    """The planar 2-link twin (tests/data/urdf/planar2_<kind>.urdf, or ``urdf``) sliding 0.3 m
    along a wall at x = −0.75 m while pressing 5 N: joint 1 turns through θ₁ = π on the way."""
    from impedance_lab.config import load_config
    from impedance_lab.config.build import build_experiment

    from .conftest import ROOT

    urdf = urdf or ROOT / "tests" / "data" / "urdf" / f"planar2_{kind}.urdf"
    cfg = tmp_path / f"{kind}_{engine}.yaml"
    cfg.write_text(
        f"name: planar2_{kind}\n"
        f"robot: {{urdf: {urdf}, tool_frame: tool_link, task_axes: [x, y], gravity: [0.0, -9.81, 0.0]}}\n"
        "initial_state: {ik: {position: [-0.75, 0.15], seed: [2.94, -1.15]}}\n"
        "environment:\n"
        "  wall: {point: [-0.75, 0.0, 0.0], normal: [1.0, 0.0, 0.0]}\n"
        "  stiffness: {kind: constant, value: 10000.0}\n"
        "  damping: 5.0\n"
        "task:\n  duration: 1.0\n"
        "  position: {kind: cycloidal, start: [-0.75, 0.15], goal: [-0.75, -0.15]}\n"
        "  force: {kind: cycloidal, magnitude: 5.0}\n"
        "impedance: {M_d: [2.5, 2.5], K_d: [250.0, 250.0], B_d: critical}\n"
        "controller: {kind: baseline, Kp: 900.0, Kv: 60.0}\n"
        f"simulation: {{dt: 0.001, engine: {engine}}}\n"
    )
    return build_experiment(load_config(cfg), str(cfg))


@pytest.mark.parametrize("engine", ["python", "compiled"])
def test_a_continuous_joint_moves_as_a_revolute_joint_without_limits(tmp_path, engine):
    """The same arm with continuous joints (q = (cos θ, sin θ), nq = 4) and with revolute
    joints of ±1e6 rad limits (nq = 2) moves alike: θ(t) [rad], θ̇(t) [rad/s] and the tool
    path [m] agree to 1e-12 (τ and f_e to 1e-12 of their scale) over a 1 s closed-loop run in
    which θ₁ passes through π (the logged angle is unwrapped)."""
    cont = _twin_config(tmp_path, "continuous", engine)
    rev = _twin_config(tmp_path, "revolute", engine)
    assert (cont.plant.robot.nq, rev.plant.robot.nq) == (4, 2)
    a, b = cont.run(), rev.run()
    assert a.meta.get("engine", "python") == b.meta.get("engine", "python") == engine
    assert a.status == b.status == "ok", (a.reason, b.reason)
    assert a.q.shape == b.q.shape == (1001, 2)
    assert a.q[:, 0].min() < np.pi < a.q[:, 0].max()  # through the cut of atan2
    for key in ("q", "dq", "x"):
        np.testing.assert_allclose(getattr(a, key), getattr(b, key), rtol=0, atol=1e-12)
    for key in ("tau", "f_e"):
        scale = float(np.abs(getattr(b, key)).max())
        np.testing.assert_allclose(getattr(a, key), getattr(b, key), rtol=0, atol=1e-12 * scale)


def test_the_unit_circle_holds_after_ten_thousand_steps():
    """A free, swinging planar arm with continuous joints (τ = 0, 10⁴ RK4 steps of 1 ms, both
    joints turning): every joint's (cos θ, sin θ) stays on the unit circle to 1e-12."""
    from impedance_lab.robot import RobotModel

    from .conftest import ROOT

    robot = RobotModel.from_urdf(
        ROOT / "tests" / "data" / "urdf" / "planar2_continuous.urdf",
        "tool_link",
        ["x", "y"],
        (0.0, -9.81, 0.0),
    )
    plant = Plant(robot, None)
    y = np.concatenate([robot.configuration([0.3, 0.5]), [4.0, -3.0]])
    turned = np.zeros(2)
    for k in range(10_000):
        y_next = plant.step(k * 1e-3, y, np.zeros(2), 1e-3)
        turned += np.abs(robot.difference(y[:4], y_next[:4]))
        y = y_next
    radius = y[[0, 2]] ** 2 + y[[1, 3]] ** 2
    np.testing.assert_allclose(radius, 1.0, rtol=0, atol=1e-12)
    assert np.all(turned > 2 * np.pi)  # each joint went round at least once


def test_plant_step_on_the_manifold_is_rk4_with_integrate(rng):
    """With continuous joints, Plant.step equals RK4 written with q_i = q ⊕ c·h·v_j and
    q ← q ⊕ h/6 (v₁ + 2v₂ + 2v₃ + v₄) (pin.integrate) to the last bit."""
    import pinocchio as pin

    from impedance_lab.robot import RobotModel

    from .conftest import ROOT

    robot = RobotModel.from_urdf(
        ROOT / "tests" / "data" / "urdf" / "planar2_continuous.urdf",
        "tool_link",
        ["x", "y"],
        (0.0, -9.81, 0.0),
    )
    plant = Plant(robot, Wall([-0.75, 0, 0], [1, 0, 0], ConstantStiffness(1e4), 5.0))
    for _ in range(5):
        q, v = robot.configuration(rng.uniform(-np.pi, np.pi, 2)), rng.normal(0, 1, 2)
        tau, h = rng.normal(0, 5, 2), 1e-3
        plant._tau = tau
        acc, m = plant.acceleration, robot.model
        a1 = acc(0.0, q, v)
        v2 = v + 0.5 * h * a1
        a2 = acc(0.5 * h, pin.integrate(m, q, 0.5 * h * v), v2)
        v3 = v + 0.5 * h * a2
        a3 = acc(0.5 * h, pin.integrate(m, q, 0.5 * h * v2), v3)
        v4 = v + h * a3
        a4 = acc(h, pin.integrate(m, q, h * v3), v4)
        expected = np.concatenate(
            [
                pin.integrate(m, q, (h / 6) * (v + 2 * v2 + 2 * v3 + v4)),
                v + (h / 6) * (a1 + 2 * a2 + 2 * a3 + a4),
            ]
        )
        np.testing.assert_array_equal(plant.step(0.0, np.concatenate([q, v]), tau, h), expected)


def test_joint_limits_skip_continuous_joints(tmp_path):
    """The kinova's limit check binds only its revolute joints 2, 3, 5 (never the (cos, sin)
    of the continuous joints 1, 4, 6), and a run whose continuous joint 1 turns past 2π
    (beyond the URDF's nominal ±6.28 rad) ends ok with joint_limits: stop, on both engines."""
    from impedance_lab.robot import RobotModel

    robot = RobotModel.from_example_robot_data("kinova", "j2s6s200_end_effector", ["x", "y", "z"])
    bounded = robot.bounded_coordinates
    coords = {n: robot.model.joints[robot.model.getJointId(n)].idx_q for n in robot.joint_names}
    assert robot.continuous_joints == [robot.joint_names[i] for i in (0, 3, 5)]
    for name, i in coords.items():
        expected = name not in robot.continuous_joints
        assert bounded[i] == expected, name
        if not expected:
            assert not bounded[i + 1]
    # The planar twin turned by a steady shoulder torque: θ₁ passes 2π, the run is ok.
    for engine in ("python", "compiled"):
        exp = _twin_config(tmp_path, "continuous", engine)
        assert exp.limits.joint_limits
        exp.plant.wall = None  # free motion: the controller's torque alone spins the arm
        exp.controller = _Spin(exp.controller_robot, exp.dt)
        result = exp.run()
        assert result.meta.get("engine", "python") == engine
        assert result.status == "ok", result.reason
        assert result.q[-1, 0] - result.q[0, 0] > 2 * np.pi


def _spin_class():
    from impedance_lab.controllers.controller import Controller

    class Spin(Controller):
        """Gravity compensation, 3 N·m·s/rad towards 12 rad/s on joint 1, joint 2 damped."""

        name = "spin"

        def compute(self, sample, target):
            tau = self.robot.gravity_torque(sample.q)
            tau[0] += 3.0 * (12.0 - sample.dq[0])
            tau[1] -= 5.0 * sample.dq[1]
            return tau

    return Spin


def _Spin(robot, dt):
    return _spin_class()(robot, dt)


def test_a_revolute_joint_after_a_continuous_one_stops_at_its_limit_on_both_engines(tmp_path):
    """Joint 1 continuous (q coordinates 0, 1), joint 2 revolute limited to [−1.16, −1.10]
    rad (coordinate 2): the run stops at joint 2's limit, naming joint2 and q_2 (the angle θ),
    with the same stop, step and reason on both engines."""
    from .conftest import ROOT

    xml = (ROOT / "tests" / "data" / "urdf" / "planar2_continuous.urdf").read_text()
    head, tail = xml.split('<joint name="joint2" type="continuous">')
    tail = tail.replace(
        '<limit effort="1000" velocity="100"/>',
        '<limit lower="-1.16" upper="-1.10" effort="1000" velocity="100"/>',
        1,
    )
    urdf = tmp_path / "mixed.urdf"
    urdf.write_text(head + '<joint name="joint2" type="revolute">' + tail)
    runs = [_twin_config(tmp_path, "mixed", e, urdf).run() for e in ("python", "compiled")]
    assert runs[1].meta["engine"] == "compiled"
    for r in runs:
        assert r.status == "stopped" and r.stop.kind.value == "joint_limit", r.reason
        assert r.stop.joint == 1 and "joint joint2 crossed its" in r.reason and "q_2 = " in r.reason
    assert (runs[0].reason, runs[0].steps) == (runs[1].reason, runs[1].steps)
    assert runs[0].stop.value == pytest.approx(runs[1].stop.value, abs=1e-12)


class _Recorder:
    """A controller (wrapping the built one) that records, at every period, whether each
    array it receives can be written."""

    def __init__(self, inner):
        self.inner, self.writable = inner, []
        self.robot, self.dt, self.name = inner.robot, inner.dt, inner.name

    @staticmethod
    def _arrays(sample, target):
        return [sample.q, sample.dq, sample.x, sample.dx, sample.force, *sample.kinematics,
                *target]  # fmt: skip

    def reset(self, sample, target):
        self.inner.reset(sample, target)

    def compute(self, sample, target):
        self.writable.append([a.flags.writeable for a in self._arrays(sample, target)])
        return self.inner.compute(sample, target)

    def state_norms(self):
        return self.inner.state_norms()

    def info(self):
        return {}

    def to_compiled(self, ctx):
        from impedance_lab.controllers.hosted import hosted

        return hosted(self, ctx)


@pytest.mark.parametrize("engine", ["python", "compiled"])
def test_every_array_a_controller_receives_is_read_only_on_both_engines(engine):
    """On both engines (the compiled one hosting the Python controller), each of the 22
    arrays of the Sample (q, q̇, x, ẋ, force, the 9 of its TaskKinematics) and of the Target
    is read-only at every period, and the run is the same as without the recorder."""
    from impedance_lab.config import build_experiment, load_config
    from impedance_lab.simulation.compiled import engine_module

    if engine == "compiled" and engine_module() is None:
        pytest.skip("the compiled engine is not built")
    path = CONFIGS / "paper" / "dac_1ms.yaml"
    sets = ["task.duration=0.05", "task.position.duration=3.0", "task.force.duration=3.0"]
    sets.append(f"simulation.engine={engine}")
    plain = build_experiment(load_config(path, sets), str(path)).run()
    exp = build_experiment(load_config(path, sets), str(path))
    exp.controller = recorder = _Recorder(exp.controller)
    result = exp.run()
    assert result.meta["engine"] == engine
    assert len(recorder.writable) == 51 and all(len(row) == 22 for row in recorder.writable)
    assert not any(any(row) for row in recorder.writable)
    np.testing.assert_allclose(result.tau, plain.tau, rtol=0, atol=1e-9)


def test_memory_estimate_refuses_only_a_log_that_does_not_fit(monkeypatch):
    """memory_problem is None when the estimated log (samples × bytes per sample, the
    documented formula) fits the memory available, else one phrase with the step count and
    both sizes; the Python engine's estimate is the larger."""
    from impedance_lab.simulation import budget

    per_c = budget.log_bytes_per_sample(2, 2, "compiled")
    per_p = budget.log_bytes_per_sample(2, 2, "python")
    assert per_c == 40 * (3 * 2 + 7 * 2 + 4) + 64 and per_p == 2500 + 40 * 24 > per_c
    assert budget.log_bytes_per_sample(2, 2, "compiled", substeps=10) == per_c + 9 * 64
    monkeypatch.setattr(budget, "available_memory", lambda: 10**9)
    fits = 10**9 // per_c - 2  # steps; steps + 1 samples
    assert budget.memory_problem(fits, 2, 2, "compiled") is None
    text = budget.memory_problem(fits + 2, 2, 2, "compiled")
    assert text is not None and f"{fits + 2:.4g} control periods" in text and "1 GB" in text
    assert budget.memory_problem(fits, 2, 2, "python") is not None
    monkeypatch.setattr(budget, "available_memory", lambda: None)  # nothing readable: allowed
    assert budget.memory_problem(10**15, 2, 2, "python") is None


def test_available_memory_is_below_the_address_space_limit():
    """The memory a process may use is bounded by its RLIMIT_AS (ulimit -v) less what it maps:
    a child process limited to 3 GB reports less than 3 GB."""
    import subprocess
    import sys

    code = (
        "import resource; resource.setrlimit(resource.RLIMIT_AS, (3 * 2**30, 3 * 2**30)); "
        "from impedance_lab.simulation.budget import available_memory; print(available_memory())"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60)
    assert out.returncode == 0, out.stderr
    assert 0 < int(out.stdout) < 3 * 2**30


def _one_config_per_controller_kind() -> list:
    from impedance_lab.config import load_config

    from .make_golden import shipped_configs

    chosen: dict = {}
    for path in shipped_configs(CONFIGS):
        kind = load_config(path).controller.kind
        chosen.setdefault(kind, path)
    # and the redundant arm's null-space branches, and a turning S on a curved surface
    for name in ("panda/dac", "panda/iac", "panda/baseline", "surface/cylinder_iac"):
        chosen[name] = CONFIGS / f"{name}.yaml"
    return sorted(chosen.items())


_KINDS = _one_config_per_controller_kind()


@pytest.mark.parametrize(("kind", "path"), _KINDS, ids=[k for k, _ in _KINDS])
def test_no_builtin_controller_writes_into_its_inputs(kind, path, monkeypatch):
    """Every built-in controller kind (one shipped config each, 20 periods, Python engine) runs
    with read-only inputs as a user's controller does, and gives the very same run as with
    the writable inputs the Python loop gives built-ins (bit for bit): none writes into them."""
    from impedance_lab.config import build_experiment, load_config
    from impedance_lab.simulation import simulator

    def run():
        cfg = load_config(path, ["simulation.engine=python"])
        cfg = load_config(
            path, ["simulation.engine=python", f"task.duration={20 * cfg.simulation.dt!r}"]
        )
        return simulator.simulate(build_experiment(cfg, str(path)))

    plain = run()
    monkeypatch.setattr(simulator, "READ_ONLY_BUILTINS", True)
    frozen = run()
    assert len(plain.t) == len(frozen.t) > 1
    for key in ("q", "dq", "tau", "x", "x_t", "f_e"):
        np.testing.assert_array_equal(getattr(plain, key), getattr(frozen, key), err_msg=key)
