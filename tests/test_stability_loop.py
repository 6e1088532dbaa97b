"""The stability analysis of the simulator's own loop (impedance_lab.analysis.runs and the
``impedance-lab stability`` command): the ring it predicts against the simulated f_e, the
metric in sweeps and tunes, the command's outputs and the docs page's numbers."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from impedance_lab.analysis import runs
from impedance_lab.analysis.stability import NEUTRAL_RATE
from impedance_lab.cli import main
from impedance_lab.studies import why_diverged as wd

from .conftest import ROOT

SHORT = ["task.duration=0.4", "task.position.duration=3.0", "task.force.duration=3.0"]


@pytest.mark.parametrize("lambda2", [4.0, 5.0])
def test_the_ring_predicted_at_2ms_is_the_ring_in_the_simulated_force(lambda2):
    """The IAC at 2 ms with an unstable λ₂ (forward integral, today's rule): max ρ > 1 over
    t = 1.3, 1.5, 1.7 s, and the dominant mode's frequency at that worst time is within 10 %
    of the largest peak of the FFT of the simulated f_e over 1.2–1.8 s."""
    _, exp, _ = runs.build("paper/iac_2ms", [f"controller.lambda2={lambda2}"])
    report = runs.analyse_experiment(exp, list(wd.RING_TIMES), window=0, engine="python")
    exp.engine = "python"
    peak = wd.ring_peak(exp.run())
    assert report.max_rho > 1.0
    predicted = report.worst.dominant.frequency_hz
    assert abs(predicted - peak) <= 0.10 * peak, (predicted, peak)
    assert report.worst.dominant.participation["plant"] > 0.5


def test_the_integral_that_includes_the_current_sample_damps_the_ring():
    """At λ₂ = 4 1/kg, 2 ms: the backward (current-sample) integral rule gives a smaller max
    frozen ρ at t = 1.5 s than today's lagging forward rule, and below 1."""
    rho = {}
    for rule in ("forward", "backward"):
        report = runs.analyse_config(
            "paper/iac_2ms",
            ["controller.lambda2=4.0", f"controller.integral_rule={rule}"],
            times=[1.5],
            window=0,
            engine="python",
        )
        rho[rule] = report.max_rho
    assert rho["backward"] < 1.0 < rho["forward"]


def test_a_frozen_loop_window_rate_matches_its_frozen_rho():
    """On the paper's IAC at 1 ms (stable), every window's growth factor per period lies
    within 1e-3 of the frozen ρ at its start (the loop varies slowly over 10 periods), and the
    margin is positive."""
    report = runs.analyse_config("paper/iac_1ms", times=[0.5, 1.5], engine="python")
    assert report.margin > 0
    for p, w in zip(report.points, report.windows, strict=True):
        assert w.rate < NEUTRAL_RATE
        assert abs(w.factor_per_period - p.rho) < 1e-3


def test_diverging_run_is_analysed_over_the_periods_it_reaches():
    """The paper's DAC at 4 ms diverges at 32 ms: the default analysis takes periods before
    that, all with ρ > 1 (the loop grows from the first period)."""
    _, exp, _ = runs.build("paper/dac_4ms")
    report = runs.analyse_experiment(exp, None, window=0, engine="python")
    assert report.points and max(p.time for p in report.points) < 0.032
    assert min(p.rho for p in report.points) > 1.0


def test_stability_margin_in_a_sweep_row_equals_the_analysis():
    """A sweep cell asked for ``stability_margin`` (the worker's run_cells, without Dask)
    records 1 − max ρ and its time exactly as runs.margin_of computes them for that config."""
    from impedance_lab.config.loading import apply_overrides, load_raw, validate_config
    from impedance_lab.resources import data_root, resolve_config
    from impedance_lab.sweep.worker import run_cells

    path = resolve_config("paper/iac_1ms")
    raw = validate_config(apply_overrides(load_raw(path), SHORT)).model_dump(mode="json")
    cell = {"index": 0, "key": "k", "raw": raw, "name": str(path), "metrics": ["stability_margin"]}
    (row,) = run_cells([cell], str(data_root()))
    assert row["status"] == "ok", row
    _, exp, _ = runs.build("paper/iac_1ms", SHORT)
    margin, at = runs.margin_of(exp)
    assert row["stability_margin"] == margin and row["stability_margin_t"] == at
    assert margin == pytest.approx(1 - runs.analyse_experiment(exp, None, 0).max_rho, abs=0)


def test_tune_constraint_min_on_stability_margin_judges_rows():
    """``constraints.min.stability_margin`` makes a trial whose margin is below it infeasible
    (naming the metric and bound) and one at or above it feasible."""
    from impedance_lab.tune.objective import judge
    from impedance_lab.tune.spec import TuneSpec

    spec = TuneSpec.model_validate(
        {
            "config": "paper/dac_1ms",
            "scenarios": [{}],
            "objective": {"metric": "sse_force"},
            "constraints": {"min": {"stability_margin": 0.002}},
        }
    )
    ok = {"scenario": 0, "status": "ok", "sse_force": 3.0, "stability_margin": 0.002}
    low = dict(ok, stability_margin=0.001)
    assert judge(spec, [ok]).values == (3.0,)
    verdict = judge(spec, [low])
    assert verdict.values is None and "stability_margin = 0.001 is below 0.002" in verdict.reason


def test_command_writes_the_analysis_and_the_predicted_edge(tmp_path, capsys):
    """``impedance-lab stability`` writes stability.json (top-level largest_stable_period with
    --periods, equal to its periods section, between a stable and an unstable period),
    rho.png and spectrum.png, prints the table, and refuses the same --out again."""
    out = tmp_path / "s"
    argv = ["stability", "paper/dac_1ms", *[a for s in SHORT for a in ("--set", s)],
            "--at", "0.1,0.2", "--window", "3", "--engine", "python",
            "--periods", "0.001,0.004", "--out", str(out)]  # fmt: skip
    assert main(argv) == 0
    data = json.loads((out / "stability.json").read_text())
    assert sorted(p.name for p in out.iterdir()) == ["rho.png", "spectrum.png", "stability.json"]
    edge = data["largest_stable_period"]
    assert edge == data["periods"]["largest_stable_period"]
    assert 0.001 <= edge < data["periods"]["first_unstable_period"] <= 0.004
    assert [t["time"] for t in data["times"]] == [0.1, 0.2]
    assert data["stability_margin"] == pytest.approx(1 - max(t["rho"] for t in data["times"]))
    printed = capsys.readouterr().out
    assert "stability_margin = 1 - max rho" in printed and "largest stable T_s" in printed
    assert main(argv) == 2


def test_docs_page_text_is_generated_from_its_numbers():
    """docs/_study/stability.inc (the numbers docs/stability.md shows) is exactly what the
    driver writes from docs/_study/stability.json."""
    study = ROOT / "docs" / "_study"
    summary = json.loads((study / "stability.json").read_text())
    assert wd.markdown(summary) == (study / "stability.inc").read_text()


def test_docs_page_numbers_are_those_of_a_rerun():
    """The DAC-at-4-ms and ring numbers stored for the docs page are those a rerun gives
    (to 1e-9: the Python engine is deterministic)."""
    summary = json.loads((ROOT / "docs" / "_study" / "stability.json").read_text())
    again = wd.dac_4ms()
    assert again["times"] == summary["dac_4ms"]["times"]
    assert np.allclose(again["rho"], summary["dac_4ms"]["rho"], rtol=1e-9, atol=0)
    for rule, stored in wd.ring().items():
        assert stored["max_rho"] == pytest.approx(summary["ring"][rule]["max_rho"], rel=1e-9)
        assert stored["fft_peak_hz"] == summary["ring"][rule]["fft_peak_hz"]


def test_predicted_edges_stored_for_the_docs_are_within_a_grid_step_or_explained():
    """Every stored prediction of the largest stable T_s is within one grid step of the
    simulated map, or its explanation shows the prediction right: at a period the map calls
    stable and the prediction not, the simulated f_e ring grows (or the run loses contact),
    i.e. the loop is unstable and saturates without reaching a divergence bound."""
    summary = json.loads((ROOT / "docs" / "_study" / "stability.json").read_text())
    explained = {(e["controller"], e["scale"]): e for e in summary.get("explained", [])}
    for r in summary.get("edges", []):
        if r["grid_steps"] is not None and r["grid_steps"] <= 1:
            continue
        e = explained.get((r["controller"], r["scale"]))
        assert e is not None, r
        assert e["growing"] or e["contact_lost"], e


@pytest.mark.slow
def test_predicted_edge_of_the_iac_on_the_paper_wall_matches_the_sweep():
    """(slow) The IAC on the paper's wall: the predicted largest stable T_s is within one grid
    step of the brute-force map of sample_rate_stability (its cells rerun)."""
    simulated = wd.simulated_edge("iac", 1)
    edge = runs.predict_period(
        "paper/iac_1ms", [], wd.EDGE_PERIODS, times=list(wd.EDGE_TIMES),
        window=wd.EDGE_WINDOW, engine=None, bisections=0,
    )  # fmt: skip
    grid = list(wd.EDGE_PERIODS)
    assert edge.period is not None and simulated is not None
    assert abs(grid.index(edge.period) - grid.index(simulated)) <= 1


def test_readme_bullet_names_the_command_and_its_outputs():
    """README's bullet on the stability command names the command, stability.json and the
    metric, as the command and the sweep spec accept them."""
    from impedance_lab.metrics import ON_REQUEST_METRICS

    readme = (ROOT / "README.md").read_text()
    bullets = [b for b in readme.split("\n- ") if "impedance-lab stability" in b]
    assert len(bullets) == 1
    (line,) = bullets
    assert "stability.json" in line and "stability_margin" in line and "--periods" in line
    argv = line.split("`impedance-lab ", 1)[1].split("`", 1)[0].split()
    assert argv[0] == "stability" and argv[1] == "paper/dac_4ms" and "--out" in argv
    assert "stability_margin" in ON_REQUEST_METRICS
    assert math.isfinite(NEUTRAL_RATE)


def _compiled_map_or_skip(exp):
    from impedance_lab.exceptions import NotCompilable
    from impedance_lab.simulation import period_map

    try:
        return period_map(exp, engine="compiled")
    except (NotCompilable, ImportError) as exc:  # an engine built before the compiled state
        pytest.skip(f"no compiled period map in this build: {exc}")


@pytest.mark.parametrize("config", ["paper/dac_1ms", "paper/iac_1ms", "paper/baseline_1ms"])
def test_both_engines_give_the_same_jacobians(config):
    """The Jacobians of the compiled and the Python one-period maps at the same times agree to
    1e-6 relative (largest entry difference over the largest entry)."""
    _, exp, _ = runs.build(config)
    _compiled_map_or_skip(exp)
    a = runs.analyse_experiment(exp, [0.5, 1.5], window=0, engine="compiled")
    b = runs.analyse_experiment(exp, [0.5, 1.5], window=0, engine="python")
    assert a.engine == "compiled" and b.engine == "python"
    for p, q in zip(a.points, b.points, strict=True):
        assert np.max(np.abs(p.jacobian - q.jacobian)) <= 1e-6 * np.max(np.abs(q.jacobian))
        assert p.rho == pytest.approx(q.rho, rel=1e-6)


def test_a_tune_trial_computes_the_stability_metrics_it_names():
    """A tune naming stability_rho in its objective and stability_margin in constraints.min
    asks its trial cells for them (TuneSetup.requested_metrics), and a trial cell's row then
    holds the margin runs.margin_of gives for that config, and ρ = 1 − margin."""
    from impedance_lab.config.loading import apply_overrides, load_raw
    from impedance_lab.resources import data_root, resolve_config
    from impedance_lab.tune.spec import TuneSpec, prepare
    from impedance_lab.tune.worker import run_trial_cells

    spec = TuneSpec.model_validate(
        {
            "config": "paper/iac_1ms",
            "set": SHORT,
            "params": {"controller.lambda1": {"low": 10, "high": 60}},
            "scenarios": [{}],
            "objective": {"metric": {"sse_force": 1.0, "stability_rho": 100.0}},
            "constraints": {"min": {"stability_margin": 0.0}},
        }
    )
    setup = prepare(spec, ROOT, "tune")
    assert setup.requested_metrics == ("stability_margin",)
    path = resolve_config("paper/iac_1ms")
    raw = apply_overrides(load_raw(path), SHORT)
    (row,) = run_trial_cells(0, [(0, raw)], str(path), str(data_root()), 1, ("stability_margin",))
    assert row["status"] == "ok", row
    _, exp, _ = runs.build("paper/iac_1ms", SHORT)
    margin, _ = runs.margin_of(exp)
    assert row["stability_margin"] == margin
    assert row["stability_rho"] == 1.0 - margin
