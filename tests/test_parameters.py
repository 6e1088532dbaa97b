"""The paper's 5-parameter set and the numerically identified base parameters."""

from __future__ import annotations

import numpy as np
import pytest

from impedance_lab.exceptions import ParameterizationError
from impedance_lab.robot import BaseParameterization, PaperParameterization, RobotModel

SPEC_P_TRUE = np.array([3.8165, 1.0600, 0.7067, 81.855, 24.071])


def test_p_true_matches_the_spec(paper_robot, two_link):
    """p_true from the URDF equals the spec's ≈ [3.8165, 1.0600, 0.7067, 81.855, 24.071]
    (rounded as printed) and Spong's closed-form expressions to 1e-9 relative."""
    p = PaperParameterization(paper_robot).true_parameters()
    np.testing.assert_allclose(p, SPEC_P_TRUE, rtol=1e-4)
    np.testing.assert_allclose(p, two_link.params(), rtol=1e-9)


def test_paper_regressor_matches_spong_closed_form(paper_robot, two_link, rng):
    """W(q, q̇, q̇_r, q̈_r) equals Spong's closed-form regressor entry by entry (1e-9)."""
    P = PaperParameterization(paper_robot)
    for _ in range(25):
        q, dq, dqr, ddqr = rng.uniform(-np.pi, np.pi, 2), *rng.normal(0, 3, (3, 2))
        np.testing.assert_allclose(
            P.regressor(q, dq, dqr, ddqr), two_link.regressor(q, dq, dqr, ddqr), atol=1e-9
        )


def test_paper_regressor_times_p_true_is_rnea(paper_robot, rng):
    """W(q, q̇, q̇, q̈) p_true = RNEA(q, q̇, q̈) on random states."""
    P = PaperParameterization(paper_robot)
    p = P.true_parameters()
    for _ in range(25):
        q, dq, ddq = rng.uniform(-np.pi, np.pi, 2), *rng.normal(0, 3, (2, 2))
        np.testing.assert_allclose(
            P.regressor(q, dq, dq, ddq) @ p, paper_robot.rnea(q, dq, ddq), atol=1e-9
        )


def test_paper_parameterization_rejects_other_arms():
    """A 3-joint arm is not a planar 2R arm: ParameterizationError says why."""
    xml = _chain_urdf(3)
    robot = RobotModel.from_urdf_string(xml, "tool")
    with pytest.raises(ParameterizationError, match="2 joints"):
        PaperParameterization(robot)


def test_base_parameter_rank_of_paper_arm_is_six(paper_robot):
    """A planar 2R arm with gravity in its plane has 6 base parameters (ZZ1R, MX1R, MY1R, ZZ2,
    MX2, MY2: Gautier & Khalil), so the 20 standard columns of Y have rank 6."""
    assert BaseParameterization(paper_robot).rank == 6


def test_base_regressor_reproduces_rnea(paper_robot, rng):
    """Y_b(q, q̇, q̈) p_b = RNEA(q, q̇, q̈) exactly (1e-9) on states not used to identify p_b."""
    B = BaseParameterization(paper_robot, seed=1)
    pb = B.true_parameters()
    for _ in range(25):
        q, dq, ddq = rng.uniform(-np.pi, np.pi, 2), *rng.normal(0, 3, (2, 2))
        np.testing.assert_allclose(
            B.torque_regressor(q, dq, ddq) @ pb, paper_robot.rnea(q, dq, ddq), atol=1e-9
        )
        dqr = rng.normal(0, 3, 2)
        expected = (
            paper_robot.mass_matrix(q) @ ddq
            + paper_robot.coriolis_matrix(q, dq) @ dqr
            + paper_robot.gravity_torque(q)
        )
        np.testing.assert_allclose(B.regressor(q, dq, dqr, ddq) @ pb, expected, atol=1e-9)


def test_base_rank_of_planar_chain_without_gravity_plane_effects():
    """A planar 3R arm with gravity in its plane has 3·3 = 9 base parameters (ZZ, MX, MY each)."""
    robot = RobotModel.from_urdf_string(_chain_urdf(3), "tool", ("x", "y", "rz"))
    assert BaseParameterization(robot).rank == 9


def _chain_urdf(n: int) -> str:
    links = "".join(
        f'<link name="l{i}"><inertial><origin xyz="0.15 0.01 0"/><mass value="{2 + i}"/>'
        f'<inertia ixx="0.01" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.03"/></inertial></link>'
        for i in range(1, n + 1)
    )
    joints = "".join(
        f'<joint name="j{i}" type="revolute"><parent link="{"base" if i == 1 else f"l{i - 1}"}"/>'
        f'<child link="l{i}"/><origin xyz="{0 if i == 1 else 0.3} 0 0"/><axis xyz="0 0 1"/>'
        f'<limit lower="-3" upper="3" effort="100" velocity="5"/></joint>'
        for i in range(1, n + 1)
    )
    return (
        f'<robot name="chain"><link name="base"/>{links}<link name="tool"/>{joints}'
        f'<joint name="jt" type="fixed"><parent link="l{n}"/><child link="tool"/>'
        f'<origin xyz="0.3 0 0"/></joint></robot>'
    )


def test_the_robot_cache_makes_the_paper_parameterization_once_per_robot_model(paper_robot, rng):
    """RobotCache.paper_parameterization (what a group's IAC cells use) gives, for each of two
    copies of one model, maps equal bit for bit to a fresh PaperParameterization's, bound to
    that copy (its true parameters are the copy's), and made once; a payload (other standard
    parameters) gets its own, equal to a fresh one of the loaded arm; a 3-link arm is refused
    as PaperParameterization refuses it, each time."""
    from impedance_lab.robot.cache import RobotCache

    cache = RobotCache()
    robots = [paper_robot.copy(), paper_robot.copy(), paper_robot.with_payload(2.0)]
    fresh = [PaperParameterization(r) for r in robots]
    cached = [cache.paper_parameterization(r) for r in robots]
    assert cache.stats()["param_misses"] == 2 and cache.stats()["param_hits"] == 1
    for robot, a, b in zip(robots, fresh, cached, strict=True):
        assert b.robot is robot
        assert b.true_parameters().tobytes() == a.true_parameters().tobytes()
        q, dq, dqr, ddqr = rng.uniform(-np.pi, np.pi, 2), *rng.normal(0, 3, (3, 2))
        assert b.regressor(q, dq, dqr, ddqr).tobytes() == a.regressor(q, dq, dqr, ddqr).tobytes()
    assert cached[2].true_parameters().tobytes() != cached[0].true_parameters().tobytes()
    three = RobotModel.from_urdf_string(_chain_urdf(3), "tool")
    for _ in range(2):
        with pytest.raises(ParameterizationError):
            cache.paper_parameterization(three)
