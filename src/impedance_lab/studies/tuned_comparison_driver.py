"""The tuned comparison: every controller tuned by the same protocol, twice (seeds 0 and 1).

    python -m impedance_lab.studies.tuned_comparison_driver --out runs/tuned_comparison [--workers 2] [--trials N]

For each tune file of the shipped study ``tuned_comparison`` (DAC, IAC, the exact-model
baseline and the five classics, one file each, sharing one sampler, budget, objective and
scenario set), this runs ``impedance-lab tune`` with seed 0 and seed 1 into
``OUT/<controller>-seed<s>``, evaluates each controller's one-rule config (configs/zoo, the
paper's gains) on the same scenarios and objective, then writes:

* ``OUT/summary.md``: the one-rule and the tuned objective per controller, both seeds, the
  tuned gains, and each scenario's max force and tangent errors at the tuned gains;
* ``OUT/summary.json``: the same numbers;
* ``OUT/history.png``: every tune's best-so-far curve (seed 0 solid, seed 1 dashed);
* with ``--write-configs``: ``configs/zoo/tuned/<controller>.yaml`` from each seed-0
  best.yaml (the base config extended by its tuned sections).

Rerunning into the same OUT resumes the tunes (finished trials are kept).
"""

from __future__ import annotations

import argparse
import io
import json
from pathlib import Path

import yaml

from impedance_lab.config.loading import validate_config
from impedance_lab.resources import configs_dir, shipped_tunes
from impedance_lab.tune import load_tune, run_tune
from impedance_lab.tune.objective import judge
from impedance_lab.tune.spec import _start
from impedance_lab.tune.worker import run_trial_cell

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
SCENARIOS = ["nominal", "K_e x 0.5", "K_e x 4", "payload 2 kg", "T_s = 2 ms"]


def evaluate(setup, values: dict) -> tuple[list[dict], tuple | None, str]:
    """Every scenario of ``values`` run in this process; (rows, objective values, reason)."""
    from impedance_lab.resources import data_root

    rows = [
        run_trial_cell(0, s, setup.trial_raw(values, s), str(setup.config_path), str(data_root()))
        for s in range(len(setup.scenario_sets))
    ]
    verdict = judge(setup.spec, rows)
    return rows, verdict.values, verdict.reason


def tuned_config(name: str, setup, best_yaml: Path) -> str:
    """configs/zoo/tuned/<name>.yaml: the base config extended by best.yaml's tuned sections."""
    best = yaml.safe_load(best_yaml.read_text())
    sections = sorted({d.key.split(".")[0] for d in setup.dimensions})
    base = setup.config_path.resolve().relative_to(configs_dir().resolve())
    body = {"extends": f"../../{base.as_posix()}", "name": f"tuned_{name}"}
    for s in sections:
        body[s] = best[s]
    header = best_yaml.read_text().splitlines()[0].lstrip("# ")
    text = (
        f"# {setup.spec.description}, tuned by 'impedance-lab tune tuned_comparison/{name}'\n"
        f"# (seed 0; see the docs' tuning page). From its best.yaml: {header}\n"
    )
    return text + yaml.safe_dump(body, sort_keys=False, default_flow_style=None)


