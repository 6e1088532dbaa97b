"""Any robot from URDF: generic task spaces, base parameters, shipped robot configs."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from impedance_lab.config import build_experiment, load_config
from impedance_lab.robot import BaseParameterization, PaperParameterization, RobotModel
from impedance_lab.runner import run_config

from .conftest import CONFIGS, ROOT

PLANAR3 = ROOT / "urdf" / "planar3.urdf"
L3 = (0.4, 0.35, 0.25)
SIX = ("x", "y", "z", "rx", "ry", "rz")


@pytest.fixture(scope="module")
def planar3():
    return RobotModel.from_urdf(PLANAR3, "tool", ("x", "y", "rz"), (0.0, -9.81, 0.0))


@pytest.fixture(scope="module")
def ur5():
    robot = RobotModel.from_example_robot_data("ur5", "tool0", SIX, (0.0, 0.0, -9.81))
    robot.set_rotation_reference(pin.exp3(np.array([0.3, -2.0, 0.5])))
    return robot


def _planar3_closed_form(q):
    a = np.cumsum(q)
    x = sum(l * np.cos(t) for l, t in zip(L3, a, strict=True))
    y = sum(l * np.sin(t) for l, t in zip(L3, a, strict=True))
    J = np.zeros((3, 3))
    for j in range(3):
        J[0, j] = -sum(L3[i] * np.sin(a[i]) for i in range(j, 3))
        J[1, j] = sum(L3[i] * np.cos(a[i]) for i in range(j, 3))
        J[2, j] = 1.0
    return np.array([x, y, a[-1]]), J


def test_planar3_kinematics_match_closed_form(planar3, rng):
    """x = Σ lᵢ cos(q₁+…+qᵢ), y = Σ lᵢ sin(…), θ_z = q₁+q₂+q₃ and J, to 1e-9 (|θ| < π)."""
    for _ in range(30):
        q = rng.uniform(-1.0, 1.0, 3)
        x, J = _planar3_closed_form(q)
        kin = planar3.kinematics(q, np.zeros(3))
        np.testing.assert_allclose(kin.position, x, atol=1e-9)
        np.testing.assert_allclose(kin.jacobian, J, atol=1e-9)


@pytest.mark.parametrize("name", ["planar3", "ur5"])
def test_task_jacobian_and_derivative_are_finite_differences(name, planar3, ur5, rng):
    """ẋ = J q̇ and J̇ = dJ/dt along q̇ (central differences, h = 1e-6) for orientation tasks,
    including the UR5's 6-D task far from its reference orientation (|φ| up to ~3 rad)."""
    robot = {"planar3": planar3, "ur5": ur5}[name]
    h = 1e-6
    for _ in range(10):
        q = rng.uniform(-2.0, 2.0, robot.nq)
        dq = rng.normal(0, 1, robot.nv)
        k, kp, km = (robot.kinematics(q + s * h * dq, dq) for s in (0, 1, -1))
        np.testing.assert_allclose((kp.position - km.position) / (2 * h), k.velocity, atol=1e-7)
        np.testing.assert_allclose((kp.jacobian - km.jacobian) / (2 * h), k.jacobian_dot, atol=1e-6)


def test_orientation_error_is_geodesic(ur5, rng):
    """For full 3-D orientation, a ⊖ b vanishes only for equal rotations, is a − b to first
    order, and its rotation angle is the geodesic distance between the two orientations."""
    for _ in range(20):
        b = np.concatenate([rng.normal(0, 0.3, 3), rng.normal(0, 0.8, 3)])
        small = np.concatenate([np.zeros(3), 1e-6 * rng.normal(size=3)])
        np.testing.assert_allclose(ur5.task_difference(b + small, b), small, atol=1e-10)
        a = np.concatenate([b[:3], rng.normal(0, 0.8, 3)])
        e = ur5.task_difference(a, b)
        from impedance_lab.robot.model import _jl_inv

        w = np.linalg.solve(_jl_inv(b[3:]), e[3:])  # back to a world rotation vector
        Ra, Rb = pin.exp3(a[3:]), pin.exp3(b[3:])
        np.testing.assert_allclose(pin.exp3(w) @ Rb, Ra, atol=1e-9)
        assert np.linalg.norm(w) == pytest.approx(np.linalg.norm(pin.log3(Ra @ Rb.T)))
    np.testing.assert_allclose(ur5.task_difference(b, b), 0.0, atol=1e-12)


@pytest.mark.parametrize("robot_name", ["planar3", "ur5", "double_pendulum"])
def test_base_regressor_reproduces_rnea_exactly(robot_name, planar3, ur5, rng):
    """Y_b(q, q̇, q̈) p_b = RNEA(q, q̇, q̈) to 1e-9 relative on random states not used for the
    identification, and the Slotine–Li base regressor gives M q̈_r + C q̇_r + g."""
    robot = {
        "planar3": planar3,
        "ur5": ur5,
        "double_pendulum": RobotModel.from_example_robot_data(
            "double_pendulum_simple", "link3", ("y", "z")
        ),
    }[robot_name]
    B = BaseParameterization(robot, seed=7)
    pb = B.true_parameters()
    for _ in range(20):
        q = rng.uniform(-3, 3, robot.nq)
        dq, ddq, dqr = rng.normal(0, 2, (3, robot.nv))
        tau = robot.rnea(q, dq, ddq)
        np.testing.assert_allclose(
            B.torque_regressor(q, dq, ddq) @ pb, tau, rtol=1e-9, atol=1e-9 * np.abs(tau).max()
        )
        sl = (
            robot.mass_matrix(q) @ ddq
            + robot.coriolis_matrix(q, dq) @ dqr
            + robot.gravity_torque(q)
        )
        np.testing.assert_allclose(B.regressor(q, dq, dqr, ddq) @ pb, sl, rtol=1e-9, atol=1e-8)


