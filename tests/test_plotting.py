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


# --------------------------------------------------------------------------- inside the canvas
def _outside(fig) -> list[str]:
    """Every visible text (titles, labels, tick labels, legends, annotations) and every axes
    of ``fig`` whose drawn extent leaves the canvas by more than one pixel."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.text import Text

    canvas = FigureCanvasAgg(fig)  # what savefig draws with
    canvas.draw()
    renderer = canvas.get_renderer()
    box = fig.bbox
    out = []
    # Tick labels are measured with their axes (its tight box holds only the ticks drawn:
    # matplotlib keeps labels of ticks beyond the limits, never drawn, at the edges).
    ticks = {
        label
        for ax in fig.axes
        for axis in (ax.xaxis, ax.yaxis)
        for tick in [*axis.get_major_ticks(), *axis.get_minor_ticks()]
        for label in (tick.label1, tick.label2)
    }
    artists = [
        a for a in fig.findobj(Text) if a.get_visible() and a.get_text().strip() and a not in ticks
    ]
    for artist in [*artists, *fig.axes]:
        extent = (
            artist.get_window_extent(renderer)
            if isinstance(artist, Text)
            else artist.get_tightbbox(renderer)
        )
        if extent is None:
            continue
        if (
            extent.x0 < box.x0 - 1
            or extent.y0 < box.y0 - 1
            or extent.x1 > box.x1 + 1
            or extent.y1 > box.y1 + 1
        ):
            name = artist.get_text() if isinstance(artist, Text) else "axes"
            out.append(f"{name[:60]!r}: {extent.bounds} outside {box.bounds}")
    return out


def _overlapping_values(ax) -> list[str]:
    """Pairs of a heatmap's value labels (its ``ax.texts``) whose boxes overlap."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    canvas = FigureCanvasAgg(ax.figure)
    canvas.draw()
    renderer = canvas.get_renderer()
    boxes = [(t.get_text(), t.get_window_extent(renderer)) for t in ax.texts]
    return [
        f"{a} / {b}"
        for i, (a, ba) in enumerate(boxes)
        for b, bb in boxes[i + 1 :]
        if ba.overlaps(bb)
    ]


_SHORT = ["task.duration=0.2", "task.position.duration=3.0", "task.force.duration=3.0"]


def _diverged():
    """paper/iac_4ms over a 0.2 s task whose reference lasts 0.2 s: it diverges at 24 ms."""
    result = run_config("paper/iac_4ms", ["task.duration=0.2"]).result
    assert not result.ok
    return result


def test_every_run_figure_lies_inside_its_canvas(tmp_path):
    """plot_run (a finished run, a diverged one with its long reason in the title, a free-space
    run), plot_joints, plot_comparison and plot_figure4: after drawing, every text and every
    axes (with its tick labels and y-label) lies within the figure."""
    from impedance_lab.config import build_experiment, load_config
    from impedance_lab.plotting import plot_comparison, plot_figure4

    from .conftest import CONFIGS

    ok = run_config("paper/dac_4ms", _SHORT).result
    bad = _diverged()
    push = CONFIGS / "push" / "ur5_impedance.yaml"
    free = build_experiment(load_config(push, ["task.duration=0.2"]), str(push)).run()
    figures = {
        "run ok": plot_run(ok, tmp_path / "a.png"),
        "run diverged": plot_run(bad, tmp_path / "b.png"),
        "run free space": plot_run(free, tmp_path / "c.png"),
        "joints diverged": plot_joints(bad),
        "comparison": plot_comparison({"dac": ok, "diverged": bad}, tmp_path / "d.png"),
        "figure 4": plot_figure4(ok, bad, tmp_path / "e.png"),
    }
    problems = {name: _outside(fig) for name, fig in figures.items()}
    assert problems == {name: [] for name in figures}
    title = figures["run diverged"]._suptitle.get_text()
    assert "diverged" in title and bad.reason.split()[0] in title  # the reason is kept


