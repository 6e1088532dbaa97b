"""Writes ``_generated/config.md`` (and the controllers' key tables, ``controller_keys.inc``)
from the schema and the plug-in registries at each build, and the reproduction page's list of
reconstruction choices (``reconstruction_choices.inc``) and the experiment page's view of it
(``experiment_choices.inc``) from its table in the package. (The reconstruction study's own
numbers are in ``docs/_study/``, written by the study's driver and committed.)

The page is never edited by hand and never committed (it is regenerated before Sphinx reads
the sources), so the configuration reference cannot drift from the code.
"""

from __future__ import annotations

from pathlib import Path


def _put(out: Path, text: str) -> None:
    out.parent.mkdir(exist_ok=True)
    if not out.is_file() or out.read_text(encoding="utf-8") != text:
        out.write_text(text, encoding="utf-8")  # unchanged text keeps Sphinx's cache valid


def _write(app) -> None:
    from impedance_lab.reference import config_reference_markdown, plugin_kinds_markdown

    generated = Path(app.srcdir) / "_generated"
    _put(generated / "config.md", config_reference_markdown())
    # Included by controllers.md (not a page of its own: .inc is not a source suffix).
    _put(generated / "controller_keys.inc", plugin_kinds_markdown("controller", level=3))
    from impedance_lab.studies.reconstruction_choices import experiment_markdown
    from impedance_lab.studies.reconstruction_choices import markdown as choices_markdown

    # Included by reproduction.md and experiment.md: studies/reconstruction_choices.py, the
    # one list, in two views.
    _put(generated / "reconstruction_choices.inc", choices_markdown())
    _put(generated / "experiment_choices.inc", experiment_markdown())
    import json

    from impedance_lab.studies.tuned_comparison_driver import RESULTS
    from impedance_lab.studies.tuned_comparison_driver import markdown as tuned_markdown
    from impedance_lab.tune.bandwidth import table_markdown

    # Included by studies.md: the tuned comparison's tables and verdicts, from its shipped
    # results (studies/results/tuned_comparison.json), and by tuning.md: the transforms.
    _put(generated / "tuned_comparison.inc", tuned_markdown(json.loads(RESULTS.read_text())))
    _put(generated / "bandwidth_transforms.inc", table_markdown())


def setup(app):
    # Before sphinx-gallery's own builder-inited handler (priority 500) runs the examples: the
    # reference is the package's registries, not what the examples load into this process.
    app.connect("builder-inited", _write, priority=100)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