def test_base_parameter_counts():
    """Ranks of the stacked regressor: the double pendulum (two parallel axes, gravity in its
    plane) has 6, like the planar 2R arm; the UR5 keeps the same rank for two independent
    random stacks (rank is a property of the robot, not the samples) and loses at least the 9
    parameters that the first, vertical, joint cannot see."""
    dp = RobotModel.from_example_robot_data("double_pendulum_simple", "link3", ("y", "z"))
    assert BaseParameterization(dp).rank == 6
    ur5 = RobotModel.from_example_robot_data("ur5", "tool0", SIX)
    r1, r2 = BaseParameterization(ur5, seed=1).rank, BaseParameterization(ur5, seed=2).rank
    assert r1 == r2 <= 60 - 9


SHIPPED = [
    ("planar3/dac", 30.0),
    ("planar3/iac", 30.0),
    ("planar3/baseline", 30.0),
    ("double_pendulum/dac", 2.0),
    ("double_pendulum/iac", 2.0),
    ("double_pendulum/baseline", 2.0),
    ("ur5/dac", 20.0),
    ("ur5/iac", 20.0),
    ("ur5/baseline", 20.0),
    ("paper/payload_iac_1ms", 50.0),
    ("paper/payload_dac_1ms", 50.0),
    ("paper/payload_baseline_1ms", 50.0),
]


@pytest.mark.parametrize(("config", "force"), SHIPPED)
def test_shipped_robot_configs_run_with_bounded_errors(config, force):
    """Every shipped robot config runs to status ok, tangent error < 2.5 mm, force error
    < 10 % of the target force, orientation error RMS < 0.01 rad."""
    m = run_config(CONFIGS / f"{config}.yaml").metrics
    assert m.status == "ok", m.reason
    assert m.max_abs_position_error_mm < 2.5
    assert m.max_abs_force_error < 0.1 * force
    assert np.sqrt(m.sse_orientation / m.steps) < 0.01


def test_payload_iac_keeps_paper_bounds_and_beats_the_wrong_model_baseline():
    """With 2 kg at the tool that the controller does not know, the IAC stays within the
    paper's 0.3 mm and 0.6 N, while the exact-model baseline that believes the bare arm errs
    more than 4× as much in position; the IAC's gravity estimates p̂₄, p̂₅ close at least half
    of their initial gap to the loaded plant's values within the 3 s run."""
    iac = run_config(CONFIGS / "paper" / "payload_iac_1ms.yaml")
    base = run_config(CONFIGS / "paper" / "payload_baseline_1ms.yaml")
    assert iac.metrics.max_abs_position_error_mm < 0.3
    assert iac.metrics.max_abs_force_error < 0.6
    assert base.metrics.max_abs_position_error_mm > 4 * iac.metrics.max_abs_position_error_mm
    exp = build_experiment(load_config(CONFIGS / "paper" / "payload_iac_1ms.yaml"))
    p_plant = PaperParameterization(exp.plant.robot).true_parameters()
    p0 = np.array([3.0, 1.6, 0.4, 70.0, 12.0])
    p_end = np.array([iac.result.states[f"p_hat_{i}"][-1] for i in range(1, 6)])
    assert np.all(np.abs(p_end[3:] - p_plant[3:]) < 0.5 * np.abs(p0[3:] - p_plant[3:]))


def test_controller_urdf_is_a_separate_key(tmp_path):
    """robot.controller_urdf makes the controller believe another URDF than the plant's."""
    heavy = tmp_path / "heavy.urdf"
    heavy.write_text(
        (ROOT / "urdf" / "puma560_planar.urdf")
        .read_text()
        .replace('value="11.36"', 'value="13.36"')
    )
    exp = build_experiment(
        load_config(CONFIGS / "paper" / "iac_1ms.yaml", [f"robot.controller_urdf={heavy}"])
    )
    p_plant = PaperParameterization(exp.plant.robot).true_parameters()
    p_ctrl = PaperParameterization(exp.controller_robot).true_parameters()
    assert p_ctrl[4] == pytest.approx(p_plant[4] * 13.36 / 11.36)


def test_near_singular_arm_stops_with_time_and_joints():
    """Pressing on a wall near full reach stretches the arm: the run stops with status
    diverged and a message giving t and q, keeping the log up to that sample."""
    run = run_config(
        CONFIGS / "paper" / "iac_1ms.yaml",
        [
            "environment.wall.point=[0.855, 0, 0]",
            "initial_state={ik: {position: [0.855, -0.1]}}",
            "task.position.start=[0.855, -0.1]",
            "task.position.goal=[0.855, 0.1]",
        ],
    )
    assert run.metrics.status == "diverged"
    assert (
        "near-singular" in run.metrics.reason
        and "q = [" in run.metrics.reason
        and "t = " in run.metrics.reason
    )
    assert 0.5 < run.metrics.t_end < 3.0
    assert np.all(np.isfinite(run.result.q))
