"""The cycloidal law and the desired profiles."""

from __future__ import annotations

import numpy as np
import pytest

from impedance_lab.trajectories import CycloidalForce, CycloidalPosition, cycloid


def test_cycloid_endpoints_rest_to_rest():
    """s(0) = 0, s(T) = 1, with zero velocity and acceleration at both ends; clipped outside."""
    T = 3.0
    assert cycloid(0.0, T) == (0.0, 0.0, 0.0)
    s, ds, dds = cycloid(T - 1e-12, T)
    assert s == pytest.approx(1.0) and abs(ds) < 1e-9 and abs(dds) < 1e-9
    assert cycloid(T + 1.0, T) == (1.0, 0.0, 0.0)
    assert cycloid(-1.0, T) == (0.0, 0.0, 0.0)


def test_cycloid_derivatives_are_consistent():
    """ṡ and s̈ equal central differences of s and ṡ (h = 1e-6)."""
    T, h = 3.0, 1e-6
    for t in np.linspace(0.1, 2.9, 15):
        s_p, ds_p, _ = cycloid(t + h, T)
        s_m, ds_m, _ = cycloid(t - h, T)
        _, ds, dds = cycloid(t, T)
        assert ds == pytest.approx((s_p - s_m) / (2 * h), rel=1e-6, abs=1e-9)
        assert dds == pytest.approx((ds_p - ds_m) / (2 * h), rel=1e-5, abs=1e-7)


def test_cycloid_peak_velocity_is_twice_the_mean():
    """max ṡ = 2/T at t = T/2 (the cycloid's property)."""
    assert cycloid(1.5, 3.0)[1] == pytest.approx(2.0 / 3.0)


def test_paper_position_and_force_profiles():
    """y_d goes from −0.432 to 0.432 m through 0 at T/2; f_d goes from 0 to 50 N through 25 N."""
    pos = CycloidalPosition([0.432, -0.432], [0.432, 0.432], 3.0)
    force = CycloidalForce(50.0, 3.0)
    np.testing.assert_allclose(pos(0.0).position, [0.432, -0.432])
    np.testing.assert_allclose(pos(1.5).position, [0.432, 0.0], atol=1e-15)
    np.testing.assert_allclose(pos(3.0).position, [0.432, 0.432])
    assert pos(1.0).velocity[0] == 0.0
    assert force(0.0) == 0.0 and force(1.5) == pytest.approx(25.0) and force(3.0) == 50.0


def test_arc_stays_on_its_circle_and_its_rates_are_consistent():
    """The arc profile stays at distance R from its center, its velocity is tangent (x·ẋ = 0
    about the center), |ẋ| = ω R after the ramp, and ẋ, ẍ equal central differences of x, ẋ
    (ramp included: θ̇ and θ̈ are continuous at T_r)."""
    from impedance_lab.trajectories import ArcPosition

    arc = ArcPosition([0.55, 0.0], 0.15, (0, 1), 2.5, 0.4, ramp=1.0)
    times = np.linspace(0.0, 3.0, 301)
    m = arc.sample(times)
    r = m.position - np.array([0.55, 0.0])
    np.testing.assert_allclose(np.linalg.norm(r, axis=1), 0.15, atol=1e-15)
    np.testing.assert_allclose(np.sum(r * m.velocity, axis=1), 0.0, atol=1e-15)
    after = times >= 1.0
    np.testing.assert_allclose(np.linalg.norm(m.velocity[after], axis=1), 0.4 * 0.15, rtol=1e-12)
    np.testing.assert_array_equal(m.velocity[0], [0.0, 0.0])
    h = 1e-6
    for t in (0.3, 0.999, 1.0, 1.7):
        p, mm = arc(t + h), arc(t - h)
        np.testing.assert_allclose(arc(t).velocity, (p.position - mm.position) / (2 * h), atol=1e-8)
        np.testing.assert_allclose(
            arc(t).acceleration, (p.velocity - mm.velocity) / (2 * h), atol=1e-6
        )
