"""Regenerate tests/data/golden_metrics.json from the shipped configs (after a deliberate change).

``python tests/make_golden.py`` records both engines: ``configs`` (the Python engine, the
specification) and ``compiled`` (the default engine). ``--compiled`` re-records the compiled
rows only, keeping every Python row as it is (e.g. on a new platform for the compiled engine).
"""

from __future__ import annotations

import json
import platform
import sys
from pathlib import Path

import numpy
import pinocchio

from impedance_lab.resources import config_files, config_name
from impedance_lab.runner import run_config

FIELDS = (
    "status",
    "reason",
    "steps",
    "t_end",
    "sse_position",
    "sse_velocity",
    "sse_force",
    "max_abs_position_error_mm",
    "max_abs_force_error",
    "sse_orientation",
)


def platform_key() -> dict:
    """What besides the library versions moves the last bits of a float: the CPU's architecture
    and the SIMD kernels numpy dispatches to on it (its sums and transcendental functions round
    differently with AVX-512 than with AVX2, and the bundled OpenBLAS picks its kernels alike)."""
    try:
        from numpy._core._multiarray_umath import __cpu_dispatch__, __cpu_features__
    except ImportError:  # another numpy layout: the architecture alone
        found: list[str] = []
    else:
        found = sorted(k for k in __cpu_dispatch__ if __cpu_features__.get(k))
    return {"machine": platform.machine(), "numpy_simd": found}


def recorded(metrics: dict) -> dict:
    """The recorded keys of one run's metrics.json: FIELDS (free space: without the force
    ones) and the max deflection of each task axis."""
    keys = [k for k in FIELDS if k in metrics]
    keys += sorted(k for k in metrics if k.startswith("deflection_max_"))
    return {k: metrics[k] for k in keys}


def shipped_configs(root: Path) -> list[Path]:
    """Every runnable shipped config, in any subfolder (files starting with '_' are fragments)."""
    return [p for p in config_files(root) if not p.name.startswith("_")]


def golden(root: Path, engine: str = "python") -> dict:
    """The recorded metrics of every shipped config run on ``engine``, by config name."""
    out = {}
    for path in shipped_configs(root):
        m = run_config(path, [f"simulation.engine={engine}"]).metrics.as_dict()
        out[config_name(path, root)] = recorded(m)
    return out


if __name__ == "__main__":
    here = Path(__file__).resolve().parent
    target = here / "data" / "golden_metrics.json"
    compiled_only = "--compiled" in sys.argv[1:]
    data = json.loads(target.read_text()) if compiled_only else {}
    data["versions"] = {"numpy": numpy.__version__, "pin": pinocchio.__version__}
    data["platform"] = platform_key()
    if not compiled_only:
        data["configs"] = golden(here.parent / "configs")
    data["compiled"] = golden(here.parent / "configs", "compiled")
    target.write_text(json.dumps(data, indent=1) + "\n")
    print(f"wrote {len(data['configs'])} + {len(data['compiled'])} rows", file=sys.stderr)
