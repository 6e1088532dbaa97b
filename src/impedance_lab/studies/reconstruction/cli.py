"""``python -m impedance_lab.studies.reconstruction --out DIR``: run, tabulate, plot, write."""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence
from pathlib import Path

from .criterion import CROSS, Explanation

__all__ = ["DOC_FILES", "docs_includes", "main"]

#: The docs' includes that ``--docs DIR`` writes, by name.
DOC_FILES = (
    "reconstruction_criterion.inc",
    "reconstruction_size.inc",
    "reconstruction_table.inc",
    "reconstruction_verdict.inc",
    "reconstruction_force_fit.inc",
)


def _parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(
        prog="python -m impedance_lab.studies.reconstruction",
        description="The reconstruction study: run its sweeps, tabulate, plot, write the docs.",
    )
    ap.add_argument("--out", required=True, help="folder of the studies (resumed if present)")
    ap.add_argument("--workers", type=int, default=None, help="Dask workers (default: cores)")
    ap.add_argument("--figure", default=None, help="PNG path (default OUT/reconstruction.png)")
    ap.add_argument(
        "--force", action="store_true", help="overwrite the figure (else a free name beside it)"
    )
    ap.add_argument("--all", action="store_true", help="tabulate every explanation")
    ap.add_argument(
        "--docs", default=None, help="rewrite the docs' reconstruction_*.inc in this folder"
    )
    ap.add_argument("--no-progress", action="store_true")
    return ap


def _fits(rows: Sequence[Explanation]) -> list[tuple[str, dict]]:
    """Ours and, if a crossing passes, the passing one nearest Table 1's ratios."""
    from .tables import value_text
    from .text import fit_force, overrides_of

    fits = [("ours", fit_force())]
    defaults = rows[0]
    passing = [
        e for e in rows[1:] if not e.failures(defaults) and not e.parameter.endswith("reading")
    ]
    if passing:
        best = min(passing, key=lambda e: e.miss())
        name = f"`{best.parameter}` = {value_text(best)}".replace(CROSS, " × ")
        fits.append((name, fit_force(overrides_of(best))))
    return fits


def docs_includes(rows: Sequence[Explanation], fits: Sequence[tuple[str, dict]]) -> dict:
    """Name -> text of each of :data:`DOC_FILES`, from the conclusion rows and the fits."""
    from .tables import markdown_table
    from .text import criterion_markdown, force_fit_markdown, size_markdown, verdict_markdown

    texts = (
        criterion_markdown(),
        size_markdown(),
        markdown_table(rows, rows[0]),
        verdict_markdown(rows),
        force_fit_markdown(fits),
    )
    return dict(zip(DOC_FILES, texts, strict=True))


def main(argv: list[str] | None = None) -> int:
    """Run (resume) the study into ``--out``, print the conclusion, write the figure."""
    args = _parser().parse_args(argv)
    if args.docs and Path(args.docs).exists() and not Path(args.docs).is_dir():
        print(f"error: --docs {args.docs}: not a folder (expected the docs' _study folder)",
              file=sys.stderr)  # fmt: skip
        return 2
    from ...exceptions import ImpedanceLabError
    from ...outputs import write_text_atomic
    from .collect import collect, run_studies
    from .tables import conclusion, markdown_table

    try:
        rows = run_studies(args.out, workers=args.workers, progress=not args.no_progress)
    except ImpedanceLabError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    explanations = collect(rows)
    defaults = explanations[0]
    picked = conclusion(explanations)
    table = markdown_table(explanations if args.all else picked, defaults)
    write_text_atomic(Path(args.out) / "conclusion.md", table)
    write_text_atomic(Path(args.out) / "all.md", markdown_table(explanations, defaults))
    print(table, end="")
    if args.docs:
        for name, text in docs_includes(picked, _fits(picked)).items():
            write_text_atomic(Path(args.docs) / name, text)
    _figure(args, explanations)
    return 0


def _figure(args: argparse.Namespace, explanations: Sequence[Explanation]) -> None:
    from .figure import plot

    figure = Path(args.figure or Path(args.out) / "reconstruction.png")
    if not args.force:
        from ...sweep.plot import _free_name

        figure = _free_name(figure)
    figure = plot(explanations, figure)
    print(f"figure: {figure}", file=sys.stderr)
