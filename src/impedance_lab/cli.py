"""The ``impedance-lab`` command: run, reproduce, view.

User mistakes (bad YAML, missing files, unknown frames, taken output folders) end with one
line on stderr and exit code 2; a run that diverges writes what it logged and exits with 3.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from .exceptions import ImpedanceLabError

__all__ = ["main"]

EXIT_USER_ERROR = 2
EXIT_DIVERGED = 3


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog="impedance-lab",
        description="Simulate and compare force/impedance controllers (Pinocchio, URDF, YAML).",
    )
    from . import __version__

    p.add_argument("--version", action="version", version=f"impedance-lab {__version__}")
    sub = p.add_subparsers(dest="command", required=True)

    run = sub.add_parser("run", help="run one YAML experiment and write its folder")
    run.add_argument("config", type=Path, help="YAML experiment file")
    run.add_argument("--out", type=Path, help="output folder (default runs/<name>-<time>)")
    run.add_argument(
        "--set",
        dest="overrides",
        action="append",
        default=[],
        metavar="KEY=VALUE",
        help="override a config value, VALUE in YAML, e.g. --set controller.K1=[4000,4000]",
    )
    run.add_argument("--view", action="store_true", help="watch in meshcat while it simulates")
    run.add_argument("--no-plot", action="store_true", help="skip plot.png")

    rep = sub.add_parser("reproduce", help="run the paper's six configs: Table 1 and Figure 4")
    rep.add_argument("--out", type=Path, help="output folder (default runs/reproduce-<time>)")
    rep.add_argument(
        "--configs", type=Path, help="folder of the paper configs (default configs/paper)"
    )

    lst = sub.add_parser(
        "list", help="every registered controller, profile and sensor model, with keys and units"
    )
    lst.add_argument(
        "section",
        nargs="?",
        help="only this config section: controller, task.position, task.force, "
        "environment.stiffness, environment.sensor",
    )

    view = sub.add_parser("view", help="replay a run folder in meshcat, or export it to HTML")
    view.add_argument("run_dir", type=Path, help="a folder written by 'run' or 'reproduce'")
    view.add_argument("--html", type=Path, help="write a self-contained HTML animation and exit")
    view.add_argument("--speed", type=float, default=1.0, help="playback speed factor")
    view.add_argument("--loop", action="store_true", help="replay until interrupted")
    view.add_argument("--fps", type=float, default=30.0, help="animation frames per second")
    view.add_argument("--at", type=float, help="with --html: the instant [s] shown before playing")
    view.add_argument(
        "--no-autoplay", action="store_true", help="with --html: wait for the Play control"
    )
    return p


def _cmd_run(args) -> int:
    from .runner import run_config

    observer = None
    viewer = None
    if args.view:
        from .viz import LiveViewer

        viewer = LiveViewer.for_config(args.config, args.overrides)
        print(f"meshcat: {viewer.url}", flush=True)
        observer = viewer.observe
    try:
        run = run_config(
            args.config, args.overrides, out_dir=args.out, write=True, observer=observer
        )
    finally:
        if viewer is not None:
            viewer.close()
    m = run.metrics
    print(
        f"{run.config.name}: {m.status}  SSE(position)={m.sse_position:.4e} m²  "
        f"SSE(velocity)={m.sse_velocity:.4e} m²/s²  SSE(force)={m.sse_force:.4f} N²  "
        f"max|e_pos|={m.max_abs_position_error_mm:.4f} mm  max|e_f|={m.max_abs_force_error:.4f} N"
    )
    print(f"written to {run.out_dir}")
    if m.status != "ok":
        print(
            f"impedance-lab: run stopped: {m.reason} (the log up to then is kept)", file=sys.stderr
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


def _cmd_list(args) -> int:
    from .listing import format_listing
    from .plugins import REGISTRIES

    if args.section is not None and args.section not in REGISTRIES:
        raise ImpedanceLabError(
            f"no config section {args.section!r} takes plug-ins; choose one of {', '.join(REGISTRIES)}"
        )
    print(format_listing(args.section), end="")
    return 0


def _cmd_view(args) -> int:
    from .viz import export_html, replay

    if args.html is not None:
        path = export_html(
            args.run_dir, args.html, fps=args.fps, at=args.at, autoplay=not args.no_autoplay
        )
        print(f"wrote {path}")
        return 0
    replay(args.run_dir, speed=args.speed, loop=args.loop, announce=print)
    return 0


def main(argv: list[str] | None = None) -> int:
    """Entry point of ``impedance-lab``; returns the exit code."""
    args = _parser().parse_args(argv)
    try:
        handler = {
            "run": _cmd_run,
            "reproduce": _cmd_reproduce,
            "view": _cmd_view,
            "list": _cmd_list,
        }[args.command]
        return handler(args)
    except ImpedanceLabError as exc:
        print(f"impedance-lab: error: {exc}", file=sys.stderr)
        return EXIT_USER_ERROR
    except OSError as exc:  # e.g. an output folder that cannot be written
        where = f" {exc.filename}" if getattr(exc, "filename", None) else ""
        print(f"impedance-lab: error: cannot access{where}: {exc.strerror or exc}", file=sys.stderr)
        return EXIT_USER_ERROR
    except KeyboardInterrupt:
        print("impedance-lab: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
