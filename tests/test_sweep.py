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
        deadline = time.monotonic() + 5  # a graceful close, else ended by SIGKILL
        for proc in procs:
            try:
                proc.wait(timeout=max(deadline - time.monotonic(), 0.1))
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


def test_sweep_interrupted_mid_batch_keeps_every_finished_cell_and_reruns_none(tmp_path):
    """A sweep of compiled cells on one local worker process whose tasks run their loops in
    batches on 2 C++ threads, SIGTERM once some cells are stored: every stored cell is a
    whole row, the resume leaves each stored file untouched (same bytes, same modification
    time: none ran again), runs exactly the others, and the table equals an uninterrupted
    sweep's in every non-timing column."""
    body = "configs: [paper/iac_1ms, paper/dac_1ms]\ngrid:\n  environment.stiffness.scale: "
    body += "[0.5, 0.6, 0.7, 0.8, 0.9, 1.0, 1.1, 1.2, 1.3, 1.4, 1.5, 1.6]\n"
    sweep = _sweep_file(tmp_path, body)
    sweep.write_text(sweep.read_text().replace("task.duration=0.2", "task.duration=1.5"))
    out, cells = tmp_path / "out", tmp_path / "out" / "cells"
    cmd = [sys.executable, "-m", "impedance_lab.cli", "sweep", str(sweep), "--out", str(out)]
    proc = subprocess.Popen([*cmd, "--workers", "1", "--no-progress"], stderr=subprocess.PIPE)
    deadline = time.monotonic() + 300
    while time.monotonic() < deadline and len(list(cells.glob("*.json"))) < 3:
        time.sleep(0.05)
    proc.send_signal(signal.SIGTERM)
    proc.wait(timeout=60)
    stored = {p.name: (p.read_bytes(), p.stat().st_mtime_ns) for p in cells.glob("*.json")}
    assert 3 <= len(stored) < 24, len(stored)
    for data, _ in stored.values():
        assert json.loads(data)["status"] in ("ok", "diverged")  # every file is a whole row
    rerun = subprocess.run([*cmd, "--workers", "1"], capture_output=True, text=True, timeout=600)
    assert rerun.returncode == 0, rerun.stderr
    assert f"({24 - len(stored)} run now, {len(stored)} skipped as done)" in rerun.stdout
    assert {n: (out / "cells" / n).read_bytes() for n in stored} == {
        n: data for n, (data, _) in stored.items()
    }
    assert {n: (out / "cells" / n).stat().st_mtime_ns for n in stored} == {
        n: mtime for n, (_, mtime) in stored.items()
    }
    resumed = pq.read_table(out / "results.parquet").to_pylist()
    fresh = run_sweep(sweep, tmp_path / "fresh", workers=2, progress=False).rows
    columns = ["config", "environment.stiffness.scale", "repeat", "key", *EXACT]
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


# --------------------------------------------------------------------------- issue 21: scale
def _sweep_cmd(sweep: Path, out: Path, *extra: str) -> list[str]:
    return [sys.executable, "-m", "impedance_lab.cli", "sweep", str(sweep), "--out", str(out),
            *extra]  # fmt: skip


def _wait_for(predicate, seconds: float = 120.0) -> None:
    deadline = time.monotonic() + seconds
    while time.monotonic() < deadline and not predicate():
        time.sleep(0.05)


