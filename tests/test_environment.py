"""Contact law (eq. 3), stiffness profiles (eq. 24) and the force sensor."""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest

from impedance_lab.environment import (
    ConstantStiffness,
    ForceSensor,
    PaperStiffness,
    TabulatedStiffness,
    Wall,
)


def paper_wall(k=10000.0, b=5.0):
    return Wall([0.432, 0, 0], [-1, 0, 0], ConstantStiffness(k), b)


def test_force_is_spring_damper_along_the_push_direction():
    """Inside the wall, f_e = (K δ + B δ̇)(−n): 1 mm at 0.1 m/s inward gives 10.5 N along +x."""
    f = paper_wall().force_on_environment(0.0, [0.433, 0.2, 0], [0.1, 3.0, 0])
    np.testing.assert_allclose(f, [10000 * 1e-3 + 5 * 0.1, 0, 0], atol=1e-12)


def test_contact_is_unilateral():
    """Outside or exactly at the surface, the force is zero whatever the velocity."""
    wall = paper_wall()
    assert wall.normal_force(0.0, [0.431, 0, 0], [1.0, 0, 0]) == 0.0
    assert wall.normal_force(0.0, [0.432, 0, 0], [1.0, 0, 0]) == 0.0


def test_wall_is_frictionless():
    """Tangential velocity changes nothing: the force has no tangential part."""
    wall = paper_wall()
    f1 = wall.force_on_environment(0.0, [0.433, 0, 0], [0.0, 0.0, 0])
    f2 = wall.force_on_environment(0.0, [0.433, 0, 0], [0.0, 5.0, -2.0])
    np.testing.assert_array_equal(f1, f2)


def test_oblique_wall_penetration_and_direction():
    """For a wall with normal (1, 1, 0)/√2 the force is along −n with |f| = K δ."""
    n = np.array([1.0, 1.0, 0.0]) / math.sqrt(2)
    wall = Wall([0, 0, 0], n, ConstantStiffness(1000.0), 0.0)
    p = -0.01 * n + np.array([0.3, -0.3, 0.0])  # 1 cm inside, moved along the surface
    f = wall.force_on_environment(0.0, p, np.zeros(3))
    np.testing.assert_allclose(f, -10.0 * n, atol=1e-12)


def test_paper_stiffness_eq24_values_and_continuity():
    """K_e(0) = 10000, K_e(1) = 11000, K_e(2⁻) → 10000 = K_e(2), K_e(3) = 10000 e^(−0.25) N/m."""
    K = PaperStiffness()
    assert K(0.0) == pytest.approx(10000.0)
    assert K(1.0) == pytest.approx(11000.0)
    assert K(2.0 - 1e-9) == pytest.approx(10000.0, rel=1e-8)
    assert K(2.0) == pytest.approx(10000.0)
    assert K(3.0) == pytest.approx(10000.0 * math.exp(-0.25))


def test_tabulated_stiffness_interpolates_and_holds():
    """Linear interpolation inside the table, the end values outside it."""
    K = TabulatedStiffness([0.0, 1.0, 3.0], [100.0, 300.0, 0.0])
    assert K(0.5) == pytest.approx(200.0)
    assert K(2.0) == pytest.approx(150.0)
    assert K(-1.0) == 100.0 and K(10.0) == 0.0


def test_tabulated_stiffness_rejects_unsorted_times():
    """Times that do not increase are refused."""
    with pytest.raises(ValueError, match="increasing"):
        TabulatedStiffness([0.0, 2.0, 1.0], [1.0, 2.0, 3.0])


def test_sensor_is_exact_by_default_and_noise_is_repeatable():
    """σ = 0 returns the true force; σ > 0 gives the same sequence after reset (seeded)."""
    f = np.array([10.0, 0.0, 0.0])
    assert ForceSensor().measure(f) is f
    s = ForceSensor(noise_std=0.5, seed=3)
    a = [s.measure(f) for _ in range(5)]
    s.reset()
    b = [s.measure(f) for _ in range(5)]
    np.testing.assert_array_equal(a, b)
    assert np.std(np.array(a)[:, 0] - 10.0) > 0


from hypothesis import assume, given, settings  # noqa: E402
from hypothesis import strategies as st  # noqa: E402

finite = st.floats(-1.0, 1.0, allow_nan=False)


