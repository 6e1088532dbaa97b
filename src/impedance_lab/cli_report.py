"""What the ``impedance-lab`` commands print about their results: a run's metrics line, and a
sweep's cells that did not finish ok.
"""

from __future__ import annotations

import sys

from .cli_help import PROG

__all__: list[str] = []

EXIT_DIVERGED = 3


def _fmt(value: float, spec: str, ok: bool) -> str:
    return format(value, spec) if ok else "—"


def _report_run(run) -> int:
    m = run.metrics
    ok = m.status == "ok"
    print(
        f"{run.config.name}: {m.status}  SSE(position)={_fmt(m.sse_position, '.4e', ok)} m²  "
        f"SSE(velocity)={_fmt(m.sse_velocity, '.4e', ok)} m²/s²  "
        + (f"SSE(force)={_fmt(m.sse_force, '.4f', ok)} N²  " if not m.free_space else "")
        + f"max|e_pos|={_fmt(m.max_abs_position_error_mm, '.4f', ok)} mm  "
        + (
            f"max|e_f|={_fmt(m.max_abs_force_error, '.4f', ok)} N"
            if not m.free_space
            else "free space (no force metrics)"
        )
    )
    print(f"written to {run.out_dir}")
    if not ok:
        print(
            f"{PROG}: run stopped at t = {m.t_end:.4f} s: {m.reason} (the log up to then is "
            "kept; its metrics.json has the SSEs up to that time)",
            file=sys.stderr,
        )
        return EXIT_DIVERGED
    return 0


def _not_ok_lines(rows: list[dict], total: int, first: int = 10) -> list[str]:
    """The cells that did not finish ok (index, overrides, status, reason): the first
    ``first`` of them and how many there are in all."""
    from .config.errors import short_repr

    fixed = {"config", "repeat", "status", "reason", "cell", "key"}
    bad = [r for r in rows if r.get("status") != "ok"]
    missing = total - len(rows)
    lines = []
    if bad:
        shown = "first 10 of " if len(bad) > first else ""
        lines.append(f"cells not ok ({shown}{len(bad)}):")
    for r in bad[:first]:
        keys = [k for k in r if k not in fixed and k in _swept_columns(rows)]
        overrides = ", ".join(f"{k}={short_repr(r[k], 30)}" for k in keys)
        rep = f", repeat {r['repeat']}" if r.get("repeat") else ""
        reason = " ".join(str(r.get("reason") or "").split())
        reason = reason if len(reason) <= 160 else reason[:157] + "..."
        lines.append(
            f"  cell {r['cell']} ({r['config']}{', ' + overrides if overrides else ''}{rep}): "
            f"{r.get('status')}: {reason}"
        )
    if missing > 0:
        lines.append(f"{missing} cells have no row yet (interrupted); rerun to finish them")
    return lines


def _swept_columns(rows: list[dict]) -> list[str]:
    if not rows:
        return []
    columns = list(rows[0])
    return columns[1 : columns.index("repeat")] if "repeat" in columns else []
