"""Issue 28's four throughput ratios, measured side by side in one run against the loop alone
(the compiled C++ loop's own time for the same cells):

1. a sweep of 1-s paper cells on 2 cores / the loop limit of 2 cores (target >= 0.7), for
   2 worker processes of 1 thread and for 1 process of 2 C++ threads;
2. a tune of the paper DAC with 4 scenarios on 2 cores / the loop limit (target >= 0.6);
3. a bare ``run_config`` of a 1-s paper cell / its loop (target <= 1.3);
4. the UR5 IAC's build (config, experiment, compiled parts; the process caches warm, as a
   second ``run_config`` has them) / its run (target <= 0.5).

    python benchmarks/bench_throughput.py [--repeats 3] [--cells 24] [--large 480] [--trials 16]

A sweep's rate is its marginal one: (time of the ``--large`` sweep - time of the ``--cells``
sweep) / the cells between them, so that the cluster's start-up and the validation cancel. The
difference must be seconds of work for the start-up's jitter (a few tenths of a second) not to
swamp it: hence 480 cells against 24 by default.

The machine is shared and noisy: the load average is printed with the ratios, which are
medians of ``--repeats``, every figure measured in this run.
"""

from __future__ import annotations

import argparse
import os
import statistics
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

from bench_sweep import SET, bare, loop_alone, spec, swept
from bench_tune import SCENARIOS, tuned

from impedance_lab.sweep import expand_cells

med = statistics.median


def tune_loop_seconds() -> float:
    """Seconds of the compiled loop alone for one trial of bench_tune's study (its 4
    scenarios, the gains at their ranges' geometric middles)."""
    from impedance_lab.config import build_experiment, load_config
    from impedance_lab.simulation.compiled import prepare

    total = 0.0
    gains = ["controller.K1=[3162.3,3162.3]", "controller.Lambda=31.6"]
    for scenario in SCENARIOS:
        over = [*gains, *(f"{k}={v}" for k, v in scenario.items())]
        p = prepare(build_experiment(load_config("paper/dac_1ms", over)))
        assert not isinstance(p, str), p
        start = time.perf_counter()
        p.ctx.engine.loop.simulate(p.loop)
        total += time.perf_counter() - start
    return total


def build_vs_run(config: str, repeats: int) -> tuple[float, float]:
    """(median seconds to load, validate, build and compile ``config`` with warm process
    caches, median seconds of its compiled loop)."""
    from impedance_lab.config import build_experiment, load_config
    from impedance_lab.resources import resolve_config
    from impedance_lab.robot.cache import process_robot_cache
    from impedance_lab.simulation.compiled import prepare

    path = resolve_config(config)
    builds, runs = [], []
    for i in range(repeats + 1):
        start = time.perf_counter()
        exp = build_experiment(load_config(path), str(path), robot_cache=process_robot_cache())
        p = prepare(exp)
        built = time.perf_counter() - start
        assert not isinstance(p, str), p
        start = time.perf_counter()
        p.ctx.engine.loop.simulate(p.loop)
        if i:  # the first fills the caches
            builds.append(built)
            runs.append(time.perf_counter() - start)
    return med(builds), med(runs)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--cells", type=int, default=24, help="cells of the small sweep")
    ap.add_argument("--large", type=int, default=480, help="cells of the large sweep")
    ap.add_argument("--trials", type=int, default=16)
    args = ap.parse_args()
    r = args.repeats
    load0 = os.getloadavg()[0]
    small, large = spec(args.cells), spec(args.large)
    n_small = len(expand_cells(small, Path("."), check=False))
    n_large = len(expand_cells(large, Path("."), check=False))
    loop_cell = med(loop_alone(large) for _ in range(r)) / n_large
    bare_cell = (med(bare(large) for _ in range(r)) - med(bare(small) for _ in range(r))) / (
        n_large - n_small
    )
    sweeps = {}
    for label, workers in (("2 processes x 1 thread", 2), ("1 process x 2 threads", 1)):
        t_s = med(swept(small, workers) for _ in range(r))
        t_l = med(swept(large, workers) for _ in range(r))
        sweeps[label] = (t_l - t_s) / (n_large - n_small)
    trial_loop = med(tune_loop_seconds() for _ in range(r))
    tunes = {w: med(tuned(args.trials, w)[1] for _ in range(r)) for w in (2, 1)}
    build, run = build_vs_run("ur5/iac", r)
    load1 = os.getloadavg()[0]
    limit = 2 / loop_cell
    print(f"medians of {r}; load average {load0:.1f} at the start, {load1:.1f} at the end")
    print(
        f"1-s paper cell: loop alone {1e3 * loop_cell:.1f} ms; loop limit of 2 cores {limit:.0f} cells/s"
    )
    for label, marginal in sweeps.items():
        if marginal <= 0:  # the larger sweep took no longer: the load swamped the difference
            print(f"1. sweep, {label}: unmeasurable in this run (the machine's load swamped it)")
            continue
        print(
            f"1. sweep, {label}: {1 / marginal:6.1f} cells/s (marginal) = "
            f"{(1 / marginal) / limit:.2f} x the loop limit (target >= 0.7)"
        )
    t_limit = 2 / trial_loop
    for w, rate in tunes.items():
        print(
            f"2. tune, paper DAC x 4 scenarios, {w} worker(s): {rate:.2f} trials/s after start-up "
            f"= {rate / t_limit:.2f} x the loop limit of {t_limit:.1f} trials/s (target >= 0.6)"
        )
    print(
        f"3. bare run_config of a 1-s paper cell: {1e3 * bare_cell:.1f} ms = "
        f"{bare_cell / loop_cell:.2f} x its loop (target <= 1.3)"
    )
    print(
        f"4. UR5 IAC: build {1e3 * build:.1f} ms, run {1e3 * run:.1f} ms, build / run = "
        f"{build / run:.2f} (target <= 0.5)"
    )
    _ = SET


if __name__ == "__main__":
    main()
