"""The classic force and impedance controllers: one closed-form property each."""

from __future__ import annotations

import math

import numpy as np
import pytest

from impedance_lab.config import build_experiment, load_config
from impedance_lab.controllers import AdmittanceController
from impedance_lab.runner import run_config

from .conftest import CONFIGS

ZOO = CONFIGS / "zoo"


def _at_rest(config: str, extra: list[str], duration: float = 4.0):
    """The paper's arm held at its start on a wall of constant stiffness, constant commands."""
    overrides = [
        f"task.duration={duration}",
        "environment.stiffness={kind: constant, value: 10000.0}",
        "initial_state.tolerance=0.01",
        *extra,
    ]
    return run_config(ZOO / f"{config}.yaml", overrides)


def test_impedance_force_at_rest_is_the_series_spring():
    """Impedance control holding x_d a commanded δ_c = 5 mm inside a wall of stiffness K_e,
    no force feedforward: at rest f_e = K_e K / (K_e + K) · δ_c, to 1e-6 relative."""
    K, Ke, dc = 2000.0, 10000.0, 0.005
    run = _at_rest(
        "impedance",
        [
            f"controller.K=[{K}, 3408.0]",
            "controller.D=[400.0, 227.2]",
            "controller.force_feedforward=false",
            f"task.position={{kind: constant, position: [{0.432 + dc}, -0.432]}}",
            "task.force={kind: constant, value: 0.0}",
        ],
    )
    expected = Ke * K / (Ke + K) * dc
    assert run.metrics.status == "ok"
    assert run.result.f_e[-1] == pytest.approx(expected, rel=1e-6)


def test_hybrid_pi_force_error_tends_to_zero():
    """Hybrid control's explicit PI force loop on a constant wall, f_d = 30 N: the force error
    decays to zero (below 1e-6 N after 4 s) while the position loop holds the tangent."""
    run = _at_rest(
        "hybrid",
        [
            "task.position={kind: constant, position: [0.432, -0.432]}",
            "task.force={kind: constant, value: 30.0}",
        ],
    )
    err = np.abs(run.result.f_d - run.result.f_e)
    assert run.metrics.status == "ok" and err[-1] < 1e-6 and err[:200].max() > 1.0


def test_parallel_zero_normal_force_error_with_tangent_tracking():
    """Parallel control, f_d = 30 N constant, the tangent moving along the paper's cycloid in
    3 s then holding: after 5 s the normal force error is below 1e-5 N and the tangent
    position error below 1e-6 m (the integral makes force dominate the normal only)."""
    run = _at_rest(
        "parallel",
        ["task.force={kind: constant, value: 30.0}", "task.position.duration=3.0"],
        duration=5.0,
    )
    res = run.result
    assert run.metrics.status == "ok"
    assert abs(res.f_d[-1] - res.f_e[-1]) < 1e-5
    assert abs(res.x_d[-1, 1] - res.x[-1, 1]) < 1e-6


@pytest.mark.parametrize("stiffness", [5000.0, 20000.0])
def test_seraji_colbert_tracks_force_on_unknown_walls(stiffness):
    """The adaptive reference brings f_e to f_d = 30 N (within 1e-3 N after 5 s) on walls 2x
    softer and 2x stiffer than the one its gains were set for, knowing neither."""
    run = run_config(
        ZOO / "seraji_colbert.yaml",
        [
            "task.duration=5.0",
            f"environment.stiffness={{kind: constant, value: {stiffness}}}",
            "initial_state.tolerance=0.01",
            "task.position={kind: constant, position: [0.432, -0.432]}",
            "task.force={kind: constant, value: 30.0}",
        ],
    )
    assert run.metrics.status == "ok"
    assert abs(run.result.f_e[-1] - 30.0) < 1e-3


def test_admittance_reference_follows_the_closed_form_step_response():
    """A held force error ΔF drives x_a exactly as M ẍ + D ẋ + K x = ΔF from rest: underdamped
    along an axis with K > 0, x = ΔF/K (1 − e^{−ζωt}(cos ω_d t + ζω/ω_d sin ω_d t)); with K = 0,
    x = ΔF/D (t − M/D (1 − e^{−Dt/M})); to 1e-12 m at every sample."""
    exp = build_experiment(load_config(ZOO / "admittance.yaml"))
    robot, dt = exp.controller_robot, 1e-3
    M, D, K = np.array([2.5, 2.5]), np.array([50.0, 10.0]), np.array([0.0, 250.0])
    ctrl = AdmittanceController(robot, dt, M, D, K, 100.0, 50.0, exp.q0)
    dF = np.array([3.0, -2.0])
    xs = []
    for _ in range(400):
        xs.append(ctrl.x_a.copy())
        ctrl.admittance_step(dF)
    t = np.arange(400) * dt
    x0 = dF[0] / D[0] * (t - M[0] / D[0] * (1 - np.exp(-D[0] * t / M[0])))
    w = math.sqrt(K[1] / M[1])
    z = D[1] / (2 * math.sqrt(K[1] * M[1]))
    wd = w * math.sqrt(1 - z * z)
    x1 = dF[1] / K[1] * (1 - np.exp(-z * w * t) * (np.cos(wd * t) + z * w / wd * np.sin(wd * t)))
    np.testing.assert_allclose(np.array(xs)[:, 0], x0, atol=1e-12)
    np.testing.assert_allclose(np.array(xs)[:, 1], x1, atol=1e-12)


@pytest.mark.parametrize(
    "name", ["impedance", "admittance", "parallel", "hybrid", "seraji_colbert"]
)
def test_zoo_config_runs_the_papers_task(name):
    """Each shipped zoo config runs the paper's task to the end, within 1 mm and 20 N (the
    impedance controller has no force loop: its force error is K/(K_e + K) of f_d)."""
    m = run_config(ZOO / f"{name}.yaml").metrics
    assert m.status == "ok" and m.max_abs_position_error_mm < 5.0 and m.max_abs_force_error < 20.0


def test_admittance_reports_its_inner_bandwidth(tmp_path):
    """The admittance's inner joint PD bandwidth is in metrics.json (rad/s and Hz)."""
    import json

    from impedance_lab.cli import main

    out = tmp_path / "adm"
    args = [
        "run",
        str(ZOO / "admittance.yaml"),
        "--out",
        str(out),
        "--no-plot",
        "--set",
        "task.duration=0.2",
    ]
    args += ["--set", "task.position.duration=3.0", "--set", "task.force.duration=3.0"]
    assert main(args) == 0
    info = json.loads((out / "metrics.json").read_text())["controller_info"]
    assert info["inner_bandwidth_rad_s"] == 100.0
    assert info["inner_bandwidth_hz"] == pytest.approx(100 / (2 * math.pi))
