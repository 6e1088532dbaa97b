"""The tuned comparison's verdicts, from its results (``results.json``, or the shipped
``studies/results/tuned_comparison.json``): each controller's statistics per protocol
(:func:`stats`), the rankings (:func:`ranking`), the paper's claims under equal tuning
(:func:`claims`) and the tables the docs include (:func:`markdown`).
"""

from __future__ import annotations

__all__ = ["ORDER", "SCENARIOS", "claims", "markdown", "ranking", "stats"]

#: The controllers, in the order the tables and figures list them.
ORDER = [
    "dac",
    "iac",
    "baseline",
    "impedance",
    "admittance",
    "parallel",
    "hybrid",
    "seraji_colbert",
]
SCENARIOS = {
    "A": ["nominal", "K_e x 0.5", "K_e x 4", "payload 2 kg", "T_s = 2 ms"],
    "B": ["nominal", "K_e x 0.5", "K_e x 4", "payload 2 kg", "T_s = 2 ms", "T_s = 3 ms"],
}


def _fmt(v, spec: str = ".3g") -> str:
    return "—" if v is None else format(v, spec)


def _ms(ts) -> str:
    return "—" if ts is None else f"{1000 * ts:g} ms"


def stats(p: dict) -> dict:
    """One controller's one protocol: best J, its seed, the spread over seeds, the best
    gains' largest stable T_s, convergence and bound counts."""
    vals = {s: e["value"] for s, e in p["seeds"].items()}
    ok = [v for v in vals.values() if v is not None]
    best_seed = str(p.get("best_seed")) if p.get("best_seed") is not None else None
    best = p["seeds"][best_seed] if best_seed is not None else None
    return {
        "values": vals,
        "best": min(ok) if ok else None,
        "spread": (max(ok) - min(ok)) / min(ok) if len(ok) > 1 and min(ok) > 0 else None,
        "best_seed": best_seed,
        "stable_ts": best["stable_ts"] if best else None,
        "force": max((r["max_abs_force_error"] for r in best["rows"]), default=None)
        if best else None,
        "position": max((r["max_abs_position_error_mm"] for r in best["rows"]), default=None)
        if best else None,
        "converged": sum(bool(e["converged"]) for e in p["seeds"].values()),
        "widenings": sum(len(e["widenings"]) for e in p["seeds"].values()),
        "stopped_by": sorted({b for e in p["seeds"].values() for b in e["stopped_by"]}),
        "trials": [e["trials"] for e in p["seeds"].values()],
    }  # fmt: skip


def ranking(results: dict, protocol: str) -> list[str]:
    """Controllers by their best J under ``protocol`` (lowest first; infeasible last)."""
    ctl = results["controllers"]
    have = [c for c in ORDER if c in ctl and protocol in ctl[c]]
    return sorted(have, key=lambda c: (stats(ctl[c][protocol])["best"] is None,
                                       stats(ctl[c][protocol])["best"] or 0.0))  # fmt: skip


def claims(results: dict) -> list[tuple[str, bool | None, str]]:
    """The paper's three claims, each (claim, holds, the numbers), under equal tuning
    (protocol A's best gains; robustness also under protocol B)."""
    ctl = results["controllers"]
    out: list[tuple[str, bool | None, str]] = []
    if "dac" not in ctl or "iac" not in ctl or "A" not in ctl["dac"] or "A" not in ctl["iac"]:
        return out
    d, i = stats(ctl["dac"]["A"]), stats(ctl["iac"]["A"])

    def cmp(a, b):
        return None if a is None or b is None else a < b

    out.append(
        (
            "The IAC tracks force better than the DAC (Table 1: SSE(f_e) 0.81–0.82 of the DAC's)",
            cmp(i["force"], d["force"]),
            f"worst-scenario max |f_d − f_e|: IAC {_fmt(i['force'])} N, DAC {_fmt(d['force'])} N",
        )
    )
    out.append(
        (
            "The DAC tracks position better than the IAC (Table 1: the IAC's SSE(y) ~20 % higher)",
            cmp(d["position"], i["position"]),
            f"worst-scenario max |y_d − y|: DAC {_fmt(d['position'])} mm, "
            f"IAC {_fmt(i['position'])} mm",
        )
    )
    rob = [(pr, stats(ctl["iac"][pr])["stable_ts"], stats(ctl["dac"][pr])["stable_ts"])
           for pr in ("A", "B") if pr in ctl["iac"] and pr in ctl["dac"]]  # fmt: skip
    holds = (
        None if any(a is None or b is None for _, a, b in rob) else all(a > b for _, a, b in rob)
    )
    out.append(
        (
            "The IAC tolerates a longer sample period than the DAC (stable at 4 ms where the DAC "
            "diverges)",
            holds,
            "; ".join(f"protocol {pr}: IAC {_ms(a)}, DAC {_ms(b)}" for pr, a, b in rob),
        )
    )
    return out


def markdown(results: dict) -> str:
    """The tuned comparison's tables, ranking and claims, from the results (the docs include)."""
    ctl = results["controllers"]
    seeds = [str(s) for s in results["seeds"]]
    protocols = [p for p in ("A", "B") if any(p in e for e in ctl.values())]
    lines = []
    for pr in protocols:
        lines += [
            f"**Protocol {pr}** ({', '.join(SCENARIOS[pr])}): J per seed, the best, the spread "
            "over seeds ((max − min)/min), the best gains' worst-scenario force and position "
            "errors and their largest stable T_s; trials per seed, seeds converged, widenings.",
            "",
            "| controller | J, one rule | " + " | ".join(f"seed {s}" for s in seeds)
            + " | best J | spread | max f err [N] | max y err [mm] | largest stable T_s "
            "| trials | converged | widenings | at a cap |",
            "|---" * (11 + len(seeds)) + "|",
        ]  # fmt: skip
        for c in ranking(results, pr):
            e, st = ctl[c], stats(ctl[c][pr])
            lines.append(
                f"| {e['controller']} | {_fmt(e['one_rule']['value'])} | "
                + " | ".join(_fmt(st["values"].get(s)) for s in seeds)
                + f" | **{_fmt(st['best'])}** | "
                + (f"{100 * st['spread']:.1f} %" if st["spread"] is not None else "—")
                + f" | {_fmt(st['force'])} | {_fmt(st['position'])} | {_ms(st['stable_ts'])} | "
                + f"{', '.join(map(str, st['trials']))} | {st['converged']}/{len(seeds)} | "
                + f"{st['widenings']} | {', '.join(st['stopped_by']) or '—'} |"
            )
        order = " < ".join(ctl[c]["controller"] for c in ranking(results, pr))
        lines += ["", f"Ranking by best J under protocol {pr}: {order}.", ""]
    one = {c: e["one_rule"]["stable_ts"] for c, e in ctl.items()}
    lines += [
        "One-rule gains' largest stable T_s: "
        + ", ".join(f"{ctl[c]['controller']} {_ms(one[c])}" for c in ORDER if c in ctl)
        + ".",
        "",
        "**The paper's claims under equal tuning** (protocol A's best gains; the sample period "
        "under both protocols):",
        "",
    ]
    for claim, holds, numbers in claims(results):
        verdict = {True: "**holds**", False: "**does not hold**", None: "**undecided**"}[holds]
        lines.append(f"- {claim}: {verdict} ({numbers}).")
    return "\n".join(lines) + "\n"
