"""A picture of an exported replay page: headless Chromium's screenshot of the HTML file.

Used by the documentation's gallery (a still of the 3-D replay on the example's page); it
needs a Chromium browser (Debian's package ``chromium``) and no display.
"""

from __future__ import annotations

import contextlib
import os
import shutil
import signal
import subprocess
import tempfile
from pathlib import Path

from ..exceptions import ViewerError

__all__ = ["chromium", "screenshot_html"]


#: Headless Chromium, WebGL on SwiftShader, nothing fetched or synced.
_FLAGS = (
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--use-angle=swiftshader",
    "--enable-unsafe-swiftshader",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--no-first-run",
)


def chromium() -> str | None:
    """The Chromium executable on PATH, or None."""
    return shutil.which("chromium") or shutil.which("chromium-browser")


def screenshot_html(
    html_path: str | Path,
    png_path: str | Path,
    size: tuple[int, int] = (900, 700),
    wait_ms: int = 2000,
    timeout: float = 90.0,
    attempts: int = 3,
) -> Path:
    """Render ``html_path`` in headless Chromium (WebGL on SwiftShader) and save a PNG.

    Args:
        html_path: A page, e.g. one written by :func:`impedance_lab.viz.export_html`.
        png_path: The PNG to write.
        size: Window width and height [px].
        wait_ms: Virtual time [ms] the page runs before the picture is taken.
        timeout: Wall time [s] allowed to the browser, per attempt.
        attempts: How many times to start it before giving up.

    Raises:
        ViewerError: No Chromium on PATH, or it wrote no picture in any attempt.
    """
    browser = chromium()
    if browser is None:
        raise ViewerError("headless Chromium is not installed (Debian package 'chromium')")
    png_path = Path(png_path)
    for _ in range(attempts):  # a headless Chromium now and then never finishes: try again
        with tempfile.TemporaryDirectory(prefix="impedance-lab-chromium-") as profile:
            cmd = [
                browser,
                *_FLAGS,
                f"--user-data-dir={profile}",
                f"--window-size={size[0]},{size[1]}",
                f"--virtual-time-budget={wait_ms}",
                f"--screenshot={png_path}",
                Path(html_path).resolve().as_uri(),
            ]
            proc = subprocess.Popen(
                cmd,
                stdout=subprocess.DEVNULL,
                stderr=subprocess.DEVNULL,
                stdin=subprocess.DEVNULL,
                start_new_session=True,  # its own process group: ended whole, by its id
                # The browser's own libraries, not those a virtual environment put first.
                env={k: v for k, v in os.environ.items() if k != "LD_LIBRARY_PATH"},
            )
            try:
                proc.wait(timeout=timeout)
            except subprocess.TimeoutExpired:
                with contextlib.suppress(ProcessLookupError):
                    os.killpg(proc.pid, signal.SIGKILL)
                proc.wait()
        if png_path.is_file():
            return png_path
    raise ViewerError(f"Chromium wrote no screenshot ({attempts} tries of {timeout:g} s)")
