"""Hybrid impedance target generator (eqs. 4–7) against hand values and closed forms."""

from __future__ import annotations

import math

import numpy as np
import pytest

from impedance_lab.outer_loop import HybridImpedance, critical_damping, selection_from_normal
from impedance_lab.trajectories import DesiredMotion


def test_selection_from_the_paper_wall(paper_robot):
    """Normal −x gives S = diag(1, 0) and push direction +x."""
    S, d = selection_from_normal(paper_robot, [-1.0, 0.0, 0.0])
    np.testing.assert_array_equal(S, np.diag([1.0, 0.0]))
    np.testing.assert_array_equal(d, [1.0, 0.0])


def test_normal_outside_the_task_plane_is_rejected(paper_robot):
    """A wall normal along z cannot be force-controlled with an (x, y) task."""
    with pytest.raises(ValueError, match="no component"):
        selection_from_normal(paper_robot, [0.0, 0.0, 1.0])


def test_critical_damping_of_the_paper():
    """B_d = 2 sqrt(2.5 · 250) = 50 N·s/m."""
    np.testing.assert_allclose(critical_damping([2.5, 2.5], [250, 250]), [50.0, 50.0])


def test_target_acceleration_eq5_and_eq7_on_hand_values():
    """ẍ_tf = (−B ẋ + f_d − f_e)/M and ẍ_ti = ẍ_d + (B(ẋ_d − ẋ) + K(x_d − x) − f_e)/M."""
    loop = HybridImpedance([2.0, 4.0], [10.0, 20.0], [100.0, 400.0], np.diag([1.0, 0.0]), 1e-3)
    x, dx, fe = np.array([0.5, 0.1]), np.array([0.2, -0.3]), np.array([7.0, 0.0])
    desired = DesiredMotion(np.array([9.0, 0.3]), np.array([9.0, 0.1]), np.array([9.0, 2.0]))
    fd = np.array([12.0, 0.0])
    a = loop.target_acceleration(x, dx, fe, desired, fd)
    assert a[0] == pytest.approx((-10.0 * 0.2 + 12.0 - 7.0) / 2.0)
    assert a[1] == pytest.approx(2.0 + (20.0 * (0.1 + 0.3) + 400.0 * (0.3 - 0.1) - 0.0) / 4.0)


def _drive(loop, steps, dt, desired, f_d, f_e_of_x):
    """Perfect inner loop: the robot is exactly at the target (x = x_t, ẋ = ẋ_t)."""
    from impedance_lab.signals import Sample

    xs = []
    for _ in range(steps):
        x, dx = loop.x_t.copy(), loop.dx_t.copy()
        sample = Sample(0.0, None, None, x, dx, f_e_of_x(x, dx), None)
        loop.step(sample, desired, f_d)
        xs.append(x)
    return np.array(xs)


def test_impedance_subspace_is_a_critically_damped_mass_spring_damper():
    """With f_e = 0, e = x_d − x_t obeys M ë + B ė + K e = 0: for B critical,
    e(t) = e₀ (1 + ωt) e^(−ωt), ω = sqrt(K/M) = 10 rad/s. Semi-implicit Euler matches it to
    1e-3·e₀ over 1 s at T_s = 1e-4 s, and halving T_s halves the error (first order)."""
    M, K, e0 = 2.5, 250.0, 0.05
    w = math.sqrt(K / M)

    def worst_error(dt):
        steps = round(1.0 / dt)
        loop = HybridImpedance(
            [M, M], critical_damping([M, M], [K, K]), [K, K], np.diag([1.0, 0.0]), dt
        )
        loop.reset([0.0, e0], [0.0, 0.0])
        desired = DesiredMotion(np.zeros(2), np.zeros(2), np.zeros(2))
        xs = _drive(loop, steps, dt, desired, np.zeros(2), lambda x, dx: np.zeros(2))
        t = np.arange(steps) * dt
        return float(np.max(np.abs(xs[:, 1] - e0 * (1 + w * t) * np.exp(-w * t))))

    coarse, fine = worst_error(1e-4), worst_error(5e-5)
    assert coarse < 1e-3 * e0
    assert 1.8 < coarse / fine < 2.2


