"""The stability analysis through the project's own pipeline against a closed form: a 1-DOF
slider (tests/data/urdf/slider1.urdf) pressing a constant spring-damper wall under a PD with
zero-order hold (tests/data/slider/slider_pd.yaml, its controller slider_pd.py), loaded by
``load_config``, built by ``build_experiment``, stepped by ``period_map(…, engine="python")``
and linearized by ``impedance_lab.analysis.stability.analyse`` (issue 30)."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from scipy.linalg import expm

from impedance_lab.analysis import stability as st
from impedance_lab.config import build_experiment, load_config
from impedance_lab.simulation import period_map

CONFIG = Path(__file__).parent / "data" / "slider" / "slider_pd.yaml"
M, K_E, B_E, X_D = 1.0, 1.0e4, 5.0, 0.01  # slider1.urdf's mass [kg]; the YAML's wall and x_d
RK4_TOLERANCE = 1e-8  # the bound on RK4's one-period error the substeps are chosen for


def wall_matrices():
    """A_w, B of ż = A_w z + B τ for z = (x [m], ẋ [m/s]) in contact: m ẍ = τ − K_e x − B_e ẋ
    (the wall at x_e = 0, penetration δ = x > 0, f_n = K_e δ + B_e δ̇ > 0 throughout)."""
    A = np.array([[0.0, 1.0], [-K_E / M, -B_E / M]])
    B = np.array([[0.0], [1.0 / M]])
    return A, B


def exact_eigenvalues(dt: float, Kp: float, Kd: float) -> np.ndarray:
    """The eigenvalues of the sampled loop's one-period map z' = Φ z + Γ τ(z), τ = K_p (x_d − x)
    − K_d ẋ held over T_s = ``dt`` [s]: Φ = e^{A_w T_s}, Γ = ∫₀^{T_s} e^{A_w s} ds B, both read
    off expm([[A_w, B], [0, 0]] T_s); the Jacobian is Φ + Γ K with K = [−K_p, −K_d]."""
    A, B = wall_matrices()
    aug = np.zeros((3, 3))
    aug[:2, :2], aug[:2, 2:] = A, B
    E = expm(aug * dt)
    Phi, Gamma = E[:2, :2], E[:2, 2:]
    K = np.array([[-Kp, -Kd]])
    return np.linalg.eigvals(Phi + Gamma @ K)


def substeps_for(dt: float) -> int:
    """RK4 steps per period N such that the plant's one-period map is (Φ, Γ) to within
    RK4_TOLERANCE = 1e-8 (below the 1e-7 asked, and 100 times below the 1e-6 compared).

    Over a period the torque is held, so the plant is the linear ż = A_w z + B τ, i.e. the
    augmented w = (z, τ), ẇ = F w with F = [[A_w, B], [0, 0]], and one RK4 step of size h is
    the degree-4 Taylor polynomial R(hF) of e^{hF}: ‖e^{hF} − R(hF)‖ ≤ (ωh)⁵/5! · e^{ωh} with
    ω = ‖F‖. N steps compound to at most N e^{ωT_s} times that (‖e^{hF}‖, ‖R(hF)‖ ≤ e^{ωh}).
    The norm is taken in the scaled coordinates (ω₀ x, ẋ, τ), ω₀ = √(K_e/m) = 100 rad/s, where
    F is nearly skew and ω ≈ ω₀ + B_e/m (in raw units ‖F‖₂ ≈ K_e/m = 10⁴ s⁻¹ would be a needless
    bound); a similarity changes no eigenvalue. So N (ωT_s/N)⁵ e^{ωT_s(1 + 1/N)}/120 < 1e-8:
    N = 1 at T_s = 0.5 ms, 2 at 1 ms, 5 at 2 ms, 12 at 4 ms."""
    A, B = wall_matrices()
    F = np.zeros((3, 3))
    F[:2, :2], F[:2, 2:] = A, B
    D = np.diag([math.sqrt(K_E / M), 1.0, 1.0])
    omega = np.linalg.norm(D @ F @ np.linalg.inv(D), 2)
    for n in range(1, 1001):
        x = omega * dt / n
        if n * x**5 * math.exp(omega * dt + x) / 120.0 < RK4_TOLERANCE:
            return n
    raise AssertionError("no substeps ≤ 1000 meet the RK4 bound")


def slider_map(dt: float, Kp: float, Kd: float, periods: int):
    """The period map of the slider's experiment at T_s = dt [s], gains K_p [N/m], K_d
    [N·s/m], starting 10 % deeper than its static equilibrium x* = K_p x_d / (K_p + K_e) [m]
    (so that it moves: the step rule scales each entry by its size along the run)."""
    x_star = Kp * X_D / (Kp + K_E)
    overrides = [
        f"simulation.dt={dt!r}",
        f"simulation.substeps={substeps_for(dt)}",
        f"task.duration={(periods + 10) * dt!r}",
        f"controller.Kp={Kp!r}",
        f"controller.Kd={Kd!r}",
        f"initial_state.q=[{1.1 * x_star!r}]",
    ]
    exp = build_experiment(load_config(CONFIG, overrides), str(CONFIG))
    return period_map(exp, engine="python")


@pytest.mark.parametrize("dt", [0.0005, 0.001, 0.002, 0.004])
@pytest.mark.parametrize("gains", [(1000.0, 20.0), (4000.0, 60.0), (300.0, 2.0)])
def test_slider_config_eigenvalues_match_the_exact_zoh_discretization(dt, gains):
    """The analysis's frozen eigenvalues of the slider config's loop equal the closed form's
    to 1e-6: the plant's two are those of Φ + Γ K (expm of the augmented matrix), and the outer
    loop's two are 1, 1 (its semi-implicit Euler target, which the PD does not read)."""
    Kp, Kd = gains
    pmap = slider_map(dt, Kp, Kd, periods=40)
    assert pmap.names == ("plant.q[0]", "plant.v[0]", "outer_loop.x_t[0]", "outer_loop.dx_t[0]")
    assert pmap.stateless == ("controller (SliderPD)",)  # a user's PD that declares no state
    report = st.analyse(pmap, [10 * dt, 40 * dt])
    exact = exact_eigenvalues(dt, Kp, Kd)
    expected = np.sort_complex(np.concatenate([exact, [1.0, 1.0]]))
    assert len(report.points) == 2
    for p in report.points:
        assert p.in_contact and not p.marked
        assert np.all(p.jacobian[:2, 2:] == 0.0)  # the plant does not see the outer loop
        got = np.sort_complex(p.eigenvalues)
        assert np.max(np.abs(got - expected)) < 1e-6, (got, expected)
        assert p.rho == pytest.approx(max(abs(exact)), abs=1e-6)


