"""The tuning loop: Optuna's ask-and-tell, each trial's scenario cells as Dask tasks.

* **Cluster.** The sweep's (:func:`impedance_lab.sweep.engine._client`): an embedded
  LocalCluster on 127.0.0.1 (one single-threaded worker process per core, ended by their ids),
  or ``scheduler="tcp://host:8786"`` / ``DASK_SCHEDULER_ADDRESS``.
* **In flight.** ``in_flight`` trials are open at once (default: one per worker), each
  trial's scenarios one Dask task each; they are told in trial order (:func:`_loop`), and
  each trial's randomness is derived from (seed, trial number) (:func:`_sampler`), so a
  seeded study is repeatable for a given ``in_flight``, whatever the workers' timing.
* **Storage.** The study is Optuna's RDB storage on SQLite, ``DIR/study.db``. A trial's rows
  (one per scenario, every metric) are stored with it as user attributes as soon as its last
  cell returns, before it is told: the database alone holds everything, and the tables are
  rebuilt from it. ``study.db`` also holds the study's fingerprint and ``in_flight``
  (:mod:`.folder`); ``DIR`` is locked while a tune runs into it.
* **Resume.** Rerunning into ``DIR`` continues until ``trials`` trials have finished in total.
  Trials an interrupted run (Ctrl-C, SIGTERM, kill -9) left open are taken back with their
  parameters, so nothing is replayed: the resumed study equals an uninterrupted one.
* **Infeasible.** A trial any of whose scenarios does not end ``ok`` (or breaks a
  ``constraints.max`` bound) is stored with its ``reason`` (a user attribute) and told
  +∞ for every objective: the sampler learns to avoid its region (TPE ranks it among the
  worst; a failed trial would be ignored and the region sampled again), and it can never be
  the best. The tables show its value empty.
"""

from __future__ import annotations

import contextlib
import math
import sys
import zlib
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import yaml

from ..exceptions import PluginFailure
from ..outputs import write_text_atomic
from ..progress import Progress
from .objective import judge
from .spec import (
    TuneError,
    TuneSetup,
    TuneSpec,
    check_options,
    check_scheduler,
    load_tune,
    prepare,
)

__all__ = ["PLUGIN_STOP_TRIALS", "STUDY_NAME", "TuneResult", "is_feasible", "run_tune"]

#: The study's name inside ``study.db``.
STUDY_NAME = "tune"
#: A study stops when a user's plug-in failed in every one of its first this many trials.
PLUGIN_STOP_TRIALS = 5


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


def _derive(seed: int, number: int, what: str) -> int:
    """A seed in 0…2³²−1 for one draw of one trial: a function of (seed, trial number, what)
    only, so that a trial draws the same numbers whichever process asks it, first or after
    a resume."""
    import numpy as np

    entropy = [seed & 0xFFFFFFFFFFFFFFFF, number, zlib.crc32(what.encode("utf-8"))]
    return int(np.random.SeedSequence(entropy).generate_state(1)[0])


def _make_sampler(kind: str, seed: int, constant_liar: bool):
    import warnings

    import optuna

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # Optuna's experimental-feature notices
        if kind == "random":
            return optuna.samplers.RandomSampler(seed=seed)
        if kind == "cmaes":
            return optuna.samplers.CmaEsSampler(seed=seed, warn_independent_sampling=False)
        return optuna.samplers.TPESampler(seed=seed, constant_liar=constant_liar)


def _stem(tune: str | Path | TuneSpec) -> str:
    """The default folder's name: the tune file's stem (``dac`` for ``tuned_comparison/dac``),
    ``tune`` for a TuneSpec (as a sweep's, :func:`impedance_lab.sweep.engine._stem`)."""
    if isinstance(tune, TuneSpec):
        return "tune"
    name = Path(str(tune)).name
    return name.rsplit(".", 1)[0] if name.endswith((".yaml", ".yml")) else name


