"""impedance-lab tune: a closed-form optimum found, infeasible trials recorded, resume after
SIGTERM, a real cluster, best.yaml reproducing its trial, the SQLite study."""

from __future__ import annotations

import contextlib
import os
import signal
import sqlite3
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pyarrow.parquet as pq
import pytest
import yaml

from impedance_lab.cli import main
from impedance_lab.resources import shipped_tunes
from impedance_lab.runner import run_config
from impedance_lab.tune import load_tune, run_tune
from impedance_lab.tune.cache import cached_config, worker_robot_cache
from impedance_lab.tune.objective import judge

from .conftest import CONFIGS
from .test_sweep import EXACT, _real_cluster

SHORT = ["task.duration=0.2", "task.position.duration=3.0", "task.force.duration=3.0"]


def _tune_file(tmp_path: Path, body: str, name: str = "tune.yaml") -> Path:
    path = tmp_path / name
    path.write_text(body)
    return path


def _small(tmp_path: Path, extra: str = "", trials: int = 6, sampler: str = "random") -> Path:
    """DAC on the paper's task cut to 0.2 s; K1 and Lambda tuned over two scenarios."""
    sets = "".join(f"  - {s}\n" for s in SHORT)
    return _tune_file(
        tmp_path,
        f"config: {CONFIGS / 'paper' / 'dac_1ms.yaml'}\nset:\n{sets}trials: {trials}\n"
        "params:\n"
        "  controller.K1: {low: 1000, high: 8000, log: true, axes: tied}\n"
        "  controller.Lambda: {low: 10, high: 60, log: true}\n"
        "scenarios:\n  - {}\n  - {environment.stiffness.scale: 2.0}\n"
        "objective: {metric: {max_abs_force_error: 1.0, max_abs_position_error_mm: 1.0}, "
        "aggregate: max}\n"
        f"sampler: {{kind: {sampler}, seed: 3}}\n{extra}",
    )


def _rows(out: Path) -> list[dict]:
    return pq.read_table(out / "trials.parquet").to_pylist()


def _by_trial(rows: list[dict]) -> dict[int, list[dict]]:
    out: dict[int, list[dict]] = {}
    for r in rows:
        out.setdefault(r["trial"], []).append(r)
    return out


def test_closed_form_optimum_of_the_impedance_stiffness(tmp_path):
    """Impedance control without force feedforward, ramping x_d δ_c = 5 mm into a constant
    wall K_e = 10⁴ N/m in 4 s while f_d ramps to F = 20 N on the same cycloid, then holding
    2 s: the largest force error is smallest where the rest force of the series spring,
    K_e K/(K_e + K) δ_c, equals F, i.e. K* = K_e F / (K_e δ_c − F) = 6666.7 N/m (the slow
    ramp and light normal damping keep the lag under 0.06 N, 0.5 % of K*). TPE over
    K ∈ [2000, 20000] (log) finds it within 2 % in 40 trials."""
    Ke, dc, F = 1.0e4, 0.005, 20.0
    k_star = Ke * F / (Ke * dc - F)
    path = _tune_file(
        tmp_path,
        f"config: {CONFIGS / 'zoo' / 'impedance.yaml'}\n"
        "set:\n"
        "  - task.duration=6.0\n"
        "  - 'environment.stiffness={kind: constant, value: 10000.0}'\n"
        "  - initial_state.tolerance=0.01\n"
        "  - controller.force_feedforward=false\n"
        "  - controller.D=[60.0, 227.2]\n"
        f"  - 'task.position={{kind: cycloidal, start: [0.432, -0.432], "
        f"goal: [{0.432 + dc}, -0.432], duration: 4.0}}'\n"
        f"  - 'task.force={{kind: cycloidal, magnitude: {F}, duration: 4.0}}'\n"
        "trials: 40\n"
        "params:\n"
        "  controller.K: {low: 2000, high: 20000, log: true, axes: tied}\n"
        "scenarios: [{}]\n"
        "objective: {metric: max_abs_force_error}\n"
        "sampler: {kind: tpe, seed: 0}\n",
    )
    result = run_tune(path, tmp_path / "out", workers=2, progress=False)
    assert result.total == 40 and result.infeasible == 0
    assert result.best_params["controller.K"] == pytest.approx(k_star, rel=0.02)


def test_infeasible_trials_carry_their_reason(tmp_path):
    """A scenario at T_s = 4 ms, where the DAC's sampled loop diverges for stiff gains: every
    trial with a scenario not ``ok`` has no value and its reason names that scenario and the
    divergence; every feasible trial's value is the max over its scenarios of the weighted
    sum of its own rows' metrics (exactly)."""
    path = _small(tmp_path, trials=8)
    text = (
        path.read_text()
        .replace("  - {environment.stiffness.scale: 2.0}\n", "  - {simulation.dt: 0.004}\n")
        .replace("high: 8000", "high: 30000")
    )
    path.write_text(text)
    out = tmp_path / "out"
    result = run_tune(path, out, workers=2, progress=False)
    trials = _by_trial(_rows(out))
    assert len(trials) == 8 == result.total
    bad = [n for n, rows in trials.items() if any(r["status"] != "ok" for r in rows)]
    assert bad and len(bad) == result.infeasible
    for n, rows in trials.items():
        if n in bad:
            assert all(r["value"] is None for r in rows)
            failing = [r for r in rows if r["status"] != "ok"]
            assert all(r["reason"] for r in failing)
        else:
            expected = max(r["max_abs_force_error"] + r["max_abs_position_error_mm"] for r in rows)
            assert all(r["value"] == expected for r in rows)


