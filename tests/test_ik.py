"""Inverse kinematics round trips."""

from __future__ import annotations

import numpy as np
import pytest

from impedance_lab.robot import UnreachableTarget, planar_2link_ik, solve_ik


@pytest.mark.parametrize("elbow", [+1, -1])
def test_planar_ik_round_trip_on_both_branches(paper_robot, two_link, rng, elbow):
    """FK(IK(p)) = p to 1e-9 m on random reachable points, with q₂'s sign equal to the branch."""
    for _ in range(30):
        q_true = np.array([rng.uniform(-np.pi, np.pi), elbow * rng.uniform(0.1, np.pi - 0.1)])
        p = two_link.fk(q_true)
        sol = planar_2link_ik(paper_robot, p, elbow)
        np.testing.assert_allclose(two_link.fk(sol.q), p, atol=1e-9)
        assert np.sign(sol.q[1]) == elbow
        np.testing.assert_allclose(sol.q, q_true, atol=1e-7)


def test_paper_initial_state_is_the_positive_elbow_branch(paper_robot):
    """p1 = (0.432, −0.432) m on the q₂ > 0 branch is q0 = (−π/2, +π/2) (the spec's start)."""
    sol = planar_2link_ik(paper_robot, [0.432, -0.432], +1)
    np.testing.assert_allclose(sol.q, [-np.pi / 2, np.pi / 2], atol=1e-12)


def test_unreachable_point_is_reported(paper_robot):
    """A point farther than l1 + l2 raises UnreachableTarget giving the reach."""
    with pytest.raises(UnreachableTarget, match=r"0\.8640"):
        planar_2link_ik(paper_robot, [1.0, 0.0])


def test_numerical_ik_agrees_with_closed_form(paper_robot, rng):
    """Damped least squares from a nearby seed lands on the closed-form solution."""
    for _ in range(10):
        q_true = np.array([rng.uniform(-np.pi, np.pi), rng.uniform(0.3, 2.8)])
        p = paper_robot.task_position(q_true)
        sol = solve_ik(paper_robot, p, q_true + rng.normal(0, 0.1, 2))
        np.testing.assert_allclose(sol.q, q_true, atol=1e-7)


# ------------------------------------------------------------------ continuous joints (nq ≠ nv)
def test_ik_on_the_kinova_reaches_its_target(rng):
    """On the kinova (continuous joints 1, 4, 6): from a seed 0.3 rad off per joint, solve_ik
    reaches a 6-D target pose (position [m] and rotation vector [rad]) to 1e-9, and every
    continuous joint's (cos θ, sin θ) stays on the unit circle to 1e-12."""
    from impedance_lab.robot import RobotModel

    robot = RobotModel.from_example_robot_data(
        "kinova", "j2s6s200_end_effector", ["x", "y", "z", "rx", "ry", "rz"]
    )
    robot.set_rotation_reference(np.diag([1.0, -1.0, -1.0]))  # tool pointing down
    theta_home = np.array([0.549, 4.444, 1.720, 2.081, 1.357, 2.780])  # configs/kinova start
    for _ in range(10):
        theta = theta_home + rng.uniform(-0.3, 0.3, 6)
        target = robot.task_position(robot.configuration(theta))
        seed = robot.configuration(theta + rng.choice([-0.3, 0.3], 6))
        sol = solve_ik(robot, target, seed)
        assert sol.residual < 1e-9
        err = robot.task_difference(target, robot.task_position(sol.q))
        assert np.linalg.norm(err) < 1e-9
        c = [robot.model.joints[robot.model.getJointId(n)].idx_q for n in robot.continuous_joints]
        radius = sol.q[c] ** 2 + sol.q[np.add(c, 1)] ** 2
        np.testing.assert_allclose(radius, 1.0, rtol=0, atol=1e-12)