def _sampler(spec: TuneSpec, seed: int, in_flight: int):
    """The study's sampler: the tune file's kind, its randomness derived per trial.

    Each draw (a trial's joint "relative" sample, or one parameter's independent sample) is
    made by a fresh sampler of the file's kind seeded by :func:`_derive` from (seed, trial
    number, what is drawn); everything else it uses is the study's history, which
    the loop makes the same in every run (trials are told in trial order, see
    :func:`_loop`). So a resumed study asks the very trials an uninterrupted one would,
    instead of starting the seeded sequence again. TPE runs with the constant liar
    (running trials count as the worst) when several trials are in flight.
    """
    import optuna

    kind = spec.sampler.kind
    liar = in_flight > 1

    class TrialSeeded(optuna.samplers.BaseSampler):
        def __init__(self) -> None:
            self._base = _make_sampler(kind, seed, liar)

        def _at(self, trial, what: str):
            return _make_sampler(kind, _derive(seed, trial.number, what), liar)

        def infer_relative_search_space(self, study, trial):
            return self._at(trial, "relative").infer_relative_search_space(study, trial)

        def sample_relative(self, study, trial, search_space):
            inner = self._at(trial, "relative")
            inner.infer_relative_search_space(study, trial)  # TPE keeps its groups from it
            return inner.sample_relative(study, trial, search_space)

        def sample_independent(self, study, trial, param_name, param_distribution):
            inner = self._at(trial, f"param:{param_name}")
            return inner.sample_independent(study, trial, param_name, param_distribution)

        def before_trial(self, study, trial) -> None:
            self._base.before_trial(study, trial)

        def after_trial(self, study, trial, state, values) -> None:
            self._base.after_trial(study, trial, state, values)

        def reseed_rng(self) -> None:  # the seeds are derived per trial: nothing to reseed
            pass

    return TrialSeeded()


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
    out: str | Path | None = None,
    trials: int | None = None,
    workers: int | None = None,
    scheduler: str | None = None,
    seed: int | None = None,
    progress: bool = True,
    base_dir: str | Path | None = None,
    announce: Callable[[str], None] | None = None,
    in_flight: int | None = None,
    restart: bool = False,
    adjust: Callable[[TuneSetup], TuneSetup] | None = None,
) -> TuneResult:
    """Tune a config's gains: run trials until ``trials`` have finished in ``out``'s study.

    Args:
        tune: A tune file, a shipped tune file's name (``tuned_comparison/dac``) or a
            :class:`TuneSpec`.
        out: The tune's folder (created; rerun into it to resume the same tune). Default: a
            new ``runs/<tune>-<time>``, as a sweep's.
        trials: Total trials (default: the tune file's ``trials``).
        workers: Worker processes of the local cluster (default: one per core).
        scheduler: Address of an existing Dask scheduler (default ``DASK_SCHEDULER_ADDRESS``,
            else a local cluster).
        seed: The sampler's seed (default: the tune file's ``sampler.seed``).
        progress: Show progress on stderr.
        base_dir: Folder relative paths are resolved against (for a TuneSpec).
        announce: Called with one-line messages and warnings (default: stderr; progress
            lines only when ``progress``).
        in_flight: Trials in flight at once (default: one per worker; a resumed study keeps
            the number it was started with). A seeded study is repeatable for a given value.
        restart: Move a study already in ``out`` aside (into ``out/previous-<UTC time>/``)
            and start a new one.
        adjust: Applied to the validated setup before the study opens (the widened bounds
            of :mod:`.search`; the fingerprint is the tune file's own).

    Raises:
        TuneError: An invalid tune file, option or folder, a damaged folder, a folder in use
            by another tune, or a study of another experiment (nothing has been written).
        PluginFailure: A user's plug-in failed in every one of the first
            :data:`PLUGIN_STOP_TRIALS` trials this run told (the study keeps them).
        SchedulerError: A malformed scheduler address, or one that does not answer (nothing
            has been written).
    """
    from ..sweep.engine import _client, _holder, _locked, require_main_guard
    from . import folder as tf

    require_main_guard("run_tune()", scheduler)  # before the folder is made

    def _stderr(m: str) -> None:
        print(m, file=sys.stderr, flush=True)

    warn = announce or _stderr
    say = announce or (_stderr if progress else (lambda m: None))
    check_options(trials, workers, seed)
    if in_flight is not None and in_flight < 1:
        raise TuneError(f"--in-flight: must be at least 1 (got {in_flight})")
    setup = (
        prepare(tune, base_dir or ".", "<TuneSpec>")
        if isinstance(tune, TuneSpec)
        else load_tune(tune)
    )
    if adjust is not None:
        setup = adjust(setup)
    spec = setup.spec
    target = trials if trials is not None else spec.trials
    seed = spec.sampler.seed if seed is None else seed
    try:
        import optuna
    except ImportError:
        raise TuneError(
            "impedance-lab tune needs Optuna: pip install 'impedance_lab[tune]'"
        ) from None

    check_scheduler(scheduler)
    if out is None:  # reserved only now, when every check has passed
        from ..outputs import default_out_dir

        out = default_out_dir(_stem(tune))
    out = Path(out)

    # Everything below, up to the lock, only reads.
    fingerprint = tf.fingerprint(setup, seed)
    db_path = out / "study.db"
    # A running tune's folder is refused before it is read: its state changes under us.
    pid = _holder(out / ".lock") if out.is_dir() else None
    if pid is not None:
        raise tf.TuneBusy(out, pid if pid > 0 else None)
    if restart:
        tf.check_entries(out, restart=True)  # a damaged study may be moved aside
        state = tf.FolderState()
    else:
        state = tf.inspect_folder(out, fingerprint)
        tf.check_in_flight(db_path, state.in_flight, in_flight)
    needs_cluster = restart or state.deferred or state.complete < target
    cluster = _client(workers, scheduler) if needs_cluster else None
    optuna.logging.set_verbosity(optuna.logging.WARNING)
    with cluster or contextlib.nullcontext() as client:
        n_workers = (
            max(len(client.scheduler_info(n_workers=-1).get("workers", {})), 1) if client else 1
        )

        def busy(holder: int | None) -> Exception:
            return tf.TuneBusy(out, holder)

        def stale(holder: int) -> None:
            warn(
                f"tune: warning: {out}/.lock was left by process {holder}, which is no longer "
                "running (killed?); taking the folder over"
            )

        with _locked(out, busy=busy, stale=stale):
            if restart:
                aside = tf.move_aside(out)
                if aside is not None:
                    say(f"tune: --restart: the previous study of {out} is now in {aside}")
            # Under the lock: the folder may have changed since it was read.
            state = tf.inspect_folder(out, fingerprint)
            if state.deferred:  # a hot journal: read again by a writer, which rolls it back
                state = tf.read_study(db_path, "rw")
                diff = tf.difference(state.fingerprint, fingerprint) if state.fingerprint else None
                if diff is not None:
                    raise tf.TuneMismatch(db_path, *diff)
            tf.check_in_flight(db_path, state.in_flight, in_flight)
            flight = state.in_flight or in_flight or (workers or n_workers)
            return _run_locked(out, setup, fingerprint, seed, target, flight, client, progress, say)


