"""Running a sweep's cells on Dask's distributed scheduler, resumably.

* **Cluster.** By default an embedded ``dask.distributed.LocalCluster``: one worker process
  per core, one thread each, bound to 127.0.0.1, no dashboard; its processes are ended by their
  ids when the sweep ends. ``scheduler="tcp://host:8786"`` (or ``DASK_SCHEDULER_ADDRESS``)
  uses an existing cluster instead, whose workers need only this package installed.
* **Batching.** Cells are grouped into tasks of about :data:`TASK_SECONDS` of estimated work
  each (and at least four tasks per worker), so Dask's per-task overhead (~1 ms) stays far
  under 5 %.
* **Durability.** Each finished cell is written at once to ``DIR/cells/<key>.json`` by a
  temporary file and a rename: an interrupted sweep (Ctrl-C, SIGTERM, a killed worker) loses
  no finished cell and leaves no partial row. Rerunning the same sweep into ``DIR`` runs only
  the cells whose file is missing. The tables ``results.parquet`` and ``results.csv`` are
  rebuilt from those files at the end (and on interruption).
  A damaged cell file (truncated, empty, not a row) is named in a warning and its cell runs
  again; a damaged ``sweep.yaml`` is refused naming the file. With ``--keep-runs`` a cell's run
  folder is written before its row: a folder left without a row (an interruption between the
  two) is replaced when the cell runs again, so every resumed cell ends as one row and one
  folder.
* **Before anything is written.** The sweep's size is counted from its lists' lengths (more
  than ``max_cells`` is refused with the count and an estimated time), its cells are validated,
  the scheduler address is checked and the cluster must answer; only then is the folder
  created and locked (``DIR/.lock``: a second sweep into the same folder at once is refused).
* **Failures.** A cell that diverges or raises is a row with its status and reason; a worker
  that dies has its tasks rescheduled by Dask on another worker.
"""

from __future__ import annotations

import contextlib
import json
import logging
import math
import os
import re
import shutil
import signal
import socket
import sys
import threading
import time
import types
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import yaml

from ..exceptions import SchedulerError, SweepBusy, SweepFolderDamaged, SweepTooLarge
from ..outputs import write_text_atomic
from ..progress import Progress
from .spec import (
    STEP_SECONDS,
    Cell,
    SweepError,
    SweepSpec,
    count_cells,
    deduplicate,
    estimate_cell_seconds,
    expand_cells,
    load_sweep,
    unseeded,
)
from .table import read_rows, read_stored, write_tables

__all__ = [
    "MAX_CELLS",
    "SweepResult",
    "check_address",
    "require_main_guard",
    "run_cells",
    "run_sweep",
]

#: Target estimated seconds of work per Dask task.
TASK_SECONDS = 0.5
#: Default largest sweep accepted (``--max-cells``) [cells].
MAX_CELLS = 1_000_000
#: Default seconds to wait for a scheduler to answer [s].
CONNECT_TIMEOUT = 20.0
#: Schemes a scheduler address may have.
SCHEMES = ("tcp", "tls", "ws", "wss", "ucx")
_ = STEP_SECONDS  # re-exported for callers that batch by it


@dataclass
class SweepResult:
    """What a sweep did.

    Attributes:
        out_dir: The sweep's folder.
        total: Cells in the sweep.
        ran: Cells run now.
        skipped: Cells already done in an earlier run into the same folder.
        diverged: Cells whose status is not ``ok`` (over all cells).
        rows: One dict per cell, in cell order.
    """

    out_dir: Path
    total: int
    ran: int
    skipped: int
    diverged: int
    rows: list[dict]


# --------------------------------------------------------------------------- on the worker
def _translate(raw: Any, roots: tuple[str, str]) -> Any:
    """Point paths inside the driver's package data at this machine's package data."""
    old, new = roots
    if old == new:
        return raw
    if isinstance(raw, dict):
        return {k: _translate(v, roots) for k, v in raw.items()}
    if isinstance(raw, list):
        return [_translate(v, roots) for v in raw]
    if isinstance(raw, str) and raw.startswith(old):
        return new + raw[len(old) :]
    return raw


