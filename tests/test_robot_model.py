"""RobotModel against the closed-form 2-link formulas and the structural properties of eq. 1."""

from __future__ import annotations

import numpy as np
import pytest

from impedance_lab.exceptions import (
    FrameNotFound,
    ImpedanceLabError,
    ShapeError,
    TaskSpaceError,
    URDFError,
)
from impedance_lab.robot import RobotModel
from impedance_lab.simulation.integrators import rk4_step

from .conftest import PAPER_URDF

N_RANDOM = 25


def random_states(rng, n=N_RANDOM):
    for _ in range(n):
        yield rng.uniform(-np.pi, np.pi, 2), rng.normal(0, 2, 2), rng.normal(0, 5, 2)


def test_forward_kinematics_matches_closed_form(paper_robot, two_link, rng):
    """The tool position equals l1(c1, s1) + l2(c12, s12) to 1e-9 m."""
    for q, _, _ in random_states(rng):
        np.testing.assert_allclose(paper_robot.task_position(q), two_link.fk(q), atol=1e-9)


def test_jacobian_and_its_derivative_match_closed_form(paper_robot, two_link, rng):
    """J(q), J̇(q, q̇) and J̇q̇ equal the closed forms to 1e-9."""
    for q, dq, _ in random_states(rng):
        kin = paper_robot.kinematics(q, dq)
        np.testing.assert_allclose(kin.jacobian, two_link.jacobian(q), atol=1e-9)
        np.testing.assert_allclose(kin.jacobian_dot, two_link.jacobian_dot(q, dq), atol=1e-9)
        np.testing.assert_allclose(
            kin.jacobian_dot_times_dq, two_link.jacobian_dot(q, dq) @ dq, atol=1e-9
        )
        np.testing.assert_allclose(kin.velocity, two_link.jacobian(q) @ dq, atol=1e-9)


def test_jacobian_is_finite_difference_of_kinematics(paper_robot, rng):
    """Each column of J is the central difference of x(q) along that joint (h = 1e-6)."""
    h = 1e-6
    for q, _, _ in random_states(rng, 10):
        J = paper_robot.task_jacobian(q)
        for j in range(2):
            e = np.zeros(2)
            e[j] = h
            fd = (paper_robot.task_position(q + e) - paper_robot.task_position(q - e)) / (2 * h)
            np.testing.assert_allclose(J[:, j], fd, atol=1e-8)


def test_mass_matrix_matches_closed_form_and_is_spd(paper_robot, two_link, rng):
    """M(q) equals Spong's M to 1e-6 relative, and is symmetric positive definite."""
    for q, _, _ in random_states(rng):
        M = paper_robot.mass_matrix(q)
        np.testing.assert_allclose(M, two_link.mass(q), rtol=1e-6, atol=1e-12)
        np.testing.assert_array_equal(M, M.T)
        assert np.linalg.eigvalsh(M).min() > 0


def test_coriolis_matches_christoffel_closed_form(paper_robot, two_link, rng):
    """C(q, q̇) equals the Christoffel-symbol closed form to 1e-6 relative."""
    for q, dq, _ in random_states(rng):
        np.testing.assert_allclose(
            paper_robot.coriolis_matrix(q, dq), two_link.coriolis(q, dq), rtol=1e-6, atol=1e-10
        )


def test_coriolis_is_polarization_of_rnea(paper_robot, rng):
    """C(q, v) w = ¼[c(v + w) − c(v − w)] with c(u) = RNEA(q, u, 0) − g(q): the Christoffel form."""
    for q, v, w in random_states(rng):
        g = paper_robot.gravity_torque(q)
        cp = paper_robot.rnea(q, v + w, np.zeros(2)) - g
        cm = paper_robot.rnea(q, v - w, np.zeros(2)) - g
        np.testing.assert_allclose(
            paper_robot.coriolis_matrix(q, v) @ w, 0.25 * (cp - cm), atol=1e-9
        )