@pytest.mark.parametrize("dt", [0.0005, 0.001, 0.002, 0.004])
def test_the_substeps_bound_rk4s_period_map_error(dt):
    """RK4 with ``substeps_for(dt)`` steps per period, as a matrix (R(hF)^N, F the augmented
    [[A_w, B], [0, 0]]), is e^{F T_s} to within RK4_TOLERANCE = 1e-8 in the scaled norm the
    bound uses, and its (Φ + Γ K)'s eigenvalues are the exact ones to 1e-8."""
    A, B = wall_matrices()
    F = np.zeros((3, 3))
    F[:2, :2], F[:2, 2:] = A, B
    n = substeps_for(dt)
    hF = F * dt / n
    R = np.eye(3) + hF + hF @ hF / 2 + hF @ hF @ hF / 6 + hF @ hF @ hF @ hF / 24
    RN, E = np.linalg.matrix_power(R, n), expm(F * dt)
    D = np.diag([math.sqrt(K_E / M), 1.0, 1.0])
    assert np.linalg.norm(D @ (RN - E) @ np.linalg.inv(D), 2) < RK4_TOLERANCE
    for Kp, Kd in [(1000.0, 20.0), (4000.0, 60.0), (300.0, 2.0)]:
        K = np.array([[-Kp, -Kd]])
        rk4 = np.sort_complex(np.linalg.eigvals(RN[:2, :2] + RN[:2, 2:] @ K))
        exact = np.sort_complex(exact_eigenvalues(dt, Kp, Kd))
        assert np.max(np.abs(rk4 - exact)) < RK4_TOLERANCE


@pytest.mark.parametrize(("dt", "gains"), [(0.001, (1000.0, 20.0)), (0.004, (4000.0, 60.0))])
def test_slider_jacobians_agree_on_both_engines(dt, gains):
    """The compiled engine's period map (the PD hosted in the compiled loop) gives the same
    Jacobians as the Python engine's on the slider, to 1e-9 relative (issue 30, both engines)."""
    pmap = slider_map(dt, *gains, periods=40)
    python = st.analyse(pmap, [10 * dt, 40 * dt])
    compiled = st.analyse(period_map(pmap.experiment, engine="compiled"), [10 * dt, 40 * dt])
    for a, b in zip(python.points, compiled.points, strict=True):
        scale = np.max(np.abs(a.jacobian))
        assert np.max(np.abs(a.jacobian - b.jacobian)) <= 1e-9 * scale


def test_slider_at_rest_at_its_equilibrium_matches_the_closed_form():
    """Started exactly at its static equilibrium (the YAML's own initial state, q̇ = 0 along
    the whole run), the slider's eigenvalues still equal the closed form's to 1e-6."""
    exp = build_experiment(load_config(CONFIG), str(CONFIG))  # T_s = 1 ms, K_p 1000, K_d 20
    report = st.analyse(period_map(exp, engine="python"), [0.01, 0.05])
    expected = np.sort_complex(np.concatenate([exact_eigenvalues(0.001, 1000.0, 20.0), [1, 1]]))
    for p in report.points:
        assert np.max(np.abs(np.sort_complex(p.eigenvalues) - expected)) < 1e-6