def test_judge_names_the_failing_scenario():
    """The objective of rows where scenario 1 diverged is None with that scenario's reason."""
    spec = load_tune("tuned_comparison/dac").spec
    ok = {"status": "ok", "max_abs_force_error": 1.0, "max_abs_position_error_mm": 2.0}
    rows = [
        {"scenario": 0, **ok},
        {"scenario": 1, "status": "diverged", "reason": "joint speed", "t_end": 0.5},
    ]
    verdict = judge(spec, rows)
    assert verdict.values is None and verdict.reason.startswith("scenario 1: diverged")
    assert judge(spec, [rows[0], {**rows[0], "scenario": 1}]).values == (3.0,)


def test_judge_names_a_metric_the_run_does_not_have():
    """A row without an objective's metric (a free-space run has no force metrics) makes the
    trial infeasible with a reason naming the metric, never a KeyError or a value of 0."""
    spec = load_tune("tuned_comparison/dac").spec
    row = {"scenario": 0, "status": "ok", "max_abs_position_error_mm": 2.0}
    verdict = judge(spec, [row])
    assert verdict.values is None
    assert "max_abs_force_error is not among this run's metrics" in verdict.reason


def test_sigterm_then_rerun_counts_every_trial_once(tmp_path):
    """SIGTERM part way through a 10-trial study (one worker), then a rerun into the same
    folder: the study ends with exactly 10 finished trials, no (trial, scenario) row twice,
    the finished trials of the first run unchanged, and best.yaml naming the trial with the
    smallest value of the table. (The Python engine, about 0.3 s a trial, so that the first
    run is still going when three trials have finished: the compiled one can finish all ten
    between two polls.)"""
    path = _small(tmp_path, trials=10)
    longer = "task.duration=0.6\n  - simulation.engine=python"
    path.write_text(path.read_text().replace("task.duration=0.2", longer))
    out = tmp_path / "out"
    cmd = [sys.executable, "-m", "impedance_lab.cli", "tune", str(path), "--out", str(out)]
    proc = subprocess.Popen([*cmd, "--workers", "1", "--no-progress"], stderr=subprocess.PIPE)
    deadline = time.monotonic() + 180
    first: list[tuple] = []
    while time.monotonic() < deadline:
        time.sleep(0.3)
        if (out / "study.db").is_file():
            try:
                with contextlib.closing(sqlite3.connect(out / "study.db", timeout=1)) as db:
                    first = db.execute(
                        "SELECT number, state FROM trials WHERE state != 'RUNNING'"
                    ).fetchall()
            except sqlite3.OperationalError:
                continue
            if len(first) >= 3:
                break
    proc.send_signal(15)
    proc.wait(timeout=60)
    assert proc.returncode == 143, proc.stderr.read() if proc.stderr else ""
    with sqlite3.connect(out / "study.db") as db:
        before = dict(
            db.execute(
                "SELECT t.number, v.value FROM trials t JOIN trial_values v "
                "ON v.trial_id = t.trial_id"
            ).fetchall()
        )
        n_before = db.execute("SELECT count(*) FROM trials WHERE state != 'RUNNING'").fetchone()
    assert 3 <= n_before[0] < 10
    rerun = subprocess.run(
        [*cmd, "--workers", "2", "--no-progress"], capture_output=True, text=True, timeout=600
    )
    assert rerun.returncode == 0, rerun.stderr
    rows = _rows(out)
    keys = [(r["trial"], r["scenario"]) for r in rows]
    assert len(keys) == len(set(keys)) == 10 * 2
    values = {r["trial"]: r["value"] for r in rows}
    assert all(values[n] == v for n, v in before.items())
    feasible = {n: v for n, v in values.items() if v is not None}
    best = min(feasible, key=lambda n: (feasible[n], n))
    assert yaml.safe_load((out / "best.yaml").read_text())["name"].endswith("_tuned")
    assert f"# Best trial {best} " in (out / "best.yaml").read_text()


def test_tune_on_a_real_distributed_cluster(tmp_path):
    """`dask scheduler` and two `dask worker` processes on 127.0.0.1: `impedance-lab tune
    --scheduler` runs its cells there (both workers take cells), and each feasible trial's
    value is the max over its scenarios of its rows' objective."""
    path = _small(tmp_path, trials=6)
    out = tmp_path / "out"
    with _real_cluster(tmp_path) as (address, _):
        code = main(["tune", str(path), "--out", str(out), "--scheduler", address, "--no-progress"])
    assert code == 0
    rows = _rows(out)
    assert len({r["worker"] for r in rows}) == 2
    for rs in _by_trial(rows).values():
        expected = max(r["max_abs_force_error"] + r["max_abs_position_error_mm"] for r in rs)
        assert all(r["value"] == expected for r in rs)


def test_best_yaml_reproduces_its_trial_bit_for_bit(tmp_path):
    """`impedance-lab run DIR/best.yaml` gives the best trial's nominal-scenario metrics
    exactly (every non-timing metric), on the compiled and on the Python engine alike."""
    out = tmp_path / "out"
    result = run_tune(_small(tmp_path, trials=5), out, workers=1, progress=False)
    nominal = next(r for r in _rows(out) if r["trial"] == result.best_number and r["scenario"] == 0)
    run = run_config(out / "best.yaml")
    got = run.metrics.as_dict()
    assert {k: got[k] for k in EXACT} == {k: nominal[k] for k in EXACT}


def _beside(folder: Path, name: str, duration: float) -> Path:
    """A config ``name`` in ``folder``: the paper's DAC, cut to ``duration`` seconds."""
    folder.mkdir(parents=True, exist_ok=True)
    path = folder / "exp.yaml"
    path.write_text(
        f"extends: {CONFIGS / 'paper' / 'dac_1ms.yaml'}\nname: {name}\n"
        f"task: {{duration: {duration}, position: {{duration: 3.0}}, force: {{duration: 3.0}}}}\n"
    )
    return path


