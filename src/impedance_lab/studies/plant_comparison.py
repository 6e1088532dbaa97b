"""Does the tuned ranking of controllers survive another plant? (issue "a second physics")

    python -m impedance_lab.studies.plant_comparison --out runs/plant_comparison [--workers 2]

Every controller of the tuned comparison, with its tuned gains (``configs/zoo/tuned/``), runs
on three plants: Pinocchio's (eq. 3's wall), MuJoCo's with the matched contact, and MuJoCo's
with its native contact (:doc:`plants`). Each plant sees:

* the tuned comparison's scenarios (read from its tune files: nominal, K_e × 0.5, K_e × 4, a
  2 kg payload, T_s = 2 ms), judged by the same objective J (max over the scenarios of
  max|f_d − f_e| [N] + 1 N/mm · max|y_d − y| [mm]);
* the approach (impact) task: the arm starts 20 mm in front of the wall;
* a period grid: the largest T_s on :data:`PERIODS` below which every period runs ``ok``.

Each part is a sweep (Dask, resumable: rerunning into OUT keeps the cells done). It writes
``OUT/summary.json`` and ``OUT/summary.md``, whose sentences about the rankings are generated
from the numbers; ``--docs FILE`` also writes the Markdown include that docs/plants.md shows
(``docs/_study/plant_comparison.inc``) and its numbers beside it (``.json``), which a test
turns into the include again.
"""

from __future__ import annotations

import argparse
import json
import math
from itertools import combinations
from pathlib import Path

import yaml

from ..outputs import write_text_atomic
from ..resources import shipped_tunes
from .tuned_comparison_driver import ORDER

__all__ = ["PERIODS", "PLANTS", "main", "rank_changes", "summarize"]

#: The plants compared: (label, its overrides).
PLANTS = [
    ("pinocchio", {"simulation.plant": "pinocchio"}),
    ("mujoco matched", {"simulation.plant": "mujoco", "simulation.mujoco.contact": "matched"}),
    ("mujoco native", {"simulation.plant": "mujoco", "simulation.mujoco.contact": "native"}),
]
#: Control periods of the stability grid [s].
PERIODS = [0.001, 0.002, 0.003, 0.004, 0.005, 0.006, 0.008, 0.010]
#: The approach task: the tuned config started 20 mm in front of the wall (contact/_approach).
APPROACH = {
    "initial_state.q": None,
    "initial_state.ik": {"position": [0.412, -0.432], "elbow": 1},
    "initial_state.on_wall": False,
    "task.position.start": [0.412, -0.432],
    "task.position.goal": [0.412, 0.432],
}


def _set(overrides: dict) -> list[str]:
    return [
        f"{k}={yaml.safe_dump(v, default_flow_style=True).strip().removesuffix('...').strip()}"
        for k, v in overrides.items()
    ]


def _protocol() -> tuple[list[dict], dict]:
    """The tuned comparison's scenarios and objective weights (the same in every tune file)."""
    tunes = {name: path for name, path, _ in shipped_tunes()}
    specs = [yaml.safe_load(Path(tunes[f"tuned_comparison/{c}"]).read_text()) for c in ORDER]
    scenarios, metric = specs[0]["scenarios"], specs[0]["objective"]["metric"]
    for c, spec in zip(ORDER, specs, strict=True):
        if spec["scenarios"] != scenarios or spec["objective"]["metric"] != metric:
            raise SystemExit(f"plant_comparison: tuned_comparison/{c} has another protocol")
    return [s or {} for s in scenarios], metric


def _sweep(out: Path, name: str, overrides: dict, extra: dict | None, workers) -> list[dict]:
    """One sweep: every tuned controller × every plant, with ``overrides`` (and a grid)."""
    from ..sweep import run_sweep

    labels = [label for label, _ in PLANTS]
    spec = {
        "description": f"plant comparison: {name}",
        "configs": [f"zoo/tuned/{c}" for c in ORDER],
        "set": _set(overrides),
        "zip": {
            "description": labels,
            "simulation.plant": [o["simulation.plant"] for _, o in PLANTS],
            "simulation.mujoco.contact": [
                o.get("simulation.mujoco.contact", "matched") for _, o in PLANTS
            ],
        },
    }
    if extra:
        spec["grid"] = extra
    folder = out / name
    folder.mkdir(parents=True, exist_ok=True)
    path = folder.with_suffix(".yaml")
    if not path.exists():
        write_text_atomic(path, yaml.safe_dump(spec, sort_keys=False))
    return run_sweep(path, folder / "sweep", workers=workers, progress=False).rows


def _controller(row: dict) -> str:
    return str(row["config"]).rsplit("/", 1)[-1]


def _score(row: dict, metric: dict) -> float:
    if row.get("status") != "ok":
        return math.inf
    return sum(w * float(row[m]) for m, w in metric.items())


def rank_changes(reference: dict[str, float], other: dict[str, float]) -> list[tuple[str, str]]:
    """The pairs of controllers ordered one way by ``reference``'s J and the other by
    ``other``'s (ties and infinite pairs excluded)."""
    swapped = []
    for a, b in combinations(sorted(reference), 2):
        ra, rb, oa, ob = reference[a], reference[b], other[a], other[b]
        if math.inf in (ra, rb, oa, ob) or ra == rb or oa == ob:
            continue
        if (ra < rb) != (oa < ob):
            swapped.append((a, b) if ra < rb else (b, a))
    return swapped


