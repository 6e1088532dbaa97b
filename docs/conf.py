"""Sphinx configuration of the impedance_lab documentation.

Build (warnings are errors; no network is needed: intersphinx is off):

    python -m sphinx -W --keep-going docs docs/_build/html
"""

from __future__ import annotations

import os
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE / "_ext"))

import impedance_lab  # noqa: E402

# Dask's INFO lines (scheduler, nanny, worker start and stop) stay out of the build's console:
# the gallery's sweep runs on a local cluster, whose processes read this at import.
os.environ.setdefault("DASK_LOGGING__DISTRIBUTED", "warning")

project = "impedance_lab"
author = "impedance_lab contributors"
copyright = "impedance_lab contributors, BSD-3-Clause"
version = release = impedance_lab.__version__

extensions = [
    "myst_parser",
    "sphinx.ext.autodoc",
    "sphinx.ext.napoleon",
    "sphinx_gallery.gen_gallery",
    "config_reference",  # docs/_ext: writes _generated/config.md from the schema and registries
]

source_suffix = {".rst": "restructuredtext", ".md": "markdown"}
exclude_patterns = ["_build", "sg_execution_times.rst", "auto_examples/*.ipynb"]
root_doc = "index"

# Offline: no intersphinx, no remote images, no math renderer fetched from a CDN.
myst_enable_extensions = ["colon_fence", "deflist"]
myst_heading_anchors = 3

autodoc_member_order = "bysource"
autodoc_typehints = "description"
autodoc_default_options = {"members": True, "show-inheritance": True}
autodoc_mock_imports = ["meshcat"]
napoleon_google_docstring = True
napoleon_numpy_docstring = False
napoleon_use_rtype = False
# "Attributes:" as :ivar: fields, so a NamedTuple's fields are not described twice.
napoleon_use_ivar = True


def _absolute_values(app, what, name, obj, options, lines) -> None:
    """The docstrings write |x| for an absolute value or norm, never a reST substitution:
    escape the bars (tables, lines starting with | or +, are left alone)."""
    for i, line in enumerate(lines):
        if "|" in line and not line.lstrip().startswith(("|", "+")):
            lines[i] = line.replace("|", "\\|")


def setup(app) -> None:
    import figure_scraper

    app.connect("autodoc-process-docstring", _absolute_values)
    app.connect("source-read", figure_scraper.relative_outputs)


html_theme = "furo"
html_title = f"impedance_lab {release}"
html_static_path = ["_static"]
html_css_files = ["reference.css"]  # the config reference's key blocks
html_show_sourcelink = False

sphinx_gallery_conf = {
    "examples_dirs": "../examples",
    "gallery_dirs": "auto_examples",
    # Every script runs at build time (small runs: the build is part of CI). The docs test
    # narrows it with IMPEDANCE_LAB_DOCS_EXAMPLES (a regex of file paths) to stay bounded.
    "filename_pattern": os.environ.get("IMPEDANCE_LAB_DOCS_EXAMPLES", r".*\.py$"),
    "ignore_pattern": r"__init__\.py",
    # The project's figures come from matplotlib's object API (no pyplot): collect them
    # from each example's variables (docs/_ext/figure_scraper.py).
    "image_scrapers": ("figure_scraper.scrape_figures",),
    # Each example gets a fresh output folder outside the source tree: ``--out DIR``.
    "reset_argv": "figure_scraper.example_argv",
    "download_all_examples": False,
    "remove_config_comments": True,
    "within_subsection_order": "FileNameSortKey",
    "plot_gallery": "True",
    "show_memory": False,
    "line_numbers": False,
    "min_reported_time": 10**9,
    "show_signature": False,
}

suppress_warnings = ["config.cache"]
