"""What ``impedance-lab COMMAND --help`` says besides the options: a description, examples,
the exit codes and the docs pages of each subcommand (a table of data).
"""

from __future__ import annotations

import argparse

__all__: list[str] = []

#: The command's name, as its help and its messages print it.
PROG = "impedance-lab"

_INTERRUPTED = (130, "interrupted by Ctrl-C (143: by SIGTERM); half-written output removed")
_MISTAKE = (
    2,
    "a user mistake (YAML key or value, option, missing file): one line, nothing written",
)
_INTERNAL = (1, "an internal error: one line, a bug to report (IMPEDANCE_LAB_DEBUG=1 shows it)")
_PLUGIN = (4, "a user's plug-in raised or returned something wrong: one line and its frames")

#: What ``impedance-lab COMMAND --help`` says besides the options: a description, examples,
#: the exit codes and the docs pages (the sources, docs/*.md, which read well unbuilt).
_HELP: dict[str, tuple[str, list[str], list[tuple[int, str]], list[str]]] = {
    "run": (
        "Run one YAML experiment (a file, or a shipped config by name) and write its folder: "
        "config.yaml, trajectory.csv, metrics.json and plot.png.",
        [
            f"{PROG} run paper/iac_1ms",
            f"{PROG} run my.yaml --set controller.K1=[4000,4000] --out runs/k1",
        ],
        [
            (0, "the run finished"),
            _MISTAKE,
            (3, "the run diverged (its folder is still written, with the log up to then)"),
            _PLUGIN,
            _INTERNAL,
            _INTERRUPTED,
        ],
        ["docs/getting-started.md", "docs/configs.md"],
    ),
    "reproduce": (
        "Run the paper's six configs and write Table 1 (table1.md, table1.json) and Figure 4.",
        [f"{PROG} reproduce", f"{PROG} reproduce --out runs/paper"],
        [(0, "the table and the figure are written"), _MISTAKE, _INTERNAL, _INTERRUPTED],
        ["docs/reproduction.md"],
    ),
    "view": (
        "Replay a run folder in meshcat (a browser page; it plays once the page opens), or "
        "export it as one self-contained HTML file. A folder of runs (a reproduction's) lists "
        "them.",
        [
            f"{PROG} view runs/paper/iac_1ms",
            f"{PROG} view runs/paper/iac_1ms --html iac.html --at 1.2",
        ],
        [
            (0, "replayed, exported, or the runs of a folder listed"),
            _MISTAKE,
            _INTERNAL,
            _INTERRUPTED,
        ],
        ["docs/viewer.md"],
    ),
    "list": (
        "List every registered plug-in kind (controllers, profiles, sensor and fault models) "
        "with its keys, types, defaults and units.",
        [f"{PROG} list", f"{PROG} list controller"],
        [(0, "listed"), _MISTAKE, _INTERNAL],
        ["docs/plugins.md", "docs/controllers.md"],
    ),
    "configs": (
        "List the shipped configs (runnable by name from any folder), the fragments they "
        "extend, the studies and the tune files.",
        [f"{PROG} configs"],
        [(0, "listed"), (2, "an unknown option: one line"), _INTERNAL],
        ["docs/configs.md"],
    ),
    "sweep": (
        "Run a sweep file (or a shipped study) on Dask: one run per cell, results in "
        "results.parquet and results.csv; rerun into the same folder to resume.",
        [
            f"{PROG} sweep sample_rate_stability --workers 2",
            f"{PROG} sweep my_sweep.yaml --out runs/sweep --scheduler tcp://host:8786",
        ],
        [
            (0, "every cell ran (cells that diverged are rows with their status, listed)"),
            _MISTAKE,
            _INTERNAL,
            _INTERRUPTED,
        ],
        ["docs/studies.md"],
    ),
    "sweep-plot": (
        "Draw a sweep's metric as lines over one swept key, or a heatmap over two; writes a "
        "new PNG in the sweep folder.",
        [
            f"{PROG} sweep-plot runs/sweep --x simulation.dt --by config",
            f"{PROG} sweep-plot runs/sweep --x simulation.dt --y environment.stiffness.scale",
        ],
        [(0, "the PNG is written (its path printed)"), _MISTAKE, _INTERNAL],
        ["docs/studies.md"],
    ),
    "tune": (
        "Tune a config's gains with Optuna, its trials on Dask; writes best.yaml, trials.csv "
        "and the history plot; rerun into the same folder to resume.",
        [f"{PROG} tune tuned_comparison/dac --out runs/tune-dac --trials 20"],
        [(0, "the trials ran (the best one printed)"), _MISTAKE, _INTERNAL, _INTERRUPTED],
        ["docs/tuning.md"],
    ),
    "stability": (
        "Linearize the loop's one-period map at states along the run: the frozen-time "
        "eigenvalues and spectral radius rho(t), the dominant mode's frequency, damping and "
        "states, the finite-time growth rate; with --periods, the largest stable T_s. Writes "
        "stability.json, rho.png and spectrum.png and prints a short table.",
        [
            f"{PROG} stability paper/dac_4ms --out runs/why",
            f"{PROG} stability paper/iac_2ms --every 0.25 --periods 0.001,0.002,0.004 "
            "--out runs/edge",
        ],
        [(0, "analysed and written"), _MISTAKE, _PLUGIN, _INTERNAL, _INTERRUPTED],
        ["docs/stability.md"],
    ),
}


def _describe(parser: argparse.ArgumentParser, name: str) -> None:
    """Give a subcommand's ``--help`` its description, examples, exit codes and docs pages."""
    import textwrap

    description, examples, codes, docs = _HELP[name]
    parser.description = textwrap.fill(description, width=88)
    parser.formatter_class = argparse.RawDescriptionHelpFormatter
    lines = ["examples:", *(f"  {e}" for e in examples), "", "exit codes:"]
    lines += [f"  {code:<4} {what}" for code, what in codes]
    lines += ["", "docs: " + ", ".join(docs) + " (in the source tree; built: docs/_build/html)"]
    parser.epilog = "\n".join(lines)
