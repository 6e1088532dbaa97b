"""The ``impedance-lab tune`` subcommand (its options and its handler)."""

from __future__ import annotations

import argparse
from pathlib import Path

__all__ = ["add_parser", "command"]


_EPILOG = """\
example:
  impedance-lab tune tuned_comparison/dac --trials 60 --workers 2

exit codes:
  0    the trials ran (or were already done); best.yaml is the best feasible one
  2    a user mistake, before anything is written: the tune file (a key, a bound, a
       scenario, an objective or constraint no run can use, cmaes with two objectives),
       an option (--trials, --workers, --seed), --scheduler, --out, a plug-in refused
       by --safe; one line naming it
  1    an internal error (a bug; IMPEDANCE_LAB_DEBUG=1 shows the traceback)
  130  Ctrl-C; 143 SIGTERM: finished trials are kept, rerun into the folder to resume

docs: docs/tuning.md (impedance-lab tune), docs/configs.md (exit codes)
"""


def add_parser(sub) -> None:
    """Add ``tune`` to the ``impedance-lab`` subcommands."""
    import argparse

    from ..cli_options import _add_safe

    tu = sub.add_parser(
        "tune",
        help="tune a config's gains with Optuna, trials on Dask",
        description="Tune a config's gains with Optuna: each trial's scenarios run as Dask "
        "tasks; the study is DIR/study.db, the best trial DIR/best.yaml.",
        epilog=_EPILOG,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    tu.add_argument("tune", help="tune YAML, or a shipped tune file (tuned_comparison/dac)")
    tu.add_argument(
        "--out",
        type=Path,
        help="the tune's folder, reused to resume (default a new runs/<tune>-<time>)",
    )
    tu.add_argument(
        "--trials",
        type=int,
        help="total trials, 1 to 1000000 (default: the file's trials; with a search block, "
        "the cap)",
    )
    tu.add_argument("--workers", type=int, help="local worker processes (default: one per core)")
    tu.add_argument(
        "--scheduler",
        help="address of an existing Dask scheduler, e.g. tcp://host:8786 "
        "(default $DASK_SCHEDULER_ADDRESS, else a local cluster)",
    )
    tu.add_argument(
        "--seed", type=int, help="the sampler's seed, 0 to 2**32-1 (default: the file's)"
    )
    tu.add_argument(
        "--in-flight",
        type=int,
        help="trials in flight at once (default: one per worker; a resumed study keeps its "
        "own); a seeded study is repeatable for a given value",
    )
    tu.add_argument(
        "--restart",
        action="store_true",
        help="move the study in --out aside (into DIR/previous-<time>/) and start a new one",
    )
    tu.add_argument("--no-progress", action="store_true", help="no progress bar or lines")
    _add_safe(tu)


def command(args: argparse.Namespace) -> int:
    """Run ``impedance-lab tune``; prints the best trial and the files written."""
    from ..cli_options import _warn_workers
    from .search import run_search

    _warn_workers(args.workers)
    result, search = run_search(
        args.tune,
        args.out,
        trials=args.trials,
        workers=args.workers,
        scheduler=args.scheduler,
        seed=args.seed,
        progress=not args.no_progress,
        in_flight=args.in_flight,
        restart=args.restart,
    )
    print(
        f"tune: {result.total} trials ({result.ran} run now), {result.infeasible} infeasible; "
        f"written to {result.out_dir}"
    )
    if result.best_number is None:
        print("tune: no feasible trial yet (trials.csv has each one's reason)")
    else:
        values = ", ".join(f"{v:.6g}" for v in result.best_values or ())
        params = ", ".join(f"{k}={v:.6g}" for k, v in result.best_params.items())
        print(f"best: trial {result.best_number}, objective {values}: {params}")
    if search is not None:
        state = "converged" if search["converged"] else f"not converged (cap {search['cap']})"
        print(f"search: {search['trials']} trials, {state}, {len(search['widenings'])} "
              f"widenings; {result.out_dir / 'search.yaml'}")  # fmt: skip
    return 0
