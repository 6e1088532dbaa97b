"""The ``impedance-lab`` command line's parser: every subcommand and its options (the options
shared by several, ``--host``, ``--exit-after`` and ``--safe``, added by one function each).
"""

from __future__ import annotations

import argparse
from pathlib import Path

from .cli_help import PROG, _describe
from .cli_options import _add_exit_after, _add_host, _add_safe, _number, _Parser, add_set

__all__: list[str] = []


def _parser() -> argparse.ArgumentParser:
    from . import __version__

    p = _Parser(
        prog=PROG,
        description="Simulate and compare force/impedance controllers (Pinocchio, URDF, YAML).",
    )
    p.add_argument("--version", action="version", version=f"{PROG} {__version__}")
    sub = p.add_subparsers(dest="command", required=True, parser_class=_Parser)

    _add_run(sub)
    _add_reproduce_and_view(sub)
    _add_listings(sub)
    _add_sweep(sub)
    _add_sweep_plot(sub)
    from .tune.cli import add_parser as _add_tune

    _add_tune(sub)
    from .analysis.cli import add_parser as _add_stability

    _add_stability(sub)
    for name, command in sub.choices.items():
        _describe(command, name)
        if name in ("sweep", "tune"):
            command.add_argument(
                "--verbose",
                action="store_true",
                help="also print Dask's own INFO log lines (scheduler, workers, nannies)",
            )
    return p


def _add_run(sub) -> None:
    """``run``: one experiment, its folder, optionally watched live."""
    run = sub.add_parser("run", help="run one YAML experiment and write its folder")
    run.add_argument("config", help="YAML experiment file, or a shipped config (paper/iac_1ms)")
    run.add_argument("--out", type=Path, help="output folder (default runs/<name>-<time>)")
    add_set(run)
    run.add_argument(
        "--view",
        action="store_true",
        help="watch in meshcat: it simulates once a browser opens the URL, then keeps serving "
        "until Ctrl-C",
    )
    _add_exit_after(run)
    run.add_argument("--no-plot", action="store_true", help="skip plot.png")
    _add_host(run)
    _add_safe(run)


def _add_reproduce_and_view(sub) -> None:
    """``reproduce`` (the paper's table and figure) and ``view`` (a replay or an HTML export)."""
    rep = sub.add_parser("reproduce", help="run the paper's six configs: Table 1 and Figure 4")
    rep.add_argument("--out", type=Path, help="output folder (default runs/reproduce-<time>)")
    rep.add_argument(
        "--configs", type=Path, help="folder of the paper configs (default: the shipped ones)"
    )

    view = sub.add_parser("view", help="replay a run folder in meshcat, or export it to HTML")
    view.add_argument("run_dir", type=Path, help="a folder written by 'run' or 'reproduce'")
    view.add_argument("--html", type=Path, help="write a self-contained HTML animation and exit")
    view.add_argument("--speed", type=_number, default=1.0, help="playback speed, 0.01 to 100")
    view.add_argument(
        "--loop",
        action="store_true",
        help="replay until Ctrl-C (default: play once, when a browser has opened the URL)",
    )
    _add_exit_after(view)
    view.add_argument("--fps", type=_number, default=30.0, help="frames per second, up to 240")
    view.add_argument("--at", type=_number, help="with --html: the instant [s] shown first")
    view.add_argument(
        "--no-autoplay", action="store_true", help="with --html: wait for the Play control"
    )
    _add_host(view)
    _add_safe(view)


def _add_listings(sub) -> None:
    """``list`` (the plug-ins) and ``configs`` (the shipped files)."""
    lst = sub.add_parser(
        "list", help="every registered controller, profile and sensor model, with keys and units"
    )
    lst.add_argument(
        "section",
        nargs="?",
        help="only this config section: controller, task.position, task.force, "
        "environment.stiffness, environment.sensor, environment.surface, "
        "environment.sensor_faults, simulation.actuator_faults, "
        "environment.disturbances.force, environment.disturbances.torque",
    )
    sub.add_parser(
        "configs",
        help="the shipped configs (runnable by name from any folder), their _ fragments, "
        "studies and tune files",
    )


def _add_sweep(sub) -> None:
    """``sweep``: a sweep file or shipped study on Dask."""
    sw = sub.add_parser("sweep", help="run a sweep file (or a shipped study) on Dask")
    sw.add_argument("sweep", help="sweep YAML, or a shipped study (sample_rate_stability)")
    sw.add_argument(
        "--out",
        type=Path,
        help="the sweep's folder, reused to resume (default a new runs/<sweep>-<time>)",
    )
    sw.add_argument("--workers", type=int, help="local worker processes (default: one per core)")
    sw.add_argument(
        "--scheduler",
        help="address of an existing Dask scheduler, e.g. tcp://host:8786 "
        "(default $DASK_SCHEDULER_ADDRESS, else a local cluster)",
    )
    sw.add_argument("--no-progress", action="store_true", help="no progress bar or lines")
    sw.add_argument("--keep-runs", action="store_true", help="also write each cell's run folder")
    sw.add_argument(
        "--max-cells",
        type=int,
        default=1_000_000,
        help="refuse a sweep of more cells, before building any (default 1000000)",
    )
    sw.add_argument(
        "--connect-timeout",
        type=_number,
        default=20.0,
        metavar="SECONDS",
        help="how long the scheduler may take to answer (default 20)",
    )
    _add_safe(sw)


def _add_sweep_plot(sub) -> None:
    """``sweep-plot``: lines or a heatmap of a sweep's results."""
    sp = sub.add_parser("sweep-plot", help="heatmap or lines of a sweep's results")
    sp.add_argument("sweep_dir", type=Path, help="a folder written by 'sweep'")
    sp.add_argument("--x", required=True, help="column on the x axis, e.g. simulation.dt")
    sp.add_argument("--y", help="column on the y axis (a heatmap)")
    sp.add_argument("--metric", default="sse_force", help="column shown (default sse_force)")
    sp.add_argument("--by", help="one line (or panel) per value of this column, e.g. config")
    sp.add_argument(
        "--where",
        action="append",
        default=[],
        metavar="COLUMN=VALUE",
        help="keep only rows with this value (repeatable; numbers compare as numbers), "
        "e.g. --where simulation.dt=0.001",
    )
    sp.add_argument(
        "--agg",
        choices=["mean", "max", "min"],
        help="how cells that differ in swept keys not plotted are combined (never silently: "
        "pin those keys with --where, or choose --agg; the title says which)",
    )