def test_config_resolves_beside_the_tune_file_never_the_cwd(tmp_path, monkeypatch):
    """A tune file's relative ``config:`` and the relative paths of its ``set`` are its own
    folder's, whatever the working folder holds: with an exp.yaml in both, the tune file's is
    taken; with one in the working folder only, the tune file is refused; a shipped name is
    the shipped config even when the working folder has a file of that path."""
    from impedance_lab.resources import configs_dir
    from impedance_lab.tune import TuneError

    from .conftest import PAPER_URDF

    tunes, cwd = tmp_path / "tunes", tmp_path / "cwd"
    _beside(tunes, "beside", 0.2)
    _beside(cwd, "in_cwd", 0.3)
    (tunes / "arm.urdf").write_text(PAPER_URDF.read_text())
    tune = _tune_file(
        tunes,
        "config: exp.yaml\nset: [robot.controller_urdf=arm.urdf]\ntrials: 2\n"
        "params:\n  controller.Lambda: {low: 10, high: 60}\nscenarios: [{}]\n"
        "objective: {metric: max_abs_force_error}\n",
    )
    monkeypatch.chdir(cwd)
    setup = load_tune(tune)
    assert setup.config_path.resolve() == (tunes / "exp.yaml").resolve()
    assert setup.base["name"] == "beside" and setup.base["task"]["duration"] == 0.2
    assert setup.base["robot"]["controller_urdf"] == str((tunes / "arm.urdf").resolve())

    (tunes / "exp.yaml").unlink()
    with pytest.raises(TuneError, match=r"'exp\.yaml' is neither a file beside the tune file"):
        load_tune(tune)

    (cwd / "paper").mkdir()
    (cwd / "exp.yaml").rename(cwd / "paper" / "dac_1ms.yaml")
    tune.write_text(tune.read_text().replace("config: exp.yaml", "config: paper/dac_1ms"))
    shipped = load_tune(tune)
    assert shipped.config_path == (configs_dir() / "paper" / "dac_1ms.yaml").resolve()
    assert shipped.base["name"] == "dac_1ms"


@pytest.fixture(scope="module")
def default_out_tune(tmp_path_factory):
    """`impedance-lab tune FILE` without --out, run in a fresh working folder (2 trials, one
    worker): (the working folder, the CLI's exit code and stdout, the tune file)."""
    import contextlib
    import io
    import os

    base = tmp_path_factory.mktemp("default_out")
    path = _small(base, trials=2)
    work = base / "work"
    work.mkdir()
    stdout = io.StringIO()
    previous = os.getcwd()
    os.chdir(work)
    try:
        with contextlib.redirect_stdout(stdout):
            code = main(["tune", str(path), "--workers", "1", "--no-progress"])
    finally:
        os.chdir(previous)
    return work, code, stdout.getvalue(), path


def test_tune_without_out_writes_a_new_runs_folder(default_out_tune):
    """Without --out a tune writes, as a sweep does, into one new folder
    runs/<tune file's stem>-<YYYYmmdd-HHMMSS> of the working folder (nothing else there), and
    says so; the folder holds the study and its tables."""
    import re

    work, code, out, path = default_out_tune
    assert code == 0, out
    folders = list((work / "runs").iterdir())
    assert [p.name for p in work.iterdir()] == ["runs"] and len(folders) == 1
    assert re.fullmatch(rf"{path.stem}-\d{{8}}-\d{{6}}", folders[0].name), folders[0].name
    assert f"written to {Path('runs') / folders[0].name}" in out
    assert {"study.db", "tune.yaml", "trials.parquet", "best.yaml"} <= {
        p.name for p in folders[0].iterdir()
    }
    assert len(_by_trial(_rows(folders[0]))) == 2


def test_best_yaml_is_portable(default_out_tune, tmp_path, monkeypatch):
    """best.yaml names the shipped URDF by its shipped name, never by this install's path (no
    absolute path of the package's data in it); copied alone into another folder it runs
    there (`impedance-lab run best.yaml` from that folder, a fresh process) with the best
    trial's nominal metrics exactly; and another install's data (a copy of configs/ and urdf/
    elsewhere) is where it then finds that URDF."""
    import json
    import os
    import shutil

    from impedance_lab import resources
    from impedance_lab.config import load_config

    work, _, _, _ = default_out_tune
    folder = next((work / "runs").iterdir())
    text = (folder / "best.yaml").read_text()
    root = str(resources.data_root())
    assert root not in text and "site-packages" not in text
    assert yaml.safe_load(text)["robot"]["urdf"] == "puma560_planar.urdf"
    assert "a tune of paper/dac_1ms" in text  # the header names the shipped config

    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    shutil.copy(folder / "best.yaml", elsewhere / "best.yaml")
    proc = subprocess.run(
        [sys.executable, "-m", "impedance_lab.cli", "run", "best.yaml", "--out", "r",
         "--no-plot"], cwd=elsewhere, capture_output=True, text=True, timeout=300,
        env={**os.environ, "PYTHONDONTWRITEBYTECODE": "1"},
    )  # fmt: skip
    assert proc.returncode == 0, proc.stderr
    got = json.loads((elsewhere / "r" / "metrics.json").read_text())
    rows = _rows(folder)
    best = min((r for r in rows if r["value"] is not None), key=lambda r: (r["value"], r["trial"]))
    nominal = next(r for r in rows if r["trial"] == best["trial"] and r["scenario"] == 0)
    assert {k: got[k] for k in EXACT} == {k: nominal[k] for k in EXACT}

    other = tmp_path / "other_install"
    for sub in ("configs", "urdf"):
        shutil.copytree(Path(root) / sub, other / sub)
    monkeypatch.setattr(resources, "data_root", lambda: other)
    cfg = load_config(elsewhere / "best.yaml")
    assert cfg.robot.urdf == str((other / "urdf" / "puma560_planar.urdf").resolve())