def run_cells(cells: list[dict], data_root: str, keep_dir: str | None = None) -> list[dict]:
    """Run cells one after another (a Dask task); every cell returns a row, never raises.

    Args:
        cells: ``{"index", "key", "raw", "name"}`` per cell.
        data_root: The driver's package-data folder (paths under it are translated).
        keep_dir: Write each cell's usual run folder under this folder.
    """
    from ..config import build_experiment, config_to_yaml, validate_config
    from ..exceptions import ImpedanceLabError, OutputExistsError
    from ..metrics import compute_metrics
    from ..outputs import write_run
    from ..resources import data_root as local_root
    from ..robot.cache import process_robot_cache

    roots = (data_root, str(local_root()))
    worker = f"{socket.gethostname()}:{os.getpid()}"
    robots = process_robot_cache()  # a worker builds each robot once
    rows = []
    for cell in cells:
        start = time.perf_counter()
        row: dict[str, Any] = {"cell": cell["index"], "key": cell["key"]}
        try:
            cfg = validate_config(_translate(cell["raw"], roots), cell["name"])
            result = build_experiment(cfg, cell["name"], robot_cache=robots).run()
            metrics = compute_metrics(result)
            row.update(metrics.as_dict())
            if keep_dir is not None:
                dest = Path(keep_dir) / f"{cell['index']:05d}-{cell['key'][:8]}"
                for attempt in range(3):  # an earlier, interrupted run of this cell may race
                    _clear_stale(dest)
                    try:
                        write_run(dest, result, metrics, config_to_yaml(cfg), plot=False)
                        break
                    except OutputExistsError:
                        if attempt == 2:
                            raise
        except ImpedanceLabError as exc:
            row.update(status="error", reason=" ".join(str(exc).split()))
        except Exception as exc:  # a bug or a plug-in's own failure: the sweep goes on
            row.update(status="error", reason=f"{type(exc).__name__}: {' '.join(str(exc).split())}")
        row["wall_s"] = time.perf_counter() - start
        row["worker"] = worker
        rows.append(row)
    return rows


def _clear_stale(dest: Path) -> None:
    """Remove a run folder left without its row by an interrupted sweep (the cell runs again,
    so its folder is written again): moved aside by one rename, then deleted."""
    if not dest.exists():
        return
    aside = dest.with_name(f".{dest.name}.stale-{os.getpid()}-{time.monotonic_ns()}")
    with contextlib.suppress(FileNotFoundError):
        os.rename(dest, aside)
    shutil.rmtree(aside, ignore_errors=True)


# --------------------------------------------------------------------------- on the driver
def _estimate_seconds(cell: Cell) -> float:
    return estimate_cell_seconds(cell.raw)


def _batches(cells: list[Cell], workers: int) -> list[list[Cell]]:
    if not cells:
        return []
    per_cell = max(sum(_estimate_seconds(c) for c in cells) / len(cells), 1e-6)
    size = max(1, math.ceil(TASK_SECONDS / per_cell))
    size = min(size, max(1, math.ceil(len(cells) / (4 * max(workers, 1)))))
    return [cells[i : i + size] for i in range(0, len(cells), size)]


class _Progress(Progress):
    """The sweep's progress: cells, and how many were not ok."""

    def __init__(self, total: int, done: int, diverged: int, enabled: bool, out=sys.stderr):
        super().__init__(total, done, enabled, "cell", out, diverged=diverged)
        self.diverged = diverged

    def update(self, rows: list[dict]) -> None:
        self.diverged += sum(1 for r in rows if r.get("status") != "ok")
        self.advance(len(rows), self._line, diverged=self.diverged)

    def _line(self, p: Progress) -> str:
        rate = p.rate
        eta = (p.total - p.done) / rate if rate > 0 else float("inf")
        return (
            f"sweep: {p.done}/{p.total} cells ({100 * p.done // p.total} %), "
            f"{self.diverged} not ok, {rate:.2f} cells/s, ETA {eta:.0f} s"
        )


_ADDRESS = re.compile(
    r"^(?:(?P<scheme>[A-Za-z][A-Za-z0-9+.-]*)://)?"
    r"(?P<host>\[[0-9A-Fa-f:.]+\]|[A-Za-z0-9]([A-Za-z0-9._-]*[A-Za-z0-9])?):(?P<port>[0-9]{1,5})/?$"
)


