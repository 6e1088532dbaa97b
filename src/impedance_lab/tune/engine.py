"""The tuning loop: Optuna's ask-and-tell, each trial's scenario cells as Dask tasks.

* **Cluster.** The sweep's (:func:`impedance_lab.sweep.engine._client`): an embedded
  LocalCluster on 127.0.0.1 (one single-threaded worker process per core, ended by their ids),
  or ``scheduler="tcp://host:8786"`` / ``DASK_SCHEDULER_ADDRESS``.
* **In flight.** As many trials as workers are asked at once; each trial's scenarios are one
  Dask task each. With one worker, trials run one after another, so a seeded study is
  repeatable.
* **Storage.** The study is Optuna's RDB storage on SQLite, ``DIR/study.db``. A trial's rows
  (one per scenario, every metric) are stored with it as user attributes before it is told:
  the database alone holds everything, and the tables are rebuilt from it.
* **Resume.** Rerunning into ``DIR`` continues until ``trials`` trials have finished in total.
  A trial left running by an interrupted run (Ctrl-C, SIGTERM, a killed driver) is closed as
  failed with ``interrupted`` set and is not counted; finished trials are never rerun.
* **Infeasible.** A trial any of whose scenarios does not end ``ok`` (or breaks a
  ``constraints.max`` bound) is stored with its ``reason`` (a user attribute) and told
  +∞ for every objective: the sampler learns to avoid its region (TPE ranks it among the
  worst; a failed trial would be ignored and the region sampled again), and it can never be
  the best. The tables show its value empty.
"""

from __future__ import annotations

import math
import sys
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import yaml

from ..outputs import write_text_atomic
from ..progress import Progress
from .objective import judge
from .spec import TuneError, TuneSetup, TuneSpec, load_tune, prepare

__all__ = ["STUDY_NAME", "TuneResult", "is_feasible", "run_tune"]

#: The study's name inside ``study.db``.
STUDY_NAME = "tune"


@dataclass
class TuneResult:
    """What a tune did.

    Attributes:
        out_dir: The tune's folder.
        total: Finished trials in the study (feasible or not).
        ran: Trials finished now.
        infeasible: Finished trials that are infeasible (over all trials).
        best_number: Optuna's number of the best trial (None if none is feasible).
        best_values: Its objective values.
        best_params: Its parameters (Optuna names -> values).
        written: The files written.
    """

    out_dir: Path
    total: int
    ran: int
    infeasible: int
    best_number: int | None
    best_values: tuple[float, ...] | None
    best_params: dict[str, float]
    written: list[Path]


def _identity(spec: TuneSpec, seed: int) -> dict:
    """What makes two runs the same study (everything but the trial budget)."""
    data = spec.model_dump(mode="json", by_alias=True)
    data.pop("trials")
    data["sampler"]["seed"] = seed
    return data


def _difference(old: Any, new: Any, where: str = "") -> str | None:
    if isinstance(old, dict) and isinstance(new, dict):
        for key in [*old, *(k for k in new if k not in old)]:
            sub = f"{where}.{key}" if where else str(key)
            if key not in old or key not in new:
                return sub
            found = _difference(old[key], new[key], sub)
            if found:
                return found
        return None
    if isinstance(old, list) and isinstance(new, list) and len(old) == len(new):
        for i, (a, b) in enumerate(zip(old, new, strict=True)):
            found = _difference(a, b, f"{where}[{i}]")
            if found:
                return found
        return None
    return None if old == new else (where or "(top level)")


def _check_folder(out: Path, identity: dict) -> None:
    existing = out / "tune.yaml"
    if existing.is_file():
        old = (yaml.safe_load(existing.read_text(encoding="utf-8")) or {}).get("tune")
        diff = _difference(old, identity)
        if diff is not None:
            raise TuneError(
                f"{out} holds another tune (its tune.yaml differs at {diff}); choose another --out"
            )
    elif out.exists() and (not out.is_dir() or any(out.iterdir())):
        raise TuneError(f"{out} exists and is not a tune folder; choose another --out")


def _sampler(spec: TuneSpec, seed: int):
    import optuna

    kind = spec.sampler.kind
    if kind == "random":
        return optuna.samplers.RandomSampler(seed=seed)
    if kind == "cmaes":
        return optuna.samplers.CmaEsSampler(seed=seed, warn_independent_sampling=False)
    return optuna.samplers.TPESampler(seed=seed)


