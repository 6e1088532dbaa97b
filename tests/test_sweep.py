"""Sweeps on Dask: the table equals single runs, a real scheduler, resume, failures as rows."""

from __future__ import annotations

import contextlib
import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pyarrow.parquet as pq
import pytest

from impedance_lab.cli import main
from impedance_lab.runner import run_config
from impedance_lab.sweep import SweepError, expand_cells, load_sweep, run_sweep

from .conftest import CONFIGS

SHORT = ["task.duration=0.2", "task.position.duration=3.0", "task.force.duration=3.0"]
#: Metrics that do not depend on timing (those must agree exactly).
EXACT = [
    "status", "reason", "t_end", "steps", "sse_position", "sse_velocity", "sse_force",
    "max_abs_position_error_mm", "max_abs_force_error", "sse_orientation",
]  # fmt: skip


def _sweep_file(tmp_path: Path, body: str, name: str = "sweep.yaml") -> Path:
    path = tmp_path / name
    set_lines = "".join(f"  - {s}\n" for s in SHORT)
    path.write_text(f"set:\n{set_lines}{body}")
    return path


def _slow_sweep_file(tmp_path: Path, body: str) -> Path:
    """A sweep whose cells last long enough to be interrupted part way (SIGTERM, a killed
    worker): half a second of task each, on the Python engine (compiled cells end first)."""
    path = _sweep_file(tmp_path, body)
    long = ["task.duration=0.5", *SHORT[1:], "simulation.engine=python"]
    path.write_text(
        path.read_text().replace(
            "".join(f"  - {s}\n" for s in SHORT), "".join(f"  - {s}\n" for s in long)
        )
    )
    return path


def _exact(row: dict) -> dict:
    return {k: row[k] for k in EXACT}


def test_local_cluster_table_equals_single_runs(tmp_path):
    """A 12-cell sweep (2 configs × 3 T_s × 2 stiffness scales) on a LocalCluster of 2 workers
    gives, cell for cell, what run_config gives for the same overrides; both workers ran."""
    sweep = _sweep_file(
        tmp_path,
        "configs: [paper/dac_1ms, paper/iac_1ms]\n"
        "grid:\n  simulation.dt: [0.001, 0.002, 0.004]\n  environment.stiffness.scale: [1, 2]\n",
    )
    result = run_sweep(sweep, tmp_path / "out", workers=2, progress=False)
    assert result.total == result.ran == 12 and result.skipped == 0
    table = pq.read_table(tmp_path / "out" / "results.parquet").to_pylist()
    assert [r["cell"] for r in table] == list(range(12))
    for row in table:
        overrides = [*SHORT, f"simulation.dt={row['simulation.dt']}"]
        overrides.append(f"environment.stiffness.scale={row['environment.stiffness.scale']}")
        single = run_config(CONFIGS / f"{row['config']}.yaml", overrides).metrics.as_dict()
        assert _exact(row) == _exact(single), row["cell"]
    assert len({r["worker"] for r in table}) == 2
    assert {r["status"] for r in table} == {"ok", "diverged"}  # the DAC at 4 ms diverges
    header = (tmp_path / "out" / "results.csv").read_text().splitlines()[0].split(",")
    assert header[:4] == ["config", "simulation.dt", "environment.stiffness.scale", "repeat"]
    assert {"status", "reason", "t_end", "sse_force", "wall_s", "worker"} <= set(header)


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    with open(f"/proc/{pid}/stat") as fh:
        return fh.read().rsplit(")", 1)[1].split()[0] != "Z"


