"""What a disturbance on the plant costs, both engines, medians over interleaved repeats.

Prints µs per control step of the UR5 holding its pose (configs/push/ur5_impedance.yaml,
10 000 steps) with the sinusoidal push at the tool and without any disturbance, on the
Python and the compiled engine, and the ratio. A push adds one frame Jacobian per RK4 stage
(four per step); without a disturbance the loop does no extra work. Read the ratios: the
machine may be shared.

Run:  python benchmarks/bench_disturbances.py [--repeats 5] [--clock cpu]
"""

from __future__ import annotations

import argparse
import statistics
import time
from pathlib import Path

from impedance_lab.config import build_experiment, load_config
from impedance_lab.simulation.compiled import engine_module

ROOT = Path(__file__).resolve().parents[1]
PUSH = ROOT / "configs" / "push" / "ur5_impedance.yaml"
CASES = {"with the push": [], "no disturbance": ["environment.disturbances=[]"]}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--clock", choices=("wall", "cpu"), default="wall")
    args = parser.parse_args()
    clock = time.process_time if args.clock == "cpu" else time.perf_counter
    engines = ["python"] + (["compiled"] if engine_module() is not None else [])
    times: dict[tuple[str, str], list[float]] = {}
    for _ in range(args.repeats):
        for engine in engines:
            for case, overrides in CASES.items():
                exp = build_experiment(
                    load_config(PUSH, [*overrides, f"simulation.engine={engine}"]), str(PUSH)
                )
                t0 = clock()
                result = exp.run()
                elapsed = clock() - t0
                assert result.ok and result.meta["engine"] == engine
                times.setdefault((engine, case), []).append(elapsed / result.steps * 1e6)
    print(f"µs per control step, median of {args.repeats} ({args.clock} clock)")
    print(f"   {'engine':<10} {'with the push':>14} {'no disturbance':>15} {'ratio':>7}")
    for engine in engines:
        on = statistics.median(times[(engine, "with the push")])
        off = statistics.median(times[(engine, "no disturbance")])
        print(f"   {engine:<10} {on:14.2f} {off:15.2f} {on / off:6.2f}x")


if __name__ == "__main__":
    main()