def test_mdot_minus_2c_is_skew_symmetric(paper_robot, rng):
    """N = Ṁ − 2C is skew-symmetric (Ṁ by central differences along q̇): |N + Nᵀ| < 1e-6."""
    h = 1e-6
    for q, dq, _ in random_states(rng):
        Mdot = (paper_robot.mass_matrix(q + h * dq) - paper_robot.mass_matrix(q - h * dq)) / (2 * h)
        N = Mdot - 2 * paper_robot.coriolis_matrix(q, dq)
        np.testing.assert_allclose(N + N.T, 0.0, atol=1e-6)


def test_gravity_matches_closed_form(paper_robot, two_link, rng):
    """g(q) equals the closed form to 1e-6 relative."""
    for q, _, _ in random_states(rng):
        np.testing.assert_allclose(
            paper_robot.gravity_torque(q), two_link.gravity(q), rtol=1e-6, atol=1e-9
        )


def test_rnea_and_aba_are_inverse(paper_robot, two_link, rng):
    """ABA(q, q̇, RNEA(q, q̇, q̈)) = q̈, and RNEA equals M q̈ + C q̇ + g in closed form."""
    for q, dq, ddq in random_states(rng):
        tau = paper_robot.rnea(q, dq, ddq)
        closed = two_link.mass(q) @ ddq + two_link.coriolis(q, dq) @ dq + two_link.gravity(q)
        np.testing.assert_allclose(tau, closed, rtol=1e-6, atol=1e-9)
        np.testing.assert_allclose(paper_robot.forward_dynamics(q, dq, tau), ddq, atol=1e-9)


def test_forward_dynamics_with_tool_force_is_eq1(paper_robot, two_link, rng):
    """With a tool force f_e on the environment, M q̈ + C q̇ + g = τ − Jᵀ f_e (eq. 1)."""
    for q, dq, _ in random_states(rng):
        tau = rng.normal(0, 20, 2)
        f = np.array([rng.normal(0, 50), rng.normal(0, 50), 0.0])
        ddq = paper_robot.forward_dynamics(q, dq, tau, f)
        rhs = tau - two_link.jacobian(q).T @ f[:2]
        lhs = two_link.mass(q) @ ddq + two_link.coriolis(q, dq) @ dq + two_link.gravity(q)
        np.testing.assert_allclose(lhs, rhs, rtol=1e-6, atol=1e-8)


def test_torque_regressor_reproduces_rnea(paper_robot, rng):
    """Y(q, q̇, q̈) π = RNEA(q, q̇, q̈) with π the URDF's standard parameters."""
    pi = paper_robot.standard_parameters()
    for q, dq, ddq in random_states(rng):
        np.testing.assert_allclose(
            paper_robot.torque_regressor(q, dq, ddq) @ pi, paper_robot.rnea(q, dq, ddq), atol=1e-9
        )


def test_slotine_li_regressor_with_equal_velocities_is_rnea(paper_robot, rng):
    """Y_SL(q, q̇, q̇, q̈) π = RNEA(q, q̇, q̈): the Slotine–Li regressor reduces to the torque one."""
    pi = paper_robot.standard_parameters()
    for q, dq, ddq in random_states(rng):
        np.testing.assert_allclose(
            paper_robot.slotine_li_regressor(q, dq, dq, ddq) @ pi,
            paper_robot.rnea(q, dq, ddq),
            atol=1e-9,
        )


def test_slotine_li_regressor_is_m_c_g(paper_robot, two_link, rng):
    """Y_SL(q, q̇, q̇_r, q̈_r) π = M q̈_r + C(q, q̇) q̇_r + g for independent q̇ and q̇_r."""
    pi = paper_robot.standard_parameters()
    for q, dq, ddqr in random_states(rng):
        dqr = rng.normal(0, 2, 2)
        expected = two_link.mass(q) @ ddqr + two_link.coriolis(q, dq) @ dqr + two_link.gravity(q)
        np.testing.assert_allclose(
            paper_robot.slotine_li_regressor(q, dq, dqr, ddqr) @ pi, expected, rtol=1e-6, atol=1e-9
        )