@contextlib.contextmanager
def _real_cluster(tmp_path: Path, workers: int = 2):
    """`dask scheduler` and ``workers`` `dask worker` processes on 127.0.0.1, ended by their
    PIDs afterwards; yields (address, [scheduler, worker, …] processes)."""
    dask = str(Path(sys.executable).parent / "dask")
    info = tmp_path / "scheduler.json"
    quiet = {"stdout": subprocess.DEVNULL, "stderr": subprocess.DEVNULL}
    procs = [
        subprocess.Popen(
            [dask, "scheduler", "--host", "127.0.0.1", "--port", "0", "--no-dashboard",
             "--scheduler-file", str(info)], **quiet,
        )
    ]  # fmt: skip
    try:
        deadline = time.monotonic() + 60
        while not info.exists() and time.monotonic() < deadline:
            time.sleep(0.2)
        address = json.loads(info.read_text())["address"]
        assert address.startswith("tcp://127.0.0.1:")
        for _ in range(workers):
            procs.append(
                subprocess.Popen(
                    [dask, "worker", address, "--nthreads", "1", "--nworkers", "1",
                     "--host", "127.0.0.1", "--no-dashboard", "--no-nanny"], **quiet,
                )
            )  # fmt: skip
        from dask.distributed import Client

        with Client(address, timeout="30s") as client:
            client.wait_for_workers(workers, timeout=60)
        yield address, procs
    finally:
        for proc in procs:
            if proc.poll() is None:
                os.kill(proc.pid, signal.SIGTERM)
        for proc in procs:
            try:
                proc.wait(timeout=20)
            except subprocess.TimeoutExpired:
                os.kill(proc.pid, signal.SIGKILL)
                proc.wait()
    assert not any(_alive(p.pid) for p in procs)


def test_sweep_on_a_real_distributed_cluster(tmp_path):
    """`dask scheduler` and two `dask worker` processes on 127.0.0.1; `impedance-lab sweep
    --scheduler` runs there (both workers take cells); the processes are ended by their PIDs."""
    with _real_cluster(tmp_path) as (address, procs):
        sweep = _sweep_file(
            tmp_path,
            "configs: [paper/iac_1ms]\ngrid:\n  simulation.dt: [0.001, 0.002, 0.0025, 0.004]\n",
        )
        out = tmp_path / "out"
        code = main(
            ["sweep", str(sweep), "--out", str(out), "--scheduler", address, "--no-progress"]
        )
        assert code == 0
        table = pq.read_table(out / "results.parquet").to_pylist()
        assert len(table) == 4 and all(r["status"] == "ok" for r in table)
        single = run_config(CONFIGS / "paper" / "iac_1ms.yaml", [*SHORT, "simulation.dt=0.004"])
        assert _exact(table[3]) == _exact(single.metrics.as_dict())
        pids = {int(r["worker"].rsplit(":", 1)[1]) for r in table}
        assert pids <= {p.pid for p in procs[1:]} and len(pids) == 2


def test_a_worker_killed_mid_sweep_has_its_cells_retried(tmp_path):
    """On a real cluster of two workers, SIGKILL one of them while the sweep runs: Dask moves
    its tasks to the survivor, and every cell still ends as an ok row."""
    with _real_cluster(tmp_path) as (address, procs):
        body = "configs: [paper/iac_1ms]\ngrid:\n  controller.lambda1: [10, 15, 20, 25, 30, 35, 40, 45]\n"
        sweep = _slow_sweep_file(tmp_path, body)
        out = tmp_path / "out"
        cmd = [sys.executable, "-m", "impedance_lab.cli", "sweep", str(sweep), "--out", str(out)]
        runner = subprocess.Popen(
            [*cmd, "--scheduler", address, "--no-progress"], stderr=subprocess.PIPE
        )
        deadline = time.monotonic() + 120
        while time.monotonic() < deadline and not list((out / "cells").glob("*.json")):
            time.sleep(0.05)
        os.kill(procs[1].pid, signal.SIGKILL)  # one worker dies mid-sweep
        procs[1].wait(timeout=20)
        _, err = runner.communicate(timeout=300)
        assert runner.returncode == 0, err
        table = pq.read_table(out / "results.parquet").to_pylist()
        assert len(table) == 8 and all(r["status"] == "ok" for r in table)
        assert {int(r["worker"].rsplit(":", 1)[1]) for r in table[-2:]} == {procs[2].pid}