def test_the_study_is_a_sqlite_database(tmp_path):
    """DIR/study.db opens with sqlite3: it holds every trial as COMPLETE, each one's
    objective value and parameters exactly as in the table (feasible trials here); the run
    (in SQLite's WAL mode) leaves it alone in its rollback journal mode, no study.db-wal or
    study.db-shm beside it."""
    out = tmp_path / "out"
    run_tune(_small(tmp_path, trials=4), out, workers=1, progress=False)
    assert not any(p.name.startswith("study.db-") for p in out.iterdir())
    with sqlite3.connect(f"file:{out / 'study.db'}?mode=ro", uri=True) as db:
        assert db.execute("PRAGMA journal_mode").fetchone() == ("delete",)
    with sqlite3.connect(out / "study.db") as db:
        states = db.execute("SELECT number, state FROM trials ORDER BY number").fetchall()
        params = db.execute(
            "SELECT t.number, p.param_name, p.param_value FROM trial_params p "
            "JOIN trials t ON t.trial_id = p.trial_id"
        ).fetchall()
        values = dict(
            db.execute(
                "SELECT t.number, v.value FROM trial_values v JOIN trials t "
                "ON t.trial_id = v.trial_id"
            ).fetchall()
        )
    rows = _rows(out)
    assert states == [(n, "COMPLETE") for n in range(4)]
    assert all(r["value"] is not None and r["value"] == values[r["trial"]] for r in rows)
    for number, name, value in params:
        assert all(r[name] == value for r in rows if r["trial"] == number)


@pytest.mark.parametrize("sampler", ["tpe", "cmaes"])
def test_seeded_study_on_one_worker_is_repeatable(tmp_path, sampler):
    """The same tune file and seed on one worker, twice: the same parameters and values."""
    a = run_tune(_small(tmp_path, trials=4, sampler=sampler), tmp_path / "a", workers=1,
                 progress=False)  # fmt: skip
    b = run_tune(_small(tmp_path, trials=4, sampler=sampler), tmp_path / "b", workers=1,
                 progress=False)  # fmt: skip
    cols = ["trial", "scenario", "value", "controller.K1", "controller.Lambda"]
    assert [{c: r[c] for c in cols} for r in _rows(a.out_dir)] == [
        {c: r[c] for c in cols} for r in _rows(b.out_dir)
    ]


def test_worker_caches_give_the_same_run():
    """A run built through the per-worker caches (validated config, robot model, identified
    base parameters) equals one built from scratch in every non-timing metric: the UR5's IAC
    on its base parameters, twice (a miss, then a hit)."""
    from impedance_lab.config import build_experiment, load_config
    from impedance_lab.metrics import compute_metrics
    from impedance_lab.tune.cache import cache_stats

    path = CONFIGS / "ur5" / "iac.yaml"
    cfg = load_config(path, ["task.duration=0.05"])
    fresh = compute_metrics(build_experiment(cfg, str(path)).run()).as_dict()
    raw = cfg.model_dump(mode="json")
    hits = cache_stats()
    for _ in range(2):
        cfg = cached_config(raw, str(path))
        exp = build_experiment(cfg, str(path), robot_cache=worker_robot_cache())
        cached = compute_metrics(exp.run()).as_dict()
        assert {k: cached[k] for k in EXACT} == {k: fresh[k] for k in EXACT}
    after = cache_stats()
    assert after["robot_hits"] > hits["robot_hits"] and after["param_hits"] > hits["param_hits"]


def test_two_threads_building_different_configs_share_one_cache_and_get_their_robots():
    """Two threads build different configs (the planar 3-link arm's and the double pendulum's
    IAC, base parameters both) at the same time, 6 times each, through one shared
    RobotCache: every build has its own config's plant and controller robots (same URDF,
    joints, standard parameters as an uncached build), base parameters identified for and
    bound to its own controller robot, and robots that no other build shares; the cache hits;
    RobotModel.from_urdf is never replaced."""
    import threading

    from impedance_lab.config import build_experiment, load_config
    from impedance_lab.robot import RobotModel
    from impedance_lab.robot.cache import RobotCache

    names = ("planar3/iac", "double_pendulum/iac")
    cfgs = {n: load_config(CONFIGS / f"{n}.yaml", ["task.duration=0.05"]) for n in names}
    fresh = {n: build_experiment(cfgs[n], n) for n in names}
    original = RobotModel.__dict__["from_urdf"]
    cache, barrier = RobotCache(), threading.Barrier(2)
    built: dict[str, list] = {n: [] for n in names}
    errors: list[BaseException] = []

    def work(name):
        try:
            barrier.wait()
            for _ in range(6):
                built[name].append(build_experiment(cfgs[name], name, robot_cache=cache))
        except BaseException as exc:  # reported below, in the main thread
            errors.append(exc)

    threads = [threading.Thread(target=work, args=(n,)) for n in names]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert not errors, errors
    assert RobotModel.__dict__["from_urdf"] is original
    seen: set[int] = set()
    for name in names:
        ref = fresh[name]
        for exp in built[name]:
            for robot, expected in (
                (exp.plant.robot, ref.plant.robot),
                (exp.controller_robot, ref.controller_robot),
            ):
                assert robot.source == expected.source
                assert robot.joint_names == expected.joint_names
                np.testing.assert_array_equal(
                    robot.standard_parameters(), expected.standard_parameters()
                )
                assert id(robot) not in seen
                seen.add(id(robot))
            param = exp.controller.parameterization
            assert param.robot is exp.controller_robot
            assert param.names == ref.controller.parameterization.names
    stats = cache.stats()
    assert stats["robot_misses"] == 2 and stats["robot_hits"] == 2 * 6 - 2
    assert stats["param_misses"] == 2 and stats["param_hits"] == 2 * 6 - 2


