"""The size rule of the package (issue 29): no module over 400 lines, no function over 60.

Measured by :mod:`tests.structure` (``python -m tests.structure`` prints the same report).
Tables of data are exempt (none is needed today). A module or function that a branch is still
splitting may be listed as in progress, naming its owner; an entry that already fits the rule
fails, so the lists only shrink (both are empty now).
"""

from __future__ import annotations

from tests.structure import (
    FUNCTION_LIMIT,
    MODULE_LIMIT,
    functions,
    module_lines,
    modules,
    relative,
)

#: Tables of data (a module or a function that is mostly a literal table), exempt for good.
DATA_TABLES: set[str] = set()

#: Modules still over 400 lines while a branch splits them (none: issue 29's rule holds).
LARGE_MODULES_IN_PROGRESS: set[str] = set()

#: Functions still over 60 lines while a branch splits them (none: issue 29's rule holds).
LONG_FUNCTIONS_IN_PROGRESS: set[str] = set()


def test_no_module_is_over_the_line_limit():
    """Every module of src/impedance_lab has at most 400 lines, except the listed ones, and
    each listed module is still over (a stale entry fails)."""
    sizes = {relative(p): module_lines(p) for p in modules()}
    allowed = DATA_TABLES | LARGE_MODULES_IN_PROGRESS
    over = {m: n for m, n in sizes.items() if n > MODULE_LIMIT and m not in allowed}
    assert not over, f"modules over {MODULE_LIMIT} lines: {over}"
    stale = sorted(m for m in LARGE_MODULES_IN_PROGRESS if sizes.get(m, 0) <= MODULE_LIMIT)
    assert not stale, f"these fit now, remove them from LARGE_MODULES_IN_PROGRESS: {stale}"


def test_no_function_is_over_the_line_limit():
    """Every function and method of src/impedance_lab spans at most 60 lines (decorators and
    docstring included), except the listed ones, and each listed one is still over."""
    lengths = {f"{f.module}:{f.name}": f.lines for p in modules() for f in functions(p)}
    allowed = DATA_TABLES | LONG_FUNCTIONS_IN_PROGRESS
    over = {f: n for f, n in lengths.items() if n > FUNCTION_LIMIT and f not in allowed}
    assert not over, f"functions over {FUNCTION_LIMIT} lines: {over}"
    stale = sorted(f for f in LONG_FUNCTIONS_IN_PROGRESS if lengths.get(f, 0) <= FUNCTION_LIMIT)
    assert not stale, f"these fit now, remove them from LONG_FUNCTIONS_IN_PROGRESS: {stale}"


def test_the_measure_counts_what_wc_counts():
    """The module measure is the file's line count (``wc -l`` on a file ending in a newline)
    and a function's length runs from its first decorator to its last line."""
    path = next(p for p in modules() if relative(p) == "cli_report.py")
    text = path.read_text(encoding="utf-8")
    assert module_lines(path) == text.count("\n")
    lines = text.splitlines()
    for f in functions(path):
        name = f.name.rsplit(".", 1)[-1]
        start = next(i for i, line in enumerate(lines) if line.startswith(f"def {name}("))
        assert lines[start + f.lines - 1].strip(), f  # its last line is code, not blank
        tail = lines[start + f.lines :]
        assert not tail or not tail[0].startswith((" ", "\t")), f  # and the body ends there
