"""The tuning loop: Optuna's ask-and-tell, each trial's scenario cells as Dask tasks.

* **Cluster.** The sweep's (:func:`impedance_lab.sweep.engine._client`): an embedded
  LocalCluster on 127.0.0.1 (one single-threaded worker process per core, ended by their ids),
  or ``scheduler="tcp://host:8786"`` / ``DASK_SCHEDULER_ADDRESS``.
* **In flight.** ``in_flight`` trials are open at once (default: one per worker), each
  trial's scenarios one Dask task (a batch: their compiled loops run together on the C++
  threads of :func:`~impedance_lab.sweep.cluster.task_threads`); they are told in trial order
  (:class:`~.window.Window`), and each trial's randomness is derived from (seed, trial
  number) (:func:`~.sampling.sampler`), so a seeded study is repeatable for a given
  ``in_flight``, whatever the workers' timing, their number or their threads.
* **Storage.** The study is Optuna's RDB storage on SQLite, ``DIR/study.db``. A trial's rows
  (one per scenario, every metric) are stored with it as user attributes as soon as its last
  cell returns, before it is told: the database alone holds everything, and the tables are
  rebuilt from it. ``study.db`` also holds the study's fingerprint and ``in_flight``
  (:mod:`.folder`); ``DIR`` is locked while a tune runs into it. While it runs, ``study.db``
  is in SQLite's WAL journal mode, switched back at the end (:mod:`.study`).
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
import sys
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import yaml

from ..outputs import default_out_dir, write_text_atomic
from ..progress import Progress
from .errors import TuneError
from .loading import load_tune
from .options import check_options, check_scheduler
from .sampling import derive as _derive  # noqa: F401  (re-exported)
from .sampling import sampler as _sampler
from .sampling import suggest as _suggest  # noqa: F401  (re-exported)
from .schema import TuneSpec
from .setup import TuneSetup
from .study import STUDY_NAME, is_feasible
from .study import finished as _finished
from .study import storage as _storage
from .validate import prepare
from .window import _plugin_failure, _StudyStopped  # noqa: F401  (re-exported)

__all__ = ["PLUGIN_STOP_TRIALS", "STUDY_NAME", "TuneResult", "is_feasible", "run_tune"]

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


def _stem(tune: str | Path | TuneSpec | TuneSetup) -> str:
    """The default folder's name: the tune file's stem (``dac`` for ``tuned_comparison/dac``),
    ``tune`` for a TuneSpec (as a sweep's, :func:`impedance_lab.sweep.engine._stem`)."""
    if isinstance(tune, TuneSetup):
        if tune.path is None:
            return "tune"
        tune = tune.path
    if isinstance(tune, TuneSpec):
        return "tune"
    name = Path(str(tune)).name
    return name.rsplit(".", 1)[0] if name.endswith((".yaml", ".yml")) else name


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


def run_tune(
    tune: str | Path | TuneSpec | TuneSetup,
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
        tune: A tune file, a shipped one's name (``tuned_comparison/dac``), a TuneSpec, or a
            TuneSetup (:func:`load_tune`'s, used as it is: validated once, at load).
        out: The tune's folder (created; rerun into it to resume the same tune). Default: a
            new ``runs/<tune>-<time>``, as a sweep's.
        trials: Total trials (default: the tune file's ``trials``).
        workers: Worker processes of the local cluster (default: one per core).
        scheduler: Address of an existing Dask scheduler (default ``DASK_SCHEDULER_ADDRESS``,
            else a local cluster).
        seed: The sampler's seed (default: the tune file's ``sampler.seed``).
        progress: Show progress on stderr.
        base_dir: Folder relative paths are resolved against (for a TuneSpec).
        announce: Called with one-line messages and warnings (default: stderr).
        in_flight: Trials in flight at once (default: one per worker; a resumed study keeps
            the number it was started with). A seeded study is repeatable for a given value.
        restart: Move a study in ``out`` aside (``out/previous-<UTC time>/``), start anew.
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
    from ..sweep.engine import require_main_guard

    require_main_guard("run_tune()", scheduler)  # before the folder is made
    warn, say = _speakers(announce, progress)
    setup, target, seed = _load(tune, base_dir, trials, workers, seed, in_flight, adjust)
    check_scheduler(scheduler)
    if out is None:  # reserved only now, when every check has passed
        out = default_out_dir(_stem(tune))
    job = _Job(Path(out), setup, seed, target, workers, scheduler, in_flight, progress, say)
    job.check(restart)
    cluster = _client_for(workers, scheduler) if job.needs_cluster(restart) else None
    import optuna

    optuna.logging.set_verbosity(optuna.logging.WARNING)
    with cluster or contextlib.nullcontext() as client:
        return job.run(client, restart, warn)


def _load(
    tune, base_dir, trials, workers, seed, in_flight, adjust=None
) -> tuple[TuneSetup, int, int]:
    """The checked options and the validated tune: (setup, trials to reach, seed)."""
    check_options(trials, workers, seed)
    if in_flight is not None and in_flight < 1:
        raise TuneError(f"--in-flight: must be at least 1 (got {in_flight})")
    if isinstance(tune, TuneSetup):
        setup = tune
    elif isinstance(tune, TuneSpec):
        setup = prepare(tune, base_dir or ".", "<TuneSpec>")
    else:
        setup = load_tune(tune)
    if adjust is not None:
        setup = adjust(setup)
    spec = setup.spec
    try:
        import optuna  # noqa: F401
    except ImportError:
        raise TuneError(
            "impedance-lab tune needs Optuna: pip install 'impedance_lab[tune]'"
        ) from None
    target = trials if trials is not None else spec.trials
    return setup, target, spec.sampler.seed if seed is None else seed


def _speakers(announce, progress: bool) -> tuple[Callable[[str], None], Callable[[str], None]]:
    """(warn, say): ``announce``, else stderr (``say`` only when ``progress``)."""
    from ..sweep.engine import _speakers as speakers

    return speakers(announce, progress)


def _client_for(workers, scheduler):
    from ..sweep.engine import _client

    return _client(workers, scheduler)


@dataclass
class _Job:
    """One run of a tune into its folder: the checks that only read, then the locked run."""

    out: Path
    setup: TuneSetup
    seed: int
    target: int
    workers: int | None
    scheduler: str | None
    in_flight: int | None
    progress: bool
    say: Callable[[str], None]

    def __post_init__(self) -> None:
        from . import folder as tf

        self.fingerprint = tf.fingerprint(self.setup, self.seed)
        self.db_path = self.out / "study.db"
        self.state: Any = None  # the folder's FolderState, read by check()

    def check(self, restart: bool) -> None:
        """Everything up to the lock, reading only: a running tune's folder is refused before
        it is read (its state changes under us)."""
        from ..sweep.engine import _holder
        from . import folder as tf

        pid = _holder(self.out / ".lock") if self.out.is_dir() else None
        if pid is not None:
            raise tf.TuneBusy(self.out, pid if pid > 0 else None)
        if restart:
            tf.check_entries(self.out, restart=True)  # a damaged study may be moved aside
            self.state = tf.FolderState()
        else:
            self.state = tf.inspect_folder(self.out, self.fingerprint)
            tf.check_in_flight(self.db_path, self.state.in_flight, self.in_flight)

    def needs_cluster(self, restart: bool) -> bool:
        return restart or self.state.deferred or self.state.complete < self.target

    def run(self, client, restart: bool, warn) -> TuneResult:
        """Lock the folder, read it again, run the study (see :func:`_run_locked`)."""
        from ..sweep.engine import _locked, task_threads
        from . import folder as tf

        out, say = self.out, self.say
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
            state = self._read_again()
            flight = state.in_flight or self.in_flight or (self.workers or n_workers)
            threads = task_threads(self.workers, self.scheduler, n_workers)
            return _run_locked(self, flight, threads, client)

    def _read_again(self):
        """The folder's state under the lock (it may have changed since it was read)."""
        from . import folder as tf

        state = tf.inspect_folder(self.out, self.fingerprint)
        if state.deferred:  # a hot journal: read again by a writer, which rolls it back
            state = tf.read_study(self.db_path, "rw")
            diff = tf.difference(state.fingerprint, self.fingerprint) if state.fingerprint else None
            if diff is not None:
                raise tf.TuneMismatch(self.db_path, *diff)
        tf.check_in_flight(self.db_path, state.in_flight, self.in_flight)
        return state


def _open_study(job: _Job, flight: int, storage):
    """The study of ``job``'s folder in ``storage`` (created if new); ``tune.yaml`` written."""
    import optuna

    from . import folder as tf

    setup, out = job.setup, job.out
    study = optuna.create_study(
        storage=storage,
        study_name=STUDY_NAME,
        directions=["minimize"] * len(setup.spec.objectives()),
        sampler=_sampler(setup.spec, job.seed, flight),
        load_if_exists=True,
    )
    if tf.FINGERPRINT_KEY not in study.user_attrs:  # a new study (or one created, then killed)
        study.set_user_attr(tf.IN_FLIGHT_KEY, flight)
        study.set_user_attr(tf.FINGERPRINT_KEY, job.fingerprint)
    text = yaml.safe_dump(
        {
            "tune": job.fingerprint["tune"],
            "in_flight": flight,
            "source": str(setup.path or "<TuneSpec>"),
            "fingerprint": job.fingerprint,
        },
        sort_keys=False,
    )
    write_text_atomic(out / "tune.yaml", text)
    return study


def _run_locked(job: _Job, flight: int, threads: int, client) -> TuneResult:
    """The tune in its locked folder: open (or create) the study, run, write the outputs;
    ``study.db`` in SQLite's WAL mode meanwhile, back to its rollback journal at the end
    (:func:`~.study.close`), however the run ends in Python."""
    from .study import close

    storage = _storage(job.out, wal=True)
    try:
        return _run_study(job, flight, threads, client, storage)
    finally:
        close(storage, job.out)


def _run_study(job: _Job, flight: int, threads: int, client, storage) -> TuneResult:
    from .window import Window

    out, setup, target = job.out, job.setup, job.target
    study = _open_study(job, flight, storage)
    n_obj = len(setup.spec.objectives())
    before = len(_finished(study)[0])
    if before:
        job.say(f"tune: {before} of {target} trials already done in {out}")
    bar = _Bar(target, min(before, target), job.progress)
    ran = 0
    try:
        if before < target:
            window = Window(
                study, setup, target, flight, client, storage, threads, PLUGIN_STOP_TRIALS
            )
            ran = window.run(bar, n_obj, out)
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
