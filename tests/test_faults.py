"""Sensor and actuator faults, friction, approach, contact loss: closed forms and properties."""

from __future__ import annotations

import math

import numpy as np
import pytest

from impedance_lab.actuators import CommandDelay, RateLimit, TorqueSaturation
from impedance_lab.environment import (
    Bias,
    ConstantStiffness,
    Delay,
    Dropout,
    LowPass,
    Quantization,
    Saturation,
    SensorChain,
    Wall,
)
from impedance_lab.environment.wall import SurfaceFeature
from impedance_lab.runner import run_config
from impedance_lab.simulation import JointFriction, Plant

from .conftest import CONFIGS

CONTACT = CONFIGS / "contact"
SHORT = ["task.duration=0.6", "task.position.duration=3.0", "task.force.duration=3.0"]


def _feed(model, signal):
    model.reset()
    return np.array([model.measure(np.array(u, float)) for u in signal])


def test_sensor_delay_shifts_by_exactly_k_samples(rng):
    """reading_k = force_{k−d} for k ≥ d (and the first force before), for d = 0 … 5."""
    signal = rng.normal(size=(50, 3))
    for d in range(6):
        out = _feed(Delay(d), signal)
        np.testing.assert_array_equal(out[d:], signal[: len(signal) - d])
        np.testing.assert_array_equal(out[:d], np.repeat(signal[:1], d, axis=0))


def test_lowpass_step_response_is_first_order_at_the_samples():
    """A unit step at t₀ reads 1 − exp(−(t − t₀)/τ) at every sample, τ = 1/(2π f_c)."""
    dt, fc = 1e-3, 20.0
    tau = 1 / (2 * math.pi * fc)
    signal = np.zeros((200, 3))
    signal[40:] = 1.0
    out = _feed(LowPass(fc, dt), signal)
    t = (np.arange(200) - 40) * dt
    expected = np.where(t >= 0, 1 - np.exp(-np.maximum(t, 0) / tau), 0.0)
    np.testing.assert_allclose(out[:, 1], expected, atol=1e-12)


def test_dropouts_hold_the_last_value_at_the_configured_rate():
    """Lost samples repeat the previous reading exactly; over 20 000 seeded samples the loss
    rate is p within 4 binomial standard deviations."""
    p, n = 0.2, 20_000
    signal = np.arange(n, dtype=float)[:, None] * np.ones(3)
    model = Dropout(p, seed=3)
    out = _feed(model, signal)
    held = out[1:, 0] != signal[1:, 0]
    np.testing.assert_array_equal(out[1:][held], out[:-1][held])  # held = previous reading
    np.testing.assert_array_equal(out[~np.r_[False, held]], signal[~np.r_[False, held]])
    assert abs(held.mean() - p) < 4 * math.sqrt(p * (1 - p) / n)
    again = _feed(Dropout(p, seed=3), signal)
    np.testing.assert_array_equal(out, again)  # seeded: repeatable


def test_bias_quantization_saturation_closed_forms(rng):
    """Bias adds b; quantization is q·round(f/q) (error ≤ q/2); saturation clips to ±limit;
    a chain applies them in order."""
    f = rng.normal(0, 50, size=(100, 3))
    np.testing.assert_allclose(_feed(Bias([1.0, -2.0, 0.5]), f), f + [1.0, -2.0, 0.5])
    q = _feed(Quantization(0.25), f)
    assert np.all(np.abs(q - f) <= 0.125 + 1e-12) and np.allclose(q / 0.25, np.round(q / 0.25))
    np.testing.assert_array_equal(_feed(Saturation(30.0), f), np.clip(f, -30, 30))
    chain = SensorChain([Bias([100.0, 0, 0]), Saturation(30.0)])
    assert np.all(_feed(chain, f)[:, 0] == np.clip(f[:, 0] + 100, -30, 30))


def test_actuator_saturation_rate_limit_and_delay(rng):
    """Saturation clips per joint; a rate limit bounds each change by ρ T_s and otherwise
    passes the command; a delay of d periods shifts the commands by d."""
    tau = rng.normal(0, 100, size=(60, 2))
    sat = TorqueSaturation([50.0, 20.0])
    np.testing.assert_array_equal([sat.apply(t) for t in tau], np.clip(tau, [-50, -20], [50, 20]))
    limit = RateLimit([1000.0, 1000.0], 1e-3)
    out = np.array([limit.apply(t) for t in tau])
    assert np.all(np.abs(np.diff(out, axis=0)) <= 1.0 + 1e-12)
    slow = 0.5 * np.cumsum(np.ones((20, 2)), axis=0)  # changes by 0.5 N·m < 1 N·m per period
    limit.reset()
    np.testing.assert_allclose([limit.apply(t) for t in slow], slow)
    delay = CommandDelay(3)
    out = np.array([delay.apply(t) for t in tau])
    np.testing.assert_array_equal(out[3:], tau[:-3])


