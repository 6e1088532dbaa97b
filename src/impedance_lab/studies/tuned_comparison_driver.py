"""The tuned comparison: every controller tuned by one protocol over equal bandwidth, seeds 0, 1, 2.

    python -m impedance_lab.studies.tuned_comparison_driver --out runs/tuned_comparison \\
        [--workers 2] [--step N] [--cap N] [--seeds 0 1 2] [--protocols A B] [--ship]

For each tune file of the shipped study ``tuned_comparison`` (DAC, IAC, the exact-model
baseline and the five classics; every loop a bandwidth space, :mod:`impedance_lab.tune.bandwidth`,
with a ``search`` block: widening and a converged budget, :mod:`impedance_lab.tune.search`):

* **Protocol A**: the tune file as shipped (its five scenarios and J), into ``OUT/A/<c>-seed<s>``.
* **Protocol B**: the same with T_s = 3 ms added as a sixth scenario (``OUT/B/tunes/<c>.yaml``),
  into ``OUT/B/<c>-seed<s>``.

Every best gain set's **largest stable T_s** is found on the nominal scenario by a grid on
``simulation.dt`` (:data:`TS_GRID`, 0.5 ms steps to 10 ms): the largest grid period such that
the run ends ``ok`` (the project's divergence detection) there and at every shorter one.

Writes ``OUT/results.json`` (every number below), ``OUT/summary.md`` (:func:`markdown`), the
figures ``OUT/history.png`` and ``OUT/tradeoff.png`` (J against the largest stable T_s, one
point per controller and protocol). With ``--ship``: ``configs/zoo/tuned/<c>.yaml`` (protocol A)
and ``configs/zoo/tuned_robust/<c>.yaml`` (protocol B), each from the best seed's best.yaml,
``studies/results/tuned_comparison.json`` (the results the docs and the tests read) and the two
figures under ``studies/figures/``. docs/studies.md's tuned-comparison numbers, rankings and
the paper's claims are :func:`markdown` of the shipped JSON (docs/_ext writes it to
``_generated/tuned_comparison.inc``); tests/test_tuned_comparison.py checks both.

Rerunning into the same OUT resumes the tunes (finished trials, widened bounds and the search
record are kept in each study.db).
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import yaml

from impedance_lab.config.loading import apply_overrides
from impedance_lab.resources import configs_dir, shipped_tunes, studies_dir
from impedance_lab.tune import load_tune
from impedance_lab.tune.objective import judge
from impedance_lab.tune.worker import run_trial_cell

from .tuned_comparison_figures import plot_history, plot_tradeoff
from .tuned_comparison_report import ORDER, SCENARIOS, claims, markdown, ranking, stats

__all__ = [  # the verdicts and figures are re-exported: docs/_ext and the tests read them here
    "ORDER",
    "RESULTS",
    "SCENARIOS",
    "TS_GRID",
    "ZOO",
    "claims",
    "evaluate_raw",
    "largest_stable_ts",
    "main",
    "markdown",
    "merge",
    "plot_history",
    "plot_tradeoff",
    "protocol_b_tune",
    "ranking",
    "run_one",
    "scenario_raws",
    "stats",
    "tuned_config",
]

#: The sample periods tried for the largest stable T_s [s].
TS_GRID = [round(0.0005 * i, 4) for i in range(2, 21)]
#: Where --ship puts the results the docs and tests read.
RESULTS = studies_dir() / "results" / "tuned_comparison.json"
ZOO = {"A": "tuned", "B": "tuned_robust"}


def _cell(setup, raw: dict, s: int = 0) -> dict:
    from impedance_lab.resources import data_root

    return run_trial_cell(0, s, raw, str(setup.config_path), str(data_root()))


def evaluate_raw(setup, raws: list[dict]) -> tuple[list[dict], float | None, str]:
    """Each scenario's raw config run in this process; (rows, J or None, reason)."""
    rows = [_cell(setup, raw, s) for s, raw in enumerate(raws)]
    verdict = judge(setup.spec, rows)
    return rows, (verdict.values[0] if verdict.values else None), verdict.reason


def scenario_raws(setup, base: dict) -> list[dict]:
    """``base`` under each of the tune file's scenarios."""
    return [apply_overrides(base, list(sc), cwd=setup.cwd) for sc in setup.scenario_sets]


def largest_stable_ts(setup, nominal_raw: dict) -> float | None:
    """The largest period of :data:`TS_GRID` at which the nominal run ends ok, as do all the
    shorter ones [s] (None: not even the shortest)."""
    best = None
    for dt in TS_GRID:
        row = _cell(setup, apply_overrides(nominal_raw, [f"simulation.dt={dt}"]))
        if row.get("status") != "ok":
            break
        best = dt
    return best


