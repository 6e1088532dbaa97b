"""The plant and the fixed-step loop: integrator identity, energy balance, divergence."""

from __future__ import annotations

import numpy as np
import pytest

from impedance_lab.environment import ConstantStiffness, Wall
from impedance_lab.simulation import Plant, rk4_step

from .conftest import CONFIGS


def test_plant_step_is_classic_rk4_to_the_last_bit(paper_robot, rng):
    """Plant.step (RK4 written on q, q̇) equals rk4_step on ẏ = (q̇, q̈) exactly, in and out
    of contact, with 1 and 3 substeps."""
    wall = Wall([0.432, 0, 0], [-1, 0, 0], ConstantStiffness(1e4), 5.0)
    plant = Plant(paper_robot, wall)
    for _ in range(10):
        q = np.array([-np.pi / 2, np.pi / 2]) + rng.normal(0, 0.05, 2)
        y = np.concatenate([q, rng.normal(0, 0.3, 2)])
        tau = rng.normal(0, 20, 2)
        for substeps in (1, 3):
            plant.substeps = substeps
            got = plant.step(0.2, y, tau, 1e-3)
            plant._tau = tau
            expected, h = y, 1e-3 / substeps
            for i in range(substeps):
                expected = rk4_step(plant.derivative, 0.2 + i * h, expected, h)
            np.testing.assert_array_equal(got, expected)


def test_contact_energy_balance(paper_robot):
    """Free arm (τ = 0) falling onto a stiff wall: kinetic + potential + spring energy at the
    end equals the start minus the energy the contact dissipated, to 2e-4 of the energy
    exchanged. The dissipation rate is f_n δ̇ − K δ δ̇ (= B_e δ̇² while the unilateral law does
    not clamp; −K δ δ̇ ≥ 0 while it does, the spring energy the wall does not give back as the
    tool leaves faster than the wall recovers). RK4 at 0.1 ms, trapezoidal integral; the
    force switches on discontinuously at touch-down, which bounds the accuracy."""
    Be, Ke = 20.0, 2e4
    wall = Wall([0.5, 0, 0], [-1, 0, 0], ConstantStiffness(Ke), Be)
    plant = Plant(paper_robot, wall)
    h = 1e-4
    y = np.array([-1.3, 1.2, 1.5, 0.0])

    def energy(y):
        c = plant.contact(0.0, y[:2], y[2:])
        spring = 0.5 * Ke * max(c.penetration, 0.0) ** 2
        return (
            paper_robot.kinetic_energy(y[:2], y[2:]) + paper_robot.potential_energy(y[:2]) + spring
        )

    def dissipation_rate(y):
        c = plant.contact(0.0, y[:2], y[2:])
        if c.penetration <= 0:
            return 0.0
        rate = -float(wall.normal @ c.velocity_tool_in_world)  # δ̇ [m/s]
        return c.normal_force * rate - Ke * c.penetration * rate

    e0, dissipated, touched, exchanged = energy(y), 0.0, False, 0.0
    p_prev = dissipation_rate(y)
    for k in range(5000):
        y = plant.step(k * h, y, np.zeros(2), h)
        p = dissipation_rate(y)
        dissipated += 0.5 * h * (p + p_prev)
        p_prev = p
        c = plant.contact(0.0, y[:2], y[2:])
        touched |= c.penetration > 0
        exchanged = max(exchanged, 0.5 * Ke * max(c.penetration, 0.0) ** 2)
    assert touched and dissipated > 0.01
    assert energy(y) + dissipated == pytest.approx(e0, abs=2e-4 * max(exchanged, dissipated))


def test_torque_bound_stops_the_run_and_keeps_the_log():
    """A torque bound below what the task needs stops at the first sample, naming the joint."""
    from impedance_lab.runner import run_config

    run = run_config(CONFIGS / "paper" / "iac_1ms.yaml", ["simulation.max_torque=1.0"])
    assert run.metrics.status == "diverged"
    assert "max_torque" in run.metrics.reason and "joint" in run.metrics.reason
    assert run.result.steps == 1 and np.all(np.isfinite(run.result.tau))


def test_raise_for_status_carries_the_partial_log():
    """From Python, a diverged Result raises SimulationDiverged with the time, the reason and
    the log up to the stop; an ok Result returns itself."""
    from impedance_lab.exceptions import SimulationDiverged
    from impedance_lab.runner import run_config

    bad = run_config(CONFIGS / "paper" / "dac_4ms.yaml").result
    with pytest.raises(SimulationDiverged, match="max_joint_speed") as info:
        bad.raise_for_status()
    assert info.value.result is bad and info.value.t == pytest.approx(bad.t[-1])
    assert 1 < bad.steps < 751 and np.all(np.isfinite(bad.q))
    ok = run_config(CONFIGS / "paper" / "iac_4ms.yaml").result
    assert ok.raise_for_status() is ok
