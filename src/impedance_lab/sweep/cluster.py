"""The Dask cluster a sweep or a tune runs on: an embedded LocalCluster, or an existing
scheduler whose address is checked (and probed) before anything is written.

* **Local.** ``dask.distributed.LocalCluster``: ``workers`` worker processes (default one per
  core), one Dask thread each, bound to 127.0.0.1, no dashboard; its processes are ended by
  their ids when the sweep ends. Each task runs its compiled loops on the C++ threads of
  :func:`task_threads` (the cores given to each worker process).
* **Existing.** ``scheduler="tcp://host:8786"`` (or ``DASK_SCHEDULER_ADDRESS``): its workers
  need only this package installed.
"""

from __future__ import annotations

import contextlib
import logging
import os
import re
import signal
import socket
import threading
import time

from ..exceptions import SchedulerError
from .guard import _scheduler_address, require_main_guard

__all__ = ["CONNECT_TIMEOUT", "SCHEMES", "check_address", "task_threads"]

#: Default seconds to wait for a scheduler to answer [s].
CONNECT_TIMEOUT = 20.0
#: Schemes a scheduler address may have.
SCHEMES = ("tcp", "tls", "ws", "wss", "ucx")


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


def _local_cluster(n: int):
    """A LocalCluster of ``n`` single-threaded worker processes on 127.0.0.1, started with
    SIGINT ignored (see :func:`_sigint_ignored`)."""
    from dask.distributed import LocalCluster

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
    return cluster


@contextlib.contextmanager
def _client(workers: int | None, scheduler: str | None, timeout: float = CONNECT_TIMEOUT):
    """A Dask client: on ``scheduler`` if given (else ``DASK_SCHEDULER_ADDRESS``), else on a
    LocalCluster it ends afterwards.

    Raises:
        SchedulerError: A malformed address, or one that does not answer as a Dask scheduler
            within ``timeout`` seconds.
    """
    from dask.distributed import Client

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
    cluster = _local_cluster(workers or os.cpu_count() or 1)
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


def task_threads(workers: int | None, scheduler: str | None, n_workers: int) -> int:
    """C++ threads a task's compiled loops run on: on a local cluster the machine's cores
    shared among its ``n_workers`` worker processes (``--workers 1`` on 2 cores: one process,
    two threads); on an existing scheduler one (each Dask thread of a worker is a core)."""
    if _scheduler_address(scheduler) is not None:
        return 1
    cores = os.cpu_count() or 1
    return max(1, cores // max(workers or n_workers, 1))
