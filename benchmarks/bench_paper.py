"""Speed of the paper's experiment: medians over repeats, in µs per control step.

Prints, for T_s = 1 ms (3000 steps):
- plant: one RK4 step over T_s with the contact law (4 ABA evaluations);
- sampling: task kinematics (x, ẋ, J, J̇) + contact force of one sample;
- outer loop: hybrid impedance target (eqs. 5, 7) and its integration;
- each controller's compute() (DAC, IAC, baseline);
- a whole paper run per controller: µs per step and real-time factor.

Run:  python benchmarks/bench_paper.py [--repeats 7]
"""

from __future__ import annotations

import argparse
import statistics
import time
from pathlib import Path

import numpy as np

from impedance_lab.config import build_experiment, load_config
from impedance_lab.signals import Sample

ROOT = Path(__file__).resolve().parents[1]
PAPER = ROOT / "configs" / "paper"


def per_call_us(fn, calls: int, repeats: int) -> float:
    """Median over ``repeats`` of the mean time of ``calls`` calls [µs]."""
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        for _ in range(calls):
            fn()
        times.append((time.perf_counter() - t0) / calls * 1e6)
    return statistics.median(times)


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeats", type=int, default=7)
    args = ap.parse_args()
    reps = args.repeats

    exp = build_experiment(load_config(PAPER / "iac_1ms.yaml"))
    plant, robot = exp.plant, exp.controller_robot
    # The paper's start, touching the wall and moving into it, so the contact branch is timed.
    y = np.concatenate([exp.q0, [0.0, 0.01]])
    tau = np.array([10.0, 5.0])
    rows = []
    rows.append(
        (
            "plant RK4 step (4 ABA + contact)",
            per_call_us(lambda: plant.step(0.1, y, tau, 1e-3), 2000, reps),
        )
    )

    def sampling():
        c = plant.contact(0.1, y[:2], y[2:])
        return c, robot.kinematics(y[:2], y[2:])

    rows.append(("sampling (kinematics + contact)", per_call_us(sampling, 2000, reps)))
    kin = robot.kinematics(y[:2], y[2:])
    sample = Sample(0.1, y[:2], y[2:], kin.position, kin.velocity, np.array([5.0, 0.0]), kin)
    desired = exp.position_profile(0.1)
    fd = exp.force_profile(0.1) * exp.push_direction
    exp.outer_loop.reset(kin.position, kin.velocity)
    rows.append(
        (
            "outer loop (eqs. 5, 7 + integration)",
            per_call_us(lambda: exp.outer_loop.step(sample, desired, fd), 2000, reps),
        )
    )
    target = exp.outer_loop.step(sample, desired, fd)

    runs = []
    for name in ("dac_1ms", "iac_1ms", "baseline_1ms"):
        e = build_experiment(load_config(PAPER / f"{name}.yaml"))
        e.controller.reset(sample, target)
        rows.append(
            (
                f"controller {e.controller.name}.compute",
                per_call_us(lambda e=e: e.controller.compute(sample, target), 2000, reps),
            )
        )
        walls = []
        for _ in range(reps):
            res = e.run()
            walls.append(res.sim_wall_s)
        wall = statistics.median(walls)
        runs.append((name, wall / e.steps * 1e6, e.duration / wall))

    width = max(len(r[0]) for r in rows)
    print(f"impedance_lab benchmark, medians of {reps} repeats (µs per call)")
    for label, us in rows:
        print(f"  {label:<{width}}  {us:8.2f} µs")
    print("whole paper runs at T_s = 1 ms (3000 steps):")
    for name, us, rtf in runs:
        print(f"  {name:<14} {us:8.2f} µs/step   real-time factor {rtf:6.2f}x")


if __name__ == "__main__":
    main()
