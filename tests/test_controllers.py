"""DAC (eqs. 8–14), IAC (eqs. 15–23) and the exact-model baseline."""

from __future__ import annotations

import numpy as np
import pytest

from impedance_lab.controllers import (
    DirectAdaptiveController,
    InverseDynamicsController,
    PassivityAdaptiveController,
)
from impedance_lab.robot import PaperParameterization
from impedance_lab.runner import run_config
from impedance_lab.signals import Sample, Target

from .conftest import CONFIGS

PAPER = CONFIGS / "paper"


def _sample_and_target(robot, rng):
    q = np.array([-1.2, 1.4]) + rng.normal(0, 0.1, 2)
    dq = rng.normal(0, 0.5, 2)
    kin = robot.kinematics(q, dq)
    force = np.array([rng.uniform(0, 40), 0.0])
    sample = Sample(0.1, q, dq, kin.position, kin.velocity, force, kin)
    target = Target(
        kin.position + rng.normal(0, 1e-3, 2),
        kin.velocity + rng.normal(0, 1e-2, 2),
        rng.normal(0, 1.0, 2),
        kin.position,
        kin.velocity,
        np.zeros(2),
        np.array([30.0, 0.0]),
        np.diag([1.0, 0.0]),
    )
    return sample, target


def test_dac_first_step_is_eq10_and_updates_follow_eqs11_14(paper_robot, rng):
    """With zero adaptive gains, τ = Jᵀ(f_e + K₁σ); after the step, f_a = T_s β σ,
    A = T_s β σ ẍ_rᵀ, B = T_s β σ ẋ_rᵀ, K_a = T_s β σ σᵀ (forward Euler from zero)."""
    dt, lam = 1e-3, 30.0
    c = DirectAdaptiveController(paper_robot, dt, K1=[3500, 3500], Lambda=lam, beta=2.0)
    s, t = _sample_and_target(paper_robot, rng)
    e, de = t.x - s.x, t.dx - s.dx
    sigma = de + lam * e
    ddx_r, dx_r = t.ddx + lam * de, t.dx + lam * e
    tau = c.compute(s, t)
    np.testing.assert_allclose(tau, s.kinematics.jacobian.T @ (s.force + 3500 * sigma), rtol=1e-12)
    np.testing.assert_allclose(c.f_a, dt * 2.0 * sigma)
    np.testing.assert_allclose(c.A, dt * 2.0 * np.outer(sigma, ddx_r))
    np.testing.assert_allclose(c.B, dt * 2.0 * np.outer(sigma, dx_r))
    np.testing.assert_allclose(c.K_a, dt * 2.0 * np.outer(sigma, sigma))
    # Second step uses the adapted gains in eq. 10 and the leak −α X in eqs. 11–14.
    f_a, A, B, K_a = c.f_a.copy(), c.A.copy(), c.B.copy(), c.K_a.copy()
    tau2 = c.compute(s, t)
    f_c = A @ ddx_r + B @ dx_r + f_a + s.force + (np.diag([3500, 3500]) + K_a) @ sigma
    np.testing.assert_allclose(tau2, s.kinematics.jacobian.T @ f_c, rtol=1e-12)
    np.testing.assert_allclose(c.f_a, (1 - dt * 0.001) * f_a + dt * 2.0 * sigma)


