"""The discretization rules (controllers/rules.py) against their closed forms, in the laws that
use them, and in the limit T_s → 0."""

from __future__ import annotations

import numpy as np
import pytest

from impedance_lab.config import load_config
from impedance_lab.controllers import DirectAdaptiveController, PassivityAdaptiveController
from impedance_lab.controllers.rules import RULES, DiscreteIntegral
from impedance_lab.runner import build_experiment

from .conftest import CONFIGS
from .test_controllers import _sample_and_target


def _values(rule: str, dt: float, us: np.ndarray, leak: float = 0.0, held=None) -> np.ndarray:
    """The value I_k a law uses at each sample k of the sequence ``us`` (k, n)."""
    integral = DiscreteIntegral(rule, dt, us.shape[1], leak)
    out = []
    for k, u in enumerate(us):
        h = bool(held[k]) if held is not None else False
        integral.before(u, h)
        out.append(integral.value.copy())
        integral.after(u, h)
    return np.array(out)


def test_each_rule_is_its_sum_exactly(rng):
    """On a random sequence u_j: forward I_k = Σ_{j<k} T_s u_j, backward Σ_{j≤k} T_s u_j,
    trapezoid Σ_{j<k} T_s (u_j + u_{j+1})/2 — equal bit for bit to the running sums."""
    dt, us = 1e-3, rng.normal(0.0, 5.0, (200, 2))
    zero = np.zeros((1, 2))
    forward = np.concatenate([zero, np.cumsum(dt * us, axis=0)[:-1]])
    backward = np.cumsum(dt * us, axis=0)
    trapezoid = np.concatenate([zero, np.cumsum((0.5 * dt) * (us[:-1] + us[1:]), axis=0)])
    np.testing.assert_array_equal(_values("forward", dt, us), forward)
    np.testing.assert_array_equal(_values("backward", dt, us), backward)
    np.testing.assert_array_equal(_values("trapezoid", dt, us), trapezoid)


def test_the_sums_of_a_linear_signal_are_their_closed_forms():
    """u(t) = a + b t sampled at t_j = j T_s: forward gives a t_k + b t_k²/2 − b T_s t_k/2,
    backward a (t_k + T_s) + b t_k²/2 + b T_s t_k/2, trapezoid the exact integral
    a t_k + b t_k²/2 (to 1e-12 relative)."""
    dt, a, b = 2e-3, 3.0, -7.0
    t = dt * np.arange(500)
    us = (a + b * t)[:, None]
    exact = a * t + b * t**2 / 2
    cases = {
        "forward": exact - b * dt * t / 2,
        "backward": a * (t + dt) + b * t**2 / 2 + b * dt * t / 2,
        "trapezoid": exact,
    }
    for rule, want in cases.items():
        np.testing.assert_allclose(_values(rule, dt, us)[:, 0], want, rtol=1e-12, atol=1e-14)


def test_a_leaky_integral_of_a_constant_is_each_rules_geometric_series():
    """d/dt I = u − L I with u constant: forward I_k = (u/L)(1 − (1 − T_s L)^k) (explicit),
    backward (u/L)(1 − (1 + T_s L)^−(k+1)) (implicit), trapezoid (u/L)(1 − ρ^k) with
    ρ = (1 − T_s L/2)/(1 + T_s L/2); each tends to u/L, the continuous steady state."""
    dt, leak, u = 1e-3, 20.0, 4.0
    k = np.arange(400)
    us = np.full((400, 1), u)
    rho = (1 - dt * leak / 2) / (1 + dt * leak / 2)
    cases = {
        "forward": u / leak * (1 - (1 - dt * leak) ** k),
        "backward": u / leak * (1 - (1 + dt * leak) ** -(k + 1.0)),
        "trapezoid": u / leak * (1 - rho**k),
    }
    for rule, want in cases.items():
        np.testing.assert_allclose(_values(rule, dt, us, leak)[:, 0], want, rtol=1e-12)


