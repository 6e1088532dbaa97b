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


# --------------------------------------------------------------------------- the batch path
#: Metrics that are wall times (or derived from them): they differ between any two runs.
TIMING = {
    "controller_us_per_step", "controller_us_mean", "sim_wall_s", "real_time_factor",
    "wall_s", "worker",
}  # fmt: skip


def _bits(row: dict) -> dict:
    """A row's numbers as exact bit patterns (float.hex; NaN equal to NaN), wall times out."""
    return {k: (v.hex() if isinstance(v, float) else v) for k, v in row.items() if k not in TIMING}


def _single(raw: dict, name: str) -> dict:
    """The row of one cell run alone, as run_config runs it: validated, built (no cache),
    run by Experiment.run, its metrics."""
    from impedance_lab.config import validate_config
    from impedance_lab.metrics import compute_metrics

    cfg = validate_config(raw, name)
    return compute_metrics(build_experiment(cfg, name).run()).as_dict()


def _sample(items: list, k: int = 3) -> list:
    """Up to ``k`` items spread over the list: the first, the middle, the last."""
    picks = sorted({0, len(items) // 2, len(items) - 1})[:k]
    return [items[i] for i in picks if items]


def _differing(name: str, cells: list) -> list[str]:
    """The cells of study ``name`` whose row, run as one sweep task on 2 C++ threads, holds
    other bits than the cell run alone (every metric but the wall times)."""
    from impedance_lab.resources import data_root
    from impedance_lab.sweep.worker import run_cells

    payload = [{"index": c.index, "key": c.key, "raw": c.raw, "name": c.config} for c in cells]
    rows = run_cells(payload, str(data_root()), threads=2)
    out = []
    for cell, row in zip(cells, rows, strict=True):
        assert row["status"] != "error", (name, cell.index, row.get("reason"))
        alone = {"cell": cell.index, "key": cell.key, **_single(cell.raw, cell.config)}
        if _bits(row) != _bits(alone):
            out.append(f"{name}#{cell.index}")
    return out


def test_batch_cells_of_every_shipped_study_equal_their_single_runs_bit_for_bit():
    """Three cells of every shipped study (first, middle, last), run as one sweep task (a
    batch on 2 C++ threads), give rows whose every metric but the wall times holds the same
    bits as the cell run alone by the run_config path."""
    from impedance_lab.resources import shipped_studies
    from impedance_lab.sweep.spec import expand_cells, load_sweep

    studies = shipped_studies()
    assert studies
    different = []
    for name, _ in studies:
        spec, folder = load_sweep(name)
        cells = _sample(expand_cells(spec, folder, check=False))
        different += _differing(name, cells)
    assert different == []


def _grouped_cells(cells: list, k: int = 3) -> list:
    """Up to ``k`` cells of the largest group (cells equal but in their controller and
    impedance numbers, :mod:`impedance_lab.config.groups`), spread over it."""
    from impedance_lab.config.groups import _key

    groups: dict[str, list] = {}
    for c in cells:
        groups.setdefault(_key(c.raw, c.config), []).append(c)
    return _sample(max(groups.values(), key=len), k)


def test_grouped_cells_of_every_shipped_study_equal_their_single_runs_bit_for_bit():
    """Cells of one group (built once, each rebuilding only its controller and outer loop) of
    every shipped study, run as one sweep task on 2 C++ threads, give rows whose every metric
    but the wall times holds the same bits as the cell built whole and run alone; the
    grouped path is taken (a group hit for every study whose group has two cells)."""
    from impedance_lab.config.groups import group_stats
    from impedance_lab.resources import shipped_studies
    from impedance_lab.sweep.spec import expand_cells, load_sweep

    different, expected_hits = [], 0
    before = group_stats()["group_hits"]
    for name, _ in shipped_studies():
        spec, folder = load_sweep(name)
        cells = _grouped_cells(expand_cells(spec, folder, check=False))
        expected_hits += len(cells) - 1
        different += _differing(name, cells)
    assert different == []
    assert expected_hits > 0
    assert group_stats()["group_hits"] - before >= expected_hits


def test_batch_trial_of_every_shipped_tune_equals_its_single_runs_bit_for_bit():
    """Two trials (every gain at its range's low end, then at its high end) of every shipped
    tune file, each trial's scenarios run as one tune task (a batch on 2 C++ threads), give
    per scenario the same bits in every metric but the wall times as the cell built whole
    and run alone; the second trial's cells come from their scenario's group."""
    from impedance_lab.config.groups import group_stats
    from impedance_lab.resources import data_root, shipped_tunes
    from impedance_lab.tune.spec import load_tune
    from impedance_lab.tune.worker import run_trial_cells

    tunes = shipped_tunes()
    assert tunes
    different = []
    for name, _, _ in tunes:
        setup = load_tune(name)
        for trial, end in ((7, "low"), (8, "high")):
            values = {
                d.name: (
                    int(np.floor(getattr(d.spec, end)))
                    if d.spec.integer
                    else float(getattr(d.spec, end))
                )
                for d in setup.dimensions
            }
            cells = [(s, setup.trial_raw(values, s)) for s in range(len(setup.scenario_sets))]
            source = str(setup.config_path)
            hits = group_stats()["group_hits"]
            rows = run_trial_cells(trial, cells, source, str(data_root()), threads=2)
            if end == "high":
                assert group_stats()["group_hits"] - hits == len(cells), name
            for (s, raw), row in zip(cells, rows, strict=True):
                alone = {"trial": trial, "scenario": s, **_single(raw, source)}
                if _bits(row) != _bits(alone):
                    different.append(f"{name}/trial {trial}/scenario {s}")
    assert different == []


def test_run_experiments_falls_back_for_a_python_controller_and_keeps_order():
    """A batch mixing compiled laws with an experiment on the Python engine returns, in
    order, each experiment's own result: the Python one from the Python loop, the others
    equal bit for bit to their single runs."""
    from impedance_lab.simulation.batch import run_experiments

    paths = [CONFIGS / "paper" / "dac_1ms.yaml", CONFIGS / "paper" / "iac_1ms.yaml"]
    sets = [["task.duration=0.2"], ["task.duration=0.2", "simulation.engine=python"]]
    exps = [build_experiment(load_config(p, s), str(p)) for p in paths for s in sets]
    got = run_experiments(exps, threads=2)
    alone = [build_experiment(load_config(p, s), str(p)).run() for p in paths for s in sets]
    assert [r.meta["engine"] for r in got] == [r.meta["engine"] for r in alone]
    assert [r.meta["engine"] for r in got][:2] == ["compiled", "python"]
    for a, b in zip(got, alone, strict=True):
        assert a.q.tobytes() == b.q.tobytes() and a.f_e.tobytes() == b.f_e.tobytes()


def test_run_config_like_an_earlier_run_is_built_from_its_group_bit_for_bit():
    """run_config of a config that differs from the run before it only in its controller and
    impedance numbers is built from that run's group (a group hit) and logs the same bits in
    every signal as the experiment built whole and run alone."""
    from impedance_lab.config.groups import group_stats
    from impedance_lab.runner import run_config

    path = CONFIGS / "paper" / "iac_1ms.yaml"
    first = ["task.duration=0.3"]
    second = [*first, "controller.lambda1=25.0", "impedance.K_d=[180.0, 260.0]"]
    run_config(path, first)
    hits = group_stats()["group_hits"]
    got = run_config(path, second).result
    assert group_stats()["group_hits"] == hits + 1
    alone = build_experiment(load_config(path, second), str(path)).run()
    for name in ("q", "dq", "tau", "x", "f_e", "f_measured", "x_d"):
        assert getattr(got, name).tobytes() == getattr(alone, name).tobytes(), name


def test_a_group_cell_with_a_bad_gain_fails_as_its_whole_build():
    """A cell of a group whose impedance gain has the wrong length is refused with the same
    ConfigError (the same dotted keys and messages) as the config built whole."""
    from impedance_lab.exceptions import ConfigError
    from impedance_lab.runner import run_config

    path = CONFIGS / "paper" / "dac_1ms.yaml"
    run_config(path, ["task.duration=0.1"])
    bad = ["task.duration=0.1", "impedance.K_d=[1.0, 2.0, 3.0]"]
    with pytest.raises(ConfigError) as grouped:
        run_config(path, bad)
    with pytest.raises(ConfigError) as whole:
        build_experiment(load_config(path, bad), str(path))
    assert str(grouped.value) == str(whole.value)


def test_a_group_cell_the_compiled_engine_refuses_runs_whole_on_the_python_loop(monkeypatch):
    """A group's cell that the compiled engine cannot take runs on the Python loop with parts
    of its own (built whole), logging the same bits as the Python loop on the config built
    whole, and its group is dropped (the next such cell starts a new group)."""
    from impedance_lab.config import validate_config
    from impedance_lab.config.groups import build_cell, group_stats
    from impedance_lab.config.loading import apply_overrides, load_raw
    from impedance_lab.robot.cache import RobotCache
    from impedance_lab.simulation import engines
    from impedance_lab.simulation.simulator import simulate

    path = CONFIGS / "paper" / "dac_1ms.yaml"
    cache, sets = RobotCache(), ["task.duration=0.05", "controller.Lambda=20.0"]
    raw = [apply_overrides(load_raw(path), sets[:n]) for n in (1, 2)]
    cfgs = [validate_config(r, str(path)) for r in raw]
    build_cell(cfgs[0], str(path), cache, raw[0])
    hits = group_stats()["group_hits"]
    cell = build_cell(cfgs[1], str(path), cache, raw[1])
    assert group_stats()["group_hits"] == hits + 1 and cell.whole is not None
    monkeypatch.setattr(engines, "prepare", lambda exp, observer=None: "refused in this test")
    got = cell.run()
    alone = simulate(build_experiment(cfgs[1], str(path)))
    assert got.meta["engine"].startswith("python")
    for name in ("q", "tau", "x", "f_e", "f_measured"):
        assert getattr(got, name).tobytes() == getattr(alone, name).tobytes(), name
    misses = group_stats()["group_misses"]
    build_cell(cfgs[1], str(path), cache, raw[1])
    assert group_stats()["group_misses"] == misses + 1


#: The signals of a Result compared bit for bit between a warm and a fresh process.
_SIGNALS = ("q", "dq", "tau", "x", "dx", "f_e", "f_measured", "x_d", "f_d", "stiffness")


def test_a_warm_run_config_equals_a_fresh_process_run_bit_for_bit(tmp_path):
    """The second run_config of a process (its config merged from the process's memo, its
    --set items parsed from the memo, built from the first run's group, its compiled robots
    copies of the group's) logs the same bits in every signal and gives the same metrics
    (but the wall times) as the same run in a fresh Python process."""
    import json
    import subprocess
    import sys

    from impedance_lab.config.groups import group_stats
    from impedance_lab.runner import run_config

    path = CONFIGS / "paper" / "dac_1ms.yaml"
    sets = ["task.duration=0.3", "task.position.duration=3.0"]
    second = [*sets, "impedance.K_d=[180.0, 260.0]", "controller.Lambda=25.0"]
    run_config(path, sets)
    hits = group_stats()["group_hits"]
    warm = run_config(path, second)
    assert group_stats()["group_hits"] == hits + 1
    out = tmp_path / "fresh.npz"
    code = (
        "import json, sys, numpy as np\n"
        "from impedance_lab.runner import run_config\n"
        f"run = run_config({str(path)!r}, {second!r})\n"
        f"np.savez({str(out)!r}, **{{k: getattr(run.result, k) for k in {_SIGNALS!r}}})\n"
        "print(json.dumps(run.metrics.as_dict()))\n"
    )
    done = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, timeout=300, check=True
    )
    fresh = np.load(out)
    for name in _SIGNALS:
        assert getattr(warm.result, name).tobytes() == fresh[name].tobytes(), name
    wall = {"sim_wall_s", "real_time_factor", "controller_us_per_step", "controller_us_mean"}
    got = {k: v for k, v in warm.metrics.as_dict().items() if k not in wall}
    want = {k: v for k, v in json.loads(done.stdout.splitlines()[-1]).items() if k not in wall}
    assert json.dumps(got, sort_keys=True) == json.dumps(want, sort_keys=True)


def test_run_config_sees_files_edited_between_two_runs_of_a_process(tmp_path):
    """Nothing a process keeps between runs (the merged configs, the groups, the robots)
    hides a change on disk: after a URDF is put beside the config where a shipped one of that
    name was used, after that URDF is edited (a link's mass), and after the config's parent
    (``extends``) changes a gain, each next run equals a run built whole from fresh parses of
    the files and differs from the run before; with nothing changed, a run repeats the last."""
    import re

    from impedance_lab.config.loading import _PARSED, _load_raw, apply_overrides, validate_config
    from impedance_lab.runner import run_config

    shipped = CONFIGS.parent / "urdf" / "puma560_planar.urdf"
    base = tmp_path / "base.yaml"
    text = (CONFIGS / "paper" / "_base.yaml").read_text()
    base.write_text(re.sub(r"urdf: \S+", "urdf: puma560_planar.urdf", text, count=1))
    dac = (CONFIGS / "paper" / "_dac.yaml").read_text().replace("extends: _base.yaml", "")
    cfg = tmp_path / "cell.yaml"
    cfg.write_text("extends: base.yaml\n" + dac + "\nname: cell\n")
    sets = ["task.duration=0.05"]

    def whole():
        """The run built from scratch: no memo of parsed files, no group, no robot cache."""
        _PARSED.clear()
        raw = apply_overrides(_load_raw(cfg), sets)
        return build_experiment(validate_config(raw, str(cfg)), str(cfg)).run()

    def same(a, b) -> bool:
        return all(getattr(a, n).tobytes() == getattr(b, n).tobytes() for n in ("q", "f_e"))

    runs = [run_config(cfg, sets).result, run_config(cfg, sets).result]
    assert same(runs[0], runs[1]) and same(runs[1], whole())
    urdf = shipped.read_text()
    assert 'value="11.36"' in urdf
    beside = tmp_path / "puma560_planar.urdf"
    beside.write_text(urdf.replace('value="11.36"', 'value="17.0"'))
    runs.append(run_config(cfg, sets).result)  # the URDF beside the config, now there
    assert same(runs[-1], whole()) and not same(runs[-1], runs[-2])
    beside.write_text(urdf.replace('value="11.36"', 'value="22.72"'))
    runs.append(run_config(cfg, sets).result)  # that URDF edited
    assert same(runs[-1], whole()) and not same(runs[-1], runs[-2])
    assert "M_d: [2.5, 2.5]" in base.read_text()
    base.write_text(base.read_text().replace("M_d: [2.5, 2.5]", "M_d: [2.0, 2.0]"))
    runs.append(run_config(cfg, sets).result)  # the parent config edited
    assert same(runs[-1], whole()) and not same(runs[-1], runs[-2])
