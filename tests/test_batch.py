"""The compiled engine's batch: ``_engine.loop.simulate_batch`` runs prepared loops on C++
threads without the GIL, and each log equals ``simulate`` of the same loop bit for bit."""

from __future__ import annotations

import numpy as np
import pytest

from impedance_lab.config import build_experiment, load_config
from impedance_lab.simulation.compiled import engine_module, prepare

from .conftest import CONFIGS
from .make_golden import shipped_configs

ENGINE = engine_module()
pytestmark = pytest.mark.skipif(
    ENGINE is None or not hasattr(ENGINE.loop, "simulate_batch"),
    reason="the compiled engine is not built (or predates simulate_batch)",
)
#: Every array of a Log but the wall times (controller_seconds, loop_seconds).
LOGGED = (
    "q", "dq", "tau", "tau_applied", "x", "dx", "x_t", "dx_t", "f_measured", "f_e",
    "f_friction", "push", "states",
)  # fmt: skip


def _loops(paths) -> list:
    """One freshly prepared compiled loop per config (no part shared between them)."""
    loops = []
    for path in paths:
        exp = build_experiment(load_config(path, ["simulation.engine=compiled"]), str(path))
        prepared = prepare(exp)
        assert not isinstance(prepared, str), (path, prepared)
        loops.append(prepared.loop)
    return loops


def _same(a, b) -> bool:
    """Two logs hold the same bits in every logged row (0 … last; the rows after a stop are
    never written) and the same stop record."""
    if a.last != b.last:
        return False
    for name in LOGGED:
        x = np.asarray(getattr(a, name))[: a.last + 1]
        y = np.asarray(getattr(b, name))[: b.last + 1]
        if x.shape != y.shape or x.tobytes() != y.tobytes():
            return False
    sa, sb = a.stop, b.stop
    return (sa.kind, sa.t, sa.joint, sa.value) == (
        sb.kind,
        sb.t,
        sb.joint,
        sb.value,
    ) and np.asarray(sa.q).tobytes() == np.asarray(sb.q).tobytes()


def test_threaded_batch_equals_sequential_runs_bit_for_bit():
    """Every shipped config's loop run in one batch on 3 threads gives the same log, bit for
    bit, as simulate() of an identically prepared loop run alone."""
    paths = shipped_configs(CONFIGS)
    sequential = [ENGINE.loop.simulate(loop) for loop in _loops(paths)]
    batch = ENGINE.loop.simulate_batch(_loops(paths), threads=3)
    assert len(batch) == len(paths)
    different = [
        str(p) for p, a, b in zip(paths, sequential, batch, strict=True) if not _same(a, b)
    ]
    assert different == []


def test_batch_refuses_loops_that_share_a_part():
    """The same loop twice in a batch (its robot, plant and controller shared) is refused
    with a ValueError before anything runs, since two threads would write the same state."""
    (loop,) = _loops([CONFIGS / "paper" / "dac_1ms.yaml"])
    with pytest.raises(ValueError, match="share a part"):
        ENGINE.loop.simulate_batch([loop, loop], threads=2)


def test_batch_refuses_zero_threads():
    """threads < 1 is a ValueError naming threads."""
    (loop,) = _loops([CONFIGS / "paper" / "dac_1ms.yaml"])
    with pytest.raises(ValueError, match="threads"):
        ENGINE.loop.simulate_batch([loop], threads=0)
