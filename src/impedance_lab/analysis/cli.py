"""The ``impedance-lab stability`` subcommand (its options and its handler).

    impedance-lab stability CONFIG [--set KEY=VALUE …] [--at t1,t2,… | --every S]
        [--periods LIST] [--window W] [--engine python|compiled] --out DIR

Writes DIR/stability.json (the analysis; ``largest_stable_period`` [s] at the top level with
``--periods``), DIR/rho.png and DIR/spectrum.png, atomically (the folder appears whole or not
at all; an existing non-empty DIR is refused before anything runs), and prints a short table.
"""

from __future__ import annotations

import argparse
import math
from pathlib import Path

__all__ = ["add_parser", "command", "parse_list"]


def parse_list(text: str, option: str) -> list[float]:
    """``"0.001,0.002"`` -> [0.001, 0.002]; one line naming ``option`` otherwise ([] for "")."""
    from .stability import StabilityError

    items = [s.strip() for s in text.split(",")]
    if items == [""]:
        return []
    out = []
    for s in items:
        try:
            value = float(s)
        except ValueError:
            raise StabilityError(
                f"{option}: expected comma-separated numbers [s], got {s!r} in {text!r}"
            ) from None
        if not math.isfinite(value):
            raise StabilityError(f"{option}: expected finite numbers [s], got {s!r}")
        out.append(value)
    return out


def add_parser(sub) -> None:
    """Add ``stability`` to the ``impedance-lab`` subcommands."""
    from ..cli_options import _add_safe, _number, add_set

    st = sub.add_parser(
        "stability",
        help="linearize the loop's one-period map along a run: ρ(t), modes, largest stable T_s",
    )
    st.add_argument("config", help="YAML experiment file, or a shipped config (paper/dac_4ms)")
    add_set(st)
    when = st.add_mutually_exclusive_group()
    when.add_argument(
        "--at", metavar="T1,T2,…", help="analyse at these times of the run [s] (comma-separated)"
    )
    when.add_argument(
        "--every", type=_number, metavar="S", help="analyse every S seconds from t = 0"
    )
    st.add_argument(
        "--periods",
        metavar="LIST",
        help="also predict the largest stable T_s: evaluate these periods [s] "
        "(comma-separated), then bisect between the last stable and the first unstable",
    )
    st.add_argument(
        "--window",
        type=int,
        default=None,
        metavar="W",
        help="periods per finite-time growth window (default 10; 0: frozen eigenvalues only)",
    )
    st.add_argument(
        "--engine",
        choices=["python", "compiled"],
        help="the engine whose period is linearized (default: the config's simulation.engine)",
    )
    st.add_argument("--out", type=Path, required=True, help="output folder (must not exist)")
    _add_safe(st)


def command(args: argparse.Namespace) -> int:
    """Run ``impedance-lab stability``: analyse, write the folder, print the table."""
    from ..outputs import _check_free, staged_dir, write_json
    from . import runs
    from .stability import StabilityError

    _check_free(args.out)  # before anything runs: a run never overwrites an earlier one
    window = runs.DEFAULT_WINDOW if args.window is None else args.window
    if window < 0:
        raise StabilityError(f"--window must be at least 0 periods, got {window}")
    at = parse_list(args.at, "--at") if args.at is not None else None
    periods = None
    if args.periods is not None:
        from .stability import check_periods

        periods = check_periods(parse_list(args.periods, "--periods"))
    cfg, exp, path = runs.build(args.config, args.overrides)
    times: list[float] | None = runs.resolve_times(at, args.every, exp.duration, exp.dt)
    if at is None and args.every is None:
        times = None  # the default times (over the periods reached, if the run diverges)
    runs.check_stateful(exp)
    report = runs.analyse_experiment(exp, times, window, args.engine)
    data: dict = {}
    predicted = None
    if periods is not None:
        predicted = runs.predict_period(
            args.config, args.overrides, periods, at, window, args.engine
        )
        data["largest_stable_period"] = predicted.period
    data.update(
        {
            "config": str(path),
            "overrides": list(args.overrides),
            "name": cfg.name,
            "duration": exp.duration,
            **report.as_dict(),
        }
    )
    if predicted is not None:
        data["periods"] = predicted.as_dict()
    from .plots import plot_rho, plot_spectrum

    with staged_dir(args.out) as stage:
        write_json(stage / "stability.json", data)
        plot_rho(report, stage / "rho.png")
        plot_spectrum(report, stage / "spectrum.png")
    print(format_table(report, predicted))
    print(f"written to {args.out} (stability.json, rho.png, spectrum.png)")
    return 0


def format_table(report, predicted=None) -> str:
    """The short table the command prints: one line per analysed time, the worst, the edge."""
    lines = [
        f"stability of the one-period map ({report.engine} engine, T_s = {report.dt * 1e3:g} ms, "
        f"{len(report.names)} states)",
        f"{'t [s]':>8} {'rho':>8} {'f [Hz]':>8} {'zeta':>8} {'growth [1/s]':>13}  "
        "mode lives in   contact",
    ]
    rates = {w.start: w.rate for w in report.windows}
    for p in report.points:
        m = p.dominant
        top = max(m.participation, key=m.participation.get) if m.participation else "-"
        share = m.participation.get(top, 0.0)
        rate = rates.get(p.time)
        contact = "in" if p.in_contact else "out"
        shown_rate = f"{rate:13.3f}" if rate is not None else "-".rjust(13)
        if p.near_change:
            contact += ", near a change"
        lines.append(
            f"{p.time:8.4f} {p.rho:8.5f} {m.frequency_hz:8.2f} {m.damping_ratio:8.4f} "
            f"{shown_rate}  "
            f"{top} {share:4.0%}".ljust(64)
            + f" {contact}"
        )
    if report.unreached:
        shown = ", ".join(f"{t:g}" for t in report.unreached[:5])
        lines.append(f"the run stopped (diverged) before t = {shown} s: not analysed there")
    w = report.worst
    lines.append(
        f"stability_margin = 1 - max rho = {report.margin:.5f} (max rho {w.rho:.5f} at "
        f"t = {w.time:.4f} s{', marked' if w.marked else ''})"
    )
    if predicted is not None:
        if predicted.period is None:
            lines.append("largest stable T_s: none of the listed periods is stable")
        else:
            edge = f"largest stable T_s = {predicted.period * 1e3:.4g} ms"
            if predicted.first_unstable is None:
                edge += " (every listed period is stable)"
            else:
                m = predicted.crossing_mode
                how = (
                    f"; at {predicted.first_unstable * 1e3:.4g} ms the mode at "
                    f"{m.frequency_hz:.1f} Hz ({', '.join(m.states[:3])}) leaves the unit "
                    f"circle at t = {predicted.crossing_time:.3f} s"
                    if m is not None
                    else f"; at {predicted.first_unstable * 1e3:.4g} ms the run diverges at "
                    f"t = {predicted.crossing_time:.3f} s"
                )
                edge += how
            lines.append(edge)
    return "\n".join(lines)
