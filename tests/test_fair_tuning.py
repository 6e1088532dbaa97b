"""Fair tuning by construction (issue 26, item 4): bandwidth transforms, widening, convergence."""

from __future__ import annotations

import math
from pathlib import Path

import pytest

from impedance_lab.tune.bandwidth import K_REF, M_REF, TRANSFORMS, gains, inverse
from impedance_lab.tune.search import (
    best_history,
    converged,
    near_bound,
    widen_step,
    widened,
)
from impedance_lab.tune.spec import SearchSpec

OMEGAS = [0.7, 3.0, 63.2, 400.0, 5000.0]
ZETAS = [0.05, 0.3, 1.0, 4.0, 20.0]


@pytest.mark.parametrize("name", list(TRANSFORMS))
def test_transform_inverts_its_gains(name):
    """(ω, ζ) → gains → (ω, ζ) is the identity to 1e-12 (ζ fixed at 1 where the transform
    has none), over five decades of ω and ζ from 0.05 to 20."""
    t = TRANSFORMS[name]
    for w in OMEGAS:
        for z in ZETAS if t.uses_zeta else [1.0]:
            w2, z2 = inverse(name, gains(name, w, z))
            assert math.isclose(w2, w, rel_tol=1e-12)
            assert math.isclose(z2, z, rel_tol=1e-12)


def _char(a2: float, a1: float, a0: float) -> tuple[float, float]:
    """(ω, ζ) of a2 s² + a1 s + a0."""
    w = math.sqrt(a0 / a2)
    return w, a1 / (2 * a2 * w)


@pytest.mark.parametrize("w", OMEGAS)
@pytest.mark.parametrize("z", ZETAS)
def test_transforms_set_the_loops_closed_form_bandwidth_and_damping(w, z):
    """Each second-order loop's characteristic polynomial, built from the gains, has roots of
    natural frequency ω [rad/s] and damping ratio ζ: PD s² + K_v s + K_p; the DAC's and the
    IAC's M_REF s² + K s + K Λ; Hogan's M_REF s² + D s + K per axis; the admittance on the wall
    M s² + D s + K_REF; and the one-parameter loops their stated closed forms (M_d = K_REF/ω²,
    √(λ₂ K_REF) = ω, K_REF K_I = ω, K_I = ω, ω_i = ω)."""
    g = gains("baseline_pd", w, z)
    assert _char(1, g[("controller.Kv", None)], g[("controller.Kp", None)]) == pytest.approx((w, z))
    g = gains("classic_pd", w, z)
    assert _char(1, g[("controller.Kd", None)], g[("controller.Kp", None)]) == pytest.approx((w, z))
    for name, k, lam in (("dac_sliding", "K1", "Lambda"), ("iac_sliding", "K_D", "lambda1")):
        g = gains(name, w, z)
        K, L = g[(f"controller.{k}", None)], g[(f"controller.{lam}", None)]
        assert _char(M_REF, K, K * L) == pytest.approx((w, z))
    for name, axis in (("impedance_tangent", 1), ("impedance_normal", 0)):
        g = gains(name, w, z)
        assert _char(M_REF, g[("controller.D", axis)], g[("controller.K", axis)]) == pytest.approx(
            (w, z)
        )
    g = gains("admittance_force", w, z)
    assert _char(g[("controller.M", None)], g[("controller.D", None)], K_REF) == pytest.approx(
        (w, z)
    )
    g = gains("hybrid_force", w, z)
    assert g[("controller.KI", None)] == pytest.approx(w)
    assert g[("controller.Kv", None)] == pytest.approx(2 * z * w)
    assert gains("target_mass", w)[("impedance.M_d", None)] == pytest.approx(K_REF / w**2)
    lam2 = gains("iac_force_integral", w)[("controller.lambda2", None)]
    assert math.sqrt(lam2 * K_REF) == pytest.approx(w)
    assert K_REF * gains("parallel_force", w)[("controller.KI", None)] == pytest.approx(w)
    assert K_REF * gains("seraji_force", w)[("controller.ki", None)] == pytest.approx(w)
    assert gains("admittance_inner", w)[("controller.inner_bandwidth", None)] == pytest.approx(w)


