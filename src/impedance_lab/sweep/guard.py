"""Refusing a local cluster started from the top level of an unguarded script.

Dask starts its worker processes with multiprocessing's ``spawn`` method, which imports the
main script again in each worker: :func:`require_main_guard` detects, before anything starts,
a call that this import would repeat.
"""

from __future__ import annotations

import os
import sys
import types
from pathlib import Path
from typing import Any

__all__ = ["require_main_guard", "unguarded"]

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


def _script_frame(main: types.ModuleType) -> types.FrameType | None:
    """The frame of the main script's top level on the call stack (None: not called from
    there)."""
    frame: types.FrameType | None = sys._getframe(2)
    while frame is not None and not (
        frame.f_globals is vars(main) and frame.f_code.co_name == "<module>"
    ):
        frame = frame.f_back
    return frame


def _scheduler_address(scheduler: str | None) -> tuple[str, str] | None:
    """The scheduler address in force and where it came from, or None (a local cluster)."""
    if scheduler is not None:
        return scheduler, "--scheduler"
    env = os.environ.get("DASK_SCHEDULER_ADDRESS")
    if env is not None and env.strip():
        return env, "DASK_SCHEDULER_ADDRESS"
    return None


def require_main_guard(caller: str, scheduler: str | None = None) -> None:
    """Refuse, before anything starts or is written, a local cluster started from the top
    level of a script that lacks ``if __name__ == "__main__":``.

    Dask starts its worker processes with multiprocessing's ``spawn`` method, and a spawned
    process imports the main script again (as ``__mp_main__``): unguarded, that import calls
    ``caller`` once more in every worker, which fails ("Nanny failed to start"). Detected from
    the call stack and the script's source: one line on stderr saying what to add, exit code
    2. An existing scheduler (``scheduler`` or ``DASK_SCHEDULER_ADDRESS``), the ``fork`` start
    method, an interactive session, ``-c`` or ``python -m pkg`` start no such import.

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
    frame = _script_frame(main)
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