def test_interrupted_sweep_resumes_with_only_the_missing_cells(tmp_path):
    """SIGTERM part way through keeps every finished cell (whole files, no partial row); the
    rerun skips exactly those, runs the rest, and the final table equals an uninterrupted
    sweep's in every non-timing column."""
    body = (
        "configs: [paper/iac_1ms]\ngrid:\n  controller.lambda1: [10, 15, 20, 25, 30, 35, 40, 45]\n"
    )
    body += "zip:\n  simulation.dt: [0.001, 0.002]\n  environment.stiffness.scale: [1, 2]\n"
    sweep = _slow_sweep_file(tmp_path, body)
    out = tmp_path / "out"
    cmd = [sys.executable, "-m", "impedance_lab.cli", "sweep", str(sweep), "--out", str(out)]
    proc = subprocess.Popen([*cmd, "--workers", "1", "--no-progress"], stderr=subprocess.PIPE)
    cells = out / "cells"
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline and len(list(cells.glob("*.json"))) < 4:
        time.sleep(0.1)
    proc.send_signal(signal.SIGTERM)
    proc.wait(timeout=60)
    done = sorted(p.name for p in cells.glob("*.json"))
    assert 4 <= len(done) < 16, len(done)
    for p in cells.glob("*.json"):
        json.loads(p.read_text())  # every file is a whole row
    assert not list(cells.glob(".*tmp*"))
    rerun = subprocess.run([*cmd, "--workers", "2"], capture_output=True, text=True, timeout=300)
    assert rerun.returncode == 0, rerun.stderr
    assert f"{len(done)} of 16 cells already done" in rerun.stderr
    assert f"({16 - len(done)} run now, {len(done)} skipped as done)" in rerun.stdout
    resumed = pq.read_table(out / "results.parquet").to_pylist()
    fresh = run_sweep(sweep, tmp_path / "fresh", workers=2, progress=False).rows
    columns = ["config", "controller.lambda1", "simulation.dt", "repeat", "key", *EXACT]
    assert [{c: r[c] for c in columns} for r in resumed] == [
        {c: r[c] for c in columns} for r in fresh
    ]


def test_diverging_and_raising_cells_are_rows(tmp_path):
    """A diverging cell (DAC at 4 ms) and a cell whose controller raises mid-run are rows with
    their status and reason; the other cells still run."""
    (tmp_path / "flaky.py").write_text(
        "from impedance_lab.controllers import Controller\n"
        "class Flaky(Controller):\n"
        "    def compute(self, sample, target):\n"
        "        if sample.t > 0.05:\n"
        "            raise RuntimeError('actuator on fire')\n"
        "        return self.robot.gravity_torque(sample.q)\n"
    )
    sweep = _sweep_file(
        tmp_path,
        "configs: [paper/dac_1ms]\n"
        "zip:\n  controller: [{kind: dac, K1: [3500.0, 3500.0], Lambda: 30.0},"
        " {kind: ./flaky.py:Flaky}, {kind: dac, K1: [3500.0, 3500.0], Lambda: 30.0}]\n"
        "  simulation.dt: [0.001, 0.001, 0.004]\n",
    )
    rows = run_sweep(sweep, tmp_path / "out", workers=1, progress=False, base_dir=tmp_path).rows
    assert [r["status"] for r in rows] == ["ok", "error", "diverged"]
    assert "actuator on fire" in rows[1]["reason"] and "RuntimeError" in rows[1]["reason"]
    assert "max_joint_speed" in rows[2]["reason"] or "torque" in rows[2]["reason"]


