"""Every shipped config reproduces its recorded metrics to the last digit."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy
import pinocchio
import pytest

from impedance_lab.resources import config_name

from .conftest import CONFIGS
from .make_golden import platform_key, recorded, shipped_configs

GOLDEN = json.loads((Path(__file__).parent / "data" / "golden_metrics.json").read_text())
SAME_LIBRARIES = GOLDEN["versions"] == {
    "numpy": numpy.__version__,
    "pin": pinocchio.__version__,
} and GOLDEN.get("platform") == platform_key()


def test_golden_table_covers_every_shipped_config():
    """The golden table has one row per shipped config and engine (the Python engine's under
    ``configs``, the default compiled engine's under ``compiled``), no more, no less."""
    names = {config_name(p, CONFIGS) for p in shipped_configs(CONFIGS)}
    assert names == set(GOLDEN["configs"]) == set(GOLDEN["compiled"])


def _assert_golden(name: str, engine: str, want: dict) -> None:
    from impedance_lab.runner import run_config

    m = run_config(CONFIGS / f"{name}.yaml", [f"simulation.engine={engine}"]).metrics.as_dict()
    assert set(want) == set(recorded(m)), name  # free space: no force keys
    for key in want:
        got, expected = m[key], want[key]
        if isinstance(expected, float) and not SAME_LIBRARIES:
            # Measured between an AVX-512 and an AVX2 machine (same numpy and pin): at most
            # 6.6e-8 relative over the 53 rows, and 7e-18 absolute on a deflection of 7e-15 rad.
            assert math.isclose(got, expected, rel_tol=1e-6, abs_tol=1e-13), key
        else:
            assert got == expected, f"{name} ({engine}): {key} = {got!r}, golden {expected!r}"


@pytest.mark.parametrize("name", sorted(GOLDEN["configs"]))
def test_shipped_config_reproduces_its_golden_metrics(name):
    """Status, reason, steps, every SSE and max error and the max deflection per task axis of
    the Python engine equal the recorded
    ones bit for bit
    (with the recorded numpy and pin on a CPU with the recorded SIMD kernels; other library
    versions or another CPU's kernels move the last bits, and thousands of steps amplify them,
    so there they must agree to 1e-6 relative, 1e-13 absolute)."""
    _assert_golden(name, "python", GOLDEN["configs"][name])


@pytest.mark.parametrize("name", sorted(GOLDEN["compiled"]))
def test_shipped_config_reproduces_its_golden_metrics_on_the_default_engine(name):
    """The same for the default engine (``compiled``; a config it cannot run falls back to the
    Python loop, as ``run`` does): status, reason, steps and every metric equal its recorded
    row bit for bit on the recorded platform and libraries (1e-6 relative elsewhere). The two
    engines' rows differ by round-off only (test_compiled holds them to 1e-9 per signal)."""
    _assert_golden(name, "compiled", GOLDEN["compiled"][name])
