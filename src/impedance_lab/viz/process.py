"""The meshcat server process a scene starts (:mod:`impedance_lab.viz.server`), bound to one
address, followed while it runs and ended by its process id."""

from __future__ import annotations

import atexit
import contextlib
import os
import signal
import subprocess
import sys
import tempfile
import threading
import time
from typing import Any

from ..exceptions import ViewerError

__all__ = ["ServerProcess", "start_server"]


def start_server(host: str = "127.0.0.1", timeout: float = 20.0):
    """Start a meshcat server bound to ``host``; returns (process, zmq_url, web_url).

    Args:
        host: The address the server binds (loopback by default).
        timeout: How long to wait for its URLs [s].

    Raises:
        ViewerError: The server did not start (its own message is included).
    """
    log = tempfile.TemporaryFile()
    proc = subprocess.Popen(
        [sys.executable, "-u", "-m", "impedance_lab.viz.server", "--host", host],
        stdout=subprocess.PIPE,
        stderr=log,
        stdin=subprocess.DEVNULL,
        start_new_session=True,
    )
    assert proc.stdout is not None
    urls: dict[str, str] = {}
    deadline = time.monotonic() + timeout
    while len(urls) < 2:
        line = proc.stdout.readline().decode("utf-8", "replace").strip()
        if "=" in line:
            key, _, value = line.partition("=")
            urls[key] = value
        if (not line and proc.poll() is not None) or time.monotonic() > deadline:
            with contextlib.suppress(ProcessLookupError):
                proc.kill()
            proc.wait()
            log.seek(0)
            detail = log.read().decode("utf-8", "replace").strip().splitlines()
            raise ViewerError(
                f"the meshcat server on {host} did not start"
                + (f": {detail[-1]}" if detail else "")
            )
    log.close()
    return proc, urls["zmq_url"], urls["web_url"]


class ServerProcess:
    """A meshcat server started on ``host`` for one scene: the browser pages connected to it,
    and :meth:`close`, which ends it by its process id (also at interpreter exit)."""

    vis: Any = None

    def _start_server(self, host: str) -> str:
        """Start the server; returns its ZMQ address."""
        self._server_proc: subprocess.Popen | None = None
        proc, zmq_url, _ = start_server(host)
        self._server_proc = proc
        self.clients = 0  # browser pages connected now
        self.ever_connected = threading.Event()
        threading.Thread(target=self._read_clients, args=(proc,), daemon=True).start()
        atexit.register(self.close)
        return zmq_url

    def _read_clients(self, proc: subprocess.Popen) -> None:
        """Follow the server's ``clients=N`` lines (a daemon thread; ends with the server)."""
        stream = proc.stdout
        if stream is None:
            return
        with contextlib.suppress(ValueError, OSError):
            for raw in iter(stream.readline, b""):
                key, _, value = raw.decode("utf-8", "replace").strip().partition("=")
                if key == "clients" and value.isdigit():
                    self.clients = int(value)
                    if self.clients:
                        self.ever_connected.set()

    def wait_for_client(self, timeout: float | None = None) -> bool:
        """Block until a browser page has connected (True), or ``timeout`` seconds passed."""
        return self.ever_connected.wait(timeout)

    def close(self) -> None:
        """End the meshcat server process this scene started (by its process id)."""
        proc = getattr(self, "_server_proc", None)
        self._server_proc = None
        if proc is None:
            return
        with contextlib.suppress(AttributeError, ValueError, TypeError):
            atexit.unregister(self.close)
        if proc.poll() is None:
            with contextlib.suppress(ProcessLookupError):
                os.kill(proc.pid, signal.SIGTERM)
            try:
                proc.wait(timeout=5)
            except subprocess.TimeoutExpired:
                with contextlib.suppress(ProcessLookupError):
                    os.kill(proc.pid, signal.SIGKILL)
                proc.wait(timeout=5)
        with contextlib.suppress(Exception):
            self.vis.window.zmq_socket.close(linger=0)
        if proc.stdout is not None:
            proc.stdout.close()

    @property
    def server_pid(self) -> int | None:
        """Process id of the meshcat server (None once closed)."""
        proc = getattr(self, "_server_proc", None)
        return proc.pid if proc is not None else None

    def __enter__(self):
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    def __del__(self) -> None:  # pragma: no cover - best effort
        with contextlib.suppress(Exception):
            self.close()
