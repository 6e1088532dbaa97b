"""How much memory a run's log needs, and how much this process may still use.

A run keeps every sample of its log in memory until it ends (then writes it). Before anything
is built, a config whose log cannot fit is refused (exit 2) with its step count and the
estimate, instead of failing with an out-of-memory error (or being killed) after minutes.

The estimate, per logged sample (N + 1 samples for N = task.duration / simulation.dt control
periods), with W = 3 nv + 7 n + 4 the logged numbers of one sample (q, q̇, τ; x, ẋ, x_d, ẋ_d,
x_t, ẋ_t and the measured force per task axis; f_e, f_d, K_e and the controller's time):

* compiled engine: 40 W bytes, plus 64 bytes per RK4 substep (the profiles tabulated at the
  stage times);
* Python engine: 2500 + 40 W bytes (each sample is first held as small Python objects).

Measured peaks (the whole ``run`` command, trajectory.csv included) are about 650 and 2000
bytes per sample on the compiled engine for the paper's 2-joint arm and the 7-joint Panda,
2700 and 3300 bytes on the Python engine: the estimate is a little above them.

The memory this process may use is the smallest of: the system's available memory
(``MemAvailable`` of /proc/meminfo, else ``os.sysconf``), the address-space limit
(``ulimit -v``, RLIMIT_AS) less what the process maps already, and the cgroup's
``memory.max`` less its ``memory.current`` (a container's limit).
"""

from __future__ import annotations

import os
from pathlib import Path

__all__ = ["available_memory", "log_bytes", "log_bytes_per_sample", "memory_problem"]


def log_bytes_per_sample(nv: int, n: int, engine: str, substeps: int = 1) -> int:
    """Estimated bytes one logged sample costs a run (module docstring) [B].

    Args:
        nv: Joint velocities of the plant.
        n: Task axes.
        engine: ``compiled`` or ``python``.
        substeps: RK4 substeps per control period.
    """
    width = 3 * nv + 7 * n + 4  # numbers logged per sample
    if engine == "python":
        return 2500 + 40 * width
    return 40 * width + 64 * int(substeps)


def log_bytes(samples: int, nv: int, n: int, engine: str, substeps: int = 1) -> int:
    """Estimated bytes the log of ``samples`` samples needs [B]."""
    return int(samples) * log_bytes_per_sample(nv, n, engine, substeps)


def _meminfo_available() -> int | None:
    try:
        for line in Path("/proc/meminfo").read_text().splitlines():
            if line.startswith("MemAvailable:"):
                return int(line.split()[1]) * 1024
    except (OSError, ValueError, IndexError):
        return None
    return None


def _sysconf_available() -> int | None:
    try:
        return int(os.sysconf("SC_AVPHYS_PAGES")) * int(os.sysconf("SC_PAGE_SIZE"))
    except (AttributeError, ValueError, OSError):
        return None


def _address_space_left() -> int | None:
    """RLIMIT_AS less the process's mapped size (None: no limit)."""
    try:
        import resource

        soft, _ = resource.getrlimit(resource.RLIMIT_AS)
    except (ImportError, OSError, ValueError):
        return None
    if soft == resource.RLIM_INFINITY or soft < 0:
        return None
    mapped = 0
    try:
        pages = int(Path("/proc/self/statm").read_text().split()[0])
        mapped = pages * int(os.sysconf("SC_PAGE_SIZE"))
    except (OSError, ValueError, IndexError):
        pass
    return max(0, soft - mapped)


def _cgroup_left() -> int | None:
    """The cgroup (v2) memory.max less memory.current (None: no limit, or no cgroup v2)."""
    try:
        line = Path("/proc/self/cgroup").read_text().splitlines()[0]
        rel = line.split(":", 2)[2].strip().lstrip("/")
        base = Path("/sys/fs/cgroup") / rel
        limit = (base / "memory.max").read_text().strip()
        if limit == "max":
            return None
        current = int((base / "memory.current").read_text().strip())
        return max(0, int(limit) - current)
    except (OSError, ValueError, IndexError):
        return None


def available_memory() -> int | None:
    """Bytes this process may still allocate, the smallest of the bounds in the module
    docstring; None when none of them can be read."""
    system = _meminfo_available()
    if system is None:
        system = _sysconf_available()
    bounds = [b for b in (system, _address_space_left(), _cgroup_left()) if b is not None]
    return min(bounds) if bounds else None


def memory_problem(steps: int, nv: int, n: int, engine: str, substeps: int = 1) -> str | None:
    """Why a run of ``steps`` control periods cannot keep its log in memory (one phrase with
    the step count and the estimate), or None when it fits (or nothing can be read)."""
    need = log_bytes(steps + 1, nv, n, engine, substeps)  # [B]
    free = available_memory()
    if free is None or need <= free:
        return None
    return (
        f"task.duration / simulation.dt = {steps:.4g} control periods: the log would need "
        f"about {need / 1e9:.3g} GB on the {engine} engine, more than the {free / 1e9:.3g} GB of "
        "memory this process may use; use a larger simulation.dt or a shorter task.duration"
    )
