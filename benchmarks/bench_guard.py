"""Cost of the guard around a user's plug-in (``impedance_lab.plugin_guard``), medians.

A user's controller (``examples/custom_controller.py``'s TaskPD, named by file in
``examples/custom_controller.yaml``) runs on the Python engine twice per repeat, interleaved:
as built (the guarded twin: every ``compute`` is checked) and with the benchmark swapping the
twin's class back to the user's own (unguarded). Printed: µs per control step of each, and the difference. The built-ins are
never guarded, so ``bench_paper.py``'s numbers do not move.

Run:  python benchmarks/bench_guard.py [--repeats 7]
"""

from __future__ import annotations

import argparse
import statistics
import time
from pathlib import Path

from impedance_lab.config import build_experiment, load_config
from impedance_lab.contract import vector_problem

ROOT = Path(__file__).resolve().parents[1]
CONFIG = ROOT / "examples" / "custom_controller.yaml"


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
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=7)
    args = ap.parse_args()
    overrides = ["simulation.engine=python", "task.duration=1.0"]
    exp = build_experiment(load_config(CONFIG, overrides), str(CONFIG))
    ctrl = exp.controller
    guarded_cls = type(ctrl)
    user_cls = guarded_cls.__mro__[1]
    assert guarded_cls.__name__ == user_cls.__name__ and guarded_cls is not user_cls

    # 1. one compute() call on a real sample of the run, guarded and not
    seen: list = []
    ctrl.__class__ = user_cls
    original = user_cls.compute
    user_cls.compute = lambda self, s, t: (seen.append((s, t)), original(self, s, t))[1]
    exp.run()
    user_cls.compute = original
    sample, target = seen[len(seen) // 2]
    calls, reps = 2_000, 15 * args.repeats
    samples: dict[str, list[float]] = {"guarded": [], "unguarded": []}
    pairs = [("guarded", guarded_cls), ("unguarded", user_cls)]
    for r in range(reps):  # interleaved, order alternating: the machine's noise hits both
        for label, cls in pairs if r % 2 == 0 else pairs[::-1]:
            ctrl.__class__ = cls
            samples[label].append(per_call_us(lambda: ctrl.compute(sample, target), calls, 1))
    us = {k: statistics.median(v) for k, v in samples.items()}
    tau = user_cls.compute(ctrl, sample, target)
    check = per_call_us(lambda: vector_problem(tau, tau.shape), 20_000, args.repeats)
    print(f"1. {user_cls.__name__}.compute(), median µs per call ({reps} x {calls} calls)")
    print(
        f"   guarded {us['guarded']:.2f}, unguarded {us['unguarded']:.2f}, "
        f"guard {us['guarded'] - us['unguarded']:+.2f} µs per call; the output check "
        f"alone {check:.2f} µs"
    )

    # 2. whole runs, interleaved (order alternating each repeat)
    times: dict[str, list[float]] = {"guarded": [], "unguarded": []}
    order = [("guarded", guarded_cls), ("unguarded", user_cls)]
    for r in range(args.repeats):
        for label, cls in order if r % 2 == 0 else order[::-1]:
            ctrl.__class__ = cls
            t0 = time.perf_counter()
            exp.run()
            times[label].append((time.perf_counter() - t0) / exp.steps * 1e6)
    g, u = (statistics.median(times[k]) for k in ("guarded", "unguarded"))
    print(f"2. whole runs on the Python engine, {exp.steps} steps, median µs per control step")
    print(
        f"   guarded {g:.1f}, unguarded {u:.1f} (difference {g - u:+.1f}: within the noise "
        "of a shared machine unless it is near section 1's figure)"
    )


if __name__ == "__main__":
    main()
