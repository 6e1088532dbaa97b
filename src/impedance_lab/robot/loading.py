"""Finding URDF files: plain paths, strings, and example-robot-data's stock robots.

example-robot-data 6 ships only the model files (no Python loader) under its installed share
folder; :func:`stock_robot_urdf` finds them and :func:`package_dirs_for` gives the folders that
``package://`` mesh paths resolve against.
"""

from __future__ import annotations

import contextlib
import os
import sys
import tempfile
from collections.abc import Iterator
from functools import lru_cache
from pathlib import Path

from ..exceptions import RobotNotFound, URDFError

__all__ = [
    "captured_stderr",
    "example_robot_data_root",
    "package_dirs_for",
    "resolve_package_uri",
    "stock_robot_names",
    "stock_robot_urdf",
]


@contextlib.contextmanager
def captured_stderr() -> Iterator[list[str]]:
    """Catch what native code (Pinocchio's C++ URDF parser) writes to file descriptor 2.

    Yields a list that holds the captured lines once the block ends; nothing reaches the
    terminal, so a refused URDF is still one line. Python's own ``sys.stderr`` is flushed
    first (while the block runs, what it writes to descriptor 2 is captured too).
    """
    lines: list[str] = []
    fd = 2  # C++'s std::cerr: descriptor 2, whatever Python's sys.stderr is now
    try:
        sys.stderr.flush()
        saved = os.dup(fd)
    except (OSError, ValueError):  # no descriptor 2 at all: nothing to capture
        yield lines
        return
    with tempfile.TemporaryFile(mode="w+b") as sink:
        os.dup2(sink.fileno(), fd)
        try:
            yield lines
        finally:
            os.dup2(saved, fd)
            os.close(saved)
            sink.seek(0)
            lines.extend(sink.read().decode("utf-8", "replace").splitlines())


@lru_cache(maxsize=1)
def example_robot_data_root() -> Path | None:
    """The installed ``share/example-robot-data`` folder, or None when the package is absent."""
    candidates: list[Path] = []
    for entry in sys.path:
        if not entry:
            continue
        candidates.append(Path(entry) / "cmeel.prefix" / "share" / "example-robot-data")
    candidates.append(Path(sys.prefix) / "share" / "example-robot-data")
    for path in candidates:
        if (path / "robots").is_dir():
            return path
    return None


@lru_cache(maxsize=1)
def _stock_index() -> dict[str, Path]:
    root = example_robot_data_root()
    if root is None:
        return {}
    index: dict[str, Path] = {}
    for urdf in sorted((root / "robots").glob("*/urdf/*.urdf")):
        index.setdefault(urdf.stem, urdf)
    for urdf in sorted((root / "robots").glob("*/robots/*.urdf")):
        index.setdefault(urdf.stem, urdf)
    # Friendly aliases for the most used arms.
    aliases = {"ur5": "ur5_robot", "ur3": "ur3_robot", "ur10": "ur10_robot", "panda": "panda"}
    for alias, stem in aliases.items():
        if stem in index and alias not in index:
            index[alias] = index[stem]
    return index


def stock_robot_names() -> list[str]:
    """Every URDF stem (and alias such as ``ur5``) that example-robot-data ships."""
    return sorted(_stock_index())


def stock_robot_urdf(name: str) -> Path:
    """Path of the stock robot ``name`` of example-robot-data.

    Raises:
        RobotNotFound: ``name`` is unknown; the error lists the names that exist.
    """
    index = _stock_index()
    if name not in index:
        if not index:
            raise RobotNotFound(name, ["(example-robot-data is not installed)"])
        raise RobotNotFound(name, sorted(index))
    return index[name]


def package_dirs_for(urdf_path: Path) -> list[str]:
    """Folders against which ``package://NAME/...`` URIs of ``urdf_path`` are resolved.

    A ``package://NAME/rest`` URI maps to ``DIR/NAME/rest`` for the first ``DIR`` that holds it:
    the two folders above the URDF's own (so ``robots/ur_description/urdf/x.urdf`` finds
    ``robots/ur_description``) and example-robot-data's folders. No folder higher up is
    searched (see :func:`~impedance_lab.robot.inspection.check_mesh_paths`).
    """
    dirs: list[str] = []
    for parent in list(urdf_path.resolve().parents)[1:3]:
        dirs.append(str(parent))
    root = example_robot_data_root()
    if root is not None:
        # URIs are package://example-robot-data/robots/<robot>/... or package://<robot>/...
        dirs.extend([str(root.parent), str(root / "robots"), str(root)])
    return dirs


def resolve_package_uri(uri: str, package_dirs: list[str]) -> Path:
    """Turn a ``package://`` or ``file://`` URI (or a plain path) into a file path.

    Raises:
        URDFError: No package folder holds the file.
    """
    if uri.startswith("file://"):
        return Path(uri[len("file://") :])
    if not uri.startswith("package://"):
        return Path(uri)
    rel = uri[len("package://") :]
    for d in package_dirs:
        candidate = Path(d) / rel
        if candidate.exists():
            return candidate
    raise URDFError(uri, f"mesh not found under any of {package_dirs}")