def test_coulomb_friction_is_mu_fn_against_the_slip(rng):
    """On a sliding contact the wall's friction on the robot has magnitude μ f_n (to the
    regularization's (v_s/|v_t|)²/2) and points against the tangential slip velocity."""
    mu, vs = 0.3, 1e-3
    for _ in range(50):
        n = rng.normal(size=3)
        n /= np.linalg.norm(n)
        wall = Wall(np.zeros(3), n, ConstantStiffness(1e4), 5.0, friction=mu, slip_speed=vs)
        p = -0.004 * n  # 4 mm inside
        v = rng.normal(0, 0.5, 3)
        v_t = v - (v @ n) * n
        fn = wall.normal_force(0.0, p, v)
        ft = wall.force_on_robot(0.0, p, v) - fn * n
        if fn == 0.0 or np.linalg.norm(v_t) < 0.05:
            continue
        rel = (vs / np.linalg.norm(v_t)) ** 2 / 2
        assert np.linalg.norm(ft) == pytest.approx(mu * fn, rel=rel + 1e-12)
        assert ft @ v_t / (np.linalg.norm(ft) * np.linalg.norm(v_t)) == pytest.approx(
            -1.0, abs=1e-12
        )
        assert abs(ft @ n) < 1e-12 * fn


def test_gap_and_step_of_the_surface():
    """Over a gap there is no force at any depth; over a step the surface is ``depth`` deeper."""
    step = SurfaceFeature(np.array([0.0, 1.0, 0.0]), 0.1, 0.2, 0.003)
    gap = SurfaceFeature(np.array([0.0, 1.0, 0.0]), 0.3, 0.4, None)
    wall = Wall(np.zeros(3), [-1, 0, 0], ConstantStiffness(1e4), 0.0, features=[step, gap])
    v = np.zeros(3)
    assert wall.normal_force(0.0, [0.005, 0.0, 0], v) == pytest.approx(50.0)
    assert wall.normal_force(0.0, [0.005, 0.15, 0], v) == pytest.approx(20.0)  # 3 mm deeper
    assert wall.normal_force(0.0, [0.05, 0.35, 0], v) == 0.0


def test_joint_friction_opposes_motion_and_only_in_the_plant(paper_robot):
    """τ_f = −b q̇ − τ_c q̇/sqrt(q̇² + ω_s²): it opposes q̇, is −b q̇ − τ_c sign(q̇) for
    |q̇| ≫ ω_s; the plant's acceleration changes by M⁻¹ τ_f."""
    jf = JointFriction(np.array([2.0, 1.0]), np.array([3.0, 0.5]), 1e-3)
    dq = np.array([0.7, -1.3])
    np.testing.assert_allclose(
        jf.torque(dq), -jf.viscous * dq - jf.coulomb * np.sign(dq), rtol=1e-5
    )
    q = np.array([-1.0, 1.2])
    free, rough = Plant(paper_robot, None), Plant(paper_robot, None, joint_friction=jf)
    free._tau = rough._tau = np.zeros(2)
    delta = rough.acceleration(0.0, q, dq) - free.acceleration(0.0, q, dq)
    np.testing.assert_allclose(
        delta, np.linalg.solve(paper_robot.mass_matrix(q), jf.torque(dq)), atol=1e-9
    )


def test_approach_force_is_zero_before_first_contact_then_positive():
    """Starting 20 mm from the wall: f_e is exactly 0 until the first contact sample, positive
    right after it, and the run (an impact included) ends ok with bounded force error."""
    for name in ("approach_dac", "approach_iac", "approach_baseline"):
        run = run_config(CONTACT / f"{name}.yaml")
        f, m = run.result.f_e, run.metrics
        first = int(np.argmax(f > 0))
        assert m.status == "ok" and np.all(f[:first] == 0.0) and f[first] > 0
        assert 0.5 < m.first_contact_t < 1.2 and np.all(np.isfinite(f))
        assert np.abs(run.result.f_d - f)[-500:].max() < 1.0  # settled on the paper's task