def test_a_held_sample_freezes_the_integral_and_the_trapezoid_restarts():
    """With samples 3 and 4 held: forward and backward drop those samples' terms; the
    trapezoid drops every interval touching a held sample (2–3, 3–4, 4–5)."""
    dt, us = 1.0, np.arange(1.0, 9.0)[:, None]  # u_j = j + 1
    held = np.zeros(8, bool)
    held[[3, 4]] = True
    mask = np.where(held, 0.0, us[:, 0])
    np.testing.assert_array_equal(
        _values("forward", dt, us, held=held)[:, 0], np.concatenate([[0.0], np.cumsum(mask)[:-1]])
    )
    np.testing.assert_array_equal(_values("backward", dt, us, held=held)[:, 0], np.cumsum(mask))
    trap = [0.0]
    for j in range(1, 8):
        skip = held[j] or held[j - 1]
        trap.append(trap[-1] + (0.0 if skip else (us[j - 1, 0] + us[j, 0]) / 2))
    np.testing.assert_array_equal(_values("trapezoid", dt, us, held=held)[:, 0], trap)


def test_an_unknown_rule_is_refused():
    """A rule outside forward | backward | trapezoid raises ValueError naming the choices."""
    with pytest.raises(ValueError, match="forward, backward, trapezoid"):
        DiscreteIntegral("midpoint", 1e-3, 2)


def test_dac_backward_and_trapezoid_gains_follow_their_updates(paper_robot, rng):
    """DAC, fixed sample: backward's first τ already uses f_a = T_s β σ / (1 + T_s α) (and A,
    B, K_a alike); the trapezoid's first τ uses the initial (zero) gains and its second
    f_a = ((1 − T_s α/2)·0 + T_s β (σ + σ)/2) / (1 + T_s α/2)."""
    dt, lam, beta, alpha = 1e-3, 30.0, 2.0, 0.5
    s, t = _sample_and_target(paper_robot, rng)
    e, de = t.x - s.x, t.dx - s.dx
    sigma, ddx_r, dx_r = de + lam * e, t.ddx + lam * de, t.dx + lam * e
    J = s.kinematics.jacobian
    K1 = np.diag([3500.0, 3500.0])

    def f_c(f_a, A, B, K_a):
        return J.T @ (A @ ddx_r + B @ dx_r + f_a + s.force + (K1 + K_a) @ sigma)

    back = DirectAdaptiveController(
        paper_robot, dt, [3500, 3500], lam, alpha0=alpha, beta=beta, adaptation_rule="backward"
    )
    g = dt * beta / (1 + dt * alpha)
    gains = (
        g * sigma,
        g * np.outer(sigma, ddx_r),
        g * np.outer(sigma, dx_r),
        g * np.outer(sigma, sigma),
    )
    np.testing.assert_allclose(back.compute(s, t), f_c(*gains), rtol=1e-12)
    np.testing.assert_allclose(back.f_a, gains[0], rtol=1e-14)
    trap = DirectAdaptiveController(
        paper_robot, dt, [3500, 3500], lam, alpha0=alpha, beta=beta, adaptation_rule="trapezoid"
    )
    zero = (np.zeros(2), *(np.zeros((2, 2)),) * 3)
    np.testing.assert_allclose(trap.compute(s, t), f_c(*zero), rtol=1e-12)
    g = dt * beta / (1 + dt * alpha / 2)
    gains = (
        g * sigma,
        g * np.outer(sigma, ddx_r),
        g * np.outer(sigma, dx_r),
        g * np.outer(sigma, sigma),
    )
    np.testing.assert_allclose(trap.compute(s, t), f_c(*gains), rtol=1e-12)


