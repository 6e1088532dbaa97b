"""The ``impedance-lab`` command: run, reproduce, view, list, configs, sweep, sweep-plot, tune.

Exit codes: 0 ok; 2 a user mistake (bad YAML, key, value, file, option, taken output folder),
always one line on stderr and never a traceback; 3 a run that diverged (its folder is still
written, with the log up to then); 4 a user's plug-in that raised or returned something wrong
(one line naming it, the step and time and what was expected, then only the user's own
traceback frames; nothing written); 1 an internal error (one line, a bug to report; set
``IMPEDANCE_LAB_DEBUG=1`` for the traceback); 130 / 143 interrupted by Ctrl-C / SIGTERM, after
removing any half-written output.

``--safe`` (or ``IMPEDANCE_LAB_SAFE=1``) refuses plug-ins named by file or import path: only
registered entry points run.
"""

from __future__ import annotations

import argparse
import math
import os
import signal
import sys
from pathlib import Path
from typing import NoReturn

from . import interrupts
from .exceptions import ImpedanceLabError, PluginFailure

__all__ = ["main"]

EXIT_INTERNAL = 1
EXIT_USER_ERROR = 2
EXIT_DIVERGED = 3
EXIT_PLUGIN = 4  # the same as plugin_guard.EXIT_PLUGIN (not imported: keeps startup light)
PROG = "impedance-lab"


class _Parser(argparse.ArgumentParser):
    """argparse, but a usage mistake is one line and exit 2 (no usage block)."""

    def error(self, message: str) -> NoReturn:
        print(f"{PROG}: error: {message} (see '{self.prog} --help')", file=sys.stderr)
        raise SystemExit(EXIT_USER_ERROR)