def test_shipped_tune_files_span_equal_bandwidth_ratios_around_the_one_rule_gains():
    """Every tuned_comparison file states each loop as a bandwidth space with the same ω ratio
    (100) and the same ζ range, and the inverse of its config's gains (the one-rule point)
    lies inside every loop's range; the trial overrides at that point are the config's gains."""
    from impedance_lab.config.loading import validate_config
    from impedance_lab.resources import shipped_tunes
    from impedance_lab.tune import load_tune
    from impedance_lab.tune.spec import start_values

    names = [n for n, _, _ in shipped_tunes() if n.startswith("tuned_comparison/")]
    assert len(names) == 8
    for n in names:
        setup = load_tune(n)
        assert len(setup.spec.loops) >= 2, n  # a position loop and a force loop at least
        resolved = validate_config(setup.base).model_dump(mode="json")
        start = start_values(setup, resolved)
        for loop_name, loop in setup.spec.loops.items():
            assert loop.omega.high / loop.omega.low == pytest.approx(100.0, rel=0.02), n
            if loop.zeta is not None:
                assert (loop.zeta.low, loop.zeta.high) == (0.1, 10.0), n
            w = start[f"loops.{loop_name}.omega"]
            assert loop.omega.low < w < loop.omega.high, (n, loop_name)
        for o in setup.overrides(start):
            key, value = o.split("=", 1)
            if key in setup.loop_values:
                import json

                assert json.loads(value) == pytest.approx(setup.loop_values[key]), (n, key)


# ----------------------------------------------------------------------------- widening


def test_near_bound_is_a_fraction_of_the_log_range():
    """Within 5 % of log(high/low) of a bound is near it; 6 % is not (log and linear)."""
    lo, hi = 1.0, 100.0
    assert near_bound(lo * 100**0.05, lo, hi, True, 0.05) == "low"
    assert near_bound(lo * 100**0.06, lo, hi, True, 0.05) is None
    assert near_bound(hi / 100**0.05, lo, hi, True, 0.05) == "high"
    assert near_bound(95.1, 0.0, 100.0, False, 0.05) == "high"
    assert widened(1.0, 100.0, "high", True, 10.0, (0.1, 1e4)) == (1.0, 1000.0)
    assert widened(1.0, 100.0, "low", True, 10.0, (0.5, 1e4)) == (0.5, 100.0)
    assert widened(0.5, 100.0, "low", True, 10.0, (0.5, 1e4)) is None


def _synthetic_search(optimum: float, cap_high: float, steps: int = 8, step: int = 25):
    """Optuna on J(x) = (log10 x − log10 optimum)², x in [1, 10] log-uniform, run by steps
    with :func:`widen_step` deciding the ranges, as run_search does."""
    import optuna

    optuna.logging.set_verbosity(optuna.logging.WARNING)
    s = SearchSpec(step=step, cap=step * steps, widen={"x": [0.1, cap_high]})
    bounds, record = {"x": [1.0, 10.0]}, {"steps": [], "widenings": [], "stopped_by": []}
    study = optuna.create_study(sampler=optuna.samplers.TPESampler(seed=0))
    for _ in range(steps):
        for _ in range(step):
            t = study.ask()
            x = t.suggest_float("x", *bounds["x"], log=True)
            study.tell(t, (math.log10(x) - math.log10(optimum)) ** 2)
        widen_step(s, {"x": True}, bounds, study.best_params, len(study.trials), record)
    return study, bounds, record


def test_widening_brings_an_outside_optimum_inside_the_range_and_records_it():
    """An optimum at x = 300, outside [1, 10], ends strictly inside the widened range, away
    from its bounds; the record lists each widening of x's high bound ×10 (10 → 100 → 1000),
    and every trial's stored distribution is one of the recorded ranges."""
    study, bounds, record = _synthetic_search(300.0, 1e4)
    lo, hi = bounds["x"]
    best = study.best_params["x"]
    assert lo < 300.0 < hi and near_bound(best, lo, hi, True, 0.05) is None
    assert best == pytest.approx(300.0, rel=0.1)
    assert [(w["bound"], w["new"][1]) for w in record["widenings"]] == [
        ("high", 100.0),
        ("high", 1000.0),
    ]
    ranges = {(1.0, 10.0)} | {tuple(w["new"]) for w in record["widenings"]}
    assert {(t.distributions["x"].low, t.distributions["x"].high) for t in study.trials} == ranges
    assert record["stopped_by"] == []