def _run_locked(out, setup, fingerprint, seed, target, flight, client, progress, say):
    """The tune in its locked folder: open (or create) the study, run, write the outputs."""
    import optuna

    from . import folder as tf

    spec = setup.spec
    storage = _storage(out)
    n_obj = len(spec.objectives())
    study = optuna.create_study(
        storage=storage,
        study_name=STUDY_NAME,
        directions=["minimize"] * n_obj,
        sampler=_sampler(spec, seed, flight),
        load_if_exists=True,
    )
    if tf.FINGERPRINT_KEY not in study.user_attrs:  # a new study (or one created, then killed)
        study.set_user_attr(tf.IN_FLIGHT_KEY, flight)
        study.set_user_attr(tf.FINGERPRINT_KEY, fingerprint)
    write_text_atomic(
        out / "tune.yaml",
        yaml.safe_dump(
            {
                "tune": fingerprint["tune"],
                "in_flight": flight,
                "source": str(setup.path or "<TuneSpec>"),
                "fingerprint": fingerprint,
            },
            sort_keys=False,
        ),
    )
    counted, _ = _finished(study)
    before = len(counted)
    if before:
        say(f"tune: {before} of {target} trials already done in {out}")
    bar = _Bar(target, min(before, target), progress)
    ran = 0
    try:
        if before < target:
            ran = _loop(study, setup, target, flight, client, bar, n_obj, storage, out)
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


class _StudyStopped(PluginFailure):
    """A user's plug-in that failed in every one of the first trials: the study stops."""

    def __init__(self, message: str, plugin: str, hook: str, frames_text: str = "") -> None:
        super().__init__(message, plugin, hook)
        self.frames_text = frames_text

    def __reduce__(self):
        return (type(self), (str(self), self.plugin, self.hook, self.frames_text))

    def format_frames(self) -> str:
        return self.frames_text


def _plugin_failure(rows: list[dict]) -> dict | None:
    """The first plug-in failure among a trial's rows (None if no cell failed in a plug-in)."""
    for row in rows:
        failure = row.get("plugin_failure")
        if isinstance(failure, dict):
            return failure
    return None


