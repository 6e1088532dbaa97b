"""Writes ``_generated/config.md`` from the schema and the plug-in registries at each build.

The page is never edited by hand and never committed (it is regenerated before Sphinx reads
the sources), so the configuration reference cannot drift from the code.
"""

from __future__ import annotations

from pathlib import Path


def _write(app) -> None:
    from impedance_lab.reference import config_reference_markdown

    out = Path(app.srcdir) / "_generated" / "config.md"
    out.parent.mkdir(exist_ok=True)
    text = config_reference_markdown()
    if not out.is_file() or out.read_text(encoding="utf-8") != text:
        out.write_text(text, encoding="utf-8")  # unchanged text keeps Sphinx's cache valid


def setup(app):
    app.connect("builder-inited", _write)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