def test_rk4_conserves_energy_of_free_undamped_arm(paper_robot):
    """With τ = 0 and no contact, RK4 at h = 1 ms keeps the total energy within 1e-6 J over 2 s.

    The arm starts 1 rad from hanging with 1 rad/s per joint (E ≈ 100 J scale): RK4's global
    error O(h⁴) makes the drift far below the 1e-6 J bound; h = 20 ms breaks it (drift > 1e-6).
    """

    def f(_t, y):
        return np.concatenate([y[2:], paper_robot.forward_dynamics(y[:2], y[2:], np.zeros(2))])

    def energy(y):
        return paper_robot.kinetic_energy(y[:2], y[2:]) + paper_robot.potential_energy(y[:2])

    def drift(h):
        y = np.array([-np.pi / 2 + 1.0, 0.5, 1.0, 1.0])
        e0 = energy(y)
        worst = 0.0
        for k in range(round(2.0 / h)):
            y = rk4_step(f, k * h, y, h)
            worst = max(worst, abs(energy(y) - e0))
        return worst, e0

    worst, e0 = drift(1e-3)
    assert abs(e0) > 10
    assert worst < 1e-6
    assert drift(2e-2)[0] > worst * 100  # the bound is tight enough to see the integrator


def test_potential_energy_gradient_is_gravity_torque(paper_robot, rng):
    """∂V/∂q = g(q) (central differences, h = 1e-6)."""
    h = 1e-6
    for q, _, _ in random_states(rng, 10):
        grad = [
            (paper_robot.potential_energy(q + h * e) - paper_robot.potential_energy(q - h * e))
            / (2 * h)
            for e in np.eye(2)
        ]
        np.testing.assert_allclose(grad, paper_robot.gravity_torque(q), rtol=1e-6, atol=1e-6)


# ---------------------------------------------------------------------- bad input
def test_missing_urdf_file_names_the_path(tmp_path):
    """A URDF path that does not exist raises URDFError naming the path."""
    missing = tmp_path / "nope.urdf"
    with pytest.raises(URDFError, match=r"nope\.urdf"):
        RobotModel.from_urdf(missing, "tool")


def test_malformed_xml_is_a_urdf_error(tmp_path):
    """Broken XML raises URDFError (an ImpedanceLabError) saying the XML is malformed."""
    bad = tmp_path / "bad.urdf"
    bad.write_text("<robot name='x'><link name='a'></robot>")
    with pytest.raises(URDFError, match="malformed XML") as info:
        RobotModel.from_urdf(bad, "tool")
    assert isinstance(info.value, ImpedanceLabError)


def test_non_robot_root_is_rejected():
    """XML whose root is not <robot> is rejected with the root's name."""
    with pytest.raises(URDFError, match="<html>"):
        RobotModel.from_urdf_string("<html/>", "tool")


def test_unknown_frame_lists_the_frames():
    """An unknown tool frame raises FrameNotFound listing every frame of the model."""
    with pytest.raises(FrameNotFound) as info:
        RobotModel.from_urdf(PAPER_URDF, "gripper")
    assert "tool" in info.value.available and "link2" in info.value.available
    assert "tool" in str(info.value) and "gripper" in str(info.value)


def test_wrong_vector_shapes_name_the_argument(paper_robot):
    """A q, q̇ or τ of the wrong length raises ShapeError naming the argument and shapes."""
    with pytest.raises(ShapeError, match=r"q: expected shape \(2,\), got \(3,\)"):
        paper_robot.mass_matrix(np.zeros(3))
    with pytest.raises(ShapeError, match="dq"):
        paper_robot.coriolis_matrix(np.zeros(2), np.zeros(1))
    with pytest.raises(ShapeError, match="tau"):
        paper_robot.forward_dynamics(np.zeros(2), np.zeros(2), np.zeros((2, 2)))
    with pytest.raises(ShapeError, match="gravity"):
        RobotModel.from_urdf(PAPER_URDF, "tool", gravity=(0, -9.81))


def test_bad_task_axes_list_the_valid_ones():
    """Task axes outside x y z rx ry rz raise TaskSpaceError listing the valid names."""
    with pytest.raises(TaskSpaceError, match="rz"):
        RobotModel.from_urdf(PAPER_URDF, "tool", ("x", "w"))