def check_address(address: str, source: str = "--scheduler") -> tuple[str, str, int]:
    """Check a scheduler address (``tcp://host:8786``, or ``host:8786`` meaning tcp).

    Returns:
        (scheme, host, port).

    Raises:
        SchedulerError: The address is malformed, with what is expected.
    """
    m = _ADDRESS.match(address.strip())
    expected = f"expected SCHEME://HOST:PORT with a scheme of {', '.join(SCHEMES)}, e.g. tcp://127.0.0.1:8786"
    if not m:
        raise SchedulerError(address, source, f"not a scheduler address; {expected}")
    scheme = (m["scheme"] or "tcp").lower()
    if scheme not in SCHEMES:
        raise SchedulerError(address, source, f"unknown scheme {scheme!r}; {expected}")
    port = int(m["port"])
    if not 1 <= port <= 65535:
        raise SchedulerError(address, source, f"port {port} is not in 1..65535; {expected}")
    return scheme, m["host"].strip("[]"), port


def _scheduler_address(scheduler: str | None) -> tuple[str, str] | None:
    """The scheduler address in force and where it came from, or None (a local cluster)."""
    if scheduler is not None:
        return scheduler, "--scheduler"
    env = os.environ.get("DASK_SCHEDULER_ADDRESS")
    if env is not None and env.strip():
        return env, "DASK_SCHEDULER_ADDRESS"
    return None


def _probe(address: str, source: str, host: str, port: int, timeout: float) -> None:
    """Connect by TCP and wait, at most ``timeout`` seconds in all, for the greeting every Dask
    server sends first; anything else (silence, another protocol, a closed port) is refused."""
    deadline = time.monotonic() + timeout
    try:
        sock = socket.create_connection((host, port), timeout=timeout)
    except OSError as exc:
        reason = exc.strerror or str(exc) or type(exc).__name__
        raise SchedulerError(address, source, f"cannot connect: {reason}") from None
    data = b""
    with sock:
        while b"compression" not in data and len(data) < 65536:
            left = deadline - time.monotonic()
            if left <= 0:
                break
            sock.settimeout(left)
            try:
                chunk = sock.recv(4096)
            except TimeoutError:
                break
            except OSError:
                chunk = b""
            if not chunk:
                break
            data += chunk
    if b"compression" not in data:
        what = "did not answer" if not data else "answered, but not as a Dask scheduler"
        raise SchedulerError(
            address, source, f"{what} within {timeout:g} s (is it a Dask scheduler's address?)"
        )


# --------------------------------------------------------------------------- a plain script
_GUARD = 'if __name__ == "__main__":'


def _is_main_test(test: Any, equal: bool) -> bool:
    """``test`` is ``__name__ == "__main__"`` (``!=`` when not ``equal``), either way round,
    or an ``and`` holding it (the guarded branch is then taken only in the main process)."""
    import ast

    if isinstance(test, ast.BoolOp) and isinstance(test.op, ast.And) and equal:
        return any(_is_main_test(v, True) for v in test.values)
    if not (isinstance(test, ast.Compare) and len(test.ops) == 1):
        return False
    if not isinstance(test.ops[0], ast.Eq if equal else ast.NotEq):
        return False
    sides = [test.left, test.comparators[0]]
    names = {s.id for s in sides if isinstance(s, ast.Name)}
    values = {s.value for s in sides if isinstance(s, ast.Constant)}
    return names == {"__name__"} and values == {"__main__"}


def unguarded(source: str, line: int) -> bool:
    """Whether the statement at ``line`` of a module's ``source`` runs on import, i.e. is not
    inside an ``if __name__ == "__main__":`` block (nor the ``else`` of its ``!=`` form) or a
    function's body. A source that does not parse counts as guarded."""
    import ast

    try:
        tree = ast.parse(source)
    except (SyntaxError, ValueError):
        return False

    def inside(nodes: list) -> bool:
        for node in nodes:
            if not node.lineno <= line <= (node.end_lineno or node.lineno):
                continue
            if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
                return False  # its body runs when called (a decorator line is outside it)
            if isinstance(node, ast.If):
                if _is_main_test(node.test, True) and inside_any(node.body):
                    return False
                if _is_main_test(node.test, False) and inside_any(node.orelse):
                    return False
            children = [
                getattr(node, f) for f in ("body", "orelse", "finalbody") if hasattr(node, f)
            ]
            children += [h.body for h in getattr(node, "handlers", [])]
            children += [c.body for c in getattr(node, "cases", [])]
            for block in children:
                if isinstance(block, list) and inside_any(block):
                    return inside(block)
            return True
        return True

    def inside_any(nodes: list) -> bool:
        return any(n.lineno <= line <= (n.end_lineno or n.lineno) for n in nodes)

    return inside(tree.body)


