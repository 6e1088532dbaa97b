"""sphinx-gallery hooks for the examples: figures from matplotlib's object API, and --out.

The examples write into a temporary folder (``--out``); the output they print names it
relative to that folder (``wrote replay_in_meshcat.html``), as if run with
``--out replay_in_meshcat``, so no page shows a path of the machine that built the docs.

The project draws with ``matplotlib.figure.Figure`` (no pyplot), so sphinx-gallery's own
matplotlib scraper (which asks pyplot for its figures) would find none. This scraper looks
through the example's variables after each code block for figures it has not shown yet.
"""

from __future__ import annotations

import atexit
import re
import shutil
import tempfile
import weakref
from pathlib import Path

_SHOWN: weakref.WeakSet = weakref.WeakSet()
_OUT_ROOT: Path | None = None


def _figures(namespace: dict) -> list:
    from matplotlib.figure import Figure

    found = []
    for value in list(namespace.values()):
        candidates = value if isinstance(value, (list, tuple)) else [value]
        for item in candidates:
            if isinstance(item, Figure) and item not in _SHOWN and item not in found:
                found.append(item)
    return found


def scrape_figures(block, block_vars, gallery_conf) -> str:
    """Save each new ``Figure`` among the example's variables; the reST that shows them."""
    from sphinx_gallery.scrapers import figure_rst

    paths = []
    image_paths = block_vars["image_path_iterator"]
    for fig in _figures(block_vars["example_globals"]):
        path = next(image_paths)
        fig.savefig(path, dpi=90)
        _SHOWN.add(fig)
        paths.append(path)
    return figure_rst(paths, gallery_conf["src_dir"]) if paths else ""


def example_argv(gallery_conf, script_vars) -> list[str]:
    """``--out DIR``: a fresh folder per example, in a temporary tree removed at exit."""
    global _OUT_ROOT
    if _OUT_ROOT is None:
        _OUT_ROOT = Path(tempfile.mkdtemp(prefix="impedance-lab-docs-"))
        atexit.register(shutil.rmtree, _OUT_ROOT, True)
    stem = Path(script_vars["src_file"]).stem
    return ["--out", str(_OUT_ROOT / stem)]


def relative_outputs(app, docname: str, source: list[str]) -> None:
    """``source-read``: the gallery pages' captured output with the temporary output folder
    (this build's, or an earlier one's when sphinx-gallery kept an unchanged example's page)
    removed from every path it printed."""
    if docname.startswith(app.config.sphinx_gallery_conf["gallery_dirs"]):
        source[0] = _TEMP_ROOT.sub(".", _TEMP_PREFIX.sub("", source[0]))


_TEMP_ROOT = re.compile(re.escape(tempfile.gettempdir()) + r"/impedance-lab-docs-[A-Za-z0-9_]+")
_TEMP_PREFIX = re.compile(_TEMP_ROOT.pattern + "/")
