"""A tune's results beside its database: ``best.yaml`` and the figures.

* ``best.yaml``: the best trial's nominal scenario (the first) as a complete, runnable config;
  ``impedance-lab run DIR/best.yaml`` gives that trial's nominal metrics exactly, from any
  folder and in any install (shipped URDFs and configs are named by their shipped names). For a Pareto
  study it is the front's trial with the smallest first objective.
* ``history.png``: every feasible trial's value and the best so far against the trial number
  (infeasible trials as red ticks on the top edge), one panel per objective.
* ``pareto.png``: for two objectives, every feasible trial and the Pareto front.
* ``importance.png``: parameter importances by Optuna's default evaluator
  (:func:`optuna.importance.get_param_importances`), for one objective, once at least two
  trials are feasible and there are at least two parameters.
"""

from __future__ import annotations

import io
import textwrap
from pathlib import Path
from typing import NamedTuple

from ..outputs import write_bytes_atomic, write_text_atomic
from .setup import TuneSetup

__all__ = ["Best", "best_trial", "write_best", "write_plots"]


class Best(NamedTuple):
    """The best trial.

    Attributes:
        number: Optuna's trial number.
        values: Its objective values.
        params: Its parameters (Optuna names -> values).
        path: Where best.yaml was written.
    """

    number: int
    values: tuple[float, ...]
    params: dict[str, float]
    path: Path


def best_trial(study):
    """The best feasible trial (None when there is none)."""
    from optuna.trial import TrialState

    done = [
        t
        for t in study.get_trials(deepcopy=False, states=(TrialState.COMPLETE,))
        if "reason" not in t.user_attrs
    ]
    if not done:
        return None
    if len(study.directions) == 1:
        return min(done, key=lambda t: (t.values[0], t.number))
    return min(_front(done), key=lambda t: (t.values[0], t.number))


def _front(done: list) -> list:
    """The non-dominated trials of ``done`` (every objective minimized)."""
    return [
        t
        for t in done
        if not any(
            all(a <= b for a, b in zip(o.values, t.values, strict=True)) and o.values != t.values
            for o in done
        )
    ]


def best_config_yaml(setup: TuneSetup, params: dict[str, float], header: str = "") -> str:
    """The nominal scenario's config of ``params`` as YAML (what best.yaml holds).

    Portable: a shipped URDF is named by its file name (``robot.urdf: puma560_planar.urdf``,
    which the loader finds in any install), never by this install's absolute path.
    """
    from ..config import config_to_yaml, validate_config
    from ..resources import shipped_urdf_name

    raw = setup.trial_raw(params, 0)
    raw["name"] = f"{raw.get('name', 'run')}_tuned"[:100]
    cfg = validate_config(raw, str(setup.config_path))
    names = {
        key: shipped_urdf_name(value)
        for key in ("urdf", "controller_urdf")
        if isinstance(value := getattr(cfg.robot, key), str)
    }
    shipped = {key: name for key, name in names.items() if name is not None}
    if shipped:
        cfg = cfg.model_copy(update={"robot": cfg.robot.model_copy(update=shipped)})
    return header + config_to_yaml(cfg)


def _config_label(setup: TuneSetup) -> str:
    """The tune's base config as the header names it: a shipped one by its name."""
    from ..resources import shipped_config_name

    return shipped_config_name(setup.config_path) or setup.spec.config


def write_best(out: Path, study, setup: TuneSetup) -> Best | None:
    """Write ``best.yaml`` (atomically) for the best trial so far."""
    t = best_trial(study)
    if t is None:
        return None
    values = tuple(float(v) for v in t.values)
    shown = ", ".join(f"{k} = {v:.6g}" for k, v in t.params.items())
    header = (
        f"# Best trial {t.number} of a tune of {_config_label(setup)}: objective "
        f"{', '.join(f'{v:.6g}' for v in values)}; {shown}.\n"
        "# Its nominal scenario (the tune file's first), complete: run it with "
        "'impedance-lab run best.yaml'.\n"
    )
    path = out / "best.yaml"
    write_text_atomic(path, best_config_yaml(setup, dict(t.params), header))
    return Best(t.number, values, dict(t.params), path)


def _save(fig, path: Path) -> Path:
    buffer = io.BytesIO()
    fig.savefig(buffer, format="png", dpi=120)
    write_bytes_atomic(path, buffer.getvalue())
    return path


