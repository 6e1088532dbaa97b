"""Sweep throughput on this machine: cells/s with 1 and 2 workers, and a sweep's per-cell
overhead against a bare ``run_config`` of the same cells (medians over repeats); and the cost of
validating a sweep's cells before anything runs (validating the base once and each swept
value once, against validating and building every cell whole).

    python benchmarks/bench_sweep.py [--repeats 3] [--cells 24]
    python benchmarks/bench_sweep.py --validation-only [--grid 40x50]

The machine is shared and noisy: compare the ratios, measured in the same run. The one-off
costs of a sweep (starting the local cluster, validating every cell) are reported apart from
the per-cell execution cost.
"""

from __future__ import annotations

import argparse
import statistics
import tempfile
import time
from pathlib import Path

from impedance_lab.runner import run_config
from impedance_lab.sweep import SweepSpec, expand_cells, run_sweep

SET = ["task.duration=1.0", "task.position.duration=3.0", "task.force.duration=3.0"]


def spec(cells: int) -> SweepSpec:
    """``cells`` cells: DAC and IAC, each over K_d from 150 to 350 N/m."""
    half = max(cells // 2, 1)
    stiffness = [150.0 + 200.0 * i / max(half - 1, 1) for i in range(half)]
    return SweepSpec.model_validate(
        {
            "configs": ["paper/dac_1ms", "paper/iac_1ms"],
            "set": SET,
            "grid": {"impedance.K_d": [[k, k] for k in stiffness]},
        }
    )


def bare(s: SweepSpec) -> float:
    """Seconds to run every cell with run_config, one after another, in this process."""
    cells = expand_cells(s, Path("."), check=False)
    start = time.perf_counter()
    for c in cells:
        overrides = [*SET, *(f"{k}={v}" for k, v in c.values.items())]
        run_config(c.config, overrides)
    return time.perf_counter() - start


def loop_alone(s: SweepSpec) -> float:
    """Seconds of the compiled loop alone over every cell (each cell built and compiled first,
    untimed): the limit a sweep's cells could reach on one core."""
    from impedance_lab.config import build_experiment, load_config
    from impedance_lab.simulation.compiled import prepare

    cells = expand_cells(s, Path("."), check=False)
    prepared = []
    for c in cells:
        overrides = [*SET, *(f"{k}={v}" for k, v in c.values.items())]
        p = prepare(build_experiment(load_config(c.config, overrides)))
        assert not isinstance(p, str), p
        prepared.append(p)
    start = time.perf_counter()
    for p in prepared:
        p.ctx.engine.loop.simulate(p.loop)
    return time.perf_counter() - start


def swept(s: SweepSpec, workers: int) -> float:
    """Seconds of a fresh sweep, everything included (cluster start, validation, tables)."""
    with tempfile.TemporaryDirectory() as out:
        start = time.perf_counter()
        run_sweep(s, Path(out) / "sweep", workers=workers, progress=False)
        return time.perf_counter() - start


def validation(repeats: int, grid: tuple[int, int], whole_sample: int = 40) -> None:
    """Print the median ms per cell of expanding (validating and building) a grid sweep, and
    of validating and building one of its cells whole (the way every cell was checked
    before), measured in this run on the same cells."""
    import json

    from impedance_lab.config import build_experiment
    from impedance_lab.config.loading import apply_overrides, load_raw, validate_config
    from impedance_lab.resources import resolve_config

    n1, n2 = grid
    s = SweepSpec.model_validate(
        {
            "configs": ["paper/iac_1ms"],
            "set": SET,
            "grid": {
                "controller.lambda1": [10.0 + 0.5 * i for i in range(n1)],
                "environment.stiffness.scale": [0.5 + 0.05 * i for i in range(n2)],
            },
        }
    )
    fast = []
    for _ in range(repeats):
        start = time.perf_counter()
        cells = expand_cells(s, Path("."))
        fast.append((time.perf_counter() - start) / len(cells))
    base = apply_overrides(load_raw(resolve_config("paper/iac_1ms")), SET)
    step = max(len(cells) // whole_sample, 1)
    whole = []
    for _ in range(repeats):
        sample = cells[::step][:whole_sample]
        start = time.perf_counter()
        for c in sample:
            raw = apply_overrides(base, [f"{k}={json.dumps(v)}" for k, v in c.values.items()])
            build_experiment(validate_config(raw))
        whole.append((time.perf_counter() - start) / len(sample))
    med = statistics.median
    print(f"validating a {n1}x{n2} = {len(cells)}-cell grid before it runs; medians of {repeats}")
    print(f"  base once + each swept value once: {1e3 * med(fast):8.3f} ms/cell")
    print(f"  every cell validated and built:    {1e3 * med(whole):8.3f} ms/cell")
    print(f"  speed-up: {med(whole) / med(fast):.1f} x")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--cells", type=int, default=24, help="the small sweep; the large has 3x")
    parser.add_argument("--grid", default="40x50", help="the validation benchmark's grid")
    parser.add_argument("--validation-only", action="store_true")
    args = parser.parse_args()
    n1, n2 = (int(v) for v in args.grid.split("x"))
    validation(args.repeats, (n1, n2))
    if args.validation_only:
        return
    small, large = spec(args.cells), spec(3 * args.cells)
    n_small = len(expand_cells(small, Path("."), check=False))
    n_large = len(expand_cells(large, Path("."), check=False))
    extra = n_large - n_small
    med = statistics.median
    bare_small = med(bare(small) for _ in range(args.repeats))
    bare_large = med(bare(large) for _ in range(args.repeats))
    total = {
        w: {
            n: med(swept(sp, w) for _ in range(args.repeats))
            for n, sp in ((n_small, small), (n_large, large))
        }
        for w in (1, 2)
    }
    bare_cell = (bare_large - bare_small) / extra
    loop_cell = med(loop_alone(large) for _ in range(args.repeats)) / n_large
    print(f"the paper's task, 1 s at T_s = 1 ms, DAC and IAC over K_d; medians of {args.repeats}")
    print(f"{'':34s}{n_small:>4d} cells {n_large:>5d} cells   marginal s/cell   cells/s (marginal)")
    print(
        f"{'bare run_config, 1 process':34s}{bare_small:9.2f} s {bare_large:9.2f} s   {bare_cell:12.4f}   {1 / bare_cell:8.2f}"
    )
    print(
        f"{'the compiled loop alone':34s}{'':>9s}   {'':>9s}     {loop_cell:12.4f}   {1 / loop_cell:8.2f}"
    )
    print(f"bare run_config cell / its loop: {bare_cell / loop_cell:.2f} x")
    marginal = {}
    for w in (1, 2):
        t_s, t_l = total[w][n_small], total[w][n_large]
        marginal[w] = (t_l - t_s) / extra
        print(
            f"{f'sweep, {w} worker(s), all included':34s}{t_s:9.2f} s {t_l:9.2f} s   {marginal[w]:12.4f}   {1 / marginal[w]:8.2f}"
        )
    fixed = total[1][n_small] - n_small * marginal[1]
    print(
        f"one-off cost of a sweep (cluster start, worker warm-up, validation): about {fixed:.1f} s"
    )
    print(
        f"speed-up, 2 workers / 1 worker: {total[1][n_large] / total[2][n_large]:.2f} x on {n_large} cells, "
        f"{marginal[1] / marginal[2]:.2f} x per marginal cell"
    )
    print(
        f"sweep on 2 workers / the loop limit of 2 cores ({2 / loop_cell:.0f} cells/s): "
        f"{(1 / marginal[2]) / (2 / loop_cell):.2f}"
    )
    print(
        f"per-cell overhead of a sweep vs bare run_config (marginal, 1 worker): "
        f"{100 * (marginal[1] - bare_cell) / bare_cell:+.1f} %"
    )


if __name__ == "__main__":
    main()
