"""What a process keeps of its config files between runs: each merged config (what
:func:`~impedance_lab.config.loading.load_raw` returns) with every file-system answer it was
made from, and each parsed ``--set`` item.

A sweep, a tune or a loop of ``run_config`` merges the same config over and over: three files
read, their paths resolved, a URDF looked for beside each. :func:`merged_config` merges each
once per path, working folder and plug-in registries' version, and on every later call asks
the file system the same questions again (:data:`_ASK`: a few ``stat`` calls), serving the
kept mapping only when every answer is the one it was made from. So an edited file (its
size or modification time), a URDF put beside a config where a shipped one was used, or an
``extends`` that now names another file, is merged again.
"""

from __future__ import annotations

import os
from collections.abc import Callable
from contextvars import ContextVar
from pathlib import Path
from typing import Any

from ..exceptions import ConfigError

__all__ = ["merged_config", "not_kept", "parsed_override", "probe", "tree_copy"]


def tree_copy(node: Any) -> Any:
    """A copy of a parsed YAML tree (dicts, lists and immutable scalars): ``deepcopy`` without
    its memo, several times faster on configs."""
    if isinstance(node, dict):
        return {k: tree_copy(v) for k, v in node.items()}
    if isinstance(node, list):
        return [tree_copy(v) for v in node]
    return node


#: Parsed ``--set`` items of this process (a pure function of the text): a sweep, a tune or a
#: loop of ``run_config`` parses the same few items over and over. Each use gets its own copy.
_OVERRIDES: dict[str, tuple[list[str], Any]] = {}
_OVERRIDES_LIMIT = 4096


def parsed_override(item: str, parse: Callable[[str], tuple[list[str], Any]]):
    """``parse(item)`` (a ``--set`` item's dotted key and value), parsed once per item."""
    found = _OVERRIDES.get(item) if isinstance(item, str) else None
    if found is None:
        found = parse(item)
        if len(_OVERRIDES) >= _OVERRIDES_LIMIT:
            _OVERRIDES.clear()
        _OVERRIDES[item] = found
    return list(found[0]), tree_copy(found[1])


#: Merged configs of this process (what :func:`~impedance_lab.config.loading.load_raw` returns), by the path asked for, the
#: working folder and the plug-in registries' version, each with every file-system answer it
#: was made from (:func:`probe`: each file's resolved path, size and modification time, every
#: ``extends`` and URDF looked for). A hit whose answers all still hold gets its own copy; a
#: config with a ``./x.py:Class`` kind is never kept (the class is the file's).
_MERGED: dict[tuple, tuple[dict, dict]] = {}
_MERGED_LIMIT = 256
#: The answers of the :func:`~impedance_lab.config.loading.load_raw` being made in this context (None: none is).
_PROBES: ContextVar[dict | None] = ContextVar("impedance_lab_config_probes", default=None)
_NOT_KEPT = ("not kept", "")


def _stat_of(path: str) -> tuple[int, int] | None:
    try:
        st = os.stat(path)
    except OSError:
        return None
    return st.st_size, st.st_mtime_ns


def _shipped_urdf_of(name: str) -> str | None:
    from ..resources import shipped_urdf

    found = shipped_urdf(name)
    return None if found is None else str(found)


def _shipped_config_of(name: str) -> str | None:
    from ..resources import resolve_config

    try:
        return str(resolve_config(name))
    except ConfigError:
        return None


#: The file-system questions a merged config depends on, by name.
_ASK: dict[str, Callable[[str], Any]] = {
    "resolve": os.path.realpath,  # Path.resolve's answer
    "stat": _stat_of,
    "exists": os.path.exists,
    "is_file": os.path.isfile,
    "shipped urdf": _shipped_urdf_of,
    "shipped config": _shipped_config_of,
}


def probe(question: str, arg: str) -> Any:
    """``_ASK[question](arg)``, noted for the :func:`~impedance_lab.config.loading.load_raw` being made."""
    answer = _ASK[question](arg)
    probes = _PROBES.get()
    if probes is not None:
        probes[(question, arg)] = answer
    return answer


def not_kept() -> None:
    """The :func:`~impedance_lab.config.loading.load_raw` being made depends on more than its probes: do not keep it."""
    probes = _PROBES.get()
    if probes is not None:
        probes[_NOT_KEPT] = True


def merged_config(path: str | Path) -> dict:
    """:func:`~impedance_lab.config.loading.load_raw`'s mapping, shared with the process's memo: never change it (pass it
    to :func:`~impedance_lab.config.loading.apply_overrides`, which copies it)."""
    from ..plugins import schema_version
    from .loading import _load_raw

    key = (str(path), os.getcwd(), schema_version())
    found = _MERGED.get(key)
    if found is not None and all(_ASK[q](a) == answer for (q, a), answer in found[1].items()):
        return found[0]
    probes: dict = {}
    token = _PROBES.set(probes)
    try:
        data = _load_raw(path)
    finally:
        _PROBES.reset(token)
    if _NOT_KEPT not in probes:
        if len(_MERGED) >= _MERGED_LIMIT:
            _MERGED.clear()
        _MERGED[key] = (data, probes)
    return data