def test_force_subspace_settles_on_the_desired_force_like_a_spring_mass():
    """On a spring wall f_e = K_e δ, eq. 4 gives M_d δ̈ + B_d δ̇ + K_e δ = f_d: the
    underdamped step response δ(t) = f_d/K_e [1 − e^(−ζωt)(cos ω_d t + ζ/√(1−ζ²) sin ω_d t)]
    is matched to 1 % of f_d/K_e over 0.5 s, where f_e is within e^(−ζω·0.5) ≈ 0.7 % of f_d."""
    dt, steps = 1e-5, 50000
    M, B, Ke, fd = 2.5, 50.0, 10000.0, 20.0
    loop = HybridImpedance([M, M], [B, B], [250.0, 250.0], np.diag([1.0, 0.0]), dt)
    loop.reset([0.0, 0.0], [0.0, 0.0])
    desired = DesiredMotion(np.zeros(2), np.zeros(2), np.zeros(2))
    xs = _drive(
        loop,
        steps,
        dt,
        desired,
        np.array([fd, 0.0]),
        lambda x, dx: np.array([Ke * max(x[0], 0.0), 0.0]),
    )
    t = np.arange(steps) * dt
    w = math.sqrt(Ke / M)
    z = B / (2 * math.sqrt(M * Ke))
    wd = w * math.sqrt(1 - z * z)
    exact = (
        fd
        / Ke
        * (1 - np.exp(-z * w * t) * (np.cos(wd * t) + z / math.sqrt(1 - z * z) * np.sin(wd * t)))
    )
    np.testing.assert_allclose(xs[:, 0], exact, atol=0.01 * fd / Ke)
    assert Ke * xs[-1, 0] == pytest.approx(fd, rel=np.exp(-z * w * 0.5))  # f_e → f_d


def test_target_starts_at_the_measurement_and_integrates_semi_implicitly():
    """x_t(0) = x(0); one step gives ẋ_t = T_s ẍ_t then x_t = x(0) + T_s ẋ_t."""
    dt = 0.01
    loop = HybridImpedance([1.0, 1.0], [0.0, 0.0], [0.0, 0.0], np.diag([1.0, 0.0]), dt)
    loop.reset([1.0, 2.0], [0.0, 0.0])
    from impedance_lab.signals import Sample

    desired = DesiredMotion(np.zeros(2), np.zeros(2), np.zeros(2))
    target = loop.step(
        Sample(0.0, None, None, np.array([1.0, 2.0]), np.zeros(2), np.zeros(2), None),
        desired,
        np.array([3.0, 0.0]),
    )
    np.testing.assert_array_equal(target.x, [1.0, 2.0])
    assert target.ddx[0] == pytest.approx(3.0)
    np.testing.assert_allclose(loop.dx_t, [dt * 3.0, 0.0])
    np.testing.assert_allclose(loop.x_t, [1.0 + dt * dt * 3.0, 2.0])


# --------------------------------------------------------------------------- turning S
def test_turning_selection_is_the_projector_on_the_local_push_direction():
    """turn(n) sets S = d dᵀ with d = −n on the translational rows (normalized): S is a
    symmetric rank-1 projector (S² = S), d is returned, I − S its complement; a normal with no
    component on the task rows gives S = 0."""
    loop = HybridImpedance([2.5, 2.5], [50.0, 50.0], [250.0, 250.0], np.diag([1.0, 0.0]), 1e-3)
    loop.turn_with([0, 1])
    angle = 0.7
    n = np.array([math.cos(angle), math.sin(angle), 0.0])
    d = loop.turn(n)
    np.testing.assert_allclose(d, -n[:2], atol=1e-15)
    np.testing.assert_allclose(loop.S, np.outer(n[:2], n[:2]), atol=1e-15)
    np.testing.assert_allclose(loop.S @ loop.S, loop.S, atol=1e-15)
    np.testing.assert_allclose(loop.S + loop.I_minus_S, np.eye(2), atol=1e-15)
    assert not loop.turn([0.0, 0.0, 1.0]).any() and not loop.S.any()
    np.testing.assert_array_equal(loop.initial_selection, np.diag([1.0, 0.0]))


def test_turned_selection_splits_eq5_and_eq7_along_the_new_normal():
    """With S turned to d = (cos a, sin a), ẍ_t·d is eq. 5's value along d and ẍ_t ⟂ d is eq.
    7's value across d (the law of the paper in the rotated frame)."""
    M, B, K = 2.0, 10.0, 100.0
    loop = HybridImpedance([M, M], [B, B], [K, K], np.diag([1.0, 0.0]), 1e-3)
    loop.turn_with([0, 1])
    a = 0.4
    d = loop.turn([-math.cos(a), -math.sin(a), 0.0])
    t = np.array([-d[1], d[0]])
    x, dx, fe = np.array([0.5, 0.1]), np.array([0.2, -0.3]), 7.0 * d
    desired = DesiredMotion(np.array([0.6, 0.3]), np.array([0.1, 0.1]), np.array([0.5, 2.0]))
    fd = 12.0 * d
    acc = loop.target_acceleration(x, dx, fe, desired, fd)
    ddx_tf = (-B * dx + fd - fe) / M
    ddx_ti = (
        desired.acceleration + (B * (desired.velocity - dx) + K * (desired.position - x) - fe) / M
    )
    assert acc @ d == pytest.approx(ddx_tf @ d, abs=1e-12)
    assert acc @ t == pytest.approx(ddx_ti @ t, abs=1e-12)