def _suggest(trial, setup: TuneSetup) -> dict[str, float]:
    values: dict[str, float] = {}
    for d in setup.dimensions:
        p = d.spec
        if p.integer:
            values[d.name] = trial.suggest_int(
                d.name, math.ceil(p.low), math.floor(p.high), log=p.log
            )
        else:
            values[d.name] = trial.suggest_float(d.name, p.low, p.high, log=p.log)
    return values


class _Bar(Progress):
    """The tune's progress: trials, with the best value so far and the infeasible count."""

    def __init__(self, total: int, done: int, enabled: bool, out=sys.stderr):
        super().__init__(total, done, enabled, "trial", out)

    def update(self, best: str, infeasible: int) -> None:
        def line(p: Progress) -> str:
            return (
                f"tune: {p.done}/{p.total} trials, best {best}, {infeasible} infeasible, "
                f"{p.rate:.2f} trials/s"
            )

        self.advance(1, line, best=best, infeasible=infeasible)


def _storage(out: Path):
    import optuna

    return optuna.storages.RDBStorage(
        f"sqlite:///{(out / 'study.db').resolve()}",
        engine_kwargs={"connect_args": {"timeout": 60}},
    )


def _finished(study) -> tuple[list, list]:
    """(finished trials: feasible or infeasible, the infeasible ones)."""
    from optuna.trial import TrialState

    counted = study.get_trials(deepcopy=False, states=(TrialState.COMPLETE,))
    return counted, [t for t in counted if "reason" in t.user_attrs]


def is_feasible(trial) -> bool:
    """A finished trial whose every scenario ended ``ok`` within the constraints."""
    return "reason" not in trial.user_attrs


def _best_text(study, n_obj: int) -> str:
    from optuna.trial import TrialState

    done = [
        t for t in study.get_trials(deepcopy=False, states=(TrialState.COMPLETE,)) if is_feasible(t)
    ]
    if not done:
        return "—"
    if n_obj == 1:
        return f"{min(t.values[0] for t in done):.4g}"
    return f"{len(done)} feasible"


def run_tune(
    tune: str | Path | TuneSpec,
    out: str | Path,
    trials: int | None = None,
    workers: int | None = None,
    scheduler: str | None = None,
    seed: int | None = None,
    progress: bool = True,
    base_dir: str | Path | None = None,
    announce: Callable[[str], None] | None = None,
) -> TuneResult:
    """Tune a config's gains: run trials until ``trials`` have finished in ``out``'s study.

    Args:
        tune: A tune file, a shipped tune file's name (``tuned_comparison/dac``) or a
            :class:`TuneSpec`.
        out: The tune's folder (created; rerun into it to resume the same tune).
        trials: Total trials (default: the tune file's ``trials``).
        workers: Worker processes of the local cluster (default: one per core).
        scheduler: Address of an existing Dask scheduler (default ``DASK_SCHEDULER_ADDRESS``,
            else a local cluster).
        seed: The sampler's seed (default: the tune file's ``sampler.seed``).
        progress: Show progress on stderr.
        base_dir: Folder relative paths are resolved against (for a TuneSpec).
        announce: Called with one-line messages (default print to stderr when ``progress``).

    Raises:
        TuneError: An invalid tune file, option or folder (nothing has been written).
    """
    from ..sweep.engine import require_main_guard

    require_main_guard("run_tune()", scheduler)  # before the folder is made
    say = announce or (
        (lambda m: print(m, file=sys.stderr, flush=True)) if progress else (lambda m: None)
    )
    if trials is not None and trials < 1:
        raise TuneError(f"--trials: must be at least 1 (got {trials})")
    if workers is not None and workers < 1:
        raise TuneError(f"--workers: must be at least 1 (got {workers})")
    setup = (
        prepare(tune, base_dir or ".", "<TuneSpec>")
        if isinstance(tune, TuneSpec)
        else load_tune(tune)
    )
    spec = setup.spec
    target = trials if trials is not None else spec.trials
    seed = spec.sampler.seed if seed is None else seed
    out = Path(out)
    identity = _identity(spec, seed)
    _check_folder(out, identity)
    try:
        import optuna
    except ImportError:
        raise TuneError(
            "impedance-lab tune needs Optuna: pip install 'impedance_lab[tune]'"
        ) from None
    from optuna.trial import TrialState

    optuna.logging.set_verbosity(optuna.logging.WARNING)
    out.mkdir(parents=True, exist_ok=True)
    write_text_atomic(
        out / "tune.yaml",
        yaml.safe_dump(
            {"tune": identity, "source": str(setup.path or "<TuneSpec>")}, sort_keys=False
        ),
    )
    storage = _storage(out)
    n_obj = len(spec.objectives())
    study = optuna.create_study(
        storage=storage,
        study_name=STUDY_NAME,
        directions=["minimize"] * n_obj,
        sampler=_sampler(spec, seed),
        load_if_exists=True,
    )
    study_id = storage.get_study_id_from_name(STUDY_NAME)
    for t in study.get_trials(deepcopy=False, states=(TrialState.RUNNING, TrialState.WAITING)):
        trial_id = storage.get_trial_id_from_study_id_trial_number(study_id, t.number)
        storage.set_trial_user_attr(trial_id, "interrupted", True)
        storage.set_trial_state_values(trial_id, TrialState.FAIL)
    counted, infeasible = _finished(study)
    before = len(counted)
    if before:
        say(f"tune: {before} of {target} trials already done in {out}")
    bar = _Bar(target, min(before, target), progress)
    ran = 0
    try:
        if before < target:
            ran = _loop(study, setup, target - before, workers, scheduler, bar, n_obj, storage)
    finally:
        bar.close()
        from .tables import write_tables

        written = write_tables(out, study, setup)
    counted, infeasible = _finished(study)
    from .outputs import write_best, write_plots

    best = write_best(out, study, setup)
    written += ([best.path] if best is not None else []) + write_plots(out, study, setup)
    return TuneResult(
        out,
        len(counted),
        ran,
        len(infeasible),
        best.number if best else None,
        best.values if best else None,
        best.params if best else {},
        written,
    )