def _loop(study, setup: TuneSetup, target: int, flight: int, client, bar, n_obj, storage, out):
    """Ask, run and tell until ``target`` trials are finished; returns how many were told.

    * **Window.** At most ``flight`` trials are open (asked, not yet told). Trials are told in
      trial order: trial n is told when it and every earlier trial have finished, and trial
      n + ``flight`` is asked right after. So the sampler sees the same history at every ask
      (trials 0…n told, the rest of the window running) whatever the workers' timing, and a
      seeded study is repeatable for a given ``flight``.
    * **Durability.** A trial's rows are stored with it (a user attribute) the moment its last
      cell returns, told or not: an interruption loses no finished trial. Trials still open
      are left RUNNING with their parameters in ``study.db``.
    * **Resume.** A RUNNING trial found at the start is taken back into the window, in trial
      order, with its stored parameters (a parameter its asking process did not store yet is
      drawn again from the same derived seed, so it is the same): its stored rows are used,
      or its cells run again. No trial is asked twice and none is added.
    * **A failing plug-in.** When each of the first :data:`PLUGIN_STOP_TRIALS` trials told
      here has a cell whose user plug-in failed, the study stops with that plug-in's error.
    """
    from dask.distributed import as_completed
    from optuna.trial import TrialState

    from ..resources import data_root
    from .worker import run_trial_cell

    root = str(data_root())
    source = str(setup.config_path)
    n_scen = len(setup.scenario_sets)
    study_id = storage.get_study_id_from_name(STUDY_NAME)
    complete = len(_finished(study)[0])
    infeasible = len(_finished(study)[1])
    stop_after = min(PLUGIN_STOP_TRIALS, target - complete)
    plugin_flags: list[dict | None] = []
    queue = as_completed()
    window: dict[int, dict[int, dict]] = {}  # trial number -> scenario -> row
    futures: list = []
    told = 0

    def trial_id(number: int) -> int:
        return storage.get_trial_id_from_study_id_trial_number(study_id, number)

    def submit(number: int, values: dict[str, float]) -> None:
        window[number] = {}
        for s in range(n_scen):
            try:
                raw = setup.trial_raw(values, s)
            except Exception as exc:  # cannot even form the config: an infeasible cell
                row = {"trial": number, "scenario": s, "status": "error"}
                row["reason"] = " ".join(str(exc).split())
                window[number][s] = row
                continue
            f = client.submit(run_trial_cell, number, s, raw, source, root, pure=False, retries=2)
            f.cell = (number, s)
            futures.append(f)
            queue.add(f)
        if len(window[number]) == n_scen:
            store(number)

    def store(number: int) -> None:
        rows = [window[number][s] for s in range(n_scen)]
        storage.set_trial_user_attr(trial_id(number), "rows", rows)

    # Trials a previous run left open, taken back in trial order.
    for t in sorted(
        study.get_trials(deepcopy=False, states=(TrialState.RUNNING, TrialState.WAITING)),
        key=lambda t: t.number,
    ):
        if complete + len(window) >= target:
            break  # beyond this run's budget: left as they are for a later, larger one
        values = dict(t.params)
        if any(d.name not in values for d in setup.dimensions):
            import optuna

            study._thread_local.cached_all_trials = None
            values = _suggest(optuna.trial.Trial(study, t._trial_id), setup)
        rows = t.user_attrs.get("rows")
        if isinstance(rows, list) and len(rows) == n_scen:
            window[t.number] = {s: rows[s] for s in range(n_scen)}
        else:
            submit(t.number, {d.name: values[d.name] for d in setup.dimensions})

    from ..interrupts import raise_pending

    try:
        while complete < target:
            raise_pending()  # a Ctrl-C or SIGTERM swallowed in a clean-up callback
            while len(window) < flight and complete + len(window) < target:
                trial = study.ask()
                submit(trial.number, _suggest(trial, setup))
            head = min(window)
            if len(window[head]) < n_scen:
                future = next(queue)
                number, s = future.cell
                try:
                    row = future.result()
                except Exception as exc:  # the task failed even after retries
                    row = {"trial": number, "scenario": s, "status": "error"}
                    row["reason"] = (
                        f"task failed: {type(exc).__name__}: {' '.join(str(exc).split())}"
                    )
                if number in window:
                    window[number][s] = row
                    if len(window[number]) == n_scen:
                        store(number)
                continue
            got = window.pop(head)
            rows = [got[s] for s in range(n_scen)]
            verdict = judge(setup.spec, rows)
            if verdict.values is None:
                storage.set_trial_user_attr(trial_id(head), "reason", verdict.reason)
                study.tell(head, [math.inf] * n_obj)
                infeasible += 1
            else:
                study.tell(head, list(verdict.values))
            complete += 1
            told += 1
            bar.update(_best_text(study, n_obj), infeasible)
            if len(plugin_flags) < stop_after:
                plugin_flags.append(_plugin_failure(rows))
                first = plugin_flags[0]
                if len(plugin_flags) == stop_after and all(plugin_flags) and first is not None:
                    raise _StudyStopped(
                        f"tune stopped: a user's plug-in failed in every one of the first "
                        f"{stop_after} trials (they are kept in {out / 'study.db'}): "
                        f"{first['message']}",
                        first.get("plugin", ""),
                        first.get("hook", ""),
                        first.get("frames", ""),
                    )
    finally:
        for f in futures:
            f.cancel()
    return told