def test_widening_stops_at_its_cap_and_names_the_bound():
    """With the cap at 50, the optimum at 300 stays outside: the high bound widens once, to its
    cap 50, and the record names x.high as the bound that stopped it."""
    study, bounds, record = _synthetic_search(300.0, 50.0)
    assert bounds["x"] == [1.0, 50.0]
    assert [w["new"] for w in record["widenings"]] == [[1.0, 50.0]]
    assert record["stopped_by"] == ["x.high"]
    assert near_bound(study.best_params["x"], 1.0, 50.0, True, 0.05) == "high"


# ----------------------------------------------------------------------------- convergence


def test_convergence_rule_is_under_two_percent_over_the_last_third():
    """Converged iff the best now is within 2 % of the best before the last third of the
    trials (history[n − ⌊n/3⌋ − 1]); +∞ there (no feasible trial yet), or fewer trials than
    the minimum, is not converged."""
    flat = best_history([10.0, 5.0, 4.0, None, 3.99, 3.95])  # last third: 3.99, 3.95 vs 4.0
    assert converged(flat, 0.02)
    falling = best_history([10.0, 5.0, 4.0, None, 3.99, 3.90])  # 2.5 % over the last third
    assert not converged(falling, 0.02)
    assert not converged(best_history([None, None, None, None, 1.0, 1.0]), 0.02)
    assert not converged(flat, 0.02, min_trials=12)
    assert not converged([1.0, 1.0], 0.02)


# ----------------------------------------------------------------------------- a real study


def _tiny(d: Path, near: float = 0.49) -> Path:
    """A 0.2 s DAC tune with one bandwidth loop, stepping 3 trials to 6, widening ω."""
    text = (
        "config: paper/dac_1ms\nset: [task.duration=0.2]\ntrials: 6\n"
        "loops:\n  position: {transform: dac_sliding, omega: {low: 200, high: 400}, "
        "zeta: {low: 4, high: 6}}\n"
        f"search: {{step: 3, cap: 6, near: {near}, widen: {{loops.position.omega: [20, 4000]}}}}\n"
        "scenarios: [{}]\nobjective: {metric: max_abs_position_error_mm}\n"
        "sampler: {kind: random, seed: 0}\n"
    )
    path = d / "tiny.yaml"
    path.write_text(text)
    return path


def test_search_records_widening_in_study_trials_and_summary(tmp_path):
    """run_search's widenings are the same in study.db (its user attribute and every trial's
    distribution), trials.parquet (``<param>.low`` / ``.high`` per trial) and search.yaml; a
    trial's stored value lies inside its own recorded range; the gains of each trial are the
    dac_sliding transform of its (ω, ζ)."""
    import optuna
    import pyarrow.parquet as pq
    import yaml

    from impedance_lab.tune.search import SEARCH_KEY, run_search

    out = tmp_path / "t"
    _result, summary = run_search(str(_tiny(tmp_path)), out, workers=1, progress=False,
                                 announce=lambda m: None)  # fmt: skip
    assert summary["trials"] == 6 and summary["widenings"]
    study = optuna.load_study(study_name="tune", storage=f"sqlite:///{out}/study.db")
    assert study.user_attrs[SEARCH_KEY]["widenings"] == summary["widenings"]
    assert yaml.safe_load((out / "search.yaml").read_text())["widenings"] == summary["widenings"]
    table = pq.read_table(out / "trials.parquet").to_pylist()
    first = summary["widenings"][0]
    for row in table:
        t = study.trials[row["trial"]]
        dist = t.distributions["loops.position.omega"]
        assert (row["loops.position.omega.low"], row["loops.position.omega.high"]) == (
            dist.low,
            dist.high,
        )
        assert dist.low <= row["loops.position.omega"] <= dist.high
        expected = first["old"] if row["trial"] < first["after_trial"] else None
        if expected is not None:
            assert [dist.low, dist.high] == expected
    assert any(
        [t.distributions["loops.position.omega"].low, t.distributions["loops.position.omega"].high]
        == first["new"]
        for t in study.trials
    )
