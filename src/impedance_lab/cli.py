"""The ``impedance-lab`` command: run, reproduce, view, list, configs, sweep, sweep-plot, tune,
stability.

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

import os
import signal
import sys

from . import interrupts
from .cli_help import PROG
from .cli_options import (  # noqa: F401  (importable from here, as before)
    EXIT_USER_ERROR,
    _add_exit_after,
    _add_host,
    _add_safe,
    _cpu_count,
    _number,
    _Parser,
    _warn_workers,
)
from .cli_parser import _parser
from .cli_report import EXIT_DIVERGED, _fmt, _not_ok_lines, _report_run, _swept_columns  # noqa: F401
from .exceptions import ImpedanceLabError, PluginFailure

__all__ = ["main"]

EXIT_INTERNAL = 1
EXIT_PLUGIN = 4  # the same as plugin_guard.EXIT_PLUGIN (not imported: keeps startup light)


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


def _cmd_sweep_plot(args) -> int:
    from .sweep.plot import plot_sweep

    print(plot_sweep(args.sweep_dir, args.x, args.y, args.metric, args.by, args.where, args.agg))
    return 0


def _cmd_tune(args) -> int:
    from .tune.cli import command

    return command(args)


def _cmd_stability(args) -> int:
    from .analysis.cli import command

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


_HANDLERS = {
    "run": _cmd_run,
    "reproduce": _cmd_reproduce,
    "view": _cmd_view,
    "list": _cmd_list,
    "configs": _cmd_configs,
    "sweep": _cmd_sweep,
    "sweep-plot": _cmd_sweep_plot,
    "tune": _cmd_tune,
    "stability": _cmd_stability,
}


def main(argv: list[str] | None = None) -> int:
    """Entry point of ``impedance-lab``; returns the exit code."""
    args = _parser().parse_args(argv)
    # Both unwind (half-written outputs are removed) and are recorded, so that a long loop
    # raises them again if Python swallowed the first (interrupts.raise_pending); SIGTERM is
    # Terminated, not a bare SystemExit, so that the plug-in guard does not take the CLI's own
    # exit for a plug-in calling sys.exit.
    interrupts.clear()
    interrupts.quiet_teardown()
    previous = signal.signal(signal.SIGTERM, interrupts.on_sigterm)
    previous_int = signal.signal(signal.SIGINT, interrupts.on_sigint)
    handler = _HANDLERS[args.command]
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
    except (PluginFailure, ImpedanceLabError, BrokenPipeError, OSError, KeyboardInterrupt) as exc:
        return _exit_code(exc)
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


def _exit_code(exc: BaseException) -> int:
    """The one line on stderr and the exit code of an expected failure of a command: a user's
    plug-in (4, then its frames), a user mistake (2), a reader that left early (quiet), an
    output that cannot be written (2), Ctrl-C (130)."""
    if isinstance(exc, PluginFailure):  # the user's plug-in: one line, then the user's frames only
        print(f"{PROG}: error: {_one_line(exc)}", file=sys.stderr)
        frames = exc.format_frames()
        if frames:
            print(frames, end="", file=sys.stderr)
        return EXIT_PLUGIN
    if isinstance(exc, ImpedanceLabError):
        print(f"{PROG}: error: {_one_line(exc)}", file=sys.stderr)
        return EXIT_USER_ERROR
    if isinstance(exc, BrokenPipeError):
        # The reader stopped early (`impedance-lab configs | head`): stop quietly, as Unix
        # tools do, and keep Python from complaining again when it flushes stdout at exit.
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        return 128 + signal.SIGPIPE
    if isinstance(exc, OSError):  # e.g. an output folder that cannot be written
        where = f" {exc.filename}" if getattr(exc, "filename", None) else ""
        print(f"{PROG}: error: cannot access{where}: {exc.strerror or exc}", file=sys.stderr)
        return EXIT_USER_ERROR
    print(f"{PROG}: interrupted", file=sys.stderr)  # KeyboardInterrupt
    return 130


def _one_line(exc: BaseException) -> str:
    text = " ".join(str(exc).split()) or type(exc).__name__
    return text if len(text) <= 2000 else text[:1997] + "..."


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