def _number(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number, got {text!r}") from None
    if not math.isfinite(value):
        raise argparse.ArgumentTypeError(f"expected a finite number, got {text!r}")
    return value


def _add_host(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--host",
        default="127.0.0.1",
        help="address the meshcat viewer binds (default 127.0.0.1: this machine only; "
        "0.0.0.0 exposes it to the network)",
    )


def _add_exit_after(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--exit-after",
        type=_number,
        metavar="SECONDS",
        help="stop serving the viewer after this many seconds, whatever happened (for tests "
        "and scripts)",
    )


def _add_safe(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--safe",
        action="store_true",
        help="run only registered plug-ins (entry points): refuse a config that names code by "
        "file (./x.py:Class) or import path; also IMPEDANCE_LAB_SAFE=1",
    )


def _parser() -> argparse.ArgumentParser:
    from . import __version__

    p = _Parser(
        prog=PROG,
        description="Simulate and compare force/impedance controllers (Pinocchio, URDF, YAML).",
    )
    p.add_argument("--version", action="version", version=f"{PROG} {__version__}")
    sub = p.add_subparsers(dest="command", required=True, parser_class=_Parser)

    run = sub.add_parser("run", help="run one YAML experiment and write its folder")
    run.add_argument("config", help="YAML experiment file, or a shipped config (paper/iac_1ms)")
    run.add_argument("--out", type=Path, help="output folder (default runs/<name>-<time>)")
    run.add_argument(
        "--set",
        dest="overrides",
        action="append",
        default=[],
        metavar="KEY=VALUE",
        help="override a config value, VALUE in YAML, e.g. --set controller.K1=[4000,4000]",
    )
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
    from .tune.cli import add_parser as _add_tune

    _add_tune(sub)
    for name, command in sub.choices.items():
        _describe(command, name)
        if name in ("sweep", "tune"):
            command.add_argument(
                "--verbose",
                action="store_true",
                help="also print Dask's own INFO log lines (scheduler, workers, nannies)",
            )
    return p


_INTERRUPTED = (130, "interrupted by Ctrl-C (143: by SIGTERM); half-written output removed")
_MISTAKE = (
    2,
    "a user mistake (YAML key or value, option, missing file): one line, nothing written",
)
_INTERNAL = (1, "an internal error: one line, a bug to report (IMPEDANCE_LAB_DEBUG=1 shows it)")
_PLUGIN = (4, "a user's plug-in raised or returned something wrong: one line and its frames")

#: What ``impedance-lab COMMAND --help`` says besides the options: a description, examples,
#: the exit codes and the docs pages (the sources, docs/*.md, which read well unbuilt).
_HELP: dict[str, tuple[str, list[str], list[tuple[int, str]], list[str]]] = {
    "run": (
        "Run one YAML experiment (a file, or a shipped config by name) and write its folder: "
        "config.yaml, trajectory.csv, metrics.json and plot.png.",
        [
            f"{PROG} run paper/iac_1ms",
            f"{PROG} run my.yaml --set controller.K1=[4000,4000] --out runs/k1",
        ],
        [
            (0, "the run finished"),
            _MISTAKE,
            (3, "the run diverged (its folder is still written, with the log up to then)"),
            _PLUGIN,
            _INTERNAL,
            _INTERRUPTED,
        ],
        ["docs/getting-started.md", "docs/configs.md"],
    ),
    "reproduce": (
        "Run the paper's six configs and write Table 1 (table1.md, table1.json) and Figure 4.",
        [f"{PROG} reproduce", f"{PROG} reproduce --out runs/paper"],
        [(0, "the table and the figure are written"), _MISTAKE, _INTERNAL, _INTERRUPTED],
        ["docs/reproduction.md"],
    ),
    "view": (
        "Replay a run folder in meshcat (a browser page; it plays once the page opens), or "
        "export it as one self-contained HTML file. A folder of runs (a reproduction's) lists "
        "them.",
        [
            f"{PROG} view runs/paper/iac_1ms",
            f"{PROG} view runs/paper/iac_1ms --html iac.html --at 1.2",
        ],
        [
            (0, "replayed, exported, or the runs of a folder listed"),
            _MISTAKE,
            _INTERNAL,
            _INTERRUPTED,
        ],
        ["docs/viewer.md"],
    ),
    "list": (
        "List every registered plug-in kind (controllers, profiles, sensor and fault models) "
        "with its keys, types, defaults and units.",
        [f"{PROG} list", f"{PROG} list controller"],
        [(0, "listed"), _MISTAKE, _INTERNAL],
        ["docs/plugins.md", "docs/controllers.md"],
    ),
    "configs": (
        "List the shipped configs (runnable by name from any folder), the fragments they "
        "extend, the studies and the tune files.",
        [f"{PROG} configs"],
        [(0, "listed"), (2, "an unknown option: one line"), _INTERNAL],
        ["docs/configs.md"],
    ),
    "sweep": (
        "Run a sweep file (or a shipped study) on Dask: one run per cell, results in "
        "results.parquet and results.csv; rerun into the same folder to resume.",
        [
            f"{PROG} sweep sample_rate_stability --workers 2",
            f"{PROG} sweep my_sweep.yaml --out runs/sweep --scheduler tcp://host:8786",
        ],
        [
            (0, "every cell ran (cells that diverged are rows with their status, listed)"),
            _MISTAKE,
            _INTERNAL,
            _INTERRUPTED,
        ],
        ["docs/studies.md"],
    ),
    "sweep-plot": (
        "Draw a sweep's metric as lines over one swept key, or a heatmap over two; writes a "
        "new PNG in the sweep folder.",
        [
            f"{PROG} sweep-plot runs/sweep --x simulation.dt --by config",
            f"{PROG} sweep-plot runs/sweep --x simulation.dt --y environment.stiffness.scale",
        ],
        [(0, "the PNG is written (its path printed)"), _MISTAKE, _INTERNAL],
        ["docs/studies.md"],
    ),
    "tune": (
        "Tune a config's gains with Optuna, its trials on Dask; writes best.yaml, trials.csv "
        "and the history plot; rerun into the same folder to resume.",
        [f"{PROG} tune tuned_comparison/dac --out runs/tune-dac --trials 20"],
        [(0, "the trials ran (the best one printed)"), _MISTAKE, _INTERNAL, _INTERRUPTED],
        ["docs/tuning.md"],
    ),
}


def _describe(parser: argparse.ArgumentParser, name: str) -> None:
    """Give a subcommand's ``--help`` its description, examples, exit codes and docs pages."""
    import textwrap

    description, examples, codes, docs = _HELP[name]
    parser.description = textwrap.fill(description, width=88)
    parser.formatter_class = argparse.RawDescriptionHelpFormatter
    lines = ["examples:", *(f"  {e}" for e in examples), "", "exit codes:"]
    lines += [f"  {code:<4} {what}" for code, what in codes]
    lines += ["", "docs: " + ", ".join(docs) + " (in the source tree; built: docs/_build/html)"]
    parser.epilog = "\n".join(lines)


def _fmt(value: float, spec: str, ok: bool) -> str:
    return format(value, spec) if ok else "—"


def _cmd_run(args) -> int:
    from .resources import check_runnable, resolve_config
    from .runner import run_config

    config = resolve_config(args.config)
    check_runnable(config)  # before a viewer starts: a fragment is no run
    observer = None
    viewer = None
    deadline = None
    if args.view:
        import time

        from .viz import LiveViewer
        from .viz.replay import check_exit_after

        check_exit_after(args.exit_after)
        if args.exit_after is not None:
            deadline = time.monotonic() + args.exit_after
        viewer = LiveViewer.for_config(config, args.overrides, host=args.host)
        print(
            f"meshcat: {viewer.url} - open it in a browser: the run starts when a page "
            "connects, and the viewer keeps serving after it until Ctrl-C"
            + (f" (or {args.exit_after:g} s)" if args.exit_after is not None else ""),
            flush=True,
        )
        if not viewer.wait_for_browser(deadline):
            print("no browser connected: simulating anyway", flush=True)
        observer = viewer.observe
    try:
        run = run_config(
            config,
            args.overrides,
            out_dir=args.out,
            write=True,
            observer=observer,
            plot=not args.no_plot,
        )
        if viewer is not None:
            _report_run(run)
            print(f"meshcat: still serving {viewer.url}; Ctrl-C ends it", flush=True)
            viewer.hold(deadline)
            return EXIT_DIVERGED if run.metrics.status != "ok" else 0
    finally:
        if viewer is not None:
            viewer.close()
    return _report_run(run)


def _report_run(run) -> int:
    m = run.metrics
    ok = m.status == "ok"
    print(
        f"{run.config.name}: {m.status}  SSE(position)={_fmt(m.sse_position, '.4e', ok)} m²  "
        f"SSE(velocity)={_fmt(m.sse_velocity, '.4e', ok)} m²/s²  "
        + (f"SSE(force)={_fmt(m.sse_force, '.4f', ok)} N²  " if not m.free_space else "")
        + f"max|e_pos|={_fmt(m.max_abs_position_error_mm, '.4f', ok)} mm  "
        + (
            f"max|e_f|={_fmt(m.max_abs_force_error, '.4f', ok)} N"
            if not m.free_space
            else "free space (no force metrics)"
        )
    )
    print(f"written to {run.out_dir}")
    if not ok:
        print(
            f"{PROG}: run stopped at t = {m.t_end:.4f} s: {m.reason} (the log up to then is "
            "kept; its metrics.json has the SSEs up to that time)",
            file=sys.stderr,
        )
        return EXIT_DIVERGED
    return 0


def _cmd_reproduce(args) -> int:
    from .runner import format_table1, reproduce

    dest, rows = reproduce(args.out, args.configs, progress=lambda line: print(line, flush=True))
    print()
    print(format_table1(rows))
    print(f"written to {dest} (table1.json, table1.md, figure4.png, one folder per run)")
    return 0


def _cmd_view(args) -> int:
    from .viz import export_html, replay
    from .viz.replay import run_folders_in

    inside = [] if (args.run_dir / "config.yaml").is_file() else run_folders_in(args.run_dir)
    if inside and args.html is None:  # a reproduction's folder: say what there is to view
        print(f"{args.run_dir} holds {len(inside)} runs; view one of them:")
        for run_dir in inside:
            print(f"  {PROG} view {run_dir}")
        return 0
    if args.html is not None:
        path = export_html(
            args.run_dir,
            args.html,
            fps=args.fps,
            at=args.at,
            autoplay=not args.no_autoplay,
            host=args.host,
        )
        print(f"wrote {path}")
        return 0
    replay(
        args.run_dir,
        speed=args.speed,
        loop=args.loop,
        fps=args.fps,
        host=args.host,
        exit_after=args.exit_after,
    )
    return 0


def _cmd_list(args) -> int:
    from .listing import format_listing
    from .plugins import LIST_REGISTRIES, REGISTRIES

    known = [*REGISTRIES, *LIST_REGISTRIES]
    if args.section is not None and args.section not in known:
        raise ImpedanceLabError(
            f"no config section {args.section!r} takes plug-ins; choose one of {', '.join(known)}"
        )
    print(format_listing(args.section), end="")
    return 0


def _cmd_configs(args) -> int:
    from .resources import (
        configs_dir,
        shipped_configs,
        shipped_studies,
        shipped_tunes,
        studies_dir,
        study_description,
        tunes_dir,
    )

    runs = shipped_configs()
    fragments = shipped_configs(fragments=True)
    studies = [(name, path, study_description(path)) for name, path in shipped_studies()]
    tunes = shipped_tunes()
    width = max(len(name) for name, _, _ in [*runs, *fragments, *studies, *tunes])

    def section(title: str, items: list, hint: str) -> None:
        print(f"{title} ({len(items)}; {hint})")
        for name, _, about in items:
            print(f"  {name:<{width}}  {about}")
        if not items:
            print("  (none shipped)")
        print()

    section("configs", runs, f"'{PROG} run NAME'; in {configs_dir()}")
    section("fragments", fragments, "not runs: other configs say 'extends: NAME'")
    section("studies", studies, f"'{PROG} sweep NAME'; in {studies_dir()}")
    section("tune files", tunes, f"in {tunes_dir()}")
    print(
        f"{len(runs)} configs, {len(fragments)} fragments, {len(studies)} studies, "
        f"{len(tunes)} tune files"
    )
    return 0


def _cmd_sweep(args) -> int:
    from .sweep import run_sweep

    if args.workers is not None and args.workers < 1:
        raise ImpedanceLabError(f"--workers must be at least 1, got {args.workers}")
    if args.max_cells < 1:
        raise ImpedanceLabError(f"--max-cells must be at least 1, got {args.max_cells}")
    if not 0 < args.connect_timeout <= 3600:
        raise ImpedanceLabError(
            f"--connect-timeout must be in (0, 3600] s, got {args.connect_timeout:g}"
        )
    _warn_workers(args.workers)
    result = run_sweep(
        args.sweep,
        args.out,
        workers=args.workers,
        scheduler=args.scheduler,
        progress=not args.no_progress,
        keep_runs=args.keep_runs,
        max_cells=args.max_cells,
        connect_timeout=args.connect_timeout,
    )
    print(
        f"sweep: {result.total} cells ({result.ran} run now, {result.skipped} skipped as done), "
        f"{result.diverged} not ok; written to {result.out_dir} (results.parquet, results.csv)"
    )
    for line in _not_ok_lines(result.rows, result.total):
        print(line)
    return 0


def _not_ok_lines(rows: list[dict], total: int, first: int = 10) -> list[str]:
    """The cells that did not finish ok (index, overrides, status, reason): the first
    ``first`` of them and how many there are in all."""
    from .config.errors import short_repr

    fixed = {"config", "repeat", "status", "reason", "cell", "key"}
    bad = [r for r in rows if r.get("status") != "ok"]
    missing = total - len(rows)
    lines = []
    if bad:
        shown = "first 10 of " if len(bad) > first else ""
        lines.append(f"cells not ok ({shown}{len(bad)}):")
    for r in bad[:first]:
        keys = [k for k in r if k not in fixed and k in _swept_columns(rows)]
        overrides = ", ".join(f"{k}={short_repr(r[k], 30)}" for k in keys)
        rep = f", repeat {r['repeat']}" if r.get("repeat") else ""
        reason = " ".join(str(r.get("reason") or "").split())
        reason = reason if len(reason) <= 160 else reason[:157] + "..."
        lines.append(
            f"  cell {r['cell']} ({r['config']}{', ' + overrides if overrides else ''}{rep}): "
            f"{r.get('status')}: {reason}"
        )
    if missing > 0:
        lines.append(f"{missing} cells have no row yet (interrupted); rerun to finish them")
    return lines


def _swept_columns(rows: list[dict]) -> list[str]:
    if not rows:
        return []
    columns = list(rows[0])
    return columns[1 : columns.index("repeat")] if "repeat" in columns else []


def _cpu_count() -> int:
    """CPU cores this process may run on."""
    try:
        return len(os.sched_getaffinity(0))
    except (AttributeError, OSError):
        return os.cpu_count() or 1


def _warn_workers(workers: int | None) -> None:
    """A warning on stderr when ``--workers`` asks for more processes than there are cores."""
    cores = _cpu_count()
    if workers is not None and workers > cores:
        print(
            f"{PROG}: warning: --workers {workers} is more than the {cores} CPU core"
            f"{'s' if cores != 1 else ''} this machine gives this process; the workers will "
            "share them (no faster, more memory)",
            file=sys.stderr,
        )


def _cmd_sweep_plot(args) -> int:
    from .sweep.plot import plot_sweep

    print(plot_sweep(args.sweep_dir, args.x, args.y, args.metric, args.by, args.where, args.agg))
    return 0


def _cmd_tune(args) -> int:
    from .tune.cli import command

    return command(args)


#: Dask's setting of the level of its ``distributed`` loggers (read by dask.config from the
#: environment when distributed is first imported, here and in every worker process).
DASK_LOG_ENV = "DASK_LOGGING__DISTRIBUTED"


def _dask_logging(verbose: bool) -> None:
    """Keep Dask's INFO lines (scheduler, nanny, worker start and stop) out of the output,
    unless ``--verbose``; a level the user set in the environment is left alone."""
    if not verbose and DASK_LOG_ENV in os.environ:
        return
    os.environ[DASK_LOG_ENV] = "info" if verbose else "warning"
    if "distributed" in sys.modules:  # already imported (main() called in-process): apply it
        import logging

        logging.getLogger("distributed").setLevel(logging.INFO if verbose else logging.WARNING)


def main(argv: list[str] | None = None) -> int:
    """Entry point of ``impedance-lab``; returns the exit code."""
    args = _parser().parse_args(argv)
    # Both unwind (half-written outputs are removed) and are recorded, so that a long loop
    # raises them again if Python swallowed the first (interrupts.raise_pending); SIGTERM is
    # Terminated, not a bare SystemExit, so that the plug-in guard does not take the CLI's own
    # exit for a plug-in calling sys.exit.
    interrupts.clear()
    previous = signal.signal(signal.SIGTERM, interrupts.on_sigterm)
    previous_int = signal.signal(signal.SIGINT, interrupts.on_sigint)
    handler = {
        "run": _cmd_run,
        "reproduce": _cmd_reproduce,
        "view": _cmd_view,
        "list": _cmd_list,
        "configs": _cmd_configs,
        "sweep": _cmd_sweep,
        "sweep-plot": _cmd_sweep_plot,
        "tune": _cmd_tune,
    }[args.command]
    _dask_logging(getattr(args, "verbose", False))
    safe_env = os.environ.get("IMPEDANCE_LAB_SAFE")
    if getattr(args, "safe", False):
        from .plugins import set_safe_mode

        set_safe_mode(True)
        os.environ["IMPEDANCE_LAB_SAFE"] = "1"  # for the worker processes of a sweep
    try:
        code = handler(args)
        sys.stdout.flush()  # inside the try: a reader that left early is handled below
        return code
    except PluginFailure as exc:  # the user's plug-in: one line, then the user's frames only
        print(f"{PROG}: error: {_one_line(exc)}", file=sys.stderr)
        frames = exc.format_frames()
        if frames:
            print(frames, end="", file=sys.stderr)
        return EXIT_PLUGIN
    except ImpedanceLabError as exc:
        print(f"{PROG}: error: {_one_line(exc)}", file=sys.stderr)
        return EXIT_USER_ERROR
    except BrokenPipeError:
        # The reader stopped early (`impedance-lab configs | head`): stop quietly, as Unix
        # tools do, and keep Python from complaining again when it flushes stdout at exit.
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        return 128 + signal.SIGPIPE
    except OSError as exc:  # e.g. an output folder that cannot be written
        where = f" {exc.filename}" if getattr(exc, "filename", None) else ""
        print(f"{PROG}: error: cannot access{where}: {exc.strerror or exc}", file=sys.stderr)
        return EXIT_USER_ERROR
    except KeyboardInterrupt:
        print(f"{PROG}: interrupted", file=sys.stderr)
        return 130
    except SystemExit as exc:
        if exc.code == 128 + signal.SIGTERM:
            print(f"{PROG}: terminated", file=sys.stderr)
        raise
    except Exception as exc:  # a bug, not the user's mistake: still one line
        if os.environ.get("IMPEDANCE_LAB_DEBUG"):
            raise
        print(
            f"{PROG}: internal error: {type(exc).__name__}: {_one_line(exc)} (please report "
            "it; IMPEDANCE_LAB_DEBUG=1 shows the traceback)",
            file=sys.stderr,
        )
        return EXIT_INTERNAL
    finally:
        signal.signal(signal.SIGTERM, previous)
        signal.signal(signal.SIGINT, previous_int)
        if getattr(args, "safe", False):
            from .plugins import set_safe_mode

            set_safe_mode(False)
            if safe_env is None:
                os.environ.pop("IMPEDANCE_LAB_SAFE", None)
            else:
                os.environ["IMPEDANCE_LAB_SAFE"] = safe_env


def _one_line(exc: BaseException) -> str:
    text = " ".join(str(exc).split()) or type(exc).__name__
    return text if len(text) <= 2000 else text[:1997] + "..."


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
