"""The compiled engine against the Python engine (its specification) and the closed forms.

Every shipped config runs on both engines: trajectories, adaptive states and SSEs agree to
1e-9 relative, with the same status, stopping step and reason. The configs that use a part the
compiled engine does not build in are listed here with the reason, so that neither a
regression (a config silently falling back to Python) nor new support goes unnoticed.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from impedance_lab.config import build_experiment, load_config
from impedance_lab.simulation.compiled import (
    engine_module,
    robot_spec,
    simulate_compiled,
    unsupported_reason,
)
from impedance_lab.simulation.simulator import simulate

from .conftest import CONFIGS
from .make_golden import shipped_configs

ENGINE = engine_module()
pytestmark = pytest.mark.skipif(ENGINE is None, reason="the compiled engine is not built")

#: Shipped configs that run on the Python engine, and the phrase that says why (none today:
#: a config listed here must fall back, any other must not).
PYTHON_ONLY: dict[str, str] = {}
NAMES = [f"{p.parent.name}/{p.stem}" for p in shipped_configs(CONFIGS)]
SIGNALS = ("q", "dq", "tau", "x", "dx", "x_d", "dx_d", "x_t", "dx_t", "f_measured", "f_e", "f_d")
SSES = ("sse_position", "sse_velocity", "sse_force", "sse_orientation")


def _experiment(name: str, overrides: list[str] | None = None):
    path = CONFIGS / f"{name}.yaml"
    return build_experiment(load_config(path, overrides), str(path))


def _close(a: np.ndarray, b: np.ndarray, rel: float = 1e-9) -> float:
    """max |a − b| relative to max |a| (the signal's own scale); asserts equal shapes."""
    assert a.shape == b.shape
    scale = float(np.max(np.abs(a))) if a.size else 0.0
    return (
        float(np.max(np.abs(a - b))) / scale if scale > 0 else float(np.max(np.abs(b), initial=0))
    )


def _assert_same_run(reference, result) -> None:
    """Same status, reason and steps; every logged signal within 1e-9 of its scale."""
    assert (result.status, result.reason, result.steps) == (
        reference.status,
        reference.reason,
        reference.steps,
    )
    for key in SIGNALS:
        assert _close(getattr(reference, key), getattr(result, key)) <= 1e-9, key


@pytest.mark.parametrize("name", NAMES)
def test_both_engines_agree_on_every_shipped_config(name):
    """Status, stopping step and reason are equal; every logged signal and adaptive state and
    every SSE agree to 1e-9 relative (a config outside the compiled engine's parts runs the
    Python loop, says why, and then agrees exactly)."""
    from impedance_lab.metrics import compute_metrics

    reference = simulate(_experiment(name))
    exp = _experiment(name)
    why = unsupported_reason(exp)
    if name in PYTHON_ONLY:
        assert why is not None and PYTHON_ONLY[name] in why, why
    else:
        assert why is None, f"{name} fell back to Python: {why}"
    result = exp.run()
    assert result.meta["engine"] == ("compiled" if why is None else f"python ({why})")
    _assert_same_run(reference, result)
    assert (reference.f_friction is None) == (result.f_friction is None)
    if reference.f_friction is not None:
        assert _close(reference.f_friction, result.f_friction) <= 1e-9, "f_friction"
    assert reference.states.keys() == result.states.keys()
    for key, values in reference.states.items():
        assert _close(values, result.states[key]) <= 1e-9, key
    m_ref, m = compute_metrics(reference).as_dict(), compute_metrics(result).as_dict()
    for key in SSES:
        if m_ref[key] is None:
            assert m[key] is None, key
        else:
            # 1e-9 relative; the 1e-15 floor only matters for an SSE at round-off level (the
            # Panda baseline holds its orientation to 2e-7 rad RMS: SSE 1e-10 rad², where
            # the engines' 1e-16 round-off on rotations of order 1 is 2e-9 of it).
            assert math.isclose(m[key], m_ref[key], rel_tol=1e-9, abs_tol=1e-15), key


def test_every_shipped_config_runs_compiled():
    """The paper's runs and payload variants, the 6-D UR5, the moving/stepped/rough walls, the
    redundant arms (Panda, null-space task) and the five classic controllers are all on the
    compiled engine by default."""
    for name in NAMES:
        assert unsupported_reason(_experiment(name)) is None, name
    assert {n for n in NAMES if n.startswith("paper/payload")}
    assert {n for n in NAMES if n.startswith("ur5/")}


def test_a_custom_controller_runs_on_the_python_engine_and_says_why():
    """The example plug-in controller (examples/custom_controller.py) is not built in: its run
    takes the Python loop, and meta and metrics.json's engine name the reason."""
    from .conftest import ROOT

    path = ROOT / "examples" / "custom_controller.yaml"
    exp = build_experiment(load_config(path), str(path))
    why = unsupported_reason(exp)
    assert why is not None and "is not built in" in why
    result = exp.run()
    assert result.meta["engine"] == f"python ({why})"


@pytest.mark.parametrize(
    ("name", "joints"),
    [("paper/iac_1ms", 2), ("planar3/iac", 3), ("ur5/iac", 6), ("double_pendulum/iac", 2)],
)
def test_the_compiled_robot_is_the_python_robot(name, joints, rng):
    """Rebuilt joint by joint in C++, each robot gives Pinocchio's own ABA, RNEA, task
    position, J, J̇ and Slotine–Li regressor to 1e-12 at seeded random states."""
    robot = _experiment(name).controller_robot
    assert robot.nv == joints
    spec = robot_spec(robot)
    for _ in range(10):
        q, dq, tau = rng.uniform(-2, 2, joints), rng.normal(0, 2, joints), rng.normal(0, 5, joints)
        out = ENGINE.probe(spec, q, dq, tau)
        kin = robot.kinematics(q, dq)
        np.testing.assert_allclose(
            out.aba, robot.forward_dynamics(q, dq, tau), rtol=1e-12, atol=1e-9
        )
        np.testing.assert_allclose(out.rnea, robot.rnea(q, dq, tau), rtol=1e-12, atol=1e-9)
        np.testing.assert_allclose(out.position, kin.position, rtol=0, atol=1e-12)
        np.testing.assert_allclose(out.jacobian, kin.jacobian, rtol=0, atol=1e-12)
        np.testing.assert_allclose(out.jacobian_dot, kin.jacobian_dot, rtol=1e-9, atol=1e-9)
        np.testing.assert_allclose(
            out.regressor, robot.slotine_li_regressor(q, dq, dq, tau), rtol=1e-12, atol=1e-9
        )


def test_compiled_paper_arm_matches_the_closed_form(paper_robot, two_link, rng):
    """The compiled paper arm's M q̈ + C q̇ + g (ABA inverted) and J equal Spong's closed-form
    2-link formulas to 1e-9."""
    spec = robot_spec(paper_robot)
    for _ in range(10):
        q, dq, tau = rng.uniform(-np.pi, np.pi, 2), rng.normal(0, 2, 2), rng.normal(0, 5, 2)
        out = ENGINE.probe(spec, q, dq, tau)
        lhs = two_link.mass(q) @ out.aba + two_link.coriolis(q, dq) @ dq + two_link.gravity(q)
        np.testing.assert_allclose(lhs, tau, atol=1e-9)
        np.testing.assert_allclose(out.jacobian, two_link.jacobian(q), atol=1e-12)
        np.testing.assert_allclose(out.position, two_link.fk(q), atol=1e-12)
        W = two_link.regressor(q, dq, dq, tau) @ two_link.params()
        np.testing.assert_allclose(out.regressor @ paper_robot.standard_parameters(), W, atol=1e-9)


def test_non_finite_and_misshapen_inputs_are_refused_before_cpp():
    """NaN in the initial state, a profile of the wrong shape, and a direct call of the
    private module with wrong sizes each give a ValueError naming the input, never a crash."""
    exp = _experiment("paper/dac_1ms")
    exp.q0 = np.array([np.nan, 0.5])
    with pytest.raises(ValueError, match="q0"):
        simulate_compiled(exp)

    exp = _experiment("paper/iac_1ms")
    inner = exp.force_profile
    exp.force_profile.sample = lambda times: inner(0.0) * np.ones((len(times), 2))  # type: ignore[method-assign]
    with pytest.raises(ValueError, match=r"task\.force"):
        simulate_compiled(exp)

    spec = robot_spec(_experiment("paper/iac_1ms").controller_robot)
    with pytest.raises(ValueError, match="q has 3 entries, expected 2"):
        ENGINE.probe(spec, np.zeros(3), np.zeros(2), np.zeros(2))
    spec.masses = np.array([1.0])
    with pytest.raises(ValueError, match="masses"):
        ENGINE.probe(spec, np.zeros(2), np.zeros(2), np.zeros(2))
    settings = ENGINE.Settings()
    good = robot_spec(_experiment("paper/iac_1ms").controller_robot)
    with pytest.raises(ValueError, match="dt"):
        ENGINE.simulate(good, good, settings)


@pytest.mark.parametrize("controller", ["iac", "dac", "baseline"])
@pytest.mark.parametrize("check", ["on", "off"])
def test_a_singular_arm_stops_cleanly_on_both_engines(controller, check):
    """The arm started stretched out (q₂ = 0, J exactly singular; built in Python, since the
    config layer refuses such a start): with the σ_min check both engines stop at the first
    sample with the same singularity message; with it off, both stop with the same
    divergence message at the same step (J⁻¹ blows up). No crash, no exception."""
    import dataclasses

    name = "paper/baseline_1ms" if controller == "baseline" else f"paper/{controller}_1ms"
    runs = []
    for engine in (simulate, simulate_compiled):
        exp = _experiment(name)
        exp.q0, exp.dq0 = np.array([0.3, 0.0]), np.zeros(2)
        exp.limits = dataclasses.replace(
            exp.limits, min_singular_value=1e-3 if check == "on" else 0.0
        )
        runs.append(engine(exp))
    reference, result = runs
    assert result.status == reference.status == "diverged"
    assert (result.reason, result.steps) == (reference.reason, reference.steps)
    if check == "on":
        assert "near-singular" in result.reason and result.steps == 0


def test_a_run_on_the_compiled_engine_writes_the_same_outputs(tmp_path):
    """metrics.json of a compiled run records engine: compiled and the same SSEs as the
    Python run to 1e-9; trajectory.csv has the same columns."""
    import json

    from impedance_lab.runner import run_config

    path = CONFIGS / "paper" / "iac_2ms.yaml"
    a = run_config(path, ["simulation.engine=python"], out_dir=tmp_path / "py", plot=False)
    b = run_config(path, out_dir=tmp_path / "c", plot=False)
    ma = json.loads((tmp_path / "py" / "metrics.json").read_text())
    mb = json.loads((tmp_path / "c" / "metrics.json").read_text())
    assert (ma["engine"], mb["engine"]) == ("python", "compiled")
    for key in SSES:
        if ma[key] is not None:
            assert math.isclose(ma[key], mb[key], rel_tol=1e-9), key
    head = lambda p: (p / "trajectory.csv").read_text().splitlines()[0]  # noqa: E731
    assert head(tmp_path / "py") == head(tmp_path / "c")
    assert a.result.steps == b.result.steps


def test_a_joint_limit_stops_both_engines_alike(tmp_path):
    """A URDF limit the motion crosses stops both engines with status stopped, at the same
    step, with the same reason (joint, time, q)."""
    from .conftest import ROOT

    text = (ROOT / "urdf" / "planar3.urdf").read_text()
    tight = text.replace(
        '<limit lower="-3.14159265" upper="3.14159265"', '<limit lower="-1.6" upper="-1.45"', 1
    )
    urdf = tmp_path / "planar3_tight.urdf"
    urdf.write_text(tight)
    overrides = [f"robot.urdf={urdf}"]
    reference = simulate(_experiment("planar3/position_only_iac", overrides))
    result = simulate_compiled(_experiment("planar3/position_only_iac", overrides))
    assert reference.status == result.status == "stopped"
    assert (result.reason, result.steps) == (reference.reason, reference.steps)
    assert _close(reference.q, result.q) <= 1e-9


FAULTS = {
    "bias": "environment.sensor_faults=[{kind: bias, value: [0.5, -0.3, 0.0]}]",
    "lowpass": "environment.sensor_faults=[{kind: lowpass, cutoff: 40.0}]",
    "delay": "environment.sensor_faults=[{kind: delay, samples: 3}]",
    "dropout": "environment.sensor_faults=[{kind: dropout, probability: 0.3, seed: 7}]",
    "quantization": "environment.sensor_faults=[{kind: quantization, step: 0.25}]",
    "saturation": "environment.sensor_faults=[{kind: saturation, limit: 30.0}]",
    "chain": "environment.sensor_faults=[{kind: delay, samples: 1}, {kind: dropout, "
    "probability: 0.1}, {kind: lowpass, cutoff: 80.0}, {kind: quantization, step: 0.05}]",
    "torque_saturation": "simulation.actuator_faults=[{kind: saturation, limit: [60.0, 25.0]}]",
    "rate_limit": "simulation.actuator_faults=[{kind: rate_limit, rate: [400.0, 400.0]}]",
    "command_delay": "simulation.actuator_faults=[{kind: delay, samples: 2}]",
}


@pytest.mark.parametrize("controller", ["dac", "iac"])
@pytest.mark.parametrize("fault", sorted(FAULTS))
def test_fault_models_run_compiled_and_agree(fault, controller):
    """Each sensor fault (and a chain of four, with Gaussian noise before it) and each actuator
    fault runs on the compiled engine and agrees with the Python engine to 1e-9: status,
    reason, steps, every signal, the applied torque."""
    overrides = [FAULTS[fault], "environment.sensor.noise_std=0.2", "task.duration=1.0"]
    overrides += ["task.position.duration=3.0", "task.force.duration=3.0"]
    name = f"paper/{controller}_1ms"
    reference = simulate(_experiment(name, overrides))
    exp = _experiment(name, overrides)
    assert unsupported_reason(exp) is None
    result = simulate_compiled(exp)
    _assert_same_run(reference, result)
    assert (reference.tau_applied is None) == (result.tau_applied is None)
    if reference.tau_applied is not None:
        assert _close(reference.tau_applied, result.tau_applied) <= 1e-9
        assert not np.array_equal(result.tau_applied, result.tau)  # the fault acted
    else:
        assert not np.allclose(result.f_measured @ result.push_direction, result.f_e, atol=1e-3)
    assert result.meta["faults"] == reference.meta["faults"]


def test_a_profile_plugin_returning_nan_is_one_line_from_the_cli(tmp_path):
    """A user's force profile that returns NaN: the compiled run refuses it before C++, and the
    CLI says so in one line naming task.force and the time, then the user's frame (a user's
    plug-in failing: exit 4, no traceback)."""
    import subprocess
    import sys

    (tmp_path / "bad_force.py").write_text(
        "import math\n"
        "from impedance_lab.plugins import PluginConfig\n"
        "from impedance_lab.trajectories import ForceProfile\n"
        "class NaNConfig(PluginConfig):\n"
        "    magnitude: float = 10.0\n"
        "class NaNForce(ForceProfile):\n"
        "    Config = NaNConfig\n"
        "    def __init__(self, magnitude):\n"
        "        self.magnitude = magnitude\n"
        "    def __call__(self, t):\n"
        "        return math.nan if t > 0.5 else self.magnitude * min(t, 1.0)\n"
    )
    cfg = tmp_path / "run.yaml"
    cfg.write_text(
        f"extends: {CONFIGS / 'paper' / 'dac_1ms.yaml'}\n"
        "task:\n  force: {kind: './bad_force.py:NaNForce'}\n"
    )
    proc = subprocess.run(
        [sys.executable, "-m", "impedance_lab.cli", "run", str(cfg), "--out", str(tmp_path / "o")],
        capture_output=True,
        text=True,
        cwd=tmp_path,
        timeout=120,
    )
    assert proc.returncode == 4, proc.stderr
    assert "Traceback" not in proc.stderr
    first = proc.stderr.splitlines()[0]
    assert first.startswith("impedance-lab: error:") and "(task.force)" in first
    assert "got nan" in first and "t = 0.5010 s" in first and not (tmp_path / "o").exists()
