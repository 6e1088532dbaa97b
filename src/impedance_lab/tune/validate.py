"""A parsed tune file checked against its config, once, at load (:func:`prepare`).

Everything is checked before anything runs or is written: the base config (with ``set``)
validates and builds; every ``params`` key is a number or a vector of the resolved config and
every ``loops`` transform's gains are there (:mod:`.dimensions`); the ``search`` block fits the
parameters (:mod:`.search_block`); no scenario sets a tuned key; the objectives, constraints
and sampler fit (:mod:`.metric_rules`); and every scenario validates and builds at the start
values, as does every parameter at each of its bounds (:class:`_Builds`, the one place a
tune's configs are built at load, with one robot model per URDF for all of them). The base
config's validated form is kept in the :class:`~.setup.TuneSetup` (its ``resolved``): nothing
later validates it again.
"""

from __future__ import annotations

import json
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

from ..config import ExperimentConfig, apply_overrides, build_experiment, load_raw, validate_config
from ..config.errors import short_repr
from ..exceptions import ImpedanceLabError, PluginFailure
from ..resources import config_beside
from ..robot.cache import RobotCache
from .dimensions import loop_dimensions, param_dimensions, start_values
from .errors import fail, first_problem
from .metric_rules import check_metrics, check_objectives, check_sampler
from .schema import TuneSpec
from .search_block import check_search
from .setup import TuneSetup

__all__ = ["prepare"]


def prepare(spec: TuneSpec, base_dir: str | Path, where: str = "<tune>", path=None) -> TuneSetup:
    """Check a parsed tune file against its config: keys, bounds, scenarios, metrics.

    Raises:
        TuneError: The first problem, one line with its dotted key.
        PluginFailure: A user's plug-in failed while a config was built (its own error).
    """
    base_dir = Path(base_dir).resolve()
    config_path = config_beside(
        spec.config, base_dir, "the tune file", lambda m: fail(where, "config", m)
    )
    builds = _Builds(where, config_path)
    base, cfg = builds.base(spec.set, base_dir)
    resolved = cfg.model_dump(mode="json")

    def fail_at(key: str, msg: str) -> Exception:
        return fail(where, key, msg)

    dims = param_dimensions(spec, resolved, fail_at)
    if not spec.params and not spec.loops:
        raise fail(where, "params", "give at least one gain to tune (params or loops)")
    loop_dims, loop_values = loop_dimensions(spec, resolved, {d.key for d in dims}, fail_at)
    dims += loop_dims
    check_search(spec, dims, fail_at)
    scenario_sets = _scenario_sets(spec, loop_values, where)
    check_objectives(spec, where)
    check_sampler(spec, dims, where)
    setup = TuneSetup(
        spec,
        path,
        config_path,
        base,
        tuple(dims),
        scenario_sets,
        base_dir,
        loop_values,
        resolved,
    )
    check_metrics(spec, builds.trials(setup), where)
    return setup


def _scenario_sets(spec: TuneSpec, loop_values: dict, where: str) -> tuple[tuple[str, ...], ...]:
    """Each scenario's overrides as ``KEY=VALUE`` strings; none may set a tuned key."""
    scenario_sets: list[tuple[str, ...]] = []
    for i, scenario in enumerate(spec.scenarios):
        items = []
        for key, value in scenario.items():
            if not isinstance(key, str) or not key or not all(p.strip() for p in key.split(".")):
                raise fail(where, f"scenarios[{i}]", f"{short_repr(key)} is not a dotted key")
            if key in spec.params or key in loop_values:
                raise fail(
                    where, f"scenarios[{i}].{key}", "is a tuned param; a scenario may not set it"
                )
            items.append(f"{key}={json.dumps(value)}")
        scenario_sets.append(tuple(items))
    return tuple(scenario_sets)


class _Builds:
    """The one place a tune's configs are validated and built at load: the base config once,
    then each trial config the checks need, all with one :class:`RobotCache`."""

    def __init__(self, where: str, config_path: Path) -> None:
        self.where, self.source = where, str(config_path)
        self.config_path = config_path
        self.cache = RobotCache()  # one robot model per URDF for every build, not one each

    @contextmanager
    def _named(self, at: str, prefix: str = "") -> Iterator[None]:
        """A config's problem as the tune file's, at ``at``; a plug-in's failure as its own
        (exit 4), not the tune file's."""
        try:
            yield
        except PluginFailure:
            raise
        except ImpedanceLabError as exc:
            raise fail(self.where, at, prefix + first_problem(exc)) from None

    def _built(self, raw: dict) -> ExperimentConfig:
        cfg = validate_config(raw, self.source)
        build_experiment(cfg, self.source, robot_cache=self.cache)
        return cfg

    def base(self, overrides: list[str], cwd: Path) -> tuple[dict, ExperimentConfig]:
        """The base config's raw mapping with ``set`` applied, and its validated form."""
        with self._named("set" if overrides else "config"):
            base = apply_overrides(load_raw(self.config_path), overrides, cwd=cwd)
            return base, self._built(base)

    def trial(self, setup: TuneSetup, values: dict, scenario: int, at: str, what: str = ""):
        """The validated config of one trial's scenario, which builds (else one line at ``at``)."""
        with self._named(at, f"the config refuses it{what}: "):
            return self._built(setup.trial_raw(values, scenario))

    def trials(self, setup: TuneSetup) -> list[ExperimentConfig]:
        """Every scenario at the start values, then every parameter at each of its bounds
        (the nominal scenario); returns the scenarios' configs."""
        nominal = start_values(setup, setup.resolved)
        cfgs = [
            self.trial(setup, nominal, i, f"scenarios[{i}]")
            for i in range(len(setup.scenario_sets))
        ]
        for d in setup.dimensions:
            for bound in ("low", "high"):
                values = dict(nominal)
                values[d.name] = getattr(d.spec, bound)
                self.trial(setup, values, 0, f"params.{d.key}", f" at its {bound} bound")
        return cfgs