def require_main_guard(caller: str, scheduler: str | None = None) -> None:
    """Refuse, before anything starts or is written, a local cluster started from the top
    level of a script that lacks ``if __name__ == "__main__":``.

    Dask starts its worker processes with multiprocessing's ``spawn`` method, and a spawned
    process imports the main script again (as ``__mp_main__``): unguarded, that import calls
    ``caller`` once more in every worker, which fails ("Nanny failed to start", hundreds of
    lines of tracebacks). Detected here from the call stack and the script's source: one line
    on stderr saying what to add, then exit code 2. An existing scheduler (``scheduler`` or
    ``DASK_SCHEDULER_ADDRESS``), the ``fork`` start method, an interactive session, ``-c`` or
    ``python -m pkg`` (its ``__main__``) start no such import and pass.

    Args:
        caller: What was called, for the message (``run_sweep()``, ``run_tune()``).
        scheduler: The ``scheduler`` argument of that function.

    Raises:
        SystemExit: With code 2, after the one line.
    """
    if _scheduler_address(scheduler) is not None:
        return
    import multiprocessing

    main = sys.modules.get("__main__")
    if main is None or multiprocessing.parent_process() is not None:
        return
    try:
        import dask
        import distributed  # noqa: F401  (loads its config defaults)

        method = dask.config.get("distributed.worker.multiprocessing-method", "spawn")
    except ImportError:  # pragma: no cover - dask is a dependency
        method = "spawn"
    if method == "fork":
        return
    # What a spawned process runs again (multiprocessing.spawn.get_preparation_data).
    name = getattr(getattr(main, "__spec__", None), "name", None)
    if name is not None and (name == "__main__" or name.endswith(".__main__")):
        return
    if name is None and not getattr(main, "__file__", None):
        return
    frame: types.FrameType | None = sys._getframe(1)
    while frame is not None and not (
        frame.f_globals is vars(main) and frame.f_code.co_name == "<module>"
    ):
        frame = frame.f_back
    if frame is None:
        return
    path = frame.f_code.co_filename
    try:
        source = Path(path).read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError):
        return
    if not unguarded(source, frame.f_lineno):
        return
    print(
        f"impedance-lab: error: {caller} at the top level of {path}, line {frame.f_lineno}, "
        f"without '{_GUARD}': each Dask worker process imports that script again and would "
        "run it again; put the call under that guard (nothing was run or written)",
        file=sys.stderr,
        flush=True,
    )
    raise SystemExit(2)