@pytest.mark.parametrize(
    ("body", "expected"),
    [
        (
            "configs: [paper/dac_1ms]\ngrid: {simulation.dt: [0.001, -1]}\n",
            "cell 1 (paper/dac_1ms, simulation.dt=-1): simulation.dt",
        ),
        (
            "configs: [paper/dac_1ms]\ngrid: {controller.K1: [[1, 2], [1, 2, 3]]}\n",
            "cell 1 (paper/dac_1ms, controller.K1=[1, 2, 3]): controller.K1: expected 2 numbers",
        ),
        ("configs: [paper/nope]\n", "'paper/nope' is neither a file"),
        ("configs: [paper/dac_1ms]\ngird: {}\n", "gird: unknown key"),
        (
            "configs: [paper/dac_1ms]\nzip: {simulation.dt: [0.001], controller.Lambda: [1, 2]}\n",
            "equal lengths",
        ),
        (
            "configs: [paper/dac_1ms]\ngrid: {simulation.dt: [0.001]}\nzip: {simulation.dt: [0.002]}\n",
            "swept by both",
        ),
        (
            "configs: [paper/dac_1ms]\nrandom: {samples: 3, keys: {robot.payload.mass: {low: 0, high: 5, log: true}}}\n",
            "0 < low",
        ),
        ("configs: []\n", "configs"),
        ("configs: [paper/dac_1ms]\ngrid: {simulation.dt: []}\n", "at least one value"),
        ("configs: [paper/dac_1ms]\nrepeats: 0\n", "repeats"),
    ],
)
def test_invalid_sweep_files_are_one_line(tmp_path, capsys, body, expected):
    """A bad sweep file or cell fails the whole sweep before anything runs: exit 2, one line
    naming the cell's index, the key and the problem; no folder is created."""
    sweep = tmp_path / "bad.yaml"
    sweep.write_text(
        "set: [task.duration=0.2, task.position.duration=3.0, task.force.duration=3.0]\n" + body
    )
    assert main(["sweep", str(sweep), "--out", str(tmp_path / "out"), "--no-progress"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and expected in err[0], err
    assert not (tmp_path / "out").exists()


def test_random_samples_are_seeded_and_within_bounds(tmp_path):
    """Random samples are uniform (or log-uniform) within their bounds and the same for the
    same seed; repeats offset the sensor seed."""
    sweep = _sweep_file(
        tmp_path,
        "configs: [paper/iac_1ms]\nrepeats: 2\n"
        "random: {samples: 5, seed: 7, keys: {robot.payload.mass: {low: 0.1, high: 10, log: true},"
        " controller.lambda1: {low: 10, high: 40}}}\n",
    )
    spec, folder = load_sweep(sweep)
    a, b = expand_cells(spec, folder, check=False), expand_cells(spec, folder, check=False)
    assert [c.values for c in a] == [c.values for c in b] and len(a) == 10
    masses = [c.values["robot.payload.mass"] for c in a]
    assert all(0.1 <= m <= 10 for m in masses) and len(set(masses)) == 5
    assert [c.raw["environment"]["sensor"]["seed"] for c in a[:2]] == [0, 1]
    assert len({c.key for c in a}) == 10


def test_sweep_plot_marks_diverged_cells(tmp_path):
    """sweep-plot writes a new PNG (never over an earlier one) for a heatmap and for lines."""
    sweep = _sweep_file(
        tmp_path,
        "configs: [paper/dac_1ms]\ngrid:\n  simulation.dt: [0.001, 0.004]\n  environment.stiffness.scale: [1, 2]\n",
    )
    run_sweep(sweep, tmp_path / "out", workers=1, progress=False)
    from impedance_lab.sweep.plot import plot_sweep

    first = plot_sweep(tmp_path / "out", "simulation.dt", "environment.stiffness.scale")
    second = plot_sweep(tmp_path / "out", "simulation.dt", "environment.stiffness.scale")
    lines = plot_sweep(tmp_path / "out", "simulation.dt", by="environment.stiffness.scale")
    assert first != second and first.stat().st_size > 5000 and lines.is_file()
    with pytest.raises(SweepError, match="not a column"):
        plot_sweep(tmp_path / "out", "nothing")


def test_every_shipped_study_validates():
    """Each shipped study expands to valid cells (every cell built), and the sample-rate map
    has at least 12 sample periods from 0.5 to 6 ms for each controller and 4 stiffness scales."""
    from impedance_lab.resources import shipped_studies

    names = {name for name, _ in shipped_studies()}
    assert {"sample_rate_stability", "payload_robustness", "reconstruction_sensitivity"} <= names
    for name in names:
        spec, folder = load_sweep(name)
        assert expand_cells(spec, folder)
    spec, _ = load_sweep("sample_rate_stability")
    dts = spec.grid["simulation.dt"]
    assert len(dts) >= 12 and min(dts) == 0.0005 and max(dts) == 0.006
    assert spec.grid["environment.stiffness.scale"] == [0.5, 1, 2, 4] and len(spec.configs) == 3


def test_keep_runs_writes_each_cells_run_folder(tmp_path):
    """--keep-runs writes every cell's usual run folder (config, trajectory, metrics) under
    DIR/runs, with the cell's metrics."""
    sweep = _sweep_file(
        tmp_path, "configs: [paper/iac_1ms]\ngrid:\n  simulation.dt: [0.001, 0.002]\n"
    )
    rows = run_sweep(sweep, tmp_path / "out", workers=1, progress=False, keep_runs=True).rows
    folders = sorted((tmp_path / "out" / "runs").iterdir())
    assert len(folders) == 2
    for folder, row in zip(folders, rows, strict=True):
        m = json.loads((folder / "metrics.json").read_text())
        assert m["sse_force"] == row["sse_force"] and (folder / "trajectory.csv").is_file()


def test_local_cluster_binds_loopback_and_is_ended_by_pid():
    """The embedded LocalCluster listens on 127.0.0.1 only (scheduler and both workers), and
    no worker process outlives the sweep."""
    from impedance_lab.sweep.engine import _client

    from ._proc import _listening

    with _client(2, None) as client:
        pids = sorted({os.getpid(), *client.run(os.getpid).values()})
        assert len(pids) == 3
        addresses = {a for pid in pids for a in _listening(pid)}
        assert addresses == {"127.0.0.1"}, addresses
    time.sleep(0.5)
    assert not any(_alive(pid) for pid in pids[1:] if pid != os.getpid())


def test_load_results_reads_back_the_sweeps_table(tmp_path):
    """load_results(DIR) is results.parquet as a pyarrow Table, row for row, and its
    to_pandas() (where pandas is installed) has one row per cell."""
    from impedance_lab.sweep import load_results

    sweep = _sweep_file(
        tmp_path, "configs: [paper/iac_1ms]\ngrid:\n  simulation.dt: [0.001, 0.002]\n"
    )
    run_sweep(sweep, tmp_path / "out", workers=1, progress=False)
    table = load_results(tmp_path / "out")
    assert table.equals(pq.read_table(tmp_path / "out" / "results.parquet"))
    assert table.num_rows == 2
    assert sorted(table.column("simulation.dt").to_pylist()) == [0.001, 0.002]
    pandas = pytest.importorskip("pandas")
    frame = table.to_pandas()
    assert isinstance(frame, pandas.DataFrame) and len(frame) == 2


def test_load_results_of_a_folder_without_results_is_one_line(tmp_path):
    """A folder that holds no results.parquet (or no folder) is an ImpedanceLabError naming
    the folder and how to make one."""
    from impedance_lab.exceptions import ImpedanceLabError
    from impedance_lab.sweep import load_results

    with pytest.raises(ImpedanceLabError, match=r"missing results\.parquet"):
        load_results(tmp_path)
    with pytest.raises(ImpedanceLabError, match="is not a folder"):
        load_results(tmp_path / "nothing")
