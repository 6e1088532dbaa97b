"""Tune throughput: trials/s for the paper's DAC with 4 scenarios, and a trial cell's cost
against a bare ``run_config`` of the same config (medians over repeats).

    python benchmarks/bench_tune.py [--repeats 3] [--trials 16] [--workers 2]

* **trials/s**: a fresh ``run_tune`` of ``--trials`` trials (random sampler) on a local cluster
  of ``--workers`` workers, everything included (cluster start, checks, tables, figures), and
  the same after the one-off start-up costs (the time from the first to the last told trial,
  read from the study's own timestamps).
* **cell / bare**: in this process, one trial cell (:func:`impedance_lab.tune.worker.
  run_trial_cell`, with its per-worker caches warm) against ``run_config`` of the same
  config (which validates, loads the robot and builds everything afresh), for the DAC and
  for the IAC with identified base parameters (on UR5, where building dominates).

The machine is shared and noisy: compare the ratios, measured in the same run.
"""

from __future__ import annotations

import argparse
import statistics
import tempfile
import time
from pathlib import Path

from impedance_lab.config import load_config
from impedance_lab.runner import run_config
from impedance_lab.tune import TuneSpec, run_tune
from impedance_lab.tune.worker import run_trial_cell

SCENARIOS = [
    {},
    {"environment.stiffness.scale": 0.5},
    {"environment.stiffness.scale": 4.0},
    {"robot.payload": {"mass": 2.0, "offset": [0.0, 0.0, 0.0]}},
]


def spec(trials: int) -> TuneSpec:
    """The paper's DAC (3 s task at 1 ms), K1 and Lambda tuned over 4 scenarios."""
    return TuneSpec.model_validate(
        {
            "config": "paper/dac_1ms",
            "trials": trials,
            "params": {
                "controller.K1": {"low": 1000.0, "high": 10000.0, "log": True, "axes": "tied"},
                "controller.Lambda": {"low": 10.0, "high": 100.0, "log": True},
            },
            "scenarios": SCENARIOS,
            "objective": {"metric": {"max_abs_force_error": 1.0, "max_abs_position_error_mm": 1.0}},
            "sampler": {"kind": "random", "seed": 0},
        }
    )


def tuned(trials: int, workers: int) -> tuple[float, float]:
    """(trials/s everything included, trials/s from the first to the last finished trial)."""
    import optuna

    with tempfile.TemporaryDirectory() as out:
        start = time.perf_counter()
        run_tune(spec(trials), Path(out) / "t", workers=workers, progress=False)
        total = time.perf_counter() - start
        study = optuna.load_study(study_name="tune", storage=f"sqlite:///{out}/t/study.db")
        ends = sorted(t.datetime_complete for t in study.trials if t.datetime_complete)
        span = (ends[-1] - ends[0]).total_seconds()
    return trials / total, (len(ends) - 1) / span if span > 0 else float("nan")


def cell_vs_bare(config: str, overrides: list[str], repeats: int) -> tuple[float, float]:
    """(median seconds of a warm trial cell, median seconds of a bare run_config)."""
    from impedance_lab.resources import data_root, resolve_config

    path = resolve_config(config)
    raw = load_config(path, overrides).model_dump(mode="json")
    run_trial_cell(0, 0, raw, str(path), str(data_root()))  # warm the caches
    cells, bares = [], []
    for _ in range(repeats):
        start = time.perf_counter()
        row = run_trial_cell(0, 0, raw, str(path), str(data_root()))
        cells.append(time.perf_counter() - start)
        assert row["status"] == "ok", row
        start = time.perf_counter()
        run_config(path, overrides)
        bares.append(time.perf_counter() - start)
    return statistics.median(cells), statistics.median(bares)


def main() -> None:
    """Print the medians."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--trials", type=int, default=16)
    ap.add_argument("--workers", type=int, default=2)
    args = ap.parse_args()
    for name, config, over in (
        ("paper DAC (3 s)", "paper/dac_1ms", []),
        ("UR5 IAC, base parameters", "ur5/iac", []),
    ):
        cell, bare = cell_vs_bare(config, over, args.repeats)
        print(
            f"{name}: trial cell {cell * 1e3:.1f} ms, bare run_config {bare * 1e3:.1f} ms, "
            f"cell / bare = {cell / bare:.2f} (median of {args.repeats})"
        )
    runs = [tuned(args.trials, args.workers) for _ in range(args.repeats)]
    print(
        f"tune, paper DAC x 4 scenarios, {args.trials} trials on {args.workers} workers: "
        f"{statistics.median(r[0] for r in runs):.2f} trials/s everything included, "
        f"{statistics.median(r[1] for r in runs):.2f} trials/s after start-up "
        f"(median of {args.repeats})"
    )


if __name__ == "__main__":
    main()