@pytest.mark.parametrize("interruption", ["sigterm", "kill-worker", "kill-client"])
def test_keep_runs_survives_interruptions_one_ok_row_and_folder_per_cell(tmp_path, interruption):
    """With --keep-runs on a real scheduler with two workers: SIGTERM of the sweep, SIGKILL of
    a worker, or SIGKILL of the sweep (the client) part way, then a resume, ends with every
    cell an ok row, no key twice, and exactly one run folder per cell holding that row's
    metrics (a folder written before its row is redone, never an error row). A killed worker's
    tasks are moved to the survivor."""
    with _real_cluster(tmp_path) as (address, procs):
        body = "configs: [paper/iac_1ms]\ngrid:\n  controller.lambda1: [10, 15, 20, 25, 30, 35]\n"
        sweep = _slow_sweep_file(tmp_path, body)
        out = tmp_path / "out"
        cmd = _sweep_cmd(sweep, out, "--scheduler", address, "--keep-runs", "--no-progress")
        first = subprocess.Popen(cmd, stderr=subprocess.PIPE, stdout=subprocess.DEVNULL)
        _wait_for(lambda: (out / "runs").is_dir() and any((out / "runs").iterdir()))
        if interruption == "sigterm":
            first.send_signal(signal.SIGTERM)
        elif interruption == "kill-client":
            first.kill()
        else:
            os.kill(procs[1].pid, signal.SIGKILL)
            procs[1].wait(timeout=20)
        first.communicate(timeout=300)
        if interruption == "kill-worker":  # Dask moved the dead worker's tasks to the survivor
            assert first.returncode == 0
            last = pq.read_table(out / "results.parquet").to_pylist()[-2:]
            assert {int(r["worker"].rsplit(":", 1)[1]) for r in last} == {procs[2].pid}
        resumed = subprocess.run(cmd, capture_output=True, text=True, timeout=300)
        assert resumed.returncode == 0, resumed.stderr
        table = pq.read_table(out / "results.parquet").to_pylist()
        assert [r["status"] for r in table] == ["ok"] * 6, [r["reason"] for r in table]
        assert len({r["key"] for r in table}) == 6
        folders = sorted(p for p in (out / "runs").iterdir() if not p.name.startswith("."))
        assert len(folders) == 6
        for folder, row in zip(folders, table, strict=True):
            assert folder.name.endswith(row["key"][:8])
            assert (
                json.loads((folder / "metrics.json").read_text())["sse_force"] == row["sse_force"]
            )


def test_ctrl_c_is_one_line_and_exit_130_and_keeps_finished_cells(tmp_path):
    """Ctrl-C (SIGINT to the whole process group, as a terminal sends it) of a sweep on a
    local cluster of two workers: exit 130, exactly one stderr line, no worker traceback;
    every finished cell file is a whole row."""
    body = (
        "configs: [paper/iac_1ms]\ngrid:\n  controller.lambda1: [10, 15, 20, 25, 30, 35, 40, 45]\n"
    )
    sweep = _slow_sweep_file(tmp_path, body)
    out = tmp_path / "out"
    proc = subprocess.Popen(
        _sweep_cmd(sweep, out, "--workers", "2", "--no-progress"),
        stderr=subprocess.PIPE, text=True, start_new_session=True,
    )  # fmt: skip
    _wait_for(lambda: (out / "cells").is_dir() and any((out / "cells").iterdir()))
    os.killpg(proc.pid, signal.SIGINT)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 130, err
    assert err.strip().splitlines() == ["impedance-lab: interrupted"], err
    for p in (out / "cells").glob("*.json"):
        assert json.loads(p.read_text())["status"] == "ok"


def test_damaged_cell_files_are_named_and_rerun(tmp_path):
    """Truncated, empty and non-mapping cells/*.json are each named in a warning, counted as
    not done and run again; the table ends with every row ok and equal to the first run's."""
    sweep = _sweep_file(
        tmp_path,
        "configs: [paper/iac_1ms]\ngrid:\n  simulation.dt: [0.001, 0.002, 0.0025, 0.004]\n",
    )
    out = tmp_path / "out"
    first = run_sweep(sweep, out, workers=1, progress=False).rows
    files = [out / "cells" / f"{r['key']}.json" for r in first]
    files[0].write_text(files[0].read_text()[:25])
    files[1].write_text("")
    files[2].write_text("[1, 2]\n")
    said: list[str] = []
    result = run_sweep(sweep, out, workers=1, progress=False, announce=said.append)
    damaged = [m for m in said if "is damaged" in m]
    assert len(damaged) == 3 and all(str(f) in " ".join(damaged) for f in files[:3])
    assert result.ran == 3 and result.skipped == 1
    assert [_exact(r) for r in result.rows] == [_exact(r) for r in first]


def test_fast_validation_resolves_every_cell_as_validating_it_whole(tmp_path):
    """Validating the base once and each swept value once gives, cell for cell, the resolved
    config (and so the key) that validating the whole cell gives, for every shipped study."""
    from impedance_lab.config.loading import apply_overrides, load_raw, validate_config
    from impedance_lab.resources import shipped_studies
    from impedance_lab.sweep.spec import _config_path, _reseed, deduplicate

    for name, _ in shipped_studies():
        spec, folder = load_sweep(name)
        spec, _ = deduplicate(spec)
        for cell in expand_cells(spec, folder, check=False):
            raw = apply_overrides(load_raw(_config_path(cell.config, folder)), spec.set,
                                  cwd=folder.resolve())  # fmt: skip
            items = [f"{k}={json.dumps(v)}" for k, v in cell.values.items()]
            whole = validate_config(apply_overrides(raw, items, cwd=folder.resolve()))
            assert cell.raw == _reseed(whole.model_dump(mode="json"), cell.repeat)[0], (
                name,
                cell.index,
            )


