"""The tune's window of trials in flight: ask, run (one Dask task per trial), tell in order.

* **Window.** At most ``flight`` trials are open (asked, not yet told). Trials are told in
  trial order: trial n is told when it and every earlier trial have finished, and trial
  n + ``flight`` is asked right after. So the sampler sees the same history at every ask
  (trials 0…n told, the rest of the window running) whatever the workers' timing, and a
  seeded study is repeatable for a given ``flight``.
* **A task is a trial.** A trial's scenario cells are one Dask task, a batch whose compiled
  loops run together on C++ threads (:func:`~impedance_lab.tune.worker.run_trial_cells`):
  ``flight`` trials fill ``flight`` workers, each trial's scenarios the threads of its worker.
  Each cell's row equals its single run's bit for bit, so the batch changes no number of a
  study: the study depends on ``flight`` (and the seed) only.
* **Durability.** A trial's rows are stored with it (a user attribute) the moment its task
  returns, told or not: an interruption loses no finished trial. Trials still open are left
  RUNNING with their parameters in ``study.db``.
* **Resume.** A RUNNING trial found at the start is taken back into the window, in trial
  order, with its stored parameters (a parameter its asking process did not store yet is
  drawn again from the same derived seed, so it is the same): its stored rows are used,
  or its cells run again. No trial is asked twice and none is added.
* **A failing plug-in.** When each of the first :data:`~.engine.PLUGIN_STOP_TRIALS` trials
  told here has a cell whose user plug-in failed, the study stops with that plug-in's error.
"""

from __future__ import annotations

import math
from typing import Any

from ..exceptions import PluginFailure
from .objective import judge
from .sampling import suggest
from .setup import TuneSetup
from .study import STUDY_NAME, finished

__all__ = ["Window"]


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


def _error_row(number: int, scenario: int, reason: str) -> dict:
    return {"trial": number, "scenario": scenario, "status": "error", "reason": reason}


def _tell(study, number: int, values: list[float]) -> None:
    """Tell trial ``number`` its values as ``study.tell`` does (through the function Optuna's
    own ``optimize`` tells with), without reading the told trial back from ``study.db`` and
    deep-copying it for a return value that is not used (a fifth of a tell's time); Optuna's
    ``tell`` if that function is not there."""
    try:
        from optuna.study._tell import _tell_with_warning
    except ImportError:
        study.tell(number, values)
        return
    _tell_with_warning(study=study, trial=number, value_or_values=values)