def protocol_b_tune(name: str, source: Path, out: Path) -> Path:
    """Protocol B's tune file: protocol A's with the T_s = 3 ms scenario appended."""
    data = yaml.safe_load(source.read_text())
    data["scenarios"].append({"simulation.dt": 0.003})
    data["description"] = f"{data['description']}"
    path = out / "tunes" / f"{name}.yaml"
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    return path


def tuned_config(name: str, protocol: str, setup, best_yaml: Path, seed: int, j: float) -> str:
    """configs/zoo/<tuned|tuned_robust>/<name>.yaml: the base config extended by the sections
    best.yaml's tuned gains are in."""
    best = yaml.safe_load(best_yaml.read_text())
    sections = sorted({o.split("=", 1)[0].split(".")[0] for o in setup.overrides(_any(setup))})
    base = setup.config_path.resolve().relative_to(configs_dir().resolve())
    body = {"extends": f"../../{base.as_posix()}", "name": f"{ZOO[protocol]}_{name}"}
    for s in sections:
        body[s] = best[s]
    header = best_yaml.read_text().splitlines()[0].lstrip("# ")
    text = (
        f"# {setup.spec.description}, tuned by the tuned comparison's protocol {protocol} "
        f"(seed {seed}, the best of seeds 0-2; J = {j:.6g};\n# docs/studies.md). From its "
        f"best.yaml: {header}\n"
    )
    return text + yaml.safe_dump(body, sort_keys=False, default_flow_style=None)


def _any(setup) -> dict:
    return {d.name: d.spec.low for d in setup.dimensions}


def _history(out: Path) -> list[float | None]:
    import optuna

    from impedance_lab.tune.search import _values

    study = optuna.load_study(study_name="tune", storage=f"sqlite:///{out}/study.db")
    return _values(study)


def _best_rows(out: Path, number: int | None) -> list[dict]:
    """The best trial's rows as its study stored them (one per scenario)."""
    import optuna

    if number is None:
        return []
    study = optuna.load_study(study_name="tune", storage=f"sqlite:///{out}/study.db")
    return next(t for t in study.trials if t.number == number).user_attrs["rows"]


def run_one(name: str, tune: str | Path, protocol: str, seed: int, args) -> dict:
    """One tune (a search), its best's rows, and its gains' largest stable T_s."""
    from impedance_lab.tune.search import run_search

    setup = load_tune(tune)  # validated once: the search's steps use it as it is
    out = args.out / protocol / f"{name}-seed{seed}"
    result, search = run_search(setup, out, trials=args.cap, scheduler=args.scheduler, seed=seed,
                                progress=False, step=args.step)  # fmt: skip
    best_raw = setup.trial_raw(result.best_params, 0) if result.best_number is not None else None
    rows = _best_rows(out, result.best_number)
    ts = largest_stable_ts(setup, best_raw) if best_raw is not None else None
    entry = {
        "value": result.best_values[0] if result.best_values else None,
        "params": result.best_params,
        "gains": setup.overrides(result.best_params) if best_raw is not None else [],
        "trial": result.best_number,
        "trials": result.total,
        "infeasible": result.infeasible,
        "converged": search["converged"],
        "widenings": search["widenings"],
        "stopped_by": search["stopped_by"],
        "bounds": search["bounds"],
        "history": _history(out),
        "rows": [
            {k: r.get(k) for k in ("status", "max_abs_force_error", "max_abs_position_error_mm")}
            for r in rows
        ],
        "stable_ts": ts,
        "out": str(out),
    }
    print(f"{protocol} {name} seed {seed}: J {entry['value']} at trial {result.best_number} of "
          f"{result.total}, converged {search['converged']}, stable to {ts}", flush=True)  # fmt: skip
    return entry


def merge(folders: list[Path], out: Path, ship: bool) -> dict:
    """The results of several driver folders (e.g. one per seed, run side by side) as one:
    their seeds united, each protocol's best seed chosen again; written as a run's outputs
    (and with ``ship`` as the shipped configs, results and figures)."""
    names = {
        n.split("/", 1)[1]: p for n, p, _ in shipped_tunes() if n.startswith("tuned_comparison/")
    }
    merged: dict | None = None
    for folder in folders:
        r = json.loads((folder / "results.json").read_text())
        if merged is None:
            merged = r
            continue
        merged["seeds"] = sorted(set(merged["seeds"]) | set(r["seeds"]))
        for c, e in r["controllers"].items():
            m = merged["controllers"].setdefault(c, e)
            for pr in ("A", "B"):
                if pr in e:
                    m.setdefault(pr, {"seeds": {}})["seeds"].update(e[pr]["seeds"])
    assert merged is not None
    for c, e in merged["controllers"].items():
        for pr in ("A", "B"):
            if pr not in e:
                continue
            done = {s: v for s, v in e[pr]["seeds"].items() if v["value"] is not None}
            if not done:
                continue
            best = min(done, key=lambda s: (done[s]["value"], int(s)))
            e[pr]["best_seed"] = int(best)
            if ship:
                tune = names[c] if pr == "A" else protocol_b_tune(c, names[c], out / "B")
                dest = configs_dir() / "zoo" / ZOO[pr] / f"{c}.yaml"
                dest.parent.mkdir(exist_ok=True)
                dest.write_text(tuned_config(c, pr, load_tune(tune),
                                             Path(done[best]["out"]) / "best.yaml",
                                             int(best), done[best]["value"]))  # fmt: skip
    _write_outputs(merged, out, ship)
    return merged


