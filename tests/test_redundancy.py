"""Redundant arms: projector properties, null-space motion, posture, joint limits, the Panda."""

from __future__ import annotations

import numpy as np
import pytest

from impedance_lab.robot import BaseParameterization, RobotModel
from impedance_lab.robot.redundancy import dynamically_consistent, moore_penrose
from impedance_lab.runner import run_config

from .conftest import CONFIGS, ROOT

SIX = ("x", "y", "z", "rx", "ry", "rz")
FINGERS = ["panda_finger_joint1", "panda_finger_joint2"]
READY = np.array([0, -np.pi / 4, 0, -3 * np.pi / 4, 0, np.pi / 2, np.pi / 4])


@pytest.fixture(scope="module")
def panda():
    robot = RobotModel.from_example_robot_data("panda", "panda_hand_tcp", SIX, (0, 0, -9.81))
    return robot.with_locked_joints(FINGERS, [0.02, 0.02])


@pytest.fixture(scope="module")
def planar3_xy():
    return RobotModel.from_urdf(ROOT / "urdf" / "planar3.urdf", "tool", ("x", "y"), (0, -9.81, 0))


def _states(robot, rng, count=10):
    for _ in range(count):
        q = rng.uniform(-1.2, 1.2, robot.nv) + (READY if robot.nv == 7 else 0.0)
        yield q, rng.normal(0, 0.8, robot.nv)


@pytest.mark.parametrize("name", ["panda", "planar3_xy"])
def test_projector_properties(name, panda, planar3_xy, rng):
    """On seeded random states: J N = 0, N² = N, J M⁻¹ Nᵀ = 0 (dynamic consistency) and
    J J⁺ᴹ = I; the Moore–Penrose projector is symmetric, idempotent and J N = 0."""
    robot = {"panda": panda, "planar3_xy": planar3_xy}[name]
    n = robot.n_task
    for q, dq in _states(robot, rng):
        J = robot.kinematics(q, dq).jacobian
        M = robot.mass_matrix(q)
        P = dynamically_consistent(J, M)
        np.testing.assert_allclose(J @ P.null, 0, atol=1e-10)
        np.testing.assert_allclose(P.null @ P.null, P.null, atol=1e-10)
        np.testing.assert_allclose(J @ np.linalg.solve(M, P.null.T), 0, atol=1e-10)
        np.testing.assert_allclose(J @ P.inverse, np.eye(n), atol=1e-10)
        mp = moore_penrose(J)
        np.testing.assert_allclose(J @ mp.null, 0, atol=1e-10)
        np.testing.assert_allclose(mp.null, mp.null.T, atol=1e-12)
        np.testing.assert_allclose(mp.null @ mp.null, mp.null, atol=1e-10)


def test_projector_derivatives_are_finite_differences(panda, rng):
    """d(J⁺ᴹ)/dt and dN/dt (from J̇ and Ṁ = C + Cᵀ) equal central differences along q̇."""
    h = 1e-6
    for q, dq in _states(panda, rng, 5):

        def proj(qq, dq=dq):
            return dynamically_consistent(panda.kinematics(qq, dq).jacobian, panda.mass_matrix(qq))

        C = panda.coriolis_matrix(q, dq)
        kin = panda.kinematics(q, dq)
        P = dynamically_consistent(kin.jacobian, panda.mass_matrix(q), kin.jacobian_dot, C + C.T)
        plus, minus = proj(q + h * dq), proj(q - h * dq)
        np.testing.assert_allclose(
            P.inverse_dot, (plus.inverse - minus.inverse) / (2 * h), atol=1e-6
        )
        np.testing.assert_allclose(P.null_dot, (plus.null - minus.null) / (2 * h), atol=1e-6)


def test_null_space_torque_does_not_move_the_tool(panda, rng):
    """At rest with gravity compensated, a torque Nᵀ τ_d (dynamically consistent N of the true
    model) gives the tool no acceleration, ẍ = J M⁻¹ Nᵀ τ_d = 0, while the joints accelerate."""
    for q, _ in _states(panda, rng, 5):
        zero = np.zeros(panda.nv)
        J = panda.kinematics(q, zero).jacobian
        N = dynamically_consistent(J, panda.mass_matrix(q)).null
        tau = panda.gravity_torque(q) + N.T @ rng.normal(0, 5, panda.nv)
        ddq = panda.forward_dynamics(q, zero, tau)
        assert np.linalg.norm(ddq) > 1e-3
        np.testing.assert_allclose(J @ ddq, 0, atol=1e-9)