def test_shipped_tunes_validate_and_share_one_protocol():
    """Every shipped tune file validates; the tuned comparison's files share one sampler, one
    budget, one objective, one constraint set and one scenario list."""
    setups = {name: load_tune(name) for name, _, _ in shipped_tunes()}
    comparison = [s.spec for n, s in setups.items() if n.startswith("tuned_comparison/")]
    assert len(comparison) == 8
    first = comparison[0]
    for spec in comparison[1:]:
        assert (spec.sampler, spec.trials, spec.objective, spec.constraints, spec.scenarios) == (
            first.sampler, first.trials, first.objective, first.constraints, first.scenarios
        )  # fmt: skip


TUNED = sorted(p.stem for p in (CONFIGS / "zoo" / "tuned").glob("*.yaml"))
ROBUST = sorted(p.stem for p in (CONFIGS / "zoo" / "tuned_robust").glob("*.yaml"))


@pytest.mark.parametrize("name", TUNED)
def test_tuned_configs_agree_on_both_engines(name):
    """Each configs/zoo/tuned config (written from a tune's best.yaml): the compiled engine's
    run agrees with the Python engine's to 1e-9 in every signal, state and SSE, as every
    shipped config must (the shipped-config tests list only configs/<folder>/*.yaml)."""
    from .test_compiled import ENGINE, test_both_engines_agree_on_every_shipped_config

    if ENGINE is None:
        pytest.skip("the compiled engine is not built")
    test_both_engines_agree_on_every_shipped_config(f"zoo/tuned/{name}")


@pytest.mark.parametrize("name", ROBUST)
def test_tuned_robust_configs_agree_on_both_engines(name):
    """Each configs/zoo/tuned_robust config (protocol B's best): the two engines agree to 1e-9,
    as for configs/zoo/tuned."""
    from .test_compiled import ENGINE, test_both_engines_agree_on_every_shipped_config

    if ENGINE is None:
        pytest.skip("the compiled engine is not built")
    test_both_engines_agree_on_every_shipped_config(f"zoo/tuned_robust/{name}")


@pytest.mark.parametrize("folder", ["tuned", "tuned_robust"])
def test_tuned_configs_are_their_tunes_best_trials(folder):
    """Each configs/zoo/tuned (protocol A) and tuned_robust (protocol B: the same tune file with
    one scenario more, the same nominal) config is its tune file's nominal scenario at the
    parameters its header records: the tuned sections (those the trial overrides set) equal
    those of the tune's own best config."""
    import re

    from impedance_lab.config import load_config
    from impedance_lab.tune.outputs import best_config_yaml

    names = TUNED if folder == "tuned" else ROBUST
    assert len(names) == 8
    for name in names:
        path = CONFIGS / "zoo" / folder / f"{name}.yaml"
        header = path.read_text().splitlines()[1]
        setup = load_tune(f"tuned_comparison/{name}")
        params = {d.name: None for d in setup.dimensions}
        for key in params:
            found = re.search(re.escape(key) + r" = ([-0-9.e+]+)", header)
            assert found, (name, key)
            params[key] = float(found.group(1).rstrip("."))
        shipped = load_config(path).model_dump(mode="json")
        best = yaml.safe_load(best_config_yaml(setup, params))
        for section in {o.split("=", 1)[0].split(".")[0] for o in setup.overrides(params)}:
            for k, v in best[section].items():
                numeric = isinstance(v, (int, float, list)) and not isinstance(v, bool)
                want = pytest.approx(v, rel=1e-5) if numeric else v
                assert shipped[section][k] == want, (name, section, k)


def test_a_worker_killed_mid_tune_loses_no_trial(tmp_path):
    """On a real cluster of two workers, SIGKILL one of them once trials have finished: Dask
    retries its cells on the survivor; the study still ends with exactly the requested trials,
    each with one row per scenario, every row ``ok`` (no trial lost, none counted twice)."""
    import os
    import signal

    path = _small(tmp_path, trials=8)
    slow = ["task.duration=0.5", "task.force.duration=3.0\n  - simulation.engine=python"]
    text = path.read_text().replace("task.duration=0.2", slow[0])
    path.write_text(text.replace("task.force.duration=3.0", slow[1]))
    out = tmp_path / "out"
    with _real_cluster(tmp_path) as (address, procs):
        cmd = [sys.executable, "-m", "impedance_lab.cli", "tune", str(path), "--out", str(out)]
        runner = subprocess.Popen(
            [*cmd, "--scheduler", address, "--no-progress"], stderr=subprocess.PIPE
        )
        deadline = time.monotonic() + 180
        while time.monotonic() < deadline:
            time.sleep(0.2)
            if (out / "study.db").is_file():
                try:
                    with sqlite3.connect(out / "study.db", timeout=1) as db:
                        n = db.execute(
                            "SELECT count(*) FROM trials WHERE state = 'COMPLETE'"
                        ).fetchone()[0]
                except sqlite3.OperationalError:
                    continue
                if n >= 1:
                    break
        os.kill(procs[1].pid, signal.SIGKILL)  # one worker dies mid-study
        procs[1].wait(timeout=20)
        _, err = runner.communicate(timeout=600)
        assert runner.returncode == 0, err
    rows = _rows(out)
    keys = [(r["trial"], r["scenario"]) for r in rows]
    assert len(keys) == len(set(keys)) == 8 * 2
    assert all(r["status"] == "ok" for r in rows)