@contextlib.contextmanager
def _sigint_ignored():
    """SIGINT ignored while worker processes start, so that they inherit it: a Ctrl-C then
    reaches this process only (one line, exit 130), not every worker (a traceback each)."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    previous = signal.signal(signal.SIGINT, signal.SIG_IGN)
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, previous)


@contextlib.contextmanager
def _client(workers: int | None, scheduler: str | None, timeout: float = CONNECT_TIMEOUT):
    """A Dask client: on ``scheduler`` if given (else ``DASK_SCHEDULER_ADDRESS``), else on a
    LocalCluster it ends afterwards.

    Raises:
        SchedulerError: A malformed address, or one that does not answer as a Dask scheduler
            within ``timeout`` seconds.
    """
    from dask.distributed import Client, LocalCluster

    given = _scheduler_address(scheduler)
    if given:
        address, source = given
        scheme, host, port = check_address(address, source)
        if scheme == "tcp":
            _probe(address, source, host, port, timeout)
        try:
            client = Client(address.strip(), timeout=f"{timeout}s")
        except (OSError, TimeoutError, ValueError) as exc:
            raise SchedulerError(
                address, source, f"cannot reach the Dask scheduler: {' '.join(str(exc).split())}"
            ) from None
        try:
            yield client
        finally:
            client.close()
        return
    require_main_guard("a Dask LocalCluster started")
    n = workers or os.cpu_count() or 1
    with _sigint_ignored():
        cluster = LocalCluster(
            n_workers=n,
            threads_per_worker=1,
            processes=True,
            host="127.0.0.1",
            dashboard_address=None,
            worker_dashboard_address=None,
            # The scheduler serves HTTP (health, metrics) even without a dashboard, on 8787 by
            # default: a free port on loopback instead, so a second sweep never collides.
            scheduler_kwargs={"dashboard": False, "dashboard_address": "127.0.0.1:0"},
            # Dask's INFO lines only when asked for (`--verbose` sets this variable to info).
            silence_logs=(
                False
                if os.environ.get("DASK_LOGGING__DISTRIBUTED", "").lower() == "info"
                else logging.ERROR
            ),
        )
    client = Client(cluster)
    pids: list[int] = []
    try:
        pids = list(client.run(os.getpid).values())
        pids += [w.process.pid for w in cluster.workers.values() if getattr(w, "process", None)]
        yield client
    finally:
        with contextlib.suppress(Exception):
            client.close()
        with contextlib.suppress(Exception):
            cluster.close(timeout=10)
        for pid in pids:  # whatever outlived close() is ended by its id
            if pid is None:
                continue
            with contextlib.suppress(ProcessLookupError, PermissionError):
                os.kill(pid, signal.SIGKILL)


def _write_cell(cells_dir: Path, row: dict) -> None:
    write_text_atomic(cells_dir / f"{row['key']}.json", json.dumps(row, default=str) + "\n")


def _check_folder(out: Path, spec_text: str) -> None:
    """Refuse a folder holding another sweep, a damaged sweep.yaml, or no sweep at all (reads
    only)."""
    existing = out / "sweep.yaml"
    if existing.is_file():
        try:
            old = yaml.safe_load(existing.read_text(encoding="utf-8"))
        except (yaml.YAMLError, UnicodeDecodeError, OSError) as exc:
            reason = " ".join(str(exc).split())[:160] or type(exc).__name__
            raise SweepFolderDamaged(str(existing), f"not readable YAML: {reason}") from None
        if not isinstance(old, dict) or not isinstance(old.get("sweep"), dict):
            got = "empty" if old is None else f"a {type(old).__name__}"
            raise SweepFolderDamaged(str(existing), f"expected a mapping with 'sweep:', got {got}")
        new = yaml.safe_load(spec_text)
        if old.get("sweep") != new.get("sweep"):
            raise SweepError(
                f"{out} holds another sweep (its sweep.yaml differs); choose another --out"
            )
    elif out.is_file():
        raise SweepError(f"{out} is a file, not a sweep folder; choose another --out")
    elif out.exists() and any(p.name not in ("cells", ".lock") for p in out.iterdir()):
        raise SweepError(f"{out} exists and is not a sweep folder; choose another --out")


def _holder(lock: Path) -> int | None:
    """The process holding ``lock`` (a sweep running into its folder), or None."""
    import fcntl

    try:
        fd = os.open(lock, os.O_RDONLY)
    except OSError:
        return None
    try:
        try:
            fcntl.flock(fd, fcntl.LOCK_SH | fcntl.LOCK_NB)
        except BlockingIOError:
            text = os.read(fd, 32).decode("ascii", "replace").strip()
            return int(text) if text.isdigit() else -1
        fcntl.flock(fd, fcntl.LOCK_UN)
        return None
    finally:
        os.close(fd)


@contextlib.contextmanager
def _locked(out: Path, busy=None, stale=None):
    """Hold ``out/.lock`` (an advisory lock the system releases when this process ends, even
    killed): a second sweep into ``out`` at once is refused.

    The file holds the holder's process id while it runs and is emptied when it ends, so a
    process id found in a lock this process could take is one a killed process left:
    ``stale(pid)`` is called with it. ``busy(pid)`` makes the error for a lock in use
    (default :class:`SweepBusy`). The lock file is never followed through a symbolic link.
    """
    import fcntl

    out.mkdir(parents=True, exist_ok=True)
    fd = os.open(out / ".lock", os.O_RDWR | os.O_CREAT | os.O_NOFOLLOW, 0o644)
    held = False
    try:
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            text = os.read(fd, 32).decode("ascii", "replace").strip()
            pid = int(text) if text.isdigit() else None
            raise (busy(pid) if busy else SweepBusy(str(out), pid)) from None
        held = True
        text = os.read(fd, 32).decode("ascii", "replace").strip()
        if text.isdigit() and stale is not None:
            stale(int(text))
        os.ftruncate(fd, 0)
        os.pwrite(fd, f"{os.getpid()}\n".encode("ascii"), 0)
        yield
    finally:
        if held:
            with contextlib.suppress(OSError):
                os.ftruncate(fd, 0)  # ended, not killed: no stale process id left behind
        os.close(fd)


def _finished(cells_dir: Path, cells: list[Cell], warn: Callable[[str], None]) -> set[str]:
    """Keys of the cells whose row is stored whole; a damaged row file is named in a warning
    and its cell counts as not done (it runs again and its file is replaced)."""
    if not cells_dir.is_dir():
        return set()
    present = {e.name[:-5] for e in os.scandir(cells_dir) if e.name.endswith(".json")}
    done = set()
    for cell in cells:
        if cell.key not in present:
            continue
        path = cells_dir / f"{cell.key}.json"
        _, problem = read_stored(path)
        if problem:
            warn(f"sweep: warning: {path} is damaged ({problem}); cell {cell.index} runs again")
            continue
        done.add(cell.key)
    return done


def _stem(sweep: str | Path | SweepSpec) -> str:
    if isinstance(sweep, SweepSpec):
        return "sweep"
    name = Path(str(sweep)).name
    return name.rsplit(".", 1)[0] if name.endswith((".yaml", ".yml")) else name


def run_sweep(
    sweep: str | Path | SweepSpec,
    out: str | Path | None = None,
    workers: int | None = None,
    scheduler: str | None = None,
    progress: bool = True,
    keep_runs: bool = False,
    base_dir: str | Path | None = None,
    announce: Callable[[str], None] | None = None,
    max_cells: int = MAX_CELLS,
    connect_timeout: float = CONNECT_TIMEOUT,
) -> SweepResult:
    """Run every cell of a sweep not already in ``out``; write the tables.

    Nothing is written before the sweep is counted (at most ``max_cells``), every cell is
    validated and the cluster answers.

    Args:
        sweep: A sweep file, a shipped study's name, or a :class:`SweepSpec`.
        out: The sweep's folder (created; reused to resume the same sweep). Default: a new
            ``runs/<sweep>-<time>``.
        workers: Worker processes of the local cluster (default: one per core).
        scheduler: Address of an existing Dask scheduler (default ``DASK_SCHEDULER_ADDRESS``,
            else a local cluster).
        progress: Show progress on stderr.
        keep_runs: Also write each cell's run folder under ``out/runs/``.
        base_dir: Folder relative config paths are resolved against (for a SweepSpec).
        announce: Called with one-line messages and warnings (default: stderr; progress lines
            only when ``progress``).
        max_cells: Largest sweep accepted [cells].
        connect_timeout: Seconds to wait for the scheduler to answer [s].

    Raises:
        SweepError: An invalid sweep file or cell (nothing has run), a sweep larger than
            ``max_cells``, an unusable or busy folder, or a scheduler that does not answer.
    """
    from ..outputs import default_out_dir
    from ..resources import data_root

    def _stderr(m: str) -> None:
        print(m, file=sys.stderr, flush=True)

    require_main_guard("run_sweep()", scheduler)
    warn = announce or _stderr
    say = announce or (_stderr if progress else (lambda m: None))
    if isinstance(sweep, SweepSpec):
        spec, folder = sweep, Path(base_dir or ".")
    else:
        spec, folder = load_sweep(sweep)
    spec, notes = deduplicate(spec)
    for note in notes:
        warn(f"sweep: warning: {note}")
    total = count_cells(spec)
    if total > max_cells:
        raise SweepTooLarge(total, max_cells, total * _first_cell_seconds(spec, folder))
    for config in unseeded(spec, folder):
        warn(
            f"sweep: warning: repeats: {spec.repeats}, but {config} has no seeded stage (no "
            "sensor, sensor fault or actuator fault with a seed): its replicas are identical"
        )
    cells = expand_cells(spec, folder, progress=_validation_progress(say), warn=warn)
    resolved = {
        "sweep": spec.model_dump(mode="json"),
        "cells": len(cells),
        "axes": ["config", *_swept_keys(spec), "repeat"],
    }
    spec_text = yaml.safe_dump(resolved, sort_keys=False)
    if out is not None:
        out = Path(out)
        _check_folder(out, spec_text)
        pid = _holder(out / ".lock")
        if pid is not None:
            raise SweepBusy(str(out), pid if pid > 0 else None)
        early = _finished(out / "cells", cells, lambda m: None)
    else:
        early = set()
    needs_cluster = len(early) < len(cells)
    cluster = _client(workers, scheduler, connect_timeout) if needs_cluster else None
    with cluster or contextlib.nullcontext() as client:
        if out is None:
            out = default_out_dir(_stem(sweep))
        with _locked(out):
            cells_dir = out / "cells"
            cells_dir.mkdir(parents=True, exist_ok=True)
            write_text_atomic(out / "sweep.yaml", spec_text)
            done = _finished(cells_dir, cells, warn)
            pending = [c for c in cells if c.key not in done]
            skipped = len(cells) - len(pending)
            if skipped:
                say(
                    f"sweep: {skipped} of {len(cells)} cells already done in {out}; "
                    f"running {len(pending)}"
                )
            previous = read_rows(cells_dir, [c for c in cells if c.key in done])
            bar = _Progress(
                len(cells), skipped, sum(1 for r in previous if r.get("status") != "ok"), progress
            )
            ran = 0
            try:
                if pending:
                    ran = _run_pending(
                        pending, cells_dir, workers, client, keep_runs, out, bar, str(data_root())
                    )
            finally:
                bar.close()
                rows = write_tables(out, cells, spec)
    diverged = sum(1 for r in rows if r.get("status") != "ok")
    return SweepResult(out, len(cells), ran, skipped, diverged, rows)


def _first_cell_seconds(spec: SweepSpec, folder: Path) -> float:
    """Estimated seconds of the first base config's cell (for the size check) [s]."""
    from ..config.loading import apply_overrides, load_raw
    from ..exceptions import ImpedanceLabError
    from .spec import _config_path

    try:
        raw = apply_overrides(
            load_raw(_config_path(spec.configs[0], folder)), spec.set, cwd=folder.resolve()
        )
    except ImpedanceLabError:
        raw = {}
    return estimate_cell_seconds(raw)