def summarize(
    scenario_rows: list[list[dict]], approach: list[dict], periods: list[dict], metric: dict
) -> dict:
    """J, the errors, the approach's peak force and the largest stable T_s, per plant and
    controller, and the ranking changes against Pinocchio's plant."""
    labels = [label for label, _ in PLANTS]
    out: dict = {
        "plants": labels,
        "controllers": ORDER,
        "J": {},
        "approach_peak_force": {},
        "largest_stable_period": {},
        "force_error": {},
        "position_error_mm": {},
    }
    for label in labels:
        J, fe, pe, peak, edge = {}, {}, {}, {}, {}
        for c in ORDER:
            rows = [
                next(r for r in rows if r["description"] == label and _controller(r) == c)
                for rows in scenario_rows
            ]
            J[c] = max(_score(r, metric) for r in rows)
            fe[c] = max(
                float(r["max_abs_force_error"]) if r["status"] == "ok" else math.inf for r in rows
            )
            pe[c] = max(
                float(r["max_abs_position_error_mm"]) if r["status"] == "ok" else math.inf
                for r in rows
            )
            a = next(r for r in approach if r["description"] == label and _controller(r) == c)
            peak[c] = float(a["peak_force"]) if a["status"] == "ok" else math.inf
            stable = 0.0
            for dt in PERIODS:
                r = next(
                    r
                    for r in periods
                    if r["description"] == label
                    and _controller(r) == c
                    and float(r["simulation.dt"]) == dt
                )
                if r["status"] != "ok":
                    break
                stable = dt
            edge[c] = stable
        for key, value in (
            ("J", J),
            ("force_error", fe),
            ("position_error_mm", pe),
            ("approach_peak_force", peak),
            ("largest_stable_period", edge),
        ):
            out[key][label] = value
    out["swaps"] = {
        label: rank_changes(out["J"]["pinocchio"], out["J"][label]) for label in labels[1:]
    }
    return out


def _order(J: dict[str, float]) -> list[str]:
    return sorted(J, key=lambda c: (J[c], c))


def headline(summary: dict) -> list[str]:
    """The verdict sentences, generated from the numbers."""
    reference = _order(summary["J"]["pinocchio"])
    lines = [f"On Pinocchio's plant the tuned ranking by J is {', '.join(reference)}."]
    pairs = len(ORDER) * (len(ORDER) - 1) // 2
    for label, swaps in summary["swaps"].items():
        J = summary["J"][label]
        failed = [c for c in ORDER if math.isinf(J[c])]
        ranked = [c for c in _order(J) if not math.isinf(J[c])]
        if not swaps:
            verdict = f"On {label}, the ranking holds: no pair of the {pairs} swaps"
        else:
            named = ", ".join(f"{a}/{b}" for a, b in swaps)
            verdict = (
                f"On {label}, {len(swaps)} of the {pairs} pairs swap (the first of each pair "
                f"is ahead on Pinocchio, behind here: {named})"
            )
        if failed:
            verdict += f"; {', '.join(failed)} fail a scenario here (not ok), outside the ranking"
        lines.append(f"{verdict}. The order here is {', '.join(ranked)}.")
        edge, ours = (
            summary["largest_stable_period"][label],
            summary["largest_stable_period"]["pinocchio"],
        )
        same = [c for c in ORDER if edge[c] == ours[c]]
        lines.append(
            f"Its largest stable T_s equals Pinocchio's for {len(same)} of {len(ORDER)} controllers."
        )
    return lines


def _number(value: float, form: str) -> str:
    return "not ok" if math.isinf(value) else form.format(value)


def _period(value: float) -> str:
    return f"< {1e3 * PERIODS[0]:.0f}" if value == 0.0 else f"{1e3 * value:.0f}"


def markdown(summary: dict) -> str:
    labels = summary["plants"]
    head = (
        "| controller | "
        + " | ".join(f"J {p}" for p in labels)
        + " | "
        + " | ".join(f"T_s max {p} [ms]" for p in labels)
        + " | "
        + " | ".join(f"approach peak {p} [N]" for p in labels)
        + " |"
    )
    rule = "|---" * (1 + 3 * len(labels)) + "|"
    rows = []
    for c in ORDER:
        cells = [_number(summary["J"][p][c], "{:.3f}") for p in labels]
        cells += [_period(summary["largest_stable_period"][p][c]) for p in labels]
        cells += [_number(summary["approach_peak_force"][p][c], "{:.1f}") for p in labels]
        rows.append(f"| {c} | " + " | ".join(cells) + " |")
    text = "\n".join(["- " + s for s in headline(summary)])
    return f"{text}\n\n{head}\n{rule}\n" + "\n".join(rows) + "\n"


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="python -m impedance_lab.studies.plant_comparison")
    ap.add_argument("--out", required=True, type=Path)
    ap.add_argument("--workers", type=int, default=None)
    ap.add_argument("--docs", type=Path, default=None, help="also write this Markdown include")
    args = ap.parse_args(argv)
    scenarios, metric = _protocol()
    scenario_rows = [
        _sweep(args.out, f"scenario-{i}", s, None, args.workers) for i, s in enumerate(scenarios)
    ]
    approach = _sweep(args.out, "approach", APPROACH, None, args.workers)
    periods = _sweep(args.out, "periods", {}, {"simulation.dt": PERIODS}, args.workers)
    summary = summarize(scenario_rows, approach, periods, metric)
    write_text_atomic(args.out / "summary.json", json.dumps(summary, indent=1) + "\n")
    text = markdown(summary)
    write_text_atomic(args.out / "summary.md", text)
    if args.docs is not None:  # the include and the numbers it was made from
        write_text_atomic(args.docs, text)
        write_text_atomic(args.docs.with_suffix(".json"), json.dumps(summary, indent=1) + "\n")
    print(text)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