def test_two_objectives_make_a_pareto_study(tmp_path):
    """Two objectives (max force error, max tangent error): the table has ``value`` and
    ``value_1``, pareto.png is written, and best.yaml's trial is dominated by no other
    feasible trial."""
    path = _small(tmp_path, trials=6)
    path.write_text(
        path.read_text().replace(
            "objective: {metric: {max_abs_force_error: 1.0, max_abs_position_error_mm: 1.0}, "
            "aggregate: max}",
            "objective: [{metric: max_abs_force_error}, {metric: max_abs_position_error_mm}]",
        )
    )
    out = tmp_path / "out"
    result = run_tune(path, out, workers=2, progress=False)
    assert (out / "pareto.png").is_file()
    points = {r["trial"]: (r["value"], r["value_1"]) for r in _rows(out) if r["value"] is not None}
    best = points[result.best_number]
    assert not any(p[0] <= best[0] and p[1] <= best[1] and p != best for p in points.values())


def test_listing_of_a_tune_file_names_every_tuned_key():
    """The `configs` line of each shipped tune file names its base config, every key its
    spec tunes, its trials and its scenario count, read from the validated spec."""
    for name, path, text in shipped_tunes():
        setup = load_tune(name)
        for dim in setup.dimensions:
            assert dim.key.rsplit(".", 1)[-1] in text, (name, dim.key, text)
        assert f"{setup.spec.trials} trials x {len(setup.spec.scenarios)} scenarios" in text
        assert yaml.safe_load(path.read_text())["config"] in text


def test_the_deflection_of_each_axis_is_an_objective_metric():
    """A tune objective or constraint may name deflection_max_<a> / deflection_rms_<a> of any
    task axis (the keys metrics.json has), not the grouping field ``deflection``; the tune
    table has one column for each."""
    from impedance_lab.tune.spec import OBJECTIVE_METRICS
    from impedance_lab.tune.tables import _columns

    for axis in ("x", "y", "z", "rx", "ry", "rz"):
        assert {f"deflection_max_{axis}", f"deflection_rms_{axis}"} <= set(OBJECTIVE_METRICS)
    assert "deflection" not in OBJECTIVE_METRICS
    columns = _columns(load_tune("tuned_comparison/dac"))
    assert "deflection_max_x" in columns and "deflection" not in columns


# --------------------------------------------------------------------------- issue 27 / 28:
# one study per folder, resumes that replay nothing, trials in flight. These share one real
# cluster (`dask scheduler` + two `dask worker`s on 127.0.0.1), kept warm for the module.
_COLS = ("trial", "scenario", "value", "controller.K1", "controller.Lambda", "status")
_CHAIN_TRIALS = 14  # past TPE's 10 random start-up trials: the model and the liar both act


@pytest.fixture(scope="module")
def cluster(tmp_path_factory):
    """A real two-worker Dask cluster on 127.0.0.1 (its address), ended by PID afterwards."""
    with _real_cluster(tmp_path_factory.mktemp("cluster")) as (address, _):
        yield address


def _chain_file(tmp_path: Path) -> Path:
    """The small DAC tune, TPE, 14 trials, two scenarios."""
    return _small(tmp_path, trials=_CHAIN_TRIALS, sampler="tpe")


@pytest.fixture(scope="module")
def reference(tmp_path_factory, cluster):
    """The chain tune run once, uninterrupted, on the cluster with two trials in flight:
    its table's rows (trial, scenario, value, parameters, status)."""
    d = tmp_path_factory.mktemp("reference")
    run_tune(_chain_file(d), d / "out", scheduler=cluster, in_flight=2, progress=False)
    _REFERENCE_DB.append(d / "out" / "study.db")
    return _key_rows(d / "out")


_REFERENCE_DB: list[Path] = []  # the reference study's database (set by the fixture)


def _key_rows(out: Path) -> list[tuple]:
    return [tuple(r[c] for c in _COLS) for r in _rows(out)]


def _complete(out: Path) -> int:
    """Finished trials in ``out``'s study, read by a connection closed at once (one left to
    the garbage collector would hold a read lock that keeps study.db in WAL mode)."""
    try:
        uri = f"file:{out / 'study.db'}?mode=ro"
        with contextlib.closing(sqlite3.connect(uri, uri=True, timeout=1)) as db:
            return db.execute("SELECT count(*) FROM trials WHERE state = 'COMPLETE'").fetchone()[0]
    except sqlite3.Error:
        return 0


def _tune_proc(path: Path, out: Path, address: str, *extra: str) -> subprocess.Popen:
    cmd = [sys.executable, "-m", "impedance_lab.cli", "tune", str(path), "--out", str(out)]
    return subprocess.Popen(
        [*cmd, "--scheduler", address, "--no-progress", *extra],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE,
        text=True,
    )


def _interrupt_at(proc: subprocess.Popen, out: Path, done: int, signum: int) -> str:
    """Send ``signum`` once ``done`` trials are finished in ``out``; the process's stderr."""
    deadline = time.monotonic() + 300
    while proc.poll() is None and _complete(out) < done and time.monotonic() < deadline:
        time.sleep(0.05)
    if proc.poll() is None:
        proc.send_signal(signum)
    _, err = proc.communicate(timeout=120)
    return err