def _write_outputs(results: dict, out: Path, ship: bool) -> None:
    out.mkdir(parents=True, exist_ok=True)
    text = json.dumps(results, indent=1)
    (out / "results.json").write_text(text)
    (out / "summary.md").write_text(markdown(results))
    plot_history(results, out / "history.png")
    plot_tradeoff(results, out / "tradeoff.png")
    if ship:
        RESULTS.parent.mkdir(exist_ok=True)
        RESULTS.write_text(text + "\n")
        figs = studies_dir() / "figures"
        (figs / "tuned_comparison.png").write_bytes((out / "history.png").read_bytes())
        (figs / "tuned_comparison_tradeoff.png").write_bytes((out / "tradeoff.png").read_bytes())


def main() -> None:
    """Run the tunes, then write the results, the summary and the figures."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path, required=True)
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--step", type=int, help="trials per step (default: the tune files')")
    ap.add_argument("--cap", type=int, help="trial cap per tune (default: the tune files')")
    ap.add_argument("--seeds", type=int, nargs="+", default=[0, 1, 2])
    ap.add_argument("--protocols", nargs="+", default=["A", "B"], choices=["A", "B"])
    ap.add_argument("--only", nargs="+", help="only these controllers")
    ap.add_argument("--ship", action="store_true")
    ap.add_argument("--merge", type=Path, nargs="+", help="unite these driver folders into OUT")
    args = ap.parse_args()
    if args.merge:
        print(markdown(merge(args.merge, args.out, args.ship)))
        return
    names = {
        n.split("/", 1)[1]: p for n, p, _ in shipped_tunes() if n.startswith("tuned_comparison/")
    }
    chosen = [c for c in ORDER if c in names and (not args.only or c in args.only)]
    from impedance_lab.sweep.engine import _client

    with _client(args.workers, None) as client:  # one cluster for every tune, ended by its ids
        args.scheduler = client.scheduler.address
        results = _run_all(args, names, chosen)
    _write_outputs(results, args.out, args.ship)
    print(markdown(results))


def _run_all(args, names: dict, chosen: list[str]) -> dict:
    """Seed by seed (so that every controller and protocol has a best after seed 0), protocol
    by protocol, controller by controller; results.json (and with --ship the shipped results
    and configs) rewritten after every tune."""
    results: dict = {"seeds": args.seeds, "step": args.step, "cap": args.cap,
                     "ts_grid": TS_GRID, "controllers": {}}  # fmt: skip
    if (args.out / "results.json").exists():
        results = json.loads((args.out / "results.json").read_text())
        results["seeds"] = sorted(set(results["seeds"]) | set(args.seeds))
    args.out.mkdir(parents=True, exist_ok=True)
    for c in chosen:
        setup = load_tune(names[c])
        entry = results["controllers"].setdefault(c, {"controller": setup.spec.description})
        if "one_rule" not in entry:
            _, one_j, one_reason = evaluate_raw(setup, scenario_raws(setup, setup.base))
            entry["one_rule"] = {"value": one_j, "reason": one_reason,
                                 "stable_ts": largest_stable_ts(setup, setup.base)}  # fmt: skip
    for seed in args.seeds:
        for protocol in args.protocols:
            for c in chosen:
                entry = results["controllers"][c]
                tune = names[c] if protocol == "A" else protocol_b_tune(c, names[c], args.out / "B")
                p = entry.setdefault(protocol, {"seeds": {}})
                p["seeds"][str(seed)] = run_one(c, tune, protocol, seed, args)
                done = {s: e for s, e in p["seeds"].items() if e["value"] is not None}
                if done:
                    best_seed = min(done, key=lambda s: done[s]["value"])
                    p["best_seed"] = int(best_seed)
                    if args.ship:
                        e = done[best_seed]
                        dest = configs_dir() / "zoo" / ZOO[protocol] / f"{c}.yaml"
                        dest.parent.mkdir(exist_ok=True)
                        dest.write_text(tuned_config(c, protocol, load_tune(tune),
                                                     Path(e["out"]) / "best.yaml",
                                                     int(best_seed), e["value"]))  # fmt: skip
                text = json.dumps(results, indent=1)
                (args.out / "results.json").write_text(text)
                if args.ship:
                    RESULTS.parent.mkdir(exist_ok=True)
                    RESULTS.write_text(text + "\n")
    return results


if __name__ == "__main__":
    main()
