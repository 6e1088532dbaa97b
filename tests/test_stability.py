"""The stability analysis (impedance_lab.analysis.stability): its numeric core against closed
forms, and the command's outputs."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pytest
from scipy.linalg import expm

from impedance_lab.analysis import stability as st


# --------------------------------------------------------------------------- a closed form
@dataclass(frozen=True)
class _Samples:
    times: np.ndarray
    z: np.ndarray
    in_contact: np.ndarray
    near_change: np.ndarray


class WallPD:
    """A 1-DOF mass m [kg] pressing a spring-damper wall (k_e [N/m], b_e [N·s/m]) under a PD
    (K_p [N/m], K_d [N·s/m]) on the sampled position and speed, the force held over T_s (zero-
    order hold), pushing towards x_d [m] beyond the wall: the period map of the protocol
    (names, groups, dt, states_at, step_from, contact_at), the plant integrated by RK4 with
    ``substeps`` steps per period as the loop does. z = (x [m], v [m/s]), x > 0 in the wall."""

    def __init__(
        self, dt, m=1.0, k_e=1.0e4, b_e=5.0, K_p=400.0, K_d=20.0, x_d=0.01, f0=0.0, substeps=64
    ):
        self.dt, self.m, self.k_e, self.b_e = dt, m, k_e, b_e
        self.K_p, self.K_d, self.x_d, self.substeps = K_p, K_d, x_d, substeps
        self.f0 = f0  # a constant push [N] (affine: it moves the equilibrium, not J)
        self.names = ("plant.q[0]", "plant.v[0]")
        self.groups = ("plant", "plant")
        self.size = 2
        self.engine = "python"

    def _f(self, z, u):
        x, v = z
        wall = -self.k_e * x - self.b_e * v if x > 0 else 0.0
        return np.array([v, (u + wall) / self.m])

    def step_from(self, z, t):
        z = np.asarray(z, float)
        u = self.K_p * (self.x_d - z[0]) - self.K_d * z[1] + self.f0  # held over the period
        h = self.dt / self.substeps
        for _ in range(self.substeps):
            k1 = self._f(z, u)
            k2 = self._f(z + h / 2 * k1, u)
            k3 = self._f(z + h / 2 * k2, u)
            k4 = self._f(z + h * k3, u)
            z = z + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
        return z

    def contact_at(self, z, t):
        return bool(z[0] > 0)

    def states_at(self, times):
        ks = sorted({round(t / self.dt) for t in times})
        # pressing at its equilibrium K_p (x_d − x) = k_e x (+ 10 % off it, to move)
        z = np.array([1.1 * (self.K_p * self.x_d + self.f0) / (self.K_p + self.k_e), 0.0])
        if self.k_e == 0.0 or self.x_d < 0:
            z = np.array([0.001, 0.0])
        out, k = [], 0
        for target in ks:
            while k < target:
                z = self.step_from(z, k * self.dt)
                k += 1
            out.append(z.copy())
        Z = np.array(out)
        return _Samples(np.array(ks) * self.dt, Z, Z[:, 0] > 0, np.zeros(len(ks), bool))

    def exact_eigenvalues(self):
        """The eigenvalues of the ZOH discretization: Φ − Γ K, (Φ, Γ) from expm of the
        augmented matrix [[A, B], [0, 0]] T_s (contact: the wall's spring-damper is linear)."""
        A = np.array([[0.0, 1.0], [-self.k_e / self.m, -self.b_e / self.m]])
        B = np.array([[0.0], [1.0 / self.m]])
        M = np.zeros((3, 3))
        M[:2, :2], M[:2, 2:] = A, B
        E = expm(M * self.dt)
        Phi, Gamma = E[:2, :2], E[:2, 2:]
        K = np.array([[self.K_p, self.K_d]])
        return np.linalg.eigvals(Phi - Gamma @ K)


def _match(a, b):
    """Largest distance between two sets of eigenvalues, paired greedily."""
    b = list(b)
    worst = 0.0
    for x in a:
        j = int(np.argmin([abs(x - y) for y in b]))
        worst = max(worst, abs(x - b.pop(j)))
    return worst


@pytest.mark.parametrize("dt", [0.0005, 0.001, 0.002, 0.004])
@pytest.mark.parametrize("gains", [(400.0, 20.0), (4000.0, 60.0), (100.0, 2.0)])
def test_zoh_pd_wall_eigenvalues_match_the_exact_discretization(dt, gains):
    """The frozen eigenvalues of a 1-DOF mass on a spring-damper wall under a ZOH PD equal
    those of the exact ZOH discretization (expm of the augmented matrix) to 1e-6."""
    pmap = WallPD(dt, K_p=gains[0], K_d=gains[1])
    report = st.analyse(pmap, [10 * dt, 40 * dt])
    exact = pmap.exact_eigenvalues()
    for p in report.points:
        assert p.in_contact and not p.marked
        assert _match(p.eigenvalues, exact) < 1e-6
        assert p.rho == pytest.approx(max(abs(exact)), abs=1e-6)


def test_dominant_mode_frequency_and_damping_are_those_of_log_lambda():
    """The dominant mode's f and ζ are |Im s|/2π and −Re s/|s| of s = log λ / T_s: for the
    ZOH wall they equal the continuous closed loop's (ω_n, ζ) mapped by λ = e^{sT_s}."""
    dt = 0.001
    pmap = WallPD(dt, K_p=0.0, K_d=0.0, b_e=20.0, f0=50.0)  # the bare wall: s = −b/2m ± iω_d
    report = st.analyse(pmap, [0.01])
    wn = math.sqrt(pmap.k_e / pmap.m)
    zeta = pmap.b_e / (2 * math.sqrt(pmap.k_e * pmap.m))
    mode = report.points[0].dominant
    assert mode.frequency_hz == pytest.approx(wn * math.sqrt(1 - zeta**2) / (2 * math.pi), rel=1e-6)
    assert mode.damping_ratio == pytest.approx(zeta, rel=1e-5)


def test_out_of_contact_is_marked():
    """A state in free space (x < 0, off the wall) is marked as linearized in its own mode,
    and its eigenvalues are those of the free mass under the PD (the wall absent)."""
    dt = 0.001
    pmap = WallPD(dt, x_d=-0.05)  # the PD pulls it off the wall
    report = st.analyse(pmap, [0.5])
    p = report.points[0]
    assert not p.in_contact and p.marked
    free = WallPD(dt, k_e=0.0, b_e=0.0)
    assert _match(p.eigenvalues, free.exact_eigenvalues()) < 1e-6


# --------------------------------------------------------------------------- the core
def test_participation_does_not_depend_on_the_units_of_the_states():
    """Participation factors |w_i v_i| are invariant under a change of units z → D z (D
    diagonal): the shares of a mode are the same for J and D J D⁻¹."""
    rng = np.random.default_rng(3)
    J = rng.normal(size=(5, 5))
    D = np.diag([1e-3, 1.0, 1e3, 10.0, 1e6])
    groups = ("plant", "plant", "adaptation", "integrals", "outer_loop")
    a = st.dominant_mode(J, 0.001, tuple("abcde"), groups)[1].participation
    b = st.dominant_mode(D @ J @ np.linalg.inv(D), 0.001, tuple("abcde"), groups)[1].participation
    assert a.keys() == b.keys()
    for g in a:
        assert a[g] == pytest.approx(b[g], abs=1e-9)
    assert sum(a.values()) == pytest.approx(1.0)


def test_participation_of_a_decoupled_mode_is_its_own_group():
    """A block-diagonal J: the dominant mode lives entirely in its own block's group."""
    J = np.diag([0.5, 0.6, 1.02, 0.3])
    J[0, 1] = 0.1
    mode = st.dominant_mode(
        J, 0.002, ("q", "v", "k", "i"), ("plant", "plant", "adaptation", "integrals")
    )[1]
    assert mode.participation["adaptation"] == pytest.approx(1.0)
    assert mode.states[0] == "k"


def test_growth_rate_of_a_frozen_map_is_log_rho_over_ts():
    """For a constant, non-normal J the window's growth rate is log ρ / T_s exactly for any W
    (no transient of the non-normal part), and stays finite where the plain product would
    overflow (1e3²⁰⁰)."""
    dt = 0.002
    J = np.array([[1.01, 50.0], [0.0, 0.9]])
    for W in (1, 3, 10, 400):
        assert st.growth_rate([J] * W, dt) == pytest.approx(math.log(1.01) / dt, rel=1e-9)
    huge = st.growth_rate([np.diag([1e3, 1e-3])] * 200, dt)
    assert huge == pytest.approx(math.log(1e3) / dt, rel=1e-12)


def test_growth_rate_does_not_depend_on_the_units_of_the_states():
    """The window rate of D J_j D⁻¹ equals that of J_j (ρ of a product is a similarity
    invariant), for states whose units differ by 10⁶ (the analysis multiplies in coordinates
    scaled by each entry's size, so its products see no such spread)."""
    rng = np.random.default_rng(7)
    Js = [0.4 * rng.normal(size=(4, 4)) for _ in range(6)]
    D = np.diag([1e-3, 1.0, 30.0, 1e3])
    Di = np.linalg.inv(D)
    a = st.growth_rate(Js, 0.001)
    b = st.growth_rate([D @ J @ Di for J in Js], 0.001)
    assert a == pytest.approx(b, rel=1e-8)


def test_growth_rate_sees_a_time_varying_instability_frozen_eigenvalues_miss():
    """Two Jacobians each with ρ < 1 whose product has ρ > 1: the frozen eigenvalues say
    stable, the growth rate over the alternating product says unstable, log ρ(J₂J₁) / 2T_s."""
    dt = 0.001
    J1 = np.array([[0.1, 2.0], [0.0, 0.5]])
    J2 = np.array([[0.5, 0.0], [2.0, 0.1]])
    assert max(abs(np.linalg.eigvals(J1))) < 1 and max(abs(np.linalg.eigvals(J2))) < 1
    rate = st.growth_rate([J1, J2] * 10, dt)
    expected = math.log(max(abs(np.linalg.eigvals(J2 @ J1)))) / (2 * dt)
    assert rate > 0
    assert rate == pytest.approx(expected, rel=1e-9)


def test_growth_rate_leaves_neutral_directions_out():
    """Integrator directions (λ = 1) do not count: a window of diag(1, 0.9) grows at
    log 0.9 / T_s, not 0."""
    dt = 0.002
    rate = st.growth_rate([np.diag([1.0, 0.9])] * 5, dt, st.NEUTRAL_RATE)
    assert rate == pytest.approx(math.log(0.9) / dt, rel=1e-9)


def test_jacobian_step_rule_is_relative_and_exact_in_floating_point():
    """h_i = ε^(1/3)·max(|z_i|, s_i), and z_i ± h_i are representable exactly."""
    z = np.array([0.0, 1.0, -3.0e4, 2.5e-7])
    s = np.array([2.0, 0.5, 1.0, 1e-3])
    h = st.step_sizes(z, s)
    assert np.allclose(h, st.RELATIVE_STEP * np.maximum(np.abs(z), s), rtol=1e-12)
    assert np.all((z + h) - z == h)


def test_bisection_brackets_the_edge_of_a_known_stability_boundary():
    """With a verdict stable iff T_s < 3.3 ms, the listed periods 1…6 ms give 3 ms stable and
    4 ms unstable, and four bisections bracket 3.3 ms within 1/16 of the step."""

    def evaluate(p):
        rate = p - 0.0033
        return st.PeriodVerdict(p, rate < 0, rate, 1 + rate, 1.0, None)

    edge = st.largest_stable_period(evaluate, [0.006, 0.001, 0.002, 0.003, 0.004, 0.005])
    assert edge.period <= 0.0033 < edge.first_unstable
    assert edge.first_unstable - edge.period <= 0.001 / 16 + 1e-12
    assert sum(v.bisection for v in edge.verdicts) == 4


@pytest.mark.parametrize("periods", [[], [0.001, -0.002], [0.0], [math.nan]])
def test_bad_period_lists_are_refused(periods):
    """An empty list, or a period ≤ 0 or not finite, is a StabilityError (one line, exit 2)."""
    with pytest.raises(st.StabilityError, match="--periods"):
        st.check_periods(periods)


def test_times_outside_the_run_are_refused():
    """A time at or before 0 (the loop's reset) or at or after the run's end is a
    StabilityError naming it; times inside pass unchanged."""
    for bad in ([0.5, 3.5], [0.0], [-1.0], [3.0], [math.inf]):
        with pytest.raises(st.StabilityError, match="outside the run"):
            st.check_times(bad, 3.0)
    assert st.check_times([0.001, 2.999], 3.0) == [0.001, 2.999]


def test_windows_follow_the_run_and_report_is_plain_json():
    """The growth window over W periods of the ZOH wall equals the QR rate of the W Jacobians
    taken one by one; the report's as_dict is plain JSON (json.dumps takes it)."""
    import json

    dt = 0.001
    pmap = WallPD(dt)
    report = st.analyse(pmap, [0.02], window=6)
    (w,) = report.windows
    assert w.periods == 6
    samples = pmap.states_at([0.02 + j * dt for j in range(6)])
    scale = np.max(np.abs(samples.z), axis=0)
    Js = [
        st.jacobian(lambda x, t=t: pmap.step_from(x, t), z, st.step_sizes(z, scale))
        * scale[None, :]
        / scale[:, None]
        for t, z in zip(samples.times, samples.z, strict=True)
    ]
    assert w.rate == pytest.approx(st.growth_rate(Js, dt, st.NEUTRAL_RATE), rel=1e-12)
    json.dumps(report.as_dict())


def test_neutral_integrator_modes_are_left_out_of_rho():
    """An eigenvalue at 1 (an estimate the regressor does not see: a pure integrator) is
    neutral: counted, and ρ is the largest modulus of the others; a mode at 1 + 1e-3 (a
    growth of 0.5 1/s at 2 ms) is not neutral."""
    dt = 0.002
    J = np.diag([1.0, 1.0 + 1e-9, 0.95, -0.5])
    _, mode, neutral = st.dominant_mode(
        J, dt, tuple("abcd"), ("adaptation",) * 2 + ("plant",) * 2, st.NEUTRAL_RATE
    )
    assert neutral == 2 and mode.modulus == pytest.approx(0.95)
    J[1, 1] = 1.0 + 1e-3
    assert st.dominant_mode(J, dt, neutral_rate=st.NEUTRAL_RATE)[1].modulus == pytest.approx(1.001)
