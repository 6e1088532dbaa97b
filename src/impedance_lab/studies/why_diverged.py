"""The numbers of the docs page "Why did it diverge?" (docs/stability.md), from runs.

    python -m impedance_lab.studies.why_diverged [--out docs/_study] [--skip-edges]

writes ``stability.json`` (every number the page shows) and ``stability.inc`` (the page's
generated text, :func:`markdown` of the JSON; tests/test_stability_loop.py checks the two agree
and reruns the cheap parts). Four parts:

1. the paper's DAC at 4 ms: the mode that leaves the unit circle before the run diverges;
2. the IAC at 2 ms with λ₂ = 4 1/kg under each ``controller.integral_rule``: ρ, the ring's
   predicted frequency and the FFT peak of the simulated f_e;
3. a user's gain choice checked before a run (the DAC's K1 doubled at 2 ms);
4. the predicted largest stable T_s of DAC, IAC and baseline at K_e × 0.5, 1, 2, 4 against the
   brute-force map of ``sample_rate_stability`` (each cell run on the compiled engine).
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path
from typing import Any

import numpy as np

__all__ = ["EDGE_PERIODS", "collect", "markdown", "ring_peak"]

#: ``sample_rate_stability``'s grid of T_s [s].
EDGE_PERIODS = (0.0005, 0.0006, 0.00075, 0.001, 0.0012, 0.0015, 0.002, 0.0024, 0.0025, 0.003,
                0.004, 0.005, 0.006)  # fmt: skip
SCALES = (0.5, 1, 2, 4)
CONTROLLERS = ("dac", "iac", "baseline")
RING_LAMBDA2 = 4.0
RULES = ("forward", "backward", "trapezoid")
RING_TIMES = (1.3, 1.5, 1.7)
#: The analysed times and growth window of the edge predictions (fewer than the command's
#: default, to keep the 12 predictions affordable).
EDGE_TIMES = (0.5, 1.0, 1.5, 2.0, 2.5)
EDGE_WINDOW = 5
USER_CHECK = ("paper/dac_2ms", ["controller.K1=[7000,7000]"])


def ring_peak(result, start: float = 1.2, end: float = 1.8) -> float:
    """The frequency [Hz] of the largest peak of f_e's spectrum over [start, end) s (a
    quadratic trend removed, Hann window, zero-padded 8×; above 2 Hz)."""
    t, f = result.t, result.f_e
    sel = (t >= start) & (t < end)
    x = f[sel] - np.polyval(np.polyfit(t[sel], f[sel], 2), t[sel])
    n = 8 * len(x)
    spectrum = np.abs(np.fft.rfft(x * np.hanning(len(x)), n))
    freq = np.fft.rfftfreq(n, result.dt)
    keep = freq > 2.0
    return float(freq[keep][np.argmax(spectrum[keep])])


def _mode(mode) -> dict:
    return {
        "modulus": mode.modulus,
        "eigenvalue": [mode.eigenvalue.real, mode.eigenvalue.imag],
        "frequency_hz": mode.frequency_hz,
        "damping_ratio": mode.damping_ratio,
        "participation": mode.participation,
        "states": list(mode.states),
    }


def dac_4ms() -> dict:
    """Part 1: the default analysis of paper/dac_4ms (over the periods it reaches)."""
    from ..analysis.runs import analyse_experiment, build

    _, exp, _ = build("paper/dac_4ms")
    result = exp.run()
    report = analyse_experiment(exp, None, window=0, engine="python")
    worst = report.worst
    return {
        "status": result.status,
        "t_end": float(result.t[-1]),
        "times": [p.time for p in report.points],
        "rho": [p.rho for p in report.points],
        "worst_time": worst.time,
        "worst": _mode(worst.dominant),
    }


def ring() -> dict:
    """Part 2: the IAC at 2 ms, λ₂ = :data:`RING_LAMBDA2`, under each integral rule."""
    from ..analysis.runs import analyse_experiment, build

    out = {}
    for rule in RULES:
        _, exp, _ = build(
            "paper/iac_2ms",
            [f"controller.lambda2={RING_LAMBDA2}", f"controller.integral_rule={rule}"],
        )
        report = analyse_experiment(exp, list(RING_TIMES), window=0, engine="python")
        result = exp.run()
        worst = report.worst
        out[rule] = {
            "status": result.status,
            "rho": [p.rho for p in report.points],
            "max_rho": report.max_rho,
            "worst_time": worst.time,
            "worst": _mode(worst.dominant),
            "fft_peak_hz": ring_peak(result),
        }
    return out


def user_check() -> dict:
    """Part 3: a gain choice checked before its run, then the run."""
    from ..analysis.runs import analyse_experiment, build

    config, overrides = USER_CHECK
    _, exp, _ = build(config, overrides)
    report = analyse_experiment(exp, None, window=0, engine="python")
    result = exp.run()
    return {
        "config": config,
        "overrides": overrides,
        "margin": report.margin,
        "worst_time": report.worst.time,
        "worst": _mode(report.worst.dominant),
        "status": result.status,
        "t_end": float(result.t[-1]),
    }


def simulated_edge(controller: str, scale: float) -> float | None:
    """The brute-force map's largest stable T_s [s]: the largest grid period below the first
    that does not end ok (None: even the smallest fails)."""
    from ..analysis.runs import build

    last = None
    for dt in EDGE_PERIODS:
        _, exp, _ = build(
            f"paper/{controller}_1ms",
            [f"simulation.dt={dt!r}", f"environment.stiffness.scale={scale!r}"],
        )
        exp.engine = "compiled"
        if exp.run().status != "ok":
            break
        last = dt
    return last


def edges(progress=print) -> list[dict]:
    """Part 4: predicted and simulated largest stable T_s per controller and wall scale."""
    from ..analysis.runs import predict_period

    rows = []
    for controller in CONTROLLERS:
        for scale in SCALES:
            simulated = simulated_edge(controller, scale)
            edge = predict_period(
                f"paper/{controller}_1ms",
                [f"environment.stiffness.scale={scale!r}"],
                EDGE_PERIODS,
                times=list(EDGE_TIMES),
                window=EDGE_WINDOW,
                engine="python",
                bisections=2,
            )
            grid = list(EDGE_PERIODS)
            steps = None
            if edge.period is not None and simulated is not None:
                # grid steps between them: the predicted edge's place among the grid periods
                pos = sum(1 for p in grid if p <= edge.period + 1e-12) - 1
                steps = abs(pos - grid.index(simulated))
            m = edge.crossing_mode
            rows.append(
                {
                    "controller": controller,
                    "scale": scale,
                    "predicted": edge.period,
                    "first_unstable": edge.first_unstable,
                    "simulated": simulated,
                    "grid_steps": steps,
                    "crossing_hz": m.frequency_hz if m is not None else None,
                    "crossing_states": list(m.states[:3]) if m is not None else [],
                    "crossing_time": edge.crossing_time,
                }
            )
            progress(json.dumps(rows[-1]))
    return rows


#: Windows [s] over which the f_e ring's amplitude is compared in :func:`explain`.
EARLY, LATE = (0.4, 0.6), (1.2, 1.4)


def _ring_amplitude(result, window: tuple[float, float]) -> float:
    """Peak-to-peak of f_e [N] over ``window`` after removing a quadratic trend."""
    t, f = result.t, result.f_e
    sel = (t >= window[0]) & (t < window[1])
    if sel.sum() < 4:
        return float("nan")
    x = f[sel] - np.polyval(np.polyfit(t[sel], f[sel], 2), t[sel])
    return float(np.ptp(x))


def explain(rows: list[dict]) -> list[dict]:
    """For each edge more than one grid step from the map (or with no stable period
    predicted): the run at the smallest grid period the prediction calls unstable and the map
    ok, on the compiled engine: its f_e ring's amplitude over :data:`EARLY` and :data:`LATE`
    (growing when the second is larger) and whether it loses contact (f_e = 0) on the way."""
    from ..analysis.runs import build

    out = []
    for r in rows:
        if r["grid_steps"] is not None and r["grid_steps"] <= 1:
            continue
        if r["simulated"] is None or r["first_unstable"] is None:
            continue
        grid = [p for p in EDGE_PERIODS if p >= r["first_unstable"] - 1e-12 and p <= r["simulated"]]
        if not grid:
            continue
        period = grid[0]
        _, exp, _ = build(
            f"paper/{r['controller']}_1ms",
            [f"simulation.dt={period!r}", f"environment.stiffness.scale={r['scale']!r}"],
        )
        exp.engine = "compiled"
        result = exp.run()
        early, late = _ring_amplitude(result, EARLY), _ring_amplitude(result, LATE)
        first = int(np.argmax(result.f_e > 0))
        lost = bool(np.any(result.f_e[first:] <= 0.0))
        out.append(
            {
                "controller": r["controller"],
                "scale": r["scale"],
                "period": period,
                "status": result.status,
                "early_ptp": early,
                "late_ptp": late,
                "growing": bool(late > early),
                "contact_lost": lost,
            }
        )
    return out


def collect(skip_edges: bool = False, progress=print) -> dict:
    """Every number of the page."""
    summary: dict[str, Any] = {"dac_4ms": dac_4ms(), "ring": ring(), "user_check": user_check()}
    progress("parts 1-3 done")
    if not skip_edges:
        summary["edges"] = edges(progress)
        summary["explained"] = explain(summary["edges"])
    return summary


def _ms(x: float | None) -> str:
    return "—" if x is None else f"{x * 1e3:g} ms"


def _states(mode: dict) -> str:
    return ", ".join(f"`{s}`" for s in mode["states"][:3])


def _share(mode: dict) -> str:
    parts = sorted(mode["participation"].items(), key=lambda kv: -kv[1])
    return ", ".join(f"{g} {v:.0%}" for g, v in parts if v >= 0.01)


def _md_dac(d: dict) -> list[str]:
    w = d["worst"]
    return [
        "**The paper's DAC at 4 ms.** The run diverges at t = "
        f"{d['t_end']:.3f} s ({d['status']}). Over the {len(d['times'])} periods it reaches, "
        f"ρ stays between {min(d['rho']):.3f} and {max(d['rho']):.3f}: the mode that leaves the "
        f"unit circle is λ = {w['eigenvalue'][0]:.3f}"
        + (f" {w['eigenvalue'][1]:+.3f}i" if abs(w["eigenvalue"][1]) > 1e-12 else "")
        + f", a ring at {w['frequency_hz']:.1f} Hz (the Nyquist frequency of 4 ms when λ is real "
        f"and negative: it flips sign every period), damping ratio {w['damping_ratio']:.3f}. It "
        f"lives in {_share(w)}; its largest states are {_states(w)}.",
    ]


def _md_ring(ring: dict) -> list[str]:
    lines = [
        f"**The IAC's λ₂ ring at 2 ms** (λ₂ = {RING_LAMBDA2:g} 1/kg, analysed at t = "
        + ", ".join(f"{t:g}" for t in RING_TIMES)
        + " s; the FFT of the simulated f_e over 1.2–1.8 s):",
        "",
        "| `controller.integral_rule` | max ρ | at t [s] | predicted ring [Hz] | FFT peak of f_e [Hz] | mode lives in |",
        "|---|---|---|---|---|---|",
    ]
    for rule, r in ring.items():
        m = r["worst"]
        ring_hz = (
            f"{m['frequency_hz']:.1f}" if r["max_rho"] > 1 else f"({m['frequency_hz']:.1f}, decays)"
        )
        lines.append(
            f"| {rule} | {r['max_rho']:.4f} | {r['worst_time']:g} | {ring_hz} | "
            f"{r['fft_peak_hz']:.1f} | {_share(m)} |"
        )
    return lines


def _md_user(u: dict) -> list[str]:
    return [
        f"**A gain choice checked before a run.** `impedance-lab stability {u['config']} "
        + " ".join(f"--set {o}" for o in u["overrides"])
        + f" --out DIR` gives stability_margin = {u['margin']:.4f} (max ρ "
        f"{1 - u['margin']:.4f} at t = {u['worst_time']:.3f} s, a mode at "
        f"{u['worst']['frequency_hz']:.1f} Hz in {_share(u['worst'])}). The run itself: "
        f"{u['status']}" + (f" at t = {u['t_end']:.3f} s." if u["status"] != "ok" else "."),
    ]


def _md_edges(edges: list[dict]) -> list[str]:
    lines = [
        "**The largest stable T_s, predicted and simulated** (predicted: `--periods` over "
        "`sample_rate_stability`'s 13 periods, growth windows of "
        f"{EDGE_WINDOW} periods at t = "
        + ", ".join(f"{t:g}" for t in EDGE_TIMES)
        + " s, two bisections; simulated: the largest period of that grid below the first "
        "run that does not end ok):",
        "",
        "| controller | K_e × | predicted | simulated | grid steps apart | crossing mode |",
        "|---|---|---|---|---|---|",
    ]
    for r in edges:
        steps = "—" if r["grid_steps"] is None else str(r["grid_steps"])
        cross = (
            f"{r['crossing_hz']:.1f} Hz ({', '.join(r['crossing_states'])}) at t = "
            f"{r['crossing_time']:.3f} s"
            if r["crossing_hz"] is not None
            else "—"
        )
        lines.append(
            f"| {r['controller']} | {r['scale']:g} | {_ms(r['predicted'])} | "
            f"{_ms(r['simulated'])} | {steps} | {cross} |"
        )
    within = sum(1 for r in edges if r["grid_steps"] is not None and r["grid_steps"] <= 1)
    return lines + ["", f"Within one grid step: {within} of {len(edges)}."]


def _md_explained(explained: list[dict]) -> list[str]:
    lines = [
        "Where they differ, the run at the smallest grid period predicted unstable but "
        "ending ok (f_e's ring, peak to peak after a quadratic trend, over "
        f"{EARLY[0]:g}–{EARLY[1]:g} s and {LATE[0]:g}–{LATE[1]:g} s):",
        "",
    ]
    for e in explained:
        trend = "grows" if e["growing"] else "does not grow"
        lost = ", losing contact on the way" if e["contact_lost"] else ""
        lines.append(
            f"- {e['controller']} at K_e × {e['scale']:g}, {_ms(e['period'])} "
            f"({e['status']}): the ring {trend}, {e['early_ptp']:.3g} N → "
            f"{e['late_ptp']:.3g} N{lost}."
        )
    return lines


def markdown(summary: dict) -> str:
    """The generated text of docs/stability.md (docs/_study/stability.inc)."""
    lines = ["<!-- generated by python -m impedance_lab.studies.why_diverged; do not edit -->"]
    lines += ["", *_md_dac(summary["dac_4ms"]), "", *_md_ring(summary["ring"])]
    lines += ["", *_md_user(summary["user_check"])]
    if "edges" in summary:
        lines += ["", *_md_edges(summary["edges"])]
        if summary.get("explained"):
            lines += ["", *_md_explained(summary["explained"])]
    return "\n".join(lines) + "\n"


def main(argv: list[str] | None = None) -> int:
    """Write stability.json and stability.inc."""
    p = argparse.ArgumentParser(prog="python -m impedance_lab.studies.why_diverged")
    p.add_argument("--out", type=Path, default=Path("docs/_study"))
    p.add_argument("--skip-edges", action="store_true", help="parts 1-3 only (fast)")
    p.add_argument("--edges-from", type=Path, help="reuse the edges of this stability.json")
    args = p.parse_args(argv)
    summary = collect(skip_edges=args.skip_edges or args.edges_from is not None)
    if args.edges_from is not None:
        summary["edges"] = json.loads(args.edges_from.read_text())["edges"]
        summary["explained"] = explain(summary["edges"])
    from ..outputs import write_json, write_text_atomic

    args.out.mkdir(parents=True, exist_ok=True)
    write_json(args.out / "stability.json", summary)
    stored = json.loads((args.out / "stability.json").read_text())
    write_text_atomic(args.out / "stability.inc", markdown(stored))
    print(f"wrote {args.out / 'stability.json'} and {args.out / 'stability.inc'}")
    return 0


if __name__ == "__main__":  # pragma: no cover
    raise SystemExit(main())
