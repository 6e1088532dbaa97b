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
from .make_golden import recorded, shipped_configs

GOLDEN = json.loads((Path(__file__).parent / "data" / "golden_metrics.json").read_text())
SAME_LIBRARIES = GOLDEN["versions"] == {"numpy": numpy.__version__, "pin": pinocchio.__version__}


def test_golden_table_covers_every_shipped_config():
    """The golden table has one row per shipped config, no more, no less."""
    names = {config_name(p, CONFIGS) for p in shipped_configs(CONFIGS)}
    assert names == set(GOLDEN["configs"])


@pytest.mark.parametrize("name", sorted(GOLDEN["configs"]))
def test_shipped_config_reproduces_its_golden_metrics(name):
    """Status, reason, steps, every SSE and max error and the max deflection per task axis of
    the Python engine equal the recorded
    ones bit for bit
    (with the recorded numpy and pin; other library versions may move the last bits, so there
    they must agree to 1e-12 relative)."""
    from impedance_lab.runner import run_config

    # The Python engine is the specification; the compiled one is held to it in test_compiled.
    m = run_config(CONFIGS / f"{name}.yaml", ["simulation.engine=python"]).metrics.as_dict()
    want = GOLDEN["configs"][name]
    assert set(want) == set(recorded(m)), name  # free space: no force keys
    for key in want:
        got, expected = m[key], want[key]
        if isinstance(expected, float) and not SAME_LIBRARIES:
            assert math.isclose(got, expected, rel_tol=1e-12, abs_tol=1e-300), key
        else:
            assert got == expected, f"{name}: {key} = {got!r}, golden {expected!r}"