@settings(max_examples=200, deadline=None)
@given(
    normal=st.tuples(finite, finite, finite).filter(lambda n: np.linalg.norm(n) > 0.1),
    depth=st.floats(-0.05, 0.05, allow_nan=False),
    slide=st.tuples(finite, finite, finite),
    velocity=st.tuples(finite, finite, finite),
    k=st.floats(0.0, 1e5),
    b=st.floats(0.0, 100.0),
)
def test_contact_law_for_any_wall(normal, depth, slide, velocity, k, b):
    """For any wall, point and velocity: f_e = max(0, K δ + B δ̇)(−n) when δ > 0, else 0 (eq. 3,
    unilateral: the wall never pulls), and it never has a tangential component (frictionless).
    Depths within 1e-9 m of the surface are skipped: there the point's side is round-off."""
    assume(abs(depth) > 1e-9)
    n = np.array(normal) / np.linalg.norm(normal)
    point = np.array([0.1, -0.2, 0.3])
    wall = Wall(point, n, ConstantStiffness(k), b)
    s = np.array(slide)
    p = point - depth * n + (s - (s @ n) * n)  # depth along −n, anywhere along the surface
    v = np.array(velocity)
    f = wall.force_on_environment(0.0, p, v)
    if depth <= 0:
        np.testing.assert_array_equal(f, 0.0)
    else:
        expected = max(0.0, k * depth + b * float(-(n @ v))) * -n
        np.testing.assert_allclose(f, expected, rtol=1e-9, atol=1e-9 * (k + b + 1))
    np.testing.assert_allclose(f - (f @ n) * n, 0.0, atol=1e-9 * (k + b + 1))


# ------------------------------------------------------------------ free space (no wall)
FREE = [
    "environment.wall=null",
    "environment.stiffness=null",
    "environment.damping=null",
    "task.force=null",
]
FREE_CONTROLLERS = [
    "paper/baseline_1ms",
    "paper/dac_1ms",
    "paper/iac_1ms",
    "zoo/impedance",
    "zoo/admittance",
    "zoo/hybrid",
    "zoo/parallel",
    "zoo/seraji_colbert",
]


def _free_experiment(name: str, overrides=()):
    from impedance_lab.config import build_experiment, load_config

    from .conftest import CONFIGS

    path = CONFIGS / f"{name}.yaml"
    return build_experiment(load_config(path, [*FREE, *overrides]), str(path))


@pytest.mark.parametrize("name", FREE_CONTROLLERS)
def test_every_controller_runs_in_free_space_on_both_engines_alike(name):
    """With no wall, every controller runs the paper's 3 s path with S = 0 and no push direction; the true
    and measured forces are exactly zero throughout; both engines agree to 1e-9 on every
    signal."""
    from impedance_lab.simulation.compiled import engine_module
    from impedance_lab.simulation.simulator import simulate

    reference = simulate(_free_experiment(name))
    assert reference.ok, reference.reason
    assert not reference.selection.any() and not reference.push_direction.any()
    assert not reference.f_e.any() and not reference.f_measured.any() and reference.free_space
    if engine_module() is None:
        pytest.skip("the compiled engine is not built")
    exp = _free_experiment(name)
    result = exp.run()
    assert result.meta["engine"] == "compiled"
    for key in ("q", "dq", "tau", "x", "dx", "x_t", "dx_t", "f_measured", "f_e"):
        a, b = getattr(reference, key), getattr(result, key)
        scale = max(float(np.abs(a).max()), 1e-300)
        assert float(np.abs(a - b).max()) <= 1e-9 * scale, key


def test_the_exact_model_baseline_tracks_the_path_in_free_space_to_first_order_in_T_s():
    """Free space, exact model, tool starting on x_d: inverse dynamics would make the task
    error vanish in continuous time; with τ held over each period the largest |x_d − x| is
    the sampling's alone, first order in T_s: it halves (ratio 2 ± 3 %) with each halving of
    T_s, and is below 3 µm at 2 ms on the paper's 0.86 m path."""
    errors = []
    for dt in (0.002, 0.001, 0.0005):
        result = _free_experiment("paper/baseline_1ms", [f"simulation.dt={dt}"]).run()
        assert result.ok
        errors.append(float(np.abs(result.x - result.x_d).max()))
    assert errors[0] < 3e-6
    for coarse, fine in itertools.pairwise(errors):
        assert abs(coarse / fine - 2.0) < 0.06, errors


def test_free_space_metrics_have_no_force_keys_and_the_run_folder_is_complete(tmp_path):
    """The shipped free-space config (free/paper_iac): metrics.json has no force metric (not
    zero, not null), has a deflection max and RMS per task axis equal to |x_d − x| of
    trajectory.csv (to its 10 significant digits: 1e-9 m); the plot is written."""
    import csv
    import json

    from impedance_lab.metrics import FORCE_METRICS
    from impedance_lab.runner import run_config

    from .conftest import CONFIGS

    run = run_config(CONFIGS / "free" / "paper_iac.yaml", out_dir=tmp_path / "run", write=True)
    data = json.loads((tmp_path / "run" / "metrics.json").read_text())
    assert not set(FORCE_METRICS) & set(data)
    assert data["free_space"] is True
    with open(tmp_path / "run" / "trajectory.csv") as fh:
        rows = list(csv.DictReader(fh))
    for axis in ("x", "y"):
        dev = np.array([abs(float(r[f"{axis}_d"]) - float(r[axis])) for r in rows])
        assert math.isclose(data[f"deflection_max_{axis}"], dev.max(), abs_tol=1e-9)
        rms = float(np.sqrt(np.mean(dev**2)))
        assert math.isclose(data[f"deflection_rms_{axis}"], rms, abs_tol=1e-9)
    assert all(float(r["f_e"]) == 0.0 for r in rows)
    assert (tmp_path / "run" / "plot.png").is_file()
    assert run.metrics.free_space