def test_sweep_size_is_counted_from_lengths_and_refused_past_max_cells(tmp_path):
    """A 10⁹-cell grid is counted from its lists' lengths (no cell built) and refused past
    --max-cells with the count; count_cells equals the number of cells expanded."""
    from impedance_lab.exceptions import SweepTooLarge
    from impedance_lab.sweep.spec import count_cells

    keys = {f"controller.lambda{i}": list(range(1, 11)) for i in range(1, 3)}
    keys.update({f"robot.payload.x{i}": list(range(10)) for i in range(7)})
    huge = _sweep_file(tmp_path, "configs: [paper/iac_1ms]\ngrid: " + json.dumps(keys) + "\n")
    spec, _ = load_sweep(huge)
    assert count_cells(spec) == 10**9
    with pytest.raises(SweepTooLarge) as info:
        run_sweep(huge, tmp_path / "out", progress=False)
    assert info.value.cells == 10**9 and "1,000,000,000 cells" in str(info.value)
    assert not (tmp_path / "out").exists()
    small = _sweep_file(
        tmp_path,
        "configs: [paper/iac_1ms, paper/dac_1ms]\nrepeats: 2\ngrid: {simulation.dt: [0.001, 0.002]}\n"
        "zip: {simulation.substeps: [1, 2, 3], task.duration: [0.2, 0.3, 0.4]}\n",
        name="small.yaml",
    )
    spec, folder = load_sweep(small)
    assert count_cells(spec) == len(expand_cells(spec, folder, check=False)) == 2 * 2 * 3 * 2


def test_repeats_reseed_every_seeded_stage(tmp_path):
    """Each repeat offsets the seed of every seeded stage (the sensor and each sensor fault)
    by its replica number, so replicas of a dropout-only sweep are distinct cells."""
    sweep = tmp_path / "sweep.yaml"
    sweep.write_text(
        "configs: [paper/iac_1ms]\nrepeats: 3\nset:\n"
        + "".join(f"  - {s}\n" for s in SHORT)
        + "  - 'environment.sensor_faults=[{kind: dropout, probability: 0.2, seed: 5}]'\n"
    )
    spec, folder = load_sweep(sweep)
    cells = expand_cells(spec, folder, check=False)
    assert len({c.key for c in cells}) == 3
    assert [c.raw["environment"]["sensor_faults"][0]["seed"] for c in cells] == [5, 6, 7]
    base = cells[0].raw["environment"]["sensor"].get("seed")
    if base is not None:
        assert [c.raw["environment"]["sensor"]["seed"] for c in cells] == [base, base + 1, base + 2]


def test_listed_twice_runs_once_with_a_warning(tmp_path):
    """A config or grid value listed twice (also 0.001 and 1.0e-3) is one cell, with a
    warning naming it."""
    sweep = _sweep_file(
        tmp_path,
        "configs: [paper/iac_1ms, paper/iac_1ms]\ngrid: {simulation.dt: [0.001, 0.002, 1.0e-3]}\n",
    )
    from impedance_lab.sweep.spec import deduplicate

    spec, notes = deduplicate(load_sweep(sweep)[0])
    assert spec.configs == ["paper/iac_1ms"] and spec.grid["simulation.dt"] == [0.001, 0.002]
    assert len(notes) == 2 and "paper/iac_1ms" in notes[0] and "0.001" in notes[1]


def _ports(pid: int) -> set[int]:
    """Local TCP ports process ``pid`` listens on (from /proc)."""
    inodes = set()
    for fd in os.listdir(f"/proc/{pid}/fd"):
        with contextlib.suppress(OSError):
            target = os.readlink(f"/proc/{pid}/fd/{fd}")
            if target.startswith("socket:["):
                inodes.add(target[8:-1])
    ports = set()
    for table in ("tcp", "tcp6"):
        with open(f"/proc/{pid}/net/{table}") as fh:
            for line in fh.readlines()[1:]:
                cols = line.split()
                if cols[3] == "0A" and cols[9] in inodes:
                    ports.add(int(cols[1].split(":")[1], 16))
    return ports