def test_interrupted_and_resumed_study_equals_the_uninterrupted_one(tmp_path, cluster, reference):
    """Two trials in flight on a real two-worker cluster, interrupted four times (Ctrl-C
    after 2 finished trials, kill -9 after 5, SIGTERM after 8, kill -9 after 10) and resumed
    each time: the final study equals, trial for trial, the same study run uninterrupted
    (same parameters, same values, same statuses); every trial is one row per scenario,
    numbered 0…13 with no gap (no trial added, none replayed); each resume after a kill -9
    warns that it takes over the dead process's lock, the others do not; a kill -9 leaves
    study.db-wal and study.db-shm (the run's WAL journal) for the resume to recover, every
    other end leaves study.db alone."""
    path, out = _chain_file(tmp_path), tmp_path / "out"
    errs, sides = [], []
    for done, signum, code in ((2, 2, 130), (5, 9, -9), (8, 15, 143), (10, 9, -9)):
        proc = _tune_proc(path, out, cluster)
        errs.append(_interrupt_at(proc, out, done, signum))
        assert proc.returncode == code, errs[-1]
        assert "Traceback" not in errs[-1]
        sides.append(sorted(p.name for p in out.iterdir() if p.name.startswith("study.db-")))
    last = _tune_proc(path, out, cluster)
    _, err = last.communicate(timeout=300)
    errs.append(err)
    assert last.returncode == 0, err
    assert _key_rows(out) == reference
    with sqlite3.connect(out / "study.db") as db:
        states = db.execute("SELECT number, state FROM trials ORDER BY number").fetchall()
    assert states == [(n, "COMPLETE") for n in range(_CHAIN_TRIALS)]
    wal = ["study.db-shm", "study.db-wal"]
    sides.append(sorted(p.name for p in out.iterdir() if p.name.startswith("study.db-")))
    assert sides == [[], wal, [], wal, []]
    taken_over = ["taking the folder over" in e for e in errs]
    assert taken_over == [False, False, True, False, True]


def _reset_trial(db_path: Path, number: int, drop_param: str | None, keep_rows: bool) -> None:
    """Make trial ``number`` (and every later one) of a finished study look as a kill -9 left
    it: RUNNING, untold; optionally one parameter not stored yet, optionally its rows not."""
    with sqlite3.connect(db_path) as db:
        ids = [i for (i,) in db.execute("SELECT trial_id FROM trials WHERE number >= ?", (number,))]
        head = db.execute("SELECT trial_id FROM trials WHERE number = ?", (number,)).fetchone()[0]
        later = [i for i in ids if i != head]
        marks = ",".join("?" * len(later))
        for table in ("trial_values", "trial_params", "trial_user_attributes",
                      "trial_system_attributes", "trial_intermediate_values"):  # fmt: skip
            db.execute(f"DELETE FROM {table} WHERE trial_id IN ({marks})", later)
        db.execute(f"DELETE FROM trials WHERE trial_id IN ({marks})", later)
        db.execute("DELETE FROM trial_values WHERE trial_id = ?", (head,))
        db.execute(
            "UPDATE trials SET state = 'RUNNING', datetime_complete = NULL WHERE trial_id = ?",
            (head,),
        )
        db.execute("DELETE FROM trial_user_attributes WHERE trial_id = ? AND key = 'reason'",
                   (head,))  # fmt: skip
        if not keep_rows:
            db.execute("DELETE FROM trial_user_attributes WHERE trial_id = ?", (head,))
        if drop_param:
            db.execute(
                "DELETE FROM trial_params WHERE trial_id = ? AND param_name = ?",
                (head, drop_param),
            )


@pytest.mark.parametrize(
    ("number", "drop_param", "keep_rows"),
    [(12, "controller.Lambda", False), (11, None, True), (3, None, False)],
    ids=["killed-between-two-parameters", "killed-between-rows-and-tell", "killed-in-startup"],
)
def test_kill_points_inside_a_trial_resume_to_the_same_study(
    tmp_path, cluster, reference, number, drop_param, keep_rows
):
    """A study cut as a kill -9 would leave it at a point inside one trial (asked, one of
    its two parameters not yet stored; all its rows stored but not yet told; asked, nothing
    run), then resumed: the resume re-draws the missing parameter from the same derived
    seed, tells stored rows without running them again, and ends equal, trial for trial, to
    the uninterrupted study."""
    import shutil

    out = tmp_path / "out"
    out.mkdir()
    shutil.copy(_REFERENCE_DB[0], out / "study.db")
    _reset_trial(out / "study.db", number, drop_param, keep_rows)
    result = run_tune(_chain_file(tmp_path), out, scheduler=cluster, progress=False)
    assert result.ran == _CHAIN_TRIALS - number
    assert _key_rows(out) == reference


def test_a_second_tune_into_a_running_ones_folder_is_refused(tmp_path, cluster, reference):
    """While a tune runs into DIR, a second `tune` into DIR is refused with one line naming
    the first one's process (exit 2), and writes nothing; the first finishes with all its
    trials, each once, equal to the same study run alone."""
    path, out = _chain_file(tmp_path), tmp_path / "out"
    first = _tune_proc(path, out, cluster)
    deadline = time.monotonic() + 300
    while first.poll() is None and _complete(out) < 1 and time.monotonic() < deadline:
        time.sleep(0.05)
    assert first.poll() is None
    # The first is paused (it keeps its lock) while the second tries, so that whatever
    # changes in DIR meanwhile is the second's doing, however fast the first would finish.
    os.kill(first.pid, signal.SIGSTOP)
    try:
        before = {p.name: p.stat().st_mtime_ns for p in out.iterdir()}
        second = subprocess.run(
            [sys.executable, "-m", "impedance_lab.cli", "tune", str(path), "--out", str(out),
             "--scheduler", cluster, "--no-progress"],
            capture_output=True, text=True, timeout=120,
        )  # fmt: skip
        after = {p.name: p.stat().st_mtime_ns for p in out.iterdir()}
    finally:
        os.kill(first.pid, signal.SIGCONT)
    lines = second.stderr.strip().splitlines()
    assert second.returncode == 2 and len(lines) == 1, second.stderr
    assert f"is in use by another tune (process {first.pid})" in lines[0]
    assert after == before
    _, err = first.communicate(timeout=300)
    assert first.returncode == 0, err
    assert _key_rows(out) == reference


