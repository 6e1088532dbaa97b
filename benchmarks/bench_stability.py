"""Cost of the stability analysis (``impedance_lab.analysis``) on the paper's arm, medians.

Two measurements, interleaved per repeat so the machine's noise hits both sides alike:

1. the ``stability_margin`` metric (``runs.margin_of``: one more run for the states, then ten
   frozen Jacobians) against a plain run of the same cell, paper/iac_1ms, on the same engine:
   the ratio margin / run (target ≤ 20×);
2. the analysis at the 10 default times of the paper's run, with the command's default growth
   windows (10 periods) and frozen only (target ≤ 2 s on the compiled engine).

The compiled engine is measured when its one-period map is built
(``period_map(exp, "compiled")``); otherwise the line says so and the Python map is used
(``engine`` printed on each line is the map's).

Run:  python benchmarks/bench_stability.py [--repeats 5] [--config paper/iac_1ms]
      [--engines compiled,python]
"""

from __future__ import annotations

import argparse
import statistics
import time

from impedance_lab.analysis import runs
from impedance_lab.exceptions import NotCompilable


def _timed(fn) -> float:
    t0 = time.perf_counter()
    fn()
    return time.perf_counter() - t0


def _map_engine(exp, engine: str) -> str:
    from impedance_lab.simulation import period_map

    try:
        return period_map(exp, engine=engine).engine
    except (NotCompilable, ImportError) as exc:
        print(f"({engine} period map not available: {type(exc).__name__}; using python)")
        return "python"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--config", default="paper/iac_1ms")
    ap.add_argument("--engines", default="compiled,python", help="comma-separated")
    args = ap.parse_args()
    for engine in args.engines.split(","):
        _, exp, _ = runs.build(args.config, [f"simulation.engine={engine}"])
        used = _map_engine(exp, engine)
        n = runs._period_map(exp, used).size
        samples: dict[str, list[float]] = {"run": [], "margin": [], "windows": [], "frozen": []}
        jobs = {
            "run": exp.run,
            "margin": lambda exp=exp, used=used: runs.margin_of(exp, used),
            "windows": lambda exp=exp, used=used: runs.analyse_experiment(
                exp, None, runs.DEFAULT_WINDOW, used
            ),
            "frozen": lambda exp=exp, used=used: runs.analyse_experiment(exp, None, 0, used),
        }
        for r in range(args.repeats):
            order = list(jobs) if r % 2 == 0 else list(jobs)[::-1]
            for name in order:
                samples[name].append(_timed(jobs[name]))
        med = {k: statistics.median(v) for k, v in samples.items()}
        print(
            f"{args.config}, run on {engine}, period map on {used} ({n} states), "
            f"{args.repeats} repeats, medians:"
        )
        print(f"  plain run                         {med['run']:8.3f} s")
        print(
            f"  stability_margin                  {med['margin']:8.3f} s   "
            f"{med['margin'] / med['run']:6.1f}x the run (target <= 20x)"
        )
        print(
            f"  analysis, 10 times, frozen        {med['frozen']:8.3f} s   (target <= 2 s compiled)"
        )
        print(f"  analysis, 10 times, windows of {runs.DEFAULT_WINDOW:<2d} {med['windows']:8.3f} s")


if __name__ == "__main__":
    main()