def _loop(study, setup: TuneSetup, n_new: int, workers, scheduler, bar, n_obj, storage) -> int:
    from dask.distributed import as_completed

    from ..resources import data_root
    from ..sweep.engine import _client
    from .worker import run_trial_cell

    root = str(data_root())
    source = str(setup.config_path)
    n_scen = len(setup.scenario_sets)
    study_id = storage.get_study_id_from_name(STUDY_NAME)
    asked = told = 0
    infeasible = len(_finished(study)[1])
    with _client(workers, scheduler) as client:
        n_workers = max(len(client.scheduler_info(n_workers=-1).get("workers", {})), 1)
        in_flight = max(1, min(workers or n_workers, n_workers))
        queue = as_completed()
        open_trials: dict[int, tuple[Any, dict[int, dict]]] = {}
        futures = []

        def ask() -> None:
            nonlocal asked
            trial = study.ask()
            values = _suggest(trial, setup)
            open_trials[trial.number] = (trial, {})
            asked += 1
            for s in range(n_scen):
                try:
                    raw = setup.trial_raw(values, s)
                except Exception as exc:  # cannot even form the config: an infeasible cell
                    row = {"trial": trial.number, "scenario": s, "status": "error"}
                    row["reason"] = " ".join(str(exc).split())
                    open_trials[trial.number][1][s] = row
                    continue
                f = client.submit(
                    run_trial_cell, trial.number, s, raw, source, root, pure=False, retries=2
                )
                f.cell = (trial.number, s)
                futures.append(f)
                queue.add(f)

        try:
            while asked < min(in_flight, n_new):
                ask()
            # A trial whose every cell failed before submission is complete already.
            while told < n_new:
                ready = [n for n, (_, rows) in open_trials.items() if len(rows) == n_scen]
                if not ready:
                    future = next(queue)
                    number, s = future.cell
                    try:
                        row = future.result()
                    except Exception as exc:  # the task failed even after retries
                        row = {"trial": number, "scenario": s, "status": "error"}
                        row["reason"] = (
                            f"task failed: {type(exc).__name__}: {' '.join(str(exc).split())}"
                        )
                    open_trials[number][1][s] = row
                    continue
                for number in ready:
                    trial, rows = open_trials.pop(number)
                    ordered = [rows[s] for s in range(n_scen)]
                    verdict = judge(setup.spec, ordered)
                    trial_id = storage.get_trial_id_from_study_id_trial_number(study_id, number)
                    storage.set_trial_user_attr(trial_id, "rows", ordered)
                    if verdict.values is None:
                        storage.set_trial_user_attr(trial_id, "reason", verdict.reason)
                        study.tell(trial, [math.inf] * n_obj)
                        infeasible += 1
                    else:
                        study.tell(trial, list(verdict.values))
                    told += 1
                    bar.update(_best_text(study, n_obj), infeasible)
                    if asked < n_new:
                        ask()
        finally:
            for f in futures:
                f.cancel()
    return told