def test_restart_moves_the_old_study_aside(tmp_path, cluster):
    """A resume with another seed is refused (exit 2, naming tune.sampler.seed); with
    --restart the old study, tables and best.yaml move, byte for byte, into
    DIR/previous-<time>/, and a new study of the new seed starts in DIR. A damaged study.db
    is refused, and --restart moves it aside too (kept, never deleted)."""
    path, out = _small(tmp_path, trials=2), tmp_path / "out"
    run_tune(path, out, scheduler=cluster, progress=False)
    old = {p.name: p.read_bytes() for p in out.iterdir() if p.is_file() and p.name != ".lock"}
    with pytest.raises(Exception, match=r"tune\.sampler\.seed differs \(3 there, 4 now\)"):
        run_tune(path, out, scheduler=cluster, seed=4, progress=False)
    result = run_tune(path, out, scheduler=cluster, seed=4, restart=True, progress=False)
    assert result.total == 2 == result.ran
    (aside,) = [p for p in out.iterdir() if p.name.startswith("previous-")]
    assert {p.name: p.read_bytes() for p in aside.iterdir()} == old
    new = yaml.safe_load((out / "tune.yaml").read_text())
    assert new["fingerprint"]["tune"]["sampler"]["seed"] == 4
    (out / "study.db").write_bytes(b"\x00garbage" * 100)  # a damaged study: refused, then
    with pytest.raises(Exception, match=r"study\.db is not an SQLite database"):
        run_tune(path, out, scheduler=cluster, seed=4, progress=False)
    run_tune(path, out, scheduler=cluster, seed=4, restart=True, progress=False)  # moved aside
    damaged = [p / "study.db" for p in out.iterdir() if p.name.startswith("previous-")]
    assert sorted(p.read_bytes()[:8] for p in damaged) == sorted([b"SQLite f", b"\x00garbage"])


_FAILING_CONTROLLER = """
from impedance_lab.controllers import Controller


class Bad(Controller):
    name = "bad"

    def compute(self, sample, target):
        raise RuntimeError("bad gain table")
"""


def test_a_plugin_failing_in_every_first_trial_stops_the_study(tmp_path, cluster):
    """A user's controller that raises in compute() on every trial: the study stops after
    the first PLUGIN_STOP_TRIALS trials (of a 40-trial budget) with exit 4 and one line
    naming the plug-in's error; those trials are kept, infeasible, in study.db."""
    from impedance_lab.tune.engine import PLUGIN_STOP_TRIALS

    (tmp_path / "plug.py").write_text(_FAILING_CONTROLLER)
    (tmp_path / "exp.yaml").write_text(
        f"extends: {CONFIGS / 'paper' / '_base.yaml'}\ncontroller: {{kind: './plug.py:Bad'}}\n"
        "task: {duration: 0.05, position: {duration: 3.0}, force: {duration: 3.0}}\n"
    )
    path = _tune_file(
        tmp_path,
        "config: exp.yaml\ntrials: 40\nparams:\n  task.force.magnitude: {low: 10, high: 50}\n"
        "scenarios: [{}]\nobjective: {metric: max_abs_force_error}\nsampler: {kind: random}\n",
    )
    out = tmp_path / "out"
    proc = subprocess.run(
        [sys.executable, "-m", "impedance_lab.cli", "tune", str(path), "--out", str(out),
         "--scheduler", cluster, "--no-progress", "--in-flight", "1"],
        capture_output=True, text=True, timeout=300,
    )  # fmt: skip
    lines = proc.stderr.strip().splitlines()
    assert proc.returncode == 4, proc.stderr
    assert "a user's plug-in failed in every one of the first 5 trials" in lines[0]
    assert "bad gain table" in lines[0] and "Traceback" not in proc.stderr
    assert _complete(out) == PLUGIN_STOP_TRIALS == 5


def _stored_rows(out: Path) -> dict[int, list]:
    """Trial number -> its stored rows (as the study holds them, wall times and worker
    included), for the trials told so far."""
    import optuna

    study = optuna.load_study(study_name="tune", storage=f"sqlite:///{out / 'study.db'}")
    return {
        t.number: t.user_attrs["rows"]
        for t in study.get_trials(deepcopy=False)
        if t.state.name == "COMPLETE"
    }


def test_trials_in_flight_on_threads_interrupted_and_resumed_replay_nothing(tmp_path, reference):
    """Two trials in flight on one local worker process whose trial tasks run their loops on
    2 C++ threads, SIGTERM after 5 finished trials, then resumed: every trial told before the
    interruption keeps its stored rows to the last wall-time digit (none ran again), and the
    final study equals, trial for trial, the uninterrupted one on a two-worker cluster with
    the same ``--in-flight`` (the study depends on it, not on the workers or threads)."""
    path, out = _chain_file(tmp_path), tmp_path / "out"
    cmd = [sys.executable, "-m", "impedance_lab.cli", "tune", str(path), "--out", str(out)]
    proc = subprocess.Popen(
        [*cmd, "--workers", "1", "--in-flight", "2", "--no-progress"],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE,
        text=True,
    )
    err = _interrupt_at(proc, out, 5, signal.SIGTERM)
    assert proc.returncode == 143, err
    before = _stored_rows(out)
    assert 5 <= len(before) < _CHAIN_TRIALS
    rerun = subprocess.run([*cmd, "--workers", "1", "--no-progress"], capture_output=True,
                           text=True, timeout=600)  # fmt: skip
    assert rerun.returncode == 0, rerun.stderr
    after = _stored_rows(out)
    assert {n: after[n] for n in before} == before
    assert _key_rows(out) == reference