# ------------------------------------------------------------------ continuous joints (nq ≠ nv)
def _kinova():
    return RobotModel.from_example_robot_data(
        "kinova", "j2s6s200_end_effector", ["x", "y", "z", "rx", "ry", "rz"]
    )


def test_integrate_and_difference_are_inverse_on_a_continuous_arm(rng):
    """On the kinova (nq = 9, nv = 6): difference(q, integrate(q, v)) = v for |v| < π and
    integrate(q0, difference(q0, q1)) = q1, both to 1e-12; integrate keeps (cos, sin) unit."""
    robot = _kinova()
    assert (robot.nq, robot.nv) == (9, 6) and not robot.vector_space
    for _ in range(50):
        q0 = robot.configuration(rng.uniform(-np.pi, np.pi, 6))
        q1 = robot.configuration(rng.uniform(-np.pi, np.pi, 6))
        v = rng.uniform(-3.0, 3.0, 6)
        np.testing.assert_allclose(robot.difference(q0, robot.integrate(q0, v)), v, atol=1e-12)
        np.testing.assert_allclose(robot.integrate(q0, robot.difference(q0, q1)), q1, atol=1e-12)
        q = robot.integrate(q0, v)
        for name in robot.continuous_joints:
            i = robot.model.joints[robot.model.getJointId(name)].idx_q
            assert abs(q[i] ** 2 + q[i + 1] ** 2 - 1.0) <= 1e-12


def test_integrate_is_plain_addition_on_revolute_arms(paper_robot, rng):
    """For an arm of revolute joints (nq = nv) pin.integrate is q + v and pin.difference
    q1 − q0 bit for bit, and RobotModel.integrate/difference are exactly those."""
    import pinocchio as pin

    ur5 = RobotModel.from_example_robot_data("ur5", "tool0", ["x", "y", "z"])
    for robot in (paper_robot, ur5):
        assert robot.vector_space
        for _ in range(20):
            q, v = rng.uniform(-3, 3, robot.nv), rng.normal(0, 2, robot.nv)
            np.testing.assert_array_equal(pin.integrate(robot.model, q, v), q + v)
            np.testing.assert_array_equal(robot.integrate(q, v), q + v)
            np.testing.assert_array_equal(pin.difference(robot.model, q, v), v - q)
            np.testing.assert_array_equal(robot.difference(q, v), v - q)


def test_joint_angles_and_configuration_are_inverse(rng):
    """θ ∈ (−π, π] → configuration → joint_angles gives θ back to 1e-15 on the kinova, a
    continuous joint's q is (cos θ, sin θ), and joint_path unwraps a turning angle."""
    robot = _kinova()
    theta = rng.uniform(-np.pi, np.pi, (20, 6))
    q = robot.configuration(theta)
    assert q.shape == (20, 9)
    np.testing.assert_allclose(robot.joint_angles(q), theta, rtol=0, atol=1e-15)
    i = robot.model.joints[robot.model.getJointId("j2s6s200_joint_1")].idx_q
    np.testing.assert_array_equal(q[:, i : i + 2], np.c_[np.cos(theta[:, 0]), np.sin(theta[:, 0])])
    turn = np.zeros((400, 6))
    turn[:, 0] = np.linspace(0.0, 5 * np.pi, 400)  # two and a half turns of joint 1
    np.testing.assert_allclose(robot.joint_path(robot.configuration(turn)), turn, atol=1e-12)


def test_only_revolute_prismatic_and_continuous_joints_load():
    """A URDF with a planar joint (nq = 4 ≠ nv = 3, not continuous) is refused, naming it."""
    xml = """<robot name="p"><link name="base"/><link name="l1"><inertial><mass value="1"/>
    <inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial></link>
    <joint name="slide" type="planar"><parent link="base"/><child link="l1"/>
    <axis xyz="0 0 1"/></joint></robot>"""
    with pytest.raises(URDFError, match=r"slide.*revolute, prismatic and continuous"):
        RobotModel.from_urdf_string(xml, "l1")
