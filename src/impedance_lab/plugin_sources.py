"""Where plug-in classes come from besides entry points: a ``./file.py:Class`` or
``package.module:Class`` import path named in a config, and a bare checkout's pyproject.toml."""

from __future__ import annotations

import importlib
import importlib.util
import re
import sys
from pathlib import Path
from typing import Any

from .exceptions import ConfigError, Terminated

__all__ = ["import_by_path", "one_line", "source_tree_entry_points"]


def one_line(exc: BaseException) -> str:
    """``Type: message``, its first line, at most 300 characters."""
    text = f"{type(exc).__name__}: {exc}".strip()
    return text.splitlines()[0][:300] if text else type(exc).__name__


def _load(module_name: str) -> tuple[Any, str]:
    """The module a path names, and the name it was put in ``sys.modules`` under ("" for an
    import path: imported as usual)."""
    if not module_name.endswith(".py"):
        return importlib.import_module(module_name), ""
    file = Path(module_name)
    if not file.is_file():
        raise FileNotFoundError(f"no file {file}")
    mod_name = "impedance_lab_plugin_" + re.sub(r"\W", "_", str(file.resolve()))
    spec = importlib.util.spec_from_file_location(mod_name, file)
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    sys.modules[mod_name] = module
    try:
        spec.loader.exec_module(module)
    except BaseException:
        sys.modules.pop(mod_name, None)
        raise
    return module, mod_name


def import_by_path(path: str, concept: str, key: str) -> Any:
    """The class ``path`` (``module:Class`` or ``./file.py:Class``) names.

    Raises:
        ConfigError: Under ``key``: the module does not import, calls ``sys.exit`` while it
            imports, or has no such class.
    """
    module_name, _, attr = path.rpartition(":")
    mod_name = ""
    try:
        module, mod_name = _load(module_name)
        return getattr(module, attr)
    except Terminated:
        raise  # the CLI's own exit on SIGTERM while the module imported: not the module's
    except SystemExit as exc:  # would end the program with its code: refused instead
        raise ConfigError(
            [
                (
                    key,
                    f"cannot import {concept} {path!r}: it called sys.exit({exc.code!r}) while "
                    "being imported (a plug-in module may only define things)",
                )
            ]
        ) from None
    except Exception as exc:
        sys.modules.pop(mod_name, None)
        raise ConfigError([(key, f"cannot import {concept} {path!r}: {one_line(exc)}")]) from None


def source_tree_entry_points(group: str) -> list[tuple[str, str, str]]:
    """Entry points of this group from pyproject.toml, when running from a checkout that was
    never installed (so the built-ins are still found the way pip would find them)."""
    pyproject = Path(__file__).resolve().parents[2] / "pyproject.toml"
    if not pyproject.is_file():
        return []
    try:
        import tomllib
    except ImportError:  # Python 3.10
        return []
    table = tomllib.loads(pyproject.read_text()).get("project", {}).get("entry-points", {})
    return [(k, v, "impedance_lab (source tree)") for k, v in table.get(group, {}).items()]