def _validation_progress(say: Callable[[str], None]) -> Callable[[int, int], None]:
    """A line every 10 % while more than 1000 cells are validated."""
    state = {"next": 1, "t0": time.monotonic()}

    def report(done: int, total: int) -> None:
        if total <= 1000 or done * 10 < state["next"] * total:
            return
        rate = done / max(time.monotonic() - state["t0"], 1e-9)
        say(f"sweep: validated {done}/{total} cells ({100 * done // total} %), {rate:.0f} cells/s")
        state["next"] = 10 * done // total + 1

    return report


def _swept_keys(spec: SweepSpec) -> list[str]:
    return [*spec.grid, *spec.zip, *spec.random.keys]


def _run_pending(pending, cells_dir, workers, client, keep_runs, out, bar, root) -> int:
    from dask.distributed import as_completed

    from ..interrupts import raise_pending

    keep_dir = str((out / "runs").resolve()) if keep_runs else None
    ran = 0
    n_workers = max(len(client.scheduler_info(n_workers=-1).get("workers", {})), 1)
    futures = {}
    for batch in _batches(pending, workers or n_workers):
        payload = [{"index": c.index, "key": c.key, "raw": c.raw, "name": c.config} for c in batch]
        future = client.submit(run_cells, payload, root, keep_dir, pure=False, retries=2)
        futures[future] = batch
    try:
        for future in as_completed(futures):
            try:
                rows = future.result()
            except Exception as exc:  # the task failed even after retries (workers died)
                reason = f"task failed: {type(exc).__name__}: {' '.join(str(exc).split())}"
                rows = [
                    {"cell": c.index, "key": c.key, "status": "error", "reason": reason}
                    for c in futures[future]
                ]
            for row in rows:
                _write_cell(cells_dir, row)
            ran += len(rows)
            bar.update(rows)
            raise_pending()  # a Ctrl-C or SIGTERM swallowed in a clean-up callback
    finally:
        for future in futures:
            future.cancel()
    return ran