def test_posture_converges_when_the_task_is_at_rest():
    """Planar 3R with a 2-D task held still (no force): a posture target off the initial
    joints is reached within the null space: the posture force that the null space can act on,
    Nᵀ(q₀ − q) (N dynamically consistent, so N M⁻¹ τ₀ = M⁻¹ Nᵀ τ₀ vanishes with it), shrinks
    100×, while the tool stays put (within 0.1 mm)."""
    q0 = [-1.5345098363898584, 1.8234765819755079, -0.288966745587516]
    target = [q0[0] + 0.15, q0[1] - 0.3, q0[2] + 0.15]
    run = run_config(
        CONFIGS / "planar3" / "position_only_iac.yaml",
        [
            "controller={kind: baseline}",
            "task.position={kind: constant, position: [0.6, -0.3]}",
            "task.force={kind: constant, value: 0.0}",
            f"task.null_space={{posture: {target}, stiffness: 20.0, damping: 5.0}}",
            "task.duration=4.0",
        ],
    )
    res = run.result
    robot = RobotModel.from_urdf(ROOT / "urdf" / "planar3.urdf", "tool", ("x", "y"), (0, -9.81, 0))

    def null_error(q):
        J = robot.kinematics(q, np.zeros(3)).jacobian
        N = dynamically_consistent(J, robot.mass_matrix(q)).null
        return np.linalg.norm(N.T @ (np.array(target) - q))

    assert run.metrics.status == "ok"
    assert null_error(res.q[-1]) < 0.01 * null_error(res.q[0])
    assert np.abs(res.x - res.x[0]).max() < 1e-4


@pytest.mark.parametrize(
    ("config", "max_y_mm", "max_f"),
    [
        ("panda/baseline", 0.05, 0.3),
        ("panda/iac", 0.2, 1.0),
        ("planar3/position_only_iac", 0.2, 0.3),
    ],
)
def test_redundant_configs_reach_ok(config, max_y_mm, max_f):
    """The shipped Panda (1-D null space) and position-only planar 3R configs end ok, with
    their tool errors small."""
    m = run_config(CONFIGS / f"{config}.yaml").metrics
    assert m.status == "ok" and m.max_abs_position_error_mm < max_y_mm
    assert m.max_abs_force_error < max_f


def test_panda_base_parameter_rank_is_stable(panda):
    """The Panda's base-parameter identification gives the same rank for two seeds."""
    a, b = BaseParameterization(panda, seed=0), BaseParameterization(panda, seed=1)
    assert a.size == b.size and 0 < a.size < panda.n_standard_parameters


def test_joint_limit_stops_the_run_naming_the_joint(tmp_path):
    """A URDF limit the motion crosses stops the run (status stopped) with the joint, t and q
    in the reason; simulation.joint_limits: ignore lets it pass."""
    text = (ROOT / "urdf" / "planar3.urdf").read_text()
    tight = text.replace(
        '<limit lower="-3.14159265" upper="3.14159265"', '<limit lower="-1.6" upper="-1.45"', 1
    )
    urdf = tmp_path / "planar3_tight.urdf"
    urdf.write_text(tight)
    config = CONFIGS / "planar3" / "position_only_iac.yaml"
    stopped = run_config(config, [f"robot.urdf={urdf}"]).metrics
    assert stopped.status == "stopped" and "crossed its" in stopped.reason
    assert "joint1" in stopped.reason and "t = " in stopped.reason and "q = [" in stopped.reason
    free = run_config(config, [f"robot.urdf={urdf}", "simulation.joint_limits=ignore"]).metrics
    assert free.status == "ok"


def test_damped_least_squares_is_bounded_near_a_singularity(planar3_xy):
    """Damped least squares: the singular values of J⁺ = Jᵀ(J Jᵀ + λ² I)⁻¹ are σ/(σ² + λ²),
    never above 1/(2λ), even at a singular (stretched) configuration where J⁺ without damping
    blows up."""
    lam = 0.02
    for q in ([0.0, 0.0, 0.0], [0.3, 1e-4, -1e-4], [1.0, 0.5, 0.2]):
        J = planar3_xy.kinematics(np.array(q), np.zeros(3)).jacobian
        sigma = np.linalg.svd(J, compute_uv=False)
        damped = np.linalg.svd(moore_penrose(J, lam).inverse, compute_uv=False)
        np.testing.assert_allclose(np.sort(damped), np.sort(sigma / (sigma**2 + lam**2)), rtol=1e-9)
        assert damped.max() <= 1 / (2 * lam) + 1e-12


def test_damped_mode_is_not_stopped_by_the_singularity_check():
    """Pressing near full reach stops the default run at the singularity check; with
    simulation.singularity: damped the run is not stopped there and gets further."""
    overrides = [
        "environment.wall.point=[0.855, 0, 0]",
        "initial_state={ik: {position: [0.855, -0.1]}}",
        "task.position.start=[0.855, -0.1]",
        "task.position.goal=[0.855, 0.1]",
        "controller={kind: baseline}",
    ]
    stop = run_config(CONFIGS / "paper" / "iac_1ms.yaml", overrides).metrics
    damped = run_config(
        CONFIGS / "paper" / "iac_1ms.yaml",
        [*overrides, "simulation.singularity=damped", "simulation.singularity_damping=0.02"],
    ).metrics
    assert "near-singular" in stop.reason and "near-singular" not in damped.reason
    assert damped.t_end > stop.t_end