def test_energy_balances_through_an_impact(paper_robot):
    """An arm thrown at a wall from 30 mm away, friction on: kinetic + potential + spring
    energy falls by exactly what the contact dissipates (damper, clamp, friction), to 1e-4
    of the energy exchanged (RK4 at 0.05 ms, trapezoidal power integral)."""
    Ke, Be, mu = 2e4, 10.0, 0.3
    x0 = float(paper_robot.tool_pose(np.array([-1.4, 1.3])).position_tool_in_world[0])
    wall = Wall([x0 + 0.03, 0, 0], [-1, 0, 0], ConstantStiffness(Ke), Be, friction=mu)
    plant = Plant(paper_robot, wall)
    y, h = np.array([-1.4, 1.3, 1.0, 1.5]), 5e-5

    def energy(y):
        c = plant.contact(0.0, y[:2], y[2:])
        spring = 0.5 * Ke * max(c.penetration, 0.0) ** 2
        return (
            paper_robot.kinetic_energy(y[:2], y[2:]) + paper_robot.potential_energy(y[:2]) + spring
        )

    def loss_rate(y):  # power leaving the arm + spring: −(F_wall · v) − K δ δ̇
        c = plant.contact(0.0, y[:2], y[2:])
        if c.penetration <= 0:
            return 0.0
        v = c.velocity_tool_in_world
        rate = -float(wall.normal @ v)  # δ̇
        return float(c.force_on_environment @ v) - Ke * c.penetration * rate

    e0, lost, prev, peak = energy(y), 0.0, loss_rate(y), 0.0
    for k in range(8000):
        y = plant.step(k * h, y, np.zeros(2), h)
        now = loss_rate(y)
        lost += 0.5 * h * (now + prev)
        prev = now
        peak = max(peak, 0.5 * Ke * max(plant.contact(0.0, y[:2], y[2:]).penetration, 0) ** 2)
    assert peak > 0.01 and lost > 0.0
    assert energy(y) + lost == pytest.approx(e0, abs=1e-4 * max(peak, lost))


def test_contact_loss_force_is_exactly_zero_off_the_wall():
    """While the tool is off the retreated wall (penetration ≤ 0) f_e is exactly 0, and the
    IAC's pure ∫Δf winds up by f_d per second there; conditional integration holds it."""
    runs = {}
    for name in ("contact_loss_iac", "contact_loss_iac_antiwindup"):
        run = run_config(
            CONTACT / f"{name}.yaml",
            ["task.duration=1.6", "task.position.duration=3.0", "task.force.duration=3.0"],
        )
        runs[name] = run.result
    res = runs["contact_loss_iac"]
    wall_x = 0.432 + np.interp(res.t, [0.0, 1.4, 1.41, 1.71, 1.76], [0, 0, 0.03, 0.03, 0])
    off = res.x[:, 0] < wall_x
    assert off.sum() > 50 and np.all(res.f_e[off] == 0.0)
    lost = np.nonzero(off & (res.t > 1.4))[0]
    i0, i1 = lost[0], lost[-1]
    grew = res.states["norm_force_integral"][i1] - res.states["norm_force_integral"][i0]
    expected = np.sum(res.f_d[i0:i1]) * res.dt  # ∫ f_d dt over the loss
    assert grew == pytest.approx(expected, rel=0.02)
    held = runs["contact_loss_iac_antiwindup"].states["norm_force_integral"]
    assert abs(held[i1] - held[i0]) < 0.05 * grew


@pytest.mark.parametrize(
    ("override", "key"),
    [
        ("environment.friction={mu: -0.1}", "environment.friction.mu"),
        (
            "environment.sensor_faults=[{kind: delay, samples: 1.5}]",
            "environment.sensor_faults[0].samples",
        ),
        (
            "environment.sensor_faults=[{kind: lowpass, cutoff: 600}]",
            "environment.sensor_faults[0].cutoff",
        ),
        (
            "environment.sensor_faults=[{kind: dropout, probability: 1.5}]",
            "environment.sensor_faults[0].probability",
        ),
        (
            "simulation.actuator_faults=[{kind: rate_limit, rate: [1, 2, 3]}]",
            "simulation.actuator_faults[0].rate",
        ),
    ],
)
def test_new_keys_are_validated_with_their_dotted_key(override, key):
    """Negative μ, a non-integer delay, a cutoff above Nyquist, a probability outside [0, 1]
    and a wrong-length rate are refused naming the dotted key."""
    from impedance_lab.config import build_experiment, load_config
    from impedance_lab.exceptions import ConfigError

    with pytest.raises(ConfigError) as info:
        build_experiment(load_config(CONFIGS / "paper" / "dac_1ms.yaml", [override]))
    assert info.value.problems[0][0] == key, info.value.problems


def test_faults_are_recorded_and_a_noisy_run_plots_both_forces(tmp_path):
    """Every fault model is named in metrics.json; the plot is written (true and measured)."""
    import json

    from impedance_lab.cli import main

    out = tmp_path / "run"
    args = ["run", str(CONFIGS / "paper" / "iac_1ms.yaml"), "--out", str(out)]
    for s in [
        *SHORT,
        "environment.sensor_faults=[{kind: bias, value: [0.5, 0, 0]}, {kind: delay, samples: 2}]",
        "simulation.actuator_faults=[{kind: saturation, limit: 400}]",
    ]:
        args += ["--set", s]
    assert main(args) == 0
    faults = json.loads((out / "metrics.json").read_text())["faults"]
    assert any("Bias" in f and "Delay" in f for f in faults) and any(
        "TorqueSaturation" in f for f in faults
    )
    assert (out / "plot.png").stat().st_size > 10_000
