"""Cost of the guard around a user's plug-in (``impedance_lab.plugin_guard``), medians.

A user's controller (``examples/custom_controller.py``'s TaskPD, named by file in
``examples/custom_controller.yaml``) runs on the Python engine twice per repeat, interleaved:
as built (guarded: every ``compute`` is checked) and with its class swapped back to the user's
own (unguarded). Printed: µs per control step of each, and the difference. The built-ins are
never guarded, so ``bench_paper.py``'s numbers do not move.

Run:  python benchmarks/bench_guard.py [--repeats 7]
"""

from __future__ import annotations

import argparse
import statistics
import time
from pathlib import Path

from impedance_lab.config import build_experiment, load_config

ROOT = Path(__file__).resolve().parents[1]
CONFIG = ROOT / "examples" / "custom_controller.yaml"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=7)
    args = ap.parse_args()
    overrides = ["simulation.engine=python", "task.duration=1.0"]
    exp = build_experiment(load_config(CONFIG, overrides), str(CONFIG))
    guarded_cls = type(exp.controller)
    user_cls = guarded_cls.__mro__[1]
    assert guarded_cls.__name__ == user_cls.__name__ and guarded_cls is not user_cls
    times: dict[str, list[float]] = {"guarded": [], "unguarded": []}
    for _ in range(args.repeats):
        for label, cls in (("guarded", guarded_cls), ("unguarded", user_cls)):
            exp.controller.__class__ = cls
            t0 = time.perf_counter()
            exp.run()
            times[label].append((time.perf_counter() - t0) / exp.steps * 1e6)
    g, u = (statistics.median(times[k]) for k in ("guarded", "unguarded"))
    print(f"user controller {user_cls.__name__}, Python engine, {exp.steps} steps, "
          f"{args.repeats} repeats (median µs per control step)")
    print(f"  guarded   {g:8.2f}")
    print(f"  unguarded {u:8.2f}")
    print(f"  guard     {g - u:+8.2f} µs per step ({(g - u) / u * 100:+.1f} %)")


if __name__ == "__main__":
    main()