def _results_table(folder, xs, ys, metric_values):
    """A sweep folder holding only a results.parquet over two swept keys."""
    import pyarrow as pa
    import pyarrow.parquet as pq

    rows = [
        {
            "config": "paper/dac_1ms",
            "simulation.dt": x,
            "environment.stiffness.scale": y,
            "repeat": 0,
            "status": "ok" if v is not None else "diverged",
            "reason": "" if v is not None else "torque beyond max_torque",
            "sse_force": v,
        }
        for (x, y), v in zip(((x, y) for y in ys for x in xs), metric_values, strict=True)
    ]
    folder.mkdir()
    pq.write_table(pa.Table.from_pylist(rows), folder / "results.parquet")
    return folder


def test_sweep_heatmap_of_13_columns_fits_and_its_values_do_not_overlap(tmp_path):
    """A 13 × 5 heatmap (values like 1234.57, a few diverged cells) and a line plot of the same
    sweep lie inside their canvases, and no two printed cell values overlap."""
    from impedance_lab.sweep.plot import sweep_figure

    xs = [round(0.0005 * (k + 1), 4) for k in range(13)]
    ys = [0.25, 0.5, 1.0, 2.0, 4.0]
    values = [None if (i * 7) % 11 == 0 else 1234.5678 * (1 + i) for i in range(len(xs) * len(ys))]
    folder = _results_table(tmp_path / "sweep", xs, ys, values)
    heat, _ = sweep_figure(folder, "simulation.dt", "environment.stiffness.scale")
    assert _outside(heat) == []
    panel = heat.axes[0]
    assert len(panel.texts) >= len([v for v in values if v is not None])
    assert _overlapping_values(panel) == []
    lines, _ = sweep_figure(
        folder, "simulation.dt", by="environment.stiffness.scale", metric="sse_force"
    )
    assert _outside(lines) == []


def test_tune_figures_lie_inside_their_canvas(tmp_path):
    """history.png with a weighted two-metric objective (a long y-label), and the importance
    plot, drawn from an in-memory study of 12 trials: every text and axes within the figure."""
    import types

    optuna = __import__("pytest").importorskip("optuna")
    from optuna.distributions import FloatDistribution

    from impedance_lab.tune.outputs import write_plots
    from impedance_lab.tune.spec import ObjectiveSpec

    study = optuna.create_study(direction="minimize")
    dist = {"K1": FloatDistribution(1.0, 1e4, log=True), "Lambda": FloatDistribution(0.1, 10)}
    for k in range(12):
        attrs = {"reason": "diverged"} if k % 5 == 4 else {}
        study.add_trial(
            optuna.trial.create_trial(
                params={"K1": 10.0 ** (k % 4), "Lambda": 0.5 + 0.7 * k},
                distributions=dist,
                value=1e4 / (k + 1),
                user_attrs=attrs,
            )
        )
    objective = ObjectiveSpec.model_validate(
        {
            "metric": {"max_abs_force_error": 1.0, "max_abs_position_error_mm": 0.5},
            "aggregate": "max",
        }
    )
    spec = types.SimpleNamespace(objectives=lambda: [objective], config="paper/dac_1ms")
    from impedance_lab.resources import resolve_config

    setup = types.SimpleNamespace(
        spec=spec, dimensions=(1, 2), config_path=resolve_config("paper/dac_1ms")
    )
    figures = []

    import matplotlib.figure

    real_savefig = matplotlib.figure.Figure.savefig

    def keep(self, *args, **kwargs):
        figures.append(self)
        return real_savefig(self, *args, **kwargs)

    mp = __import__("pytest").MonkeyPatch()
    mp.setattr(matplotlib.figure.Figure, "savefig", keep)
    try:
        written = write_plots(tmp_path, study, setup)
    finally:
        mp.undo()
    assert [p.name for p in written] == ["history.png", "importance.png"]
    assert [_outside(fig) for fig in figures] == [[], []]