class Window:
    """The trials in flight of one run of a study (see the module's description).

    Args:
        study: The Optuna study.
        setup: The validated tune.
        target: Finished trials to reach.
        flight: Trials open at once.
        client: The Dask client.
        storage: The study's storage.
        threads: C++ threads of each trial's task.
        stop_trials: Plug-in failures in this many first trials told stop the study.
    """

    def __init__(
        self, study, setup: TuneSetup, target, flight, client, storage, threads, stop_trials
    ):
        from ..resources import data_root

        self.study, self.setup, self.target, self.flight = study, setup, target, flight
        self.client, self.storage, self.threads = client, storage, threads
        self.root, self.source = str(data_root()), str(setup.config_path)
        self.n_scen = len(setup.scenario_sets)
        self.study_id = storage.get_study_id_from_name(STUDY_NAME)
        counted, infeasible = finished(study)
        self.complete, self.infeasible = len(counted), len(infeasible)
        # The feasible trials' first objective values so far (the progress line's best),
        # kept up to date at each tell instead of reading every trial back from study.db.
        self.feasible = [t.values[0] for t in counted if "reason" not in t.user_attrs]
        self.stop_after = min(stop_trials, target - self.complete)
        self.plugin_flags: list[dict | None] = []
        self.rows: dict[int, dict[int, dict]] = {}  # trial number -> scenario -> row
        self.ids: dict[int, int] = {}  # trial number -> storage id, of the trials open here
        self.waiting = False  # the study holds an enqueued trial (see _ask)
        self.futures: list = []
        self.queue: Any = None  # the as_completed of this run's tasks

    def _trial_id(self, number: int) -> int:
        """The storage's id of trial ``number`` (known from its ask, or its resume: no query)."""
        if number not in self.ids:
            self.ids[number] = self.storage.get_trial_id_from_study_id_trial_number(
                self.study_id, number
            )
        return self.ids[number]

    def _ask(self):
        """A new trial, as ``study.ask()`` makes it but for its look for an enqueued (WAITING)
        trial to run first: a tune never enqueues one (:meth:`resume` takes back the RUNNING
        ones), and that look re-reads every open trial from ``study.db`` at each ask (a fifth
        of the driver's time per trial). Optuna's own ``ask`` if its internals are not those
        of the versions this was written for (5.x), or if the study holds a WAITING trial."""
        import optuna

        study = self.study
        storage = getattr(study, "_storage", None)
        study_id = getattr(study, "_study_id", None)
        local = getattr(study, "_thread_local", None)
        if self.waiting or storage is None or study_id is None or local is None:
            return study.ask()
        local.cached_all_trials = None  # as ask does: each trial's sampler reads the study anew
        return optuna.trial.Trial(study, storage.create_new_trial(study_id))

    def submit(self, number: int, values: dict[str, float]) -> None:
        """Open trial ``number``: its cells as one task (a cell whose config cannot even be
        formed is an error row at once)."""
        from .worker import run_trial_cells

        self.rows[number] = {}
        cells = []
        for s in range(self.n_scen):
            try:
                cells.append((s, self.setup.trial_raw(values, s)))
            except Exception as exc:  # cannot even form the config: an infeasible cell
                self.rows[number][s] = _error_row(number, s, " ".join(str(exc).split()))
        if cells:
            f = self.client.submit(
                run_trial_cells, number, cells, self.source, self.root, self.threads,
                self.setup.requested_metrics, pure=False, retries=2,
            )  # fmt: skip
            f.trial = (number, [s for s, _ in cells])
            self.futures.append(f)
            self.queue.add(f)
        else:
            self._store(number)

    def _store(self, number: int) -> None:
        rows = [self.rows[number][s] for s in range(self.n_scen)]
        self.storage.set_trial_user_attr(self._trial_id(number), "rows", rows)

    def resume(self) -> None:
        """Take back, in trial order, the trials a previous run left open."""
        from optuna.trial import TrialState

        open_trials = self.study.get_trials(
            deepcopy=False, states=(TrialState.RUNNING, TrialState.WAITING)
        )
        self.waiting = any(t.state == TrialState.WAITING for t in open_trials)
        for t in sorted(open_trials, key=lambda t: t.number):
            if self.complete + len(self.rows) >= self.target:
                break  # beyond this run's budget: left as they are for a later, larger one
            self.ids[t.number] = t._trial_id
            values = dict(t.params)
            if any(d.name not in values for d in self.setup.dimensions):
                import optuna

                self.study._thread_local.cached_all_trials = None
                values = suggest(optuna.trial.Trial(self.study, t._trial_id), self.setup)
            rows = t.user_attrs.get("rows")
            if isinstance(rows, list) and len(rows) == self.n_scen:
                self.rows[t.number] = {s: rows[s] for s in range(self.n_scen)}
            else:
                self.submit(t.number, {d.name: values[d.name] for d in self.setup.dimensions})

    def _collect(self) -> None:
        """Wait for the next task to return; store its trial's rows once all are in."""
        future = next(self.queue)
        number, scenarios = future.trial
        try:
            got = future.result()
        except Exception as exc:  # the task failed even after retries
            reason = f"task failed: {type(exc).__name__}: {' '.join(str(exc).split())}"
            got = [_error_row(number, s, reason) for s in scenarios]
        if number in self.rows:
            self.rows[number].update(zip(scenarios, got, strict=True))
            if len(self.rows[number]) == self.n_scen:
                self._store(number)

    def _best_text(self, n_obj: int) -> str:
        """The progress line's best: the least objective value of the feasible trials (one
        objective), or how many are feasible (several)."""
        if not self.feasible:
            return "—"
        if n_obj == 1:
            return f"{min(self.feasible):.4g}"
        return f"{len(self.feasible)} feasible"

    def _tell(self, bar, n_obj: int, out) -> None:
        """Tell the window's first trial (all its rows are in)."""
        head = min(self.rows)
        got = self.rows.pop(head)
        trial_id = self._trial_id(head)
        self.ids.pop(head)
        rows = [got[s] for s in range(self.n_scen)]
        verdict = judge(self.setup.spec, rows)
        if verdict.values is None:
            self.storage.set_trial_user_attr(trial_id, "reason", verdict.reason)
            _tell(self.study, head, [math.inf] * n_obj)
            self.infeasible += 1
        else:
            _tell(self.study, head, list(verdict.values))
            self.feasible.append(float(verdict.values[0]))
        self.complete += 1
        bar.update(self._best_text(n_obj), self.infeasible)
        self._check_plugins(rows, out)

    def _check_plugins(self, rows: list[dict], out) -> None:
        if len(self.plugin_flags) >= self.stop_after:
            return
        self.plugin_flags.append(_plugin_failure(rows))
        first = self.plugin_flags[0]
        if len(self.plugin_flags) == self.stop_after and all(self.plugin_flags) and first:
            raise _StudyStopped(
                f"tune stopped: a user's plug-in failed in every one of the first "
                f"{self.stop_after} trials (they are kept in {out / 'study.db'}): "
                f"{first['message']}",
                first.get("plugin", ""),
                first.get("hook", ""),
                first.get("frames", ""),
            )

    def run(self, bar, n_obj: int, out) -> int:
        """Ask, run and tell until ``target`` trials are finished; how many were told."""
        from dask.distributed import as_completed

        from ..interrupts import raise_pending

        self.queue = as_completed()
        told = 0
        try:
            self.resume()
            while self.complete < self.target:
                raise_pending()  # a Ctrl-C or SIGTERM swallowed in a clean-up callback
                while len(self.rows) < self.flight and self.complete + len(self.rows) < self.target:
                    trial = self._ask()
                    self.ids[trial.number] = trial._trial_id
                    self.submit(trial.number, suggest(trial, self.setup))
                if len(self.rows[min(self.rows)]) < self.n_scen:
                    self._collect()
                    continue
                self._tell(bar, n_obj, out)
                told += 1
        finally:
            for f in self.futures:
                f.cancel()
        return told