def test_iac_torque_is_eq22_computed_from_the_dynamics(paper_robot, rng):
    """τ = M q̈_r + C q̇_r + g + Jᵀ K_D J (q̇_r − q̇) + Jᵀ f_e with p̂ = p_true, where
    q̇_r = J⁻¹ẋ_r and q̈_r = J⁻¹(ẍ_r − J̇q̇_r) from eqs. 20–21 (first step: ∫Δf = 0)."""
    P = PaperParameterization(paper_robot)
    lam1, lam2 = 30.0, 0.15
    c = PassivityAdaptiveController(
        paper_robot, 1e-3, P, [1500, 1500], 0.02, P.true_parameters(), lam1, lam2
    )
    s, t = _sample_and_target(paper_robot, rng)
    J, dJ = s.kinematics.jacobian, s.kinematics.jacobian_dot
    df = t.selection @ (t.f_d - s.force)
    dx_r = t.dx + lam1 * (t.x - s.x)
    ddx_r = t.ddx + lam1 * (t.dx - s.dx) + lam2 * df
    dq_r = np.linalg.solve(J, dx_r)
    ddq_r = np.linalg.solve(J, ddx_r - dJ @ dq_r)
    expected = (
        paper_robot.mass_matrix(s.q) @ ddq_r
        + paper_robot.coriolis_matrix(s.q, s.dq) @ dq_r
        + paper_robot.gravity_torque(s.q)
        + J.T @ np.diag([1500, 1500]) @ J @ (dq_r - s.dq)
        + J.T @ s.force
    )
    np.testing.assert_allclose(c.compute(s, t), expected, rtol=1e-9)
    # eq. 23: p̂ moved by T_s Γ⁻¹ Wᵀ (q̇_r − q̇).
    W = P.regressor(s.q, s.dq, dq_r, ddq_r)
    np.testing.assert_allclose(c.p_hat, P.true_parameters() + 1e-3 / 0.02 * W.T @ (dq_r - s.dq))


def test_baseline_is_inverse_dynamics_of_the_resolved_acceleration(paper_robot, rng):
    """τ = RNEA(q, q̇, J⁻¹(a − J̇q̇)) + Jᵀ f_e with a = ẍ_t + K_v ė + K_p e."""
    c = InverseDynamicsController(paper_robot, 1e-3, 900.0, 60.0)
    s, t = _sample_and_target(paper_robot, rng)
    a = t.ddx + 60 * (t.dx - s.dx) + 900 * (t.x - s.x)
    ddq = np.linalg.solve(s.kinematics.jacobian, a - s.kinematics.jacobian_dot_times_dq)
    M, C, g = (
        paper_robot.mass_matrix(s.q),
        paper_robot.coriolis_matrix(s.q, s.dq),
        paper_robot.gravity_torque(s.q),
    )
    np.testing.assert_allclose(
        c.compute(s, t), M @ ddq + C @ s.dq + g + s.kinematics.jacobian.T @ s.force, rtol=1e-9
    )


@pytest.mark.parametrize("name", ["dac_1ms", "iac_1ms"])
def test_adaptive_errors_shrink_and_states_stay_bounded(name):
    """On the paper task (first 1.5 s), the tangent error after 0.5 s is under a third of its
    start-up peak, and every adaptive state stays finite and bounded."""
    run = run_config(
        PAPER / f"{name}.yaml",
        ["task.duration=1.5", "task.position.duration=3.0", "task.force.duration=3.0"],
    )
    res = run.result
    assert res.ok
    e = np.abs(res.x_d[:, 1] - res.x[:, 1])
    early = e[res.t < 0.25].max()
    late = e[res.t > 0.5].max()
    assert late < early / 3
    for name_, values in res.states.items():
        assert np.all(np.isfinite(values)), name_
    if "norm_p_hat_error" in res.states:
        assert res.states["norm_p_hat_error"].max() < 0.5 * np.linalg.norm(
            [3.0, 1.6, 0.4, 70.0, 12.0]
        )
    else:
        assert max(v.max() for v in res.states.values()) < 1e3


def test_iac_with_true_parameters_and_no_adaptation_equals_exact_baseline(paper_robot):
    """IAC with p̂(0) = p_true, adaptation off and λ₂ = 0 reproduces the exact-model
    baseline: both drive the target error to zero, so trajectories agree to < 5 µm and
    contact forces to < 0.01 N (their own errors are 0.26 mm and 0.2 N scale)."""
    p = PaperParameterization(paper_robot).true_parameters().tolist()
    iac = run_config(
        PAPER / "iac_1ms.yaml",
        [f"controller.p0={p}", "controller.adapt=false", "controller.lambda2=0"],
    )
    base = run_config(PAPER / "baseline_1ms.yaml")
    assert iac.result.ok and base.result.ok
    assert np.abs(iac.result.x - base.result.x).max() < 5e-6
    assert np.abs(iac.result.f_e - base.result.f_e).max() < 1e-2
    assert np.abs(iac.result.tau - base.result.tau).max() < 1e-2
