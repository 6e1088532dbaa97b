"""The package's structure, measured from its source: module sizes, long functions, the import
graph between top-level parts and its cycles.

Run ``python -m tests.structure`` from the checkout for a report (``--graph`` adds the part-level
import edges as a Mermaid ``flowchart``). ``tests/test_structure.py`` holds the size rule
(modules ≤ 400 lines, functions ≤ 60 lines) against the same measurements.
"""

from __future__ import annotations

import ast
import sys
from dataclasses import dataclass
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
PACKAGE = ROOT / "src" / "impedance_lab"
MODULE_LIMIT = 400
FUNCTION_LIMIT = 60


@dataclass(frozen=True)
class Function:
    """One function or method: its module (relative to the package), dotted name and length in lines."""

    module: str
    name: str
    lines: int


def modules() -> list[Path]:
    """Every Python module of the package (the generated stubs are not modules)."""
    return sorted(p for p in PACKAGE.rglob("*.py") if "_core" not in p.parts)


def relative(path: Path) -> str:
    """A module's path inside the package, e.g. ``config/build.py``."""
    return path.relative_to(PACKAGE).as_posix()


def module_lines(path: Path) -> int:
    """A module's length in lines, as ``wc -l`` counts them."""
    return len(path.read_text(encoding="utf-8").splitlines())


def functions(path: Path) -> list[Function]:
    """Every function and method of a module, nested ones too, with its length (decorators included)."""
    tree = ast.parse(path.read_text(encoding="utf-8"))
    found: list[Function] = []

    def visit(node: ast.AST, prefix: str) -> None:
        for child in ast.iter_child_nodes(node):
            if isinstance(child, (ast.FunctionDef, ast.AsyncFunctionDef)):
                start = min([child.lineno, *(d.lineno for d in child.decorator_list)])
                end = child.end_lineno or child.lineno
                found.append(Function(relative(path), prefix + child.name, end - start + 1))
                visit(child, prefix + child.name + ".")
            elif isinstance(child, ast.ClassDef):
                visit(child, prefix + child.name + ".")

    visit(tree, "")
    return found


def imports(path: Path) -> set[str]:
    """The package's modules that a module imports (at top level or inside functions), dotted."""
    tree = ast.parse(path.read_text(encoding="utf-8"))
    name = "impedance_lab." + relative(path)[:-3].replace("/", ".")
    package = (
        name.removesuffix(".__init__") if path.name == "__init__.py" else name.rsplit(".", 1)[0]
    )
    out: set[str] = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            out.update(a.name for a in node.names if a.name.startswith("impedance_lab"))
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")
                base = base[: len(base) - node.level + 1]
                target = ".".join(base + ([node.module] if node.module else []))
            else:
                target = node.module or ""
            if target.startswith("impedance_lab"):
                out.add(target)
    return out


def part_graph() -> dict[str, set[str]]:
    """Top-level part → the parts it imports (``config``, ``robot``, ``cli`` ...)."""
    graph: dict[str, set[str]] = {}
    for path in modules():
        rel = relative(path)
        src = rel.split("/")[0].removesuffix(".py")
        for target in imports(path):
            bits = target.split(".")
            dst = bits[1] if len(bits) > 1 else "__init__"
            if dst != src:
                graph.setdefault(src, set()).add(dst)
    return graph


def report() -> str:
    """Modules over the limit, functions over the limit, longest first."""
    lines = [f"modules over {MODULE_LIMIT} lines:"]
    sizes = sorted(((module_lines(p), relative(p)) for p in modules()), reverse=True)
    lines += [f"  {n:5d}  {m}" for n, m in sizes if n > MODULE_LIMIT] or ["  none"]
    lines.append(f"functions over {FUNCTION_LIMIT} lines:")
    long = sorted(
        (f for p in modules() for f in functions(p) if f.lines > FUNCTION_LIMIT),
        key=lambda f: -f.lines,
    )
    lines += [f"  {f.lines:5d}  {f.module}:{f.name}" for f in long] or ["  none"]
    return "\n".join(lines)


def mermaid() -> str:
    """The part-level import graph as a Mermaid flowchart (A --> B: A imports B)."""
    rows = ["flowchart TD"]
    for src, dsts in sorted(part_graph().items()):
        rows += [f"  {src} --> {dst}" for dst in sorted(dsts)]
    return "\n".join(rows)


if __name__ == "__main__":
    print(report())
    if "--graph" in sys.argv[1:]:
        print(mermaid())
