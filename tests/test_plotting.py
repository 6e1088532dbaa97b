"""Figures: what each plot draws is the run's own data."""

from __future__ import annotations

import numpy as np

from impedance_lab.plotting import plot_joints, plot_run
from impedance_lab.runner import run_config


def test_plot_joints_draws_each_joints_position_velocity_and_torque(tmp_path):
    """plot_joints has three axes whose k-th line is exactly q_k, q̇_k and τ_k against t,
    and saves a PNG when given a path."""
    result = run_config(
        "paper/iac_4ms",
        ["task.duration=0.2", "task.position.duration=3.0", "task.force.duration=3.0"],
    ).result
    fig = plot_joints(result, tmp_path / "joints.png")
    assert (tmp_path / "joints.png").stat().st_size > 1000
    axes = fig.axes
    assert len(axes) == 3
    for ax, signal in zip(axes, (result.q, result.dq, result.tau), strict=True):
        lines = ax.get_lines()
        assert len(lines) == signal.shape[1]
        for j, line in enumerate(lines):
            np.testing.assert_array_equal(line.get_xdata(), result.t)
            np.testing.assert_array_equal(line.get_ydata(), signal[:, j])


def test_plot_run_returns_its_figure_with_the_force_error(tmp_path):
    """plot_run returns the saved figure; its third axis draws f_d − f_e exactly."""
    result = run_config(
        "paper/dac_4ms",
        ["task.duration=0.02", "task.position.duration=3.0", "task.force.duration=3.0"],
    ).result
    fig = plot_run(result, tmp_path / "plot.png")
    np.testing.assert_array_equal(fig.axes[2].get_lines()[0].get_ydata(), result.f_d - result.f_e)


def test_a_free_space_plot_shows_the_push_and_the_deflection_per_axis(tmp_path):
    """In free space the force panels give way to the disturbance force applied [N] (the
    logged column, line for line) and x_d − x per translational axis [mm]."""
    import numpy as np

    from impedance_lab.config import build_experiment, load_config
    from impedance_lab.plotting import plot_run

    from .conftest import CONFIGS

    path = CONFIGS / "push" / "ur5_impedance.yaml"
    result = build_experiment(load_config(path, ["task.duration=0.5"]), str(path)).run()
    fig = plot_run(result, tmp_path / "plot.png")
    forces, deflection = fig.axes[1], fig.axes[2]
    (line,) = forces.lines
    assert np.array_equal(line.get_ydata(), result.disturbances["dist1_tool0_fx"])
    assert [ln.get_label() for ln in deflection.lines] == ["x", "y", "z"]
    assert np.allclose(deflection.lines[0].get_ydata(), (result.x_d[:, 0] - result.x[:, 0]) * 1e3)
    assert (tmp_path / "plot.png").stat().st_size > 0