def _label(setup: TuneSetup, i: int) -> str:
    obj = setup.spec.objectives()[i]
    terms = " + ".join((f"{w:g}·{m}" if w != 1 else m) for m, w in obj.weights().items())
    return f"{obj.aggregate} over scenarios of {terms}"


def write_plots(out: Path, study, setup: TuneSetup) -> list[Path]:
    """Write history.png, pareto.png (two objectives) and importance.png; returns the paths."""
    from optuna.trial import TrialState

    trials = sorted(study.get_trials(deepcopy=False), key=lambda t: t.number)
    finished = [t for t in trials if t.state == TrialState.COMPLETE]
    done = [t for t in finished if "reason" not in t.user_attrs]
    failed = [t for t in finished if "reason" in t.user_attrs]
    n_obj = len(study.directions)
    written = [_save(_history_figure(setup, done, failed, n_obj), out / "history.png")]
    if n_obj == 2 and done:
        written.append(_save(_pareto_figure(setup, done), out / "pareto.png"))
    if n_obj == 1 and len(done) >= 2 and len(setup.dimensions) >= 2:
        written.append(_save(_importance_figure(study, done), out / "importance.png"))
    return written


def _history_figure(setup: TuneSetup, done: list, failed: list, n_obj: int):
    """Every feasible trial's value and the best so far, infeasible ones as red ticks on top."""
    from matplotlib.figure import Figure

    fig = Figure(figsize=(6.4 * n_obj, 4.2))
    for i in range(n_obj):
        ax = fig.add_subplot(1, n_obj, i + 1)
        xs = [t.number for t in done]
        ys = [t.values[i] for t in done]
        ax.plot(xs, ys, ".", color="0.6", label="feasible trial")
        best, line = float("inf"), []
        for y in ys:
            best = min(best, y)
            line.append(best)
        ax.step(xs, line, where="post", color="C0", lw=2, label="best so far")
        if failed:
            ax.plot(
                [t.number for t in failed],
                [1.0] * len(failed),
                "|",
                color="red",
                ms=10,
                transform=ax.get_xaxis_transform(),
                label=f"infeasible ({len(failed)})",
            )
        if ys and min(ys) > 0 and max(ys) / min(ys) > 10:
            ax.set_yscale("log")
        ax.set_xlabel("trial")
        # Wrapped: a weighted sum of metrics is longer than the axis is tall.
        ax.set_ylabel(textwrap.fill(_label(setup, i), 48), fontsize=8)
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=7)
    fig.suptitle(
        f"tune of {_config_label(setup)}: {len(done)} feasible of {len(done) + len(failed)}"
    )
    fig.tight_layout()
    return fig


def _pareto_figure(setup: TuneSetup, done: list):
    """Every feasible trial of a two-objective study, and the Pareto front."""
    from matplotlib.figure import Figure

    front = {t.number for t in _front(done)}
    fig = Figure(figsize=(6.4, 4.8))
    ax = fig.add_subplot(1, 1, 1)
    others = [t for t in done if t.number not in front]
    ax.plot(
        [t.values[0] for t in others],
        [t.values[1] for t in others],
        ".",
        color="0.6",
        label="trial",
    )
    pts = sorted((t.values[0], t.values[1]) for t in done if t.number in front)
    ax.plot([p[0] for p in pts], [p[1] for p in pts], "o-", color="C3", label="Pareto front")
    ax.set_xlabel(textwrap.fill(_label(setup, 0), 80), fontsize=8)
    ax.set_ylabel(textwrap.fill(_label(setup, 1), 56), fontsize=8)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    return fig


def _importance_figure(study, done: list):
    """The parameters' importances (Optuna's default evaluator) over the feasible trials."""
    import optuna
    from matplotlib.figure import Figure

    feasible = optuna.create_study(directions=study.directions)  # in memory
    feasible.add_trials(done)
    importances = optuna.importance.get_param_importances(feasible)
    names = list(importances)[::-1]
    fig = Figure(figsize=(6.4, 0.5 * len(names) + 1.5))
    ax = fig.add_subplot(1, 1, 1)
    ax.barh(names, [importances[n] for n in names], color="C0")
    ax.set_xlabel("importance (Optuna's default evaluator) [-]")
    ax.grid(True, axis="x", alpha=0.3)
    fig.tight_layout()
    return fig