def test_local_cluster_does_not_listen_on_8787():
    """No dashboard means no socket on port 8787 in this process or any worker (a second
    sweep at once then has no port to collide on)."""
    from impedance_lab.sweep.engine import _client

    with _client(1, None) as client:
        pids = {os.getpid(), *client.run(os.getpid).values()}
        assert not any(8787 in _ports(pid) for pid in pids)


def test_a_second_sweep_into_the_same_folder_is_refused(tmp_path):
    """While a sweep holds DIR/.lock, a second sweep into DIR is refused with one line naming
    the folder and the holder's pid, and writes nothing."""
    import fcntl

    from impedance_lab.exceptions import SweepBusy

    sweep = _sweep_file(tmp_path, "configs: [paper/iac_1ms]\n")
    out = tmp_path / "out"
    out.mkdir()
    with open(out / ".lock", "w") as fh:
        fh.write("4242\n")
        fh.flush()
        fcntl.flock(fh, fcntl.LOCK_EX)
        with pytest.raises(SweepBusy, match=r"in use by another sweep \(process 4242\)"):
            run_sweep(sweep, out, workers=1, progress=False)
    assert sorted(p.name for p in out.iterdir()) == [".lock"]


@pytest.mark.parametrize("answer", [b"HTTP/1.0 200 OK\r\n\r\nhello\n", None])
def test_a_non_dask_server_is_refused_within_the_timeout(tmp_path, capsys, answer):
    """A live TCP server on 127.0.0.1 that is not a Dask scheduler (one speaking HTTP, one
    silent) is refused within --connect-timeout: exit 2, one line, nothing under --out."""
    import socket
    import threading

    server = socket.socket()
    server.bind(("127.0.0.1", 0))
    server.listen(4)
    server.settimeout(10)
    port = server.getsockname()[1]
    conns = []

    def serve() -> None:
        with contextlib.suppress(OSError):
            conn, _ = server.accept()
            conns.append(conn)
            if answer:
                conn.sendall(answer)

    thread = threading.Thread(target=serve, daemon=True)
    thread.start()
    sweep = _sweep_file(tmp_path, "configs: [paper/iac_1ms]\n")
    start = time.monotonic()
    try:
        code = main(["sweep", str(sweep), "--out", str(tmp_path / "out"), "--scheduler",
                     f"tcp://127.0.0.1:{port}", "--connect-timeout", "2", "--no-progress"])  # fmt: skip
    finally:
        thread.join(timeout=10)
        for c in conns:
            c.close()
        server.close()
    elapsed = time.monotonic() - start
    err = capsys.readouterr().err.strip().splitlines()
    assert code == 2 and len(err) == 1 and "Dask scheduler" in err[0], err
    assert elapsed < 30 and not (tmp_path / "out").exists()


def test_sweep_plot_refuses_silent_averaging_and_compares_numbers(tmp_path):
    """Line mode over one of two swept keys is refused unless the other is pinned by --where
    (numbers compare as numbers: 1 finds 1.0) or combined by --agg, said in the title; the
    same x and y, or a text --metric, are refused; labels carry units."""
    from impedance_lab.sweep.plot import plot_sweep, unit_of

    sweep = _sweep_file(
        tmp_path,
        "configs: [paper/dac_1ms]\ngrid:\n  simulation.dt: [0.001, 0.004]\n  environment.stiffness.scale: [1.0, 2.0]\n",
    )
    out = tmp_path / "out"
    run_sweep(sweep, out, workers=1, progress=False)
    with pytest.raises(
        SweepError, match=r"combine cells over environment.stiffness.scale \(2 values\)"
    ):
        plot_sweep(out, "simulation.dt")
    assert plot_sweep(out, "simulation.dt", where=["environment.stiffness.scale=1"]).is_file()
    assert "-max" in plot_sweep(out, "simulation.dt", agg="max").name
    with pytest.raises(SweepError, match=r"both 'simulation\.dt'"):
        plot_sweep(out, "simulation.dt", "simulation.dt")
    with pytest.raises(SweepError, match="not a numeric column"):
        plot_sweep(out, "simulation.dt", "environment.stiffness.scale", metric="reason")
    assert unit_of("simulation.dt") == "s" and unit_of("sse_force") == "N²"
    assert unit_of("max_abs_position_error_mm") == "mm"


