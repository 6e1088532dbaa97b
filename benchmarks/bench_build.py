"""CPU time of building the compiled engine: a clean build and a rebuild, medians over repeats.

Each row builds this checkout's wheel as ``pip install .`` does (``pip wheel --no-deps``,
pip's default build isolation, scikit-build-core and CMake) into a temporary build
directory, so the checkout's own ``build/`` is never touched:

1. clean build: an empty build directory (a new isolated environment with the build
   requirements, CMake's configure, every unit compiled and linked);
2. rebuild: the same unchanged checkout again, in another new isolated environment, into the
   build directory of (1): what a second ``pip install .`` (e.g. into a fresh venv) does;
3. with ``--compile-alone``, the compile without the isolated environment's installs: a clean
   build with ``--no-build-isolation`` in the running Python's environment, which then needs
   the build requirements (scikit-build-core, nanobind, libpinocchio or pin, which brings
   it, cmeel-eigen, cmeel-urdfdom-headers).

For each: CPU-seconds (user + sys of pip and every process under it: compilers, CMake, the
isolated environment's installs; the machine is shared and loaded, so CPU time is the figure
to compare) and wall seconds, medians over ``--repeats`` (each repeat does all rows). The
1-minute load average before and after the rows is printed with them: on a shared machine the
same compile's CPU-seconds grow with the load (one unit measured 1.6 CPU-s at a load of 19 and
7.0 at 27), so compare two builds only in alternate runs at a similar load.

    python benchmarks/bench_build.py [--repeats 1] [--jobs 2] [--compile-alone] [--build-dir DIR]

``--build-dir`` keeps the build directory of (1) and (2) there (emptied first) instead of in
a temporary folder, e.g. ``build/cp311-cp311-linux_x86_64`` so that the next ``pip install .``
of the unchanged checkout reuses it.

Each unit's own CPU-seconds (docs/getting-started.md's per-unit table) come from a compiler
launcher that times each compile, which scikit-build-core passes to CMake from this script's
environment: ``CMAKE_ARGS=-DCMAKE_CXX_COMPILER_LAUNCHER=/path/to/wrapper``.
"""

from __future__ import annotations

import argparse
import importlib.util
import os
import resource
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
BUILD_REQUIREMENTS = ("scikit_build_core", "nanobind", "pinocchio")


def children_cpu() -> float:
    """User + sys CPU-seconds of every finished child process (and their children) [s]."""
    usage = resource.getrusage(resource.RUSAGE_CHILDREN)
    return usage.ru_utime + usage.ru_stime


def build(build_dir: Path, wheels: Path, jobs: int, isolated: bool = True) -> tuple[float, float]:
    """Build this checkout's wheel into ``wheels`` with ``build_dir``: (CPU s, wall s)."""
    command = [
        sys.executable, "-m", "pip", "wheel", "--no-deps", "--quiet", "-w", str(wheels),
        f"--config-settings=build-dir={build_dir}", str(ROOT),
    ]  # fmt: skip
    if not isolated:
        command.insert(4, "--no-build-isolation")
    env = dict(os.environ, CMAKE_BUILD_PARALLEL_LEVEL=str(jobs))
    cpu0, wall0 = children_cpu(), time.perf_counter()
    subprocess.run(command, check=True, env=env, cwd=ROOT)
    return children_cpu() - cpu0, time.perf_counter() - wall0


def missing_requirements() -> str | None:
    """Why the running Python cannot build without isolation (None: it can)."""
    missing = [name for name in BUILD_REQUIREMENTS if importlib.util.find_spec(name) is None]
    return f"this Python lacks {', '.join(missing)}" if missing else None


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=1)
    parser.add_argument("--jobs", type=int, default=2, help="parallel compile jobs [cores]")
    parser.add_argument("--compile-alone", action="store_true", help="also row 3")
    parser.add_argument("--build-dir", type=Path, help="where to keep rows 1-2's build folder")
    args = parser.parse_args()
    rows: dict[str, list[tuple[float, float]]] = {"clean build": [], "rebuild": []}
    skipped = missing_requirements() if args.compile_alone else "not asked (--compile-alone)"
    if skipped is None:
        rows["compile alone"] = []
    load_before = os.getloadavg()[0]
    for _ in range(args.repeats):
        with tempfile.TemporaryDirectory(prefix="bench-build-") as tmp:
            build_dir, wheels = Path(tmp) / "build", Path(tmp) / "wheels"
            if args.build_dir is not None:
                build_dir = args.build_dir.resolve()
                shutil.rmtree(build_dir, ignore_errors=True)
            rows["clean build"].append(build(build_dir, wheels, args.jobs))
            rows["rebuild"].append(build(build_dir, wheels, args.jobs))
            if skipped is None:
                rows["compile alone"].append(
                    build(Path(tmp) / "plain", wheels, args.jobs, isolated=False)
                )
    load_after = os.getloadavg()[0]
    print(f"The engine's build with pip ({args.jobs} jobs), median of {args.repeats}:")
    print(f"   {'':<28} {'CPU s':>8} {'wall s':>8}")
    labels = {
        "clean build": "clean build (isolated)",
        "rebuild": "rebuild, new isolated env",
        "compile alone": "clean, no isolation",
    }
    for key, values in rows.items():
        cpu = statistics.median(v[0] for v in values)
        wall = statistics.median(v[1] for v in values)
        print(f"   {labels[key]:<28} {cpu:8.1f} {wall:8.1f}")
    print(f"   (1-minute load average: {load_before:.1f} before, {load_after:.1f} after)")
    if skipped is not None:
        print(f"   (the compile alone without isolation: skipped, {skipped})")


if __name__ == "__main__":
    main()