def main() -> None:
    """Run the tunes, then write the summary."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path, required=True)
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--trials", type=int)
    ap.add_argument("--seeds", type=int, nargs="+", default=[0, 1])
    ap.add_argument("--only", nargs="+", help="only these controllers")
    ap.add_argument("--write-configs", action="store_true")
    args = ap.parse_args()
    names = {
        n.split("/", 1)[1]: n for n, _, _ in shipped_tunes() if n.startswith("tuned_comparison/")
    }
    chosen = [c for c in ORDER if c in names and (not args.only or c in args.only)]
    summary = {}
    for c in chosen:
        setup = load_tune(names[c])
        entry: dict = {"controller": setup.spec.description, "seeds": {}}
        resolved = validate_config(setup.base).model_dump(mode="json")
        rule = {d.name: _start(d, resolved) for d in setup.dimensions}
        rows, values, reason = evaluate(setup, rule)
        entry["one_rule"] = {"params": rule, "value": values[0] if values else None,
                             "reason": reason, "rows": rows}  # fmt: skip
        for seed in args.seeds:
            out = args.out / f"{c}-seed{seed}"
            result = run_tune(names[c], out, trials=args.trials, workers=args.workers,
                              seed=seed, progress=True)  # fmt: skip
            import optuna

            study = optuna.load_study(study_name="tune", storage=f"sqlite:///{out}/study.db")
            history, best = [], float("inf")
            for t in sorted(study.trials, key=lambda t: t.number):
                if t.values is not None:
                    best = min(best, t.values[0])
                history.append(best)
            best_rows: list = []
            if result.best_number is not None:
                best_trial = next(t for t in study.trials if t.number == result.best_number)
                best_rows = best_trial.user_attrs["rows"]
            entry["seeds"][seed] = {
                "value": result.best_values[0] if result.best_values else None,
                "params": result.best_params,
                "trial": result.best_number,
                "trials": result.total,
                "infeasible": result.infeasible,
                "history": history,
                "rows": best_rows,
            }
            print(f"{c} seed {seed}: best {entry['seeds'][seed]['value']} at trial "
                  f"{result.best_number} of {result.total}", flush=True)  # fmt: skip
            if args.write_configs and seed == args.seeds[0]:
                dest = configs_dir() / "zoo" / "tuned" / f"{c}.yaml"
                dest.parent.mkdir(exist_ok=True)
                dest.write_text(tuned_config(c, setup, out / "best.yaml"))
        summary[c] = entry
    args.out.mkdir(parents=True, exist_ok=True)
    (args.out / "summary.json").write_text(json.dumps(summary, indent=1, default=str))
    (args.out / "summary.md").write_text(markdown(summary, args.seeds))
    plot(summary, args.out / "history.png")
    print((args.out / "summary.md").read_text())


def _row_cells(rows: list[dict]) -> str:
    return " | ".join(
        f"{r['max_abs_force_error']:.2f} / {r['max_abs_position_error_mm']:.2f}"
        if r.get("status") == "ok" else r.get("status", "—")
        for r in rows
    )  # fmt: skip


def markdown(summary: dict, seeds: list[int]) -> str:
    """The summary tables."""
    s0 = seeds[0]
    lines = [
        "| controller | objective, one rule | tuned, seed "
        + " | seed ".join(map(str, seeds))
        + " | spread | "
        + " | ".join(f"{s}: max f err [N] / max y err [mm]" for s in SCENARIOS)
        + " |",
        "|---" * (3 + len(seeds) + len(SCENARIOS)) + "|",
    ]
    for entry in summary.values():
        vals = [entry["seeds"][s]["value"] for s in seeds]
        ok = [v for v in vals if v is not None]
        spread = (max(ok) - min(ok)) / min(ok) if len(ok) > 1 and min(ok) > 0 else float("nan")
        rule = entry["one_rule"]["value"]
        lines.append(
            f"| {entry['controller']} | {rule:.3f} | " if rule is not None
            else f"| {entry['controller']} | infeasible | "
        )  # fmt: skip
        lines[-1] += " | ".join(f"{v:.3f}" if v is not None else "—" for v in vals)
        lines[-1] += f" | {100 * spread:.1f} % | {_row_cells(entry['seeds'][s0]['rows'])} |"
    lines += ["", "One-rule gains, same scenarios (max f err [N] / max y err [mm]):", ""]
    for entry in summary.values():
        lines.append(f"- {entry['controller']}: {_row_cells(entry['one_rule']['rows'])}")
    lines += ["", "Tuned gains (seed " + str(s0) + "):", ""]
    for entry in summary.values():
        params = ", ".join(f"{k} = {v:.4g}" for k, v in entry["seeds"][s0]["params"].items())
        lines.append(f"- {entry['controller']}: {params}")
    return "\n".join(lines) + "\n"


def plot(summary: dict, path: Path) -> None:
    """Every tune's best-so-far curve."""
    from matplotlib.figure import Figure

    fig = Figure(figsize=(8, 5))
    ax = fig.add_subplot(1, 1, 1)
    for i, entry in enumerate(summary.values()):
        for j, (_seed, data) in enumerate(entry["seeds"].items()):
            h = [v if v != float("inf") else float("nan") for v in data["history"]]
            ax.plot(range(len(h)), h, color=f"C{i}", ls="-" if j == 0 else "--",
                    label=entry["controller"] if j == 0 else None)  # fmt: skip
    ax.set_yscale("log")
    ax.set_xlabel("trial")
    ax.set_ylabel("best so far [N]: max over scenarios of\nmax|Δf| + 1 N/mm · max|Δy|")
    ax.set_title("tuned_comparison: seed 0 solid, seed 1 dashed", fontsize=10)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=7, ncol=2)
    fig.tight_layout()
    buffer = io.BytesIO()
    fig.savefig(buffer, format="png", dpi=120)
    path.write_bytes(buffer.getvalue())


if __name__ == "__main__":
    main()