def test_validation_progress_past_1000_cells(tmp_path):
    """Validating more than 1000 cells reports a line every 10 % (ten in all, the last at
    1200/1200); 1000 cells or fewer report none."""
    from impedance_lab.sweep.engine import _validation_progress

    grid = {"controller.lambda1": list(range(10, 50)), "simulation.substeps": list(range(1, 31))}
    sweep = _sweep_file(tmp_path, "configs: [paper/iac_1ms]\ngrid: " + json.dumps(grid) + "\n")
    spec, folder = load_sweep(sweep)
    lines: list[str] = []
    assert (
        len(expand_cells(spec, folder, check=False, progress=_validation_progress(lines.append)))
        == 1200
    )
    assert len(lines) == 10 and "validated 1200/1200 cells (100 %)" in lines[-1]
    small: list[str] = []
    report = _validation_progress(small.append)
    for i in range(1, 1001):
        report(i, 1000)
    assert small == []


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


def test_the_tables_have_the_deflection_of_each_task_axis_as_a_numeric_column(tmp_path):
    """A sweep over a push on the UR5 and a free-space run of the planar arm: results.parquet
    has deflection_max_<a> / deflection_rms_<a> as float columns equal to each cell's
    metrics, null where a cell's task lacks the axis (rz on the planar arm), and no column
    for an axis no cell has; `sweep-plot --metric deflection_max_x` accepts it."""
    sweep = tmp_path / "push.yaml"
    sweep.write_text(
        "configs: [push/ur5_impedance, free/paper_iac]\n"
        "set:\n  - task.duration=0.05\n"
        "grid:\n  simulation.engine: [compiled]\n"
    )
    run_sweep(sweep, tmp_path / "out", workers=1, progress=False)
    table = pq.read_table(tmp_path / "out" / "results.parquet")
    assert str(table.schema.field("deflection_max_x").type) == "double"
    rows = table.to_pylist()
    for row in rows:
        single = run_config(
            CONFIGS / f"{row['config']}.yaml", ["task.duration=0.05"], plot=False
        ).metrics.as_dict()
        for key in ("deflection_max_x", "deflection_rms_y", "deflection_max_rz"):
            assert row[key] == single.get(key), (row["config"], key)
    assert {r["config"]: r["deflection_max_rz"] is None for r in rows} == {
        "push/ur5_impedance": False,
        "free/paper_iac": True,
    }
    assert main(["sweep-plot", str(tmp_path / "out"), "--x", "config", "--metric",
                 "deflection_max_x"]) == 0  # fmt: skip


def test_main_guard_check_reads_the_script_as_a_spawned_worker_would():
    """``unguarded(source, line)`` is True exactly where a spawned worker's re-import of the
    script would execute the statement: top level, under another ``if``, inside a ``try`` or
    ``with`` or a class body; False under ``if __name__ == "__main__":`` (either way round,
    with ``and``), in the ``else`` of ``!=``, and inside a function's body."""
    from impedance_lab.sweep.engine import unguarded

    src = (
        "import sys\n"                                  # 1
        "run()\n"                                       # 2
        "if sys.argv:\n"                                # 3
        "    run()\n"                                   # 4
        "if __name__ == '__main__':\n"                  # 5
        "    run()\n"                                   # 6
        "if '__main__' == __name__ and sys.argv:\n"     # 7
        "    run()\n"                                   # 8
        "if __name__ != '__main__':\n"                  # 9
        "    pass\n"                                    # 10
        "else:\n"                                       # 11
        "    run()\n"                                   # 12
        "def main():\n"                                 # 13
        "    run()\n"                                   # 14
        "try:\n"                                        # 15
        "    run()\n"                                   # 16
        "finally:\n"                                    # 17
        "    pass\n"                                    # 18
        "if __name__ == '__main__':\n"                  # 19
        "    with open('x') as f:\n"                    # 20
        "        run()\n"                               # 21
        "class A:\n"                                    # 22
        "    x = run()\n"                               # 23
    )  # fmt: skip
    expected = {2: True, 4: True, 6: False, 8: False, 10: True, 12: False, 14: False,
                16: True, 21: False, 23: True}  # fmt: skip
    assert {line: unguarded(src, line) for line in expected} == expected
    assert unguarded("this is not python(", 1) is False