def test_iac_backward_adaptation_uses_the_updated_estimate_in_eq22(paper_robot, rng):
    """IAC, fixed sample: with adaptation_rule backward the first τ is eq. 22 with
    p̂ = p̂(0) + T_s Γ⁻¹ Wᵀ (q̇_r − q̇), i.e. the forward law's second estimate; with
    integral_rule backward the first ẋ_r already holds λ₂ T_s Δf (eq. 20)."""
    from impedance_lab.robot import PaperParameterization

    P = PaperParameterization(paper_robot)
    p0 = P.true_parameters() * 0.9
    args = dict(K_D=[1500, 1500], gamma=0.02, p0=p0, lambda1=30.0, lambda2=0.15)
    s, t = _sample_and_target(paper_robot, rng)
    fwd = PassivityAdaptiveController(paper_robot, 1e-3, P, **args)
    fwd.compute(s, t)
    p1 = fwd.p_hat.copy()
    back = PassivityAdaptiveController(paper_robot, 1e-3, P, **args, adaptation_rule="backward")
    tau = back.compute(s, t)
    np.testing.assert_array_equal(back.p_hat, p1)
    ref = PassivityAdaptiveController(paper_robot, 1e-3, P, **{**args, "p0": p1}, adapt=False)
    np.testing.assert_allclose(tau, ref.compute(s, t), rtol=1e-12)
    ib = PassivityAdaptiveController(paper_robot, 1e-3, P, **args, integral_rule="backward")
    ib.compute(s, t)
    np.testing.assert_allclose(ib.force_integral, 1e-3 * (t.selection @ (t.f_d - s.force)))


def _run(config: str, overrides: list[str]):
    path = CONFIGS / "paper" / config
    exp = build_experiment(load_config(path, overrides), str(path))
    res = exp.run()
    assert res.status == "ok"
    return res


@pytest.mark.parametrize(
    ("config", "key"),
    [("iac_1ms.yaml", "integral_rule"), ("iac_1ms.yaml", "adaptation_rule"),
     ("dac_1ms.yaml", "adaptation_rule")],
)  # fmt: skip
def test_the_rules_converge_to_one_run_as_the_sample_period_shrinks(config, key):
    """The paper's run (0.5 s; λ₂ = 0.5 for the IAC, to make ∫Δf matter) at T_s = 1, 0.5,
    0.25 ms: the largest |f_e| difference between backward and forward, and between trapezoid
    and forward, on the common 1 ms grid, falls at least 1.6× per halving of T_s (first
    order: 2×)."""
    base = ["task.duration=0.5"] + (["controller.lambda2=0.5"] if "iac" in config else [])
    gaps = {r: [] for r in RULES[1:]}
    for dt in (0.001, 0.0005, 0.00025):
        runs = {
            r: _run(config, [*base, f"simulation.dt={dt}", f"controller.{key}={r}"]) for r in RULES
        }
        stride = round(0.001 / dt)
        ref = runs["forward"].f_e[::stride]
        for r in RULES[1:]:
            gaps[r].append(float(np.max(np.abs(runs[r].f_e[::stride] - ref))))
    for r, g in gaps.items():
        assert g[0] > g[1] * 1.6 and g[1] > g[2] * 1.6, (r, g)


def test_the_forward_update_applied_before_tau_is_backward_up_to_ts_times_the_leak(rng):
    """The one other order (the explicit update X_k = (1 − T_s L) X_{k−1} + T_s u_k applied
    before τ_k instead of after it) is not a rule of its own: without a leak (the IAC's p̂ and
    every ∫Δf) it equals backward bit for bit in exact sums, and with a leak L (the DAC's α_i)
    each step differs from backward's by T_s L × that step's increment, to second order
    (|Δ| ≤ 1.01 · T_s L · |T_s u_k − T_s L X_{k−1}|)."""
    dt, us = 1e-3, rng.normal(0.0, 5.0, (300, 2))
    explicit_before = np.cumsum(dt * us, axis=0)  # forward's update, moved before τ_k
    np.testing.assert_allclose(_values("backward", dt, us), explicit_before, rtol=1e-12)
    for leak in (0.001, 10.0):  # the paper's α_i0 [1/s], an α_i of α_i1 ‖ẋ‖ = 10 1/s
        implicit = _values("backward", dt, us, leak)
        prev = np.vstack([np.zeros((1, 2)), implicit[:-1]])
        step = dt * us - dt * leak * prev
        one_step_explicit = prev + step  # the explicit update from the same X_{k−1}
        gap = np.abs(one_step_explicit - implicit)
        assert np.all(gap <= 1.01 * dt * leak * np.abs(step) + 1e-15), leak
        assert gap.max() > 0.5 * dt * leak * np.abs(step).max() * 1e-3  # not identical
