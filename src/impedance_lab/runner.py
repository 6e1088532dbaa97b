"""Run configs and the paper's reproduction from Python (the CLI is a thin layer over this).

Example:
    >>> from impedance_lab.runner import run_config
    >>> run = run_config("configs/paper/iac_1ms.yaml", overrides=["controller.K_D=[2000,2000]"])
    >>> run.metrics.sse_force, run.metrics.max_abs_position_error_mm
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

from .config import (
    ExperimentConfig,
    apply_overrides,
    build_cell,
    build_experiment,
    config_to_yaml,
    load_raw,
    validate_config,
)
from .config.loading import merged_config
from .metrics import Metrics, compute_metrics
from .outputs import (
    default_out_dir,
    override_suffix,
    staged_dir,
    write_json,
    write_run,
    write_text_atomic,
)
from .paper import PAPER_RUNS, TABLE1
from .resources import check_runnable, configs_dir, resolve_config
from .robot.cache import process_robot_cache
from .simulation.result import Result

__all__ = ["Run", "find_configs_dir", "format_table1", "reproduce", "run_config"]


@dataclass
class Run:
    """One finished (or stopped) run.

    Attributes:
        config: The resolved configuration.
        result: The log.
        metrics: Its numbers.
        out_dir: Where it was written (None when not written).
    """

    config: ExperimentConfig
    result: Result
    metrics: Metrics
    out_dir: Path | None = None

    def __repr__(self) -> str:
        """One line: name, status, steps, the key metrics and the folder (not the config)."""
        m = self.metrics
        where = f", out_dir={str(self.out_dir)!r}" if self.out_dir is not None else ""
        if m.status != "ok":
            numbers = f"t_end={m.t_end:g} s, reason={m.reason!r}"
        else:
            numbers = (
                f"sse_position={m.sse_position:.4g} m², sse_force={m.sse_force:.4g} N², "
                f"max_abs_position_error_mm={m.max_abs_position_error_mm:.4g}"
            )
        return (
            f"Run({self.config.name!r}, {m.controller}, {m.status}, steps={m.steps}, "
            f"{numbers}{where})"
        )


def run_config(
    path: str | Path,
    overrides: list[str] | None = None,
    out_dir: str | Path | None = None,
    write: bool = False,
    observer: Callable | None = None,
    plot: bool = True,
) -> Run:
    """Load, validate, build and simulate a YAML experiment; optionally write its folder.

    A run that differs from an earlier one of this thread only in its ``controller`` and
    ``impedance`` numbers shares that run's robots, trajectories and plant and builds only its
    own outer loop and controller (:func:`~impedance_lab.config.groups.build_cell`); its
    result is the same, bit for bit.

    Args:
        path: The YAML file, or a shipped config's name (``paper/iac_1ms``).
        overrides: ``KEY=VALUE`` strings (VALUE as YAML), e.g. ``controller.K1=[4000,4000]``.
        out_dir: Destination folder (default ``runs/<name>[-set-<hash>]-<time>`` when
            ``write``; the suffix tags runs with overrides).
        write: Write config.yaml, trajectory.csv, metrics.json (and plot.png).
        observer: ``observer(t, q, f_e)`` called every sample (live viewing).
        plot: Also write plot.png.
    """
    path = resolve_config(path)
    check_runnable(path)
    raw = apply_overrides(merged_config(path), overrides) if overrides else load_raw(path)
    cfg = validate_config(raw, str(path))
    if observer is None:  # a run like an earlier one but in its gains: built from its group
        exp = build_cell(cfg, str(path), process_robot_cache(), raw)
    else:  # the Python loop steps the parts: its own
        exp = build_experiment(cfg, str(path), robot_cache=process_robot_cache())
    result = exp.run(observer)
    metrics = compute_metrics(result)
    run = Run(cfg, result, metrics)
    if write or out_dir is not None:
        provenance = {"source": str(path), "overrides": list(overrides or [])}
        dest = (
            Path(out_dir)
            if out_dir is not None
            else default_out_dir(cfg.name, suffix=override_suffix(overrides))
        )
        run.out_dir = write_run(
            dest, result, metrics, config_to_yaml(cfg), plot=plot, provenance=provenance
        )
    return run


def find_configs_dir() -> Path:
    """The shipped ``configs/paper`` folder (inside the installed package, or the checkout)."""
    return configs_dir() / "paper"


_ROW_KEYS = (
    "name",
    "controller",
    "dt",
    "status",
    "steps",
    "t_end",
    "sse_position",
    "sse_velocity",
    "sse_force",
    "max_abs_position_error_mm",
    "max_abs_force_error",
    "controller_us_per_step",
    "sim_wall_s",
    "reason",
)


def _fmt(v: float | None, spec: str) -> str:
    return "—" if v is None else format(v, spec)


def format_table1(rows: list[dict]) -> str:
    """Markdown: our SSEs beside the paper's Table 1, with ratios ours/paper."""
    lines = [
        "| run | status | SSE(y) ours | paper | ratio | SSE(ẏ) ours | paper | ratio | "
        "SSE(f_e) ours | paper | ratio | max abs y err [mm] | max abs f err [N] | controller [µs/step] |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        ref = TABLE1.get((r["controller"], round(r["dt"], 6)), {})
        ok = r["status"] == "ok"
        # A stopped run's errors cover only its truncated log: shown as "—", not compared.
        status = r["status"] if ok else f"{r['status']} (t = {r.get('t_end', float('nan')):.3f} s)"
        cells = [r["name"], status]
        for key, spec in (("sse_position", ".3e"), ("sse_velocity", ".4f"), ("sse_force", ".2f")):
            ours, theirs = (r[key] if ok else None), ref.get(key)
            ratio = ours / theirs if theirs and ours is not None else None
            cells += [_fmt(ours, spec), _fmt(theirs, spec), _fmt(ratio, ".2f")]
        cells += [
            _fmt(r["max_abs_position_error_mm"] if ok else None, ".3f"),
            _fmt(r["max_abs_force_error"] if ok else None, ".3f"),
            _fmt(r["controller_us_per_step"], ".1f"),
        ]
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"


def reproduce(
    out_dir: str | Path | None = None,
    configs_dir: str | Path | None = None,
    progress: Callable[[str], None] | None = None,
) -> tuple[Path, list[dict]]:
    """Run the six paper configs; write table1.json, table1.md, figure4.png and each run's folder.

    Returns:
        (folder written, rows of table1.json).
    """
    from .plotting import plot_figure4

    configs = Path(configs_dir) if configs_dir is not None else find_configs_dir()
    dest = Path(out_dir) if out_dir is not None else default_out_dir("reproduce")
    rows: list[dict] = []
    runs: dict[str, Run] = {}
    with staged_dir(dest) as stage:
        for name in PAPER_RUNS:
            run = run_config(configs / f"{name}.yaml", out_dir=stage / name)
            runs[name] = run
            row = {k: v for k, v in run.metrics.as_dict().items() if k in _ROW_KEYS}
            row["name"] = name
            rows.append({k: row.get(k) for k in _ROW_KEYS})
            if progress is not None:
                m = run.metrics
                if m.status == "ok":
                    numbers = (
                        f"SSE(y)={m.sse_position:.3e} SSE(dy)={m.sse_velocity:.4f} "
                        f"SSE(f)={m.sse_force:.2f}"
                    )
                else:
                    numbers = f"stopped at t = {m.t_end:.3f} s: {m.reason}"
                progress(f"{name:8s} {m.status:8s} {numbers} ({m.sim_wall_s:.2f} s)")
        write_json(stage / "table1.json", rows)
        write_text_atomic(stage / "table1.md", _table_document(rows))
        plot_figure4(runs["dac_2ms"].result, runs["iac_2ms"].result, stage / "figure4.png")
    return dest, rows


def _table_document(rows: list[dict]) -> str:
    return (
        "# Table 1, reproduced\n\n"
        "Sum squared errors over the samples t_k = k·T_s, k = 0…N, of the tangent position y, "
        "its velocity, and the normal contact force (paper Table 1). Ratio = ours / paper; the "
        "paper has no 4 ms column (its text says the IAC stays usable at 4 ms).\n\n"
        + format_table1(rows)
    )
