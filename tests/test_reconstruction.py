"""The reconstruction study (the studies/reconstruction package): its criterion, its sweeps, and the
conclusion table the docs print (docs/studies.md)."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest

from impedance_lab.studies import reconstruction as rec
from impedance_lab.sweep.spec import load_sweep

README = Path(__file__).resolve().parents[1] / "docs" / "studies.md"  # includes _study/*.inc


def _pair(dt, ratio, dac_f=40.0, y=(1e-6, 1e-6), seeds=1):
    return rec.RatePair(dt, True, ratio, 0.0, seeds, (dac_f, ratio * dac_f), y)


def _explanation(r1, r2, y1=(1e-6, 1e-6), y2=(0.5e-6, 0.5e-6), f2=20.0):
    return rec.Explanation(
        "controller.lambda2",
        1.0,
        1.0,
        (_pair(0.001, r1, 40.0, y1), _pair(0.002, r2, f2, y2)),
        (1.0, 1.0),
    )


DEFAULTS = _explanation(1.0, 1.0)


def test_criterion_band_position_and_scaling():
    """An explanation passes exactly when both ratios are within ±0.05 of Table 1's, every
    SSE(y) within ×1.3 of the defaults' and SSE(f_e) 1 ms/2 ms within 1.8–2.2; each miss is
    named."""
    p1, p2 = rec.paper_ratio(0.001), rec.paper_ratio(0.002)
    assert p1 == pytest.approx(45.61 / 56.11) and p2 == pytest.approx(22.71 / 27.65)
    assert not _explanation(p1 + 0.049, p2 + 0.049).failures(DEFAULTS)
    assert not _explanation(p1 - 0.049, p2 - 0.049).failures(DEFAULTS)
    assert len(_explanation(p1 + 0.051, p2).failures(DEFAULTS)) == 1
    assert len(_explanation(p1, p2 - 0.051).failures(DEFAULTS)) == 1
    worse_y = _explanation(p1, p2, y1=(1.31e-6, 1e-6))
    assert [f for f in worse_y.failures(DEFAULTS) if "SSE(y)" in f] == ["DAC SSE(y) ×1.31 at 1 ms"]
    assert _explanation(p1, p2, y1=(1e-6, 1 / 1.29 * 1e-6)).failures(DEFAULTS) == []
    # white noise at fixed σ per sample adds the same SSE at both rates: scaling ~1
    flat = _explanation(p1, p2, f2=40.0)
    assert any("1 ms/2 ms" in f for f in flat.failures(DEFAULTS))
    assert _explanation(p1 + 0.2, p2 + 0.1).miss() == pytest.approx(0.2)


def test_confidence_interval_is_student_t_over_seeds():
    """The ratio of noisy cells is the mean of per-seed IAC/DAC ratios, with the 95 %
    half-width t_{0.975, n−1}·s/√n (t = 2.364624 for 8 seeds); one seed gives a zero width."""
    ratios = np.array([0.7, 0.8, 0.75, 0.9, 0.85, 0.6, 0.8, 0.77])
    dac = {s: {"config": "paper/dac_1ms", "status": "ok", "sse_force": 10.0,
               "sse_position": 1e-6} for s in range(8)}  # fmt: skip
    iac = {s: {"config": "paper/iac_1ms", "status": "ok", "sse_force": 10.0 * r,
               "sse_position": 1e-6} for s, r in enumerate(ratios)}  # fmt: skip
    pair = rec._pair(0.001, dac, iac)
    assert pair.ratio == pytest.approx(ratios.mean(), abs=1e-12)
    assert pair.ci == pytest.approx(2.364624 * ratios.std(ddof=1) / math.sqrt(8), rel=1e-6)
    one = rec._pair(0.001, {0: dac[0]}, {0: iac[0]})
    assert one.ci == 0.0 and one.ratio == pytest.approx(0.7)


def _decades(values):
    v = [float(x) for x in values]
    return math.log10(max(v) / min(v))


def test_shipped_sweeps_are_wide_enough():
    """The shipped sweeps cover what the study claims: both rates everywhere; λ₁ and λ₂
    log-spaced over ≥ 3 decades with ≥ 13 values; Γ over ≥ 3 decades; σ from 0.01 to 1 N with
    ≥ 5 seeds; a low-pass cutoff over ≥ a decade; the DAC's Λ, K₁, α and β."""
    for name in rec.STUDIES:
        spec, _ = load_sweep(name)
        assert spec.grid["simulation.dt"] == list(rec.RATES), name
    iac, _ = load_sweep("reconstruction_sensitivity_iac")
    for key in ("controller.lambda2", "controller.lambda1"):
        values = sorted(set(iac.zip[key]))
        steps = np.diff(np.log(values))
        assert len(values) >= 13 and _decades(values) >= 3 and np.ptp(steps) < 1e-3, key
    assert _decades({g[0] for g in iac.zip["controller.gamma"]}) >= 3
    assert set(iac.zip["controller.kd_space"]) == {"task", "paper", "joint"}
    dac, _ = load_sweep("reconstruction_sensitivity_dac")
    for key in ("controller.Lambda", "controller.alpha0", "controller.beta"):
        assert _decades(set(dac.zip[key])) >= 3, key
    assert _decades({k[0] for k in dac.zip["controller.K1"]}) >= 3
    assert len(set(dac.zip["controller.alpha1"])) >= 5
    noise, _ = load_sweep("reconstruction_sensitivity_noise")
    sigma = noise.grid["environment.sensor.noise_std"]
    assert min(sigma) == 0.01 and max(sigma) == 1.0 and noise.repeats >= 5
    low, _ = load_sweep("reconstruction_sensitivity_lowpass")
    cut = [f[0]["cutoff"] for f in low.grid["environment.sensor_faults"]]
    assert _decades(cut) >= 1 and max(cut) < 0.5 / max(rec.RATES)


def _include(name: str) -> str:
    return (README.parent / "_study" / name).read_text(encoding="utf-8")


def _table_rows():
    rows = rec.parse_table(_include("reconstruction_table.inc"))
    assert rows and rows[0].parameter == "default"
    return rows


def _rerun_table() -> list:
    """The explanations behind the docs' table, rerun (compiled engine), in its order."""
    rows = _table_rows()
    explanations = rec.collect(rec.run_subset(rec.selector(rows)))
    by_label = {(e.parameter, rec._value_text(e)): e for e in explanations}
    return [by_label[(row.parameter, row.value)] for row in rows]


@pytest.mark.slow
def test_docs_conclusion_table_and_verdict_are_reproduced():
    """Re-running the cells behind every row of the docs' conclusion table (compiled engine,
    the same seeds) regenerates the table and the verdict text byte for byte: every ratio,
    SSE, factor and verdict the docs give about the study comes from the results."""
    from impedance_lab.studies.reconstruction.text import verdict_markdown

    picked = _rerun_table()
    assert rec.markdown_table(picked, picked[0]) == _include("reconstruction_table.inc")
    assert verdict_markdown(picked) == _include("reconstruction_verdict.inc")


@pytest.mark.slow
def test_the_force_magnitude_fit_is_reproduced():
    """F fitted to Table 1's DAC 1 ms SSE(f_e) (F = 50 N·√(56.11 / ours)) and the other three
    cells run at that F regenerate the docs' fit table byte for byte (ours, and the passing
    combination nearest Table 1 when one passes); the fitted cell itself lands on Table 1's
    56.11 N² within 1 %."""
    from impedance_lab.studies.reconstruction.cli import _fits
    from impedance_lab.studies.reconstruction.text import force_fit_markdown

    fits = _fits(_rerun_table())
    assert force_fit_markdown(fits) == _include("reconstruction_force_fit.inc")
    for _name, fit in fits:
        assert fit["cells"][("dac", 0.001)] == pytest.approx(56.11, rel=0.01)


def test_command_refuses_a_foreign_folder(tmp_path, capsys):
    """`python -m impedance_lab.studies.reconstruction --out DIR` on a folder that is not its
    sweeps' exits 2 with one line naming the folder, and writes nothing there."""
    foreign = tmp_path / "out" / rec.STUDIES[0]
    foreign.mkdir(parents=True)
    (foreign / "notes.txt").write_text("mine")
    assert rec.main(["--out", str(tmp_path / "out"), "--no-progress"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and str(foreign) in err[0] and "choose another --out" in err[0]
    assert sorted(p.name for p in foreign.iterdir()) == ["notes.txt"]
    assert sorted(p.name for p in (tmp_path / "out").iterdir()) == [rec.STUDIES[0]]


DERIVED = {"noise_density", "lambda2_reading"}  # pairings of the study's cells, not keys


def test_docs_option_naming_a_file_is_refused_before_anything_runs(tmp_path, capsys):
    """`--docs FILE` (not a folder) exits 2 with one line naming the option and the path,
    before any sweep runs: nothing is written to --out or to the file."""
    target = tmp_path / "notes.txt"
    target.write_text("mine")
    out = tmp_path / "out"
    assert rec.main(["--out", str(out), "--docs", str(target), "--no-progress"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "--docs" in err[0] and str(target) in err[0]
    assert not out.exists() and target.read_text() == "mine"


def test_every_listed_choice_has_a_study_axis_or_is_pinned_explicitly():
    """Each choice of studies/reconstruction_choices.py either has axes, every one varied by a
    sweep of the study (or a pairing of its cells), or none and a Pinned reason of a kind in
    PIN_KINDS — never both, never neither, never a bare string."""
    from impedance_lab.studies.reconstruction_choices import CHOICES, PIN_KINDS, Pinned

    swept = {k for name in rec.STUDIES for k in rec._swept(name)}
    for choice in CHOICES:
        assert bool(choice.axes) != (choice.pinned is not None), choice.key
        if choice.pinned is not None:
            assert isinstance(choice.pinned, Pinned), choice.key
            assert choice.pinned.kind in PIN_KINDS and choice.pinned.reason.strip(), choice.key
            continue
        for axis in choice.axes:
            assert axis.parameter in swept | DERIVED, f"{choice.key}: {axis.parameter} not swept"


def test_every_study_axis_is_a_listed_choice():
    """Every key a sweep of the reconstruction study varies is an axis of a listed choice, and
    the study's labels and units (rec.PARAMETERS) are the table's."""
    from impedance_lab.studies.reconstruction_choices import CHOICES, axes

    listed = {a.parameter for c in CHOICES for a in c.axes}
    for name in rec.STUDIES:
        for key in rec._swept(name):
            assert key in listed, f"{name} sweeps {key}, which the table of choices does not list"
    assert rec.PARAMETERS == axes()


def test_the_docs_list_of_choices_is_generated_from_the_table():
    """docs/reproduction.md includes the generated list (no hand-written copy), and the
    generated Markdown has one row per choice naming its key and its axis or reason."""
    from impedance_lab.studies.reconstruction_choices import CHOICES, markdown

    page = (README.parent / "reproduction.md").read_text(encoding="utf-8")
    assert "```{include} _generated/reconstruction_choices.inc" in page
    text = markdown()
    rows = [line for line in text.splitlines() if line.startswith("| ") and "---" not in line]
    assert len(rows) == len(CHOICES) + 2  # two header rows
    for choice in CHOICES:
        assert choice.key.split(" ")[0] in text
        for axis in choice.axes:
            assert f"`{axis.parameter}`" in text
        if choice.pinned is not None:
            assert choice.pinned.text().replace("|", "\\|") in text


def test_the_experiment_pages_choices_are_the_same_table():
    """docs/experiment.md's reconstruction choices are included from the generated view of
    the same table (no hand-written table left): one row per choice with a quantity, each
    with our value, and every "why" of the table in it."""
    from impedance_lab.studies.reconstruction_choices import CHOICES, experiment_markdown

    page = (README.parent / "experiment.md").read_text(encoding="utf-8")
    assert "```{include} _generated/experiment_choices.inc" in page
    assert "| quantity | our value | why |" not in page
    text = experiment_markdown()
    listed = [c for c in CHOICES if c.quantity]
    rows = [line for line in text.splitlines() if line.startswith("| ") and "---" not in line]
    assert len(rows) == len(listed) + 1
    for c, row in zip(listed, rows[1:], strict=True):
        assert row.startswith(f"| {c.quantity} | ") and c.rationale.replace("|", "\\|") in row


def _rate_pair(dt: float, iac_overrides: list[str]) -> rec.RatePair:
    from impedance_lab.config import build_experiment, load_config
    from impedance_lab.metrics import compute_metrics

    from .conftest import CONFIGS

    out = {}
    for ctrl, extra in (("dac", []), ("iac", iac_overrides)):
        path = CONFIGS / "paper" / f"{ctrl}_1ms.yaml"
        res = build_experiment(load_config(path, [f"simulation.dt={dt}", *extra]), str(path)).run()
        assert res.status == "ok"
        out[ctrl] = compute_metrics(res)
    d, i = out["dac"], out["iac"]
    return rec.RatePair(
        dt, True, i.sse_force / d.sse_force, 0.0, 1, (d.sse_force, i.sse_force),
        (d.sse_position, i.sse_position),
    )  # fmt: skip


@pytest.mark.slow
def test_a_force_integral_with_sample_k_and_lambda2_5_passes_at_both_rates():
    """Crossed with λ₂, the ∫Δf rule decides: with integral_rule backward or trapezoid and
    λ₂ = 5 m/(N·s²) the IAC/DAC SSE(f_e) ratio is 0.809 at 1 ms and at 2 ms (Table 1: 0.813,
    0.821; within the criterion's ±0.05), SSE(y) and the 1/T_s scaling are kept, so the
    criterion passes at both rates; with the forward rule (ours) the same λ₂ passes at 1 ms
    only (the 2 ms force loop rings: ratio > 5)."""
    ours = rec.Explanation(
        "default", None, "ours", tuple(_rate_pair(dt, []) for dt in rec.RATES), (None, None)
    )
    lam = ["controller.lambda2=5.0"]
    for rule in ("backward", "trapezoid"):
        pairs = tuple(_rate_pair(dt, [*lam, f"controller.integral_rule={rule}"])
                      for dt in rec.RATES)  # fmt: skip
        crossed = rec.Explanation("cross", rule, rule, pairs, (rule, rule))
        assert crossed.failures(ours) == [], rule
        assert [round(p.ratio, 3) for p in pairs] == [0.809, 0.809], rule
        for p in pairs:
            assert abs(p.ratio - rec.paper_ratio(p.dt)) <= rec.RATIO_BAND
    forward = rec.Explanation(
        "cross", "f", "f", tuple(_rate_pair(dt, lam) for dt in rec.RATES), ("f", "f")
    )
    assert forward.passes_at(0, ours) and not forward.passes_at(1, ours)
    assert forward.rates[1].ratio > 5


def _row(study, config, dt, sse_force, **values):
    """A results row of ``study``: ours for every key it sweeps, but ``values``."""
    from impedance_lab.studies.reconstruction.collect import study_defaults

    row = {k: study_defaults().get(k) for k in rec._swept(study)}
    row.update({"config": config, "simulation.dt": dt, "repeat": 0, "status": "ok",
                "sse_force": sse_force, "sse_position": 1e-6, **values})  # fmt: skip
    return row


def test_a_crossed_cell_pairs_with_the_other_controllers_cell_of_the_keys_it_has():
    """A crossing of a rule with λ₂ (an IAC-only key) is paired with the DAC's cell of the
    same rule when the DAC has that rule (adaptation_rule), else with the DAC's default
    (integral_rule): the largest subset of the changed keys the DAC has a cell for."""
    rows = {rec.DEFAULT_STUDY: [], "reconstruction_sensitivity_rules_dac": [],
            "reconstruction_sensitivity_rules_cross": [],
            "reconstruction_sensitivity_adaptation_cross": []}  # fmt: skip
    for dt in rec.RATES:
        default = 40.0 * dt / 1e-3
        rows[rec.DEFAULT_STUDY] += [_row(rec.DEFAULT_STUDY, "paper/dac_1ms", dt, default),
                                    _row(rec.DEFAULT_STUDY, "paper/iac_1ms", dt, default)]  # fmt: skip
        name = "reconstruction_sensitivity_rules_dac"
        rows[name].append(
            _row(name, "paper/dac_1ms", dt, 50.0, **{"controller.adaptation_rule": "backward"})
        )
        for short, key in (
            ("rules_cross", "integral_rule"),
            ("adaptation_cross", "adaptation_rule"),
        ):
            name = f"reconstruction_sensitivity_{short}"
            rows[name].append(
                _row(name, "paper/iac_1ms", dt, 20.0,
                     **{f"controller.{key}": "backward", "controller.lambda2": 4.5})
            )  # fmt: skip
    by = {(e.parameter, json.dumps(e.value)): e for e in rec.collect(rows)}
    integral = by[(f"controller.integral_rule{rec.CROSS}controller.lambda2", '["backward", 4.5]')]
    adapt = by[(f"controller.adaptation_rule{rec.CROSS}controller.lambda2", '["backward", 4.5]')]
    assert [p.sse_force[0] for p in integral.rates] == [40.0, 80.0]  # the DAC's default
    assert [p.sse_force[0] for p in adapt.rates] == [50.0, 50.0]  # the DAC's backward cell
    assert [p.ratio for p in adapt.rates] == [0.4, 0.4]


def test_the_readings_of_lambda2s_unit_are_the_printed_value_converted():
    """Each reading of the printed λ₂ = 0.15 is its SI conversion: mm → 0.15·10⁻³, kgf →
    0.15/9.80665 m/(N·s²) (to 6 digits, as the sweep file holds it), a ∫Δf summed without T_s → eq. 20's integral weighted by 1/T_s
    (1000 at 1 ms, 500 at 2 ms); the readings sweep holds each with every ∫Δf rule."""
    r = rec.READINGS
    for dt in rec.RATES:
        assert r["SI, m/(N·s²)"][dt] == {}
        assert r["lengths in mm"][dt]["controller.lambda2"] == pytest.approx(0.15e-3)
        assert r["forces in kgf"][dt]["controller.lambda2"] == pytest.approx(
            0.15 / 9.80665, rel=1e-5
        )
        assert r["∫Δf as a sum of samples"][dt]["controller.integral_scale"] == pytest.approx(
            1 / dt
        )
    spec, _ = load_sweep("reconstruction_sensitivity_readings")
    assert set(spec.grid["controller.integral_rule"]) == {"forward", "backward", "trapezoid"}
    cells = set(
        zip(spec.zip["controller.lambda2"], spec.zip["controller.integral_scale"], strict=True)
    )
    for reading in r.values():
        for dt in rec.RATES:
            v = reading[dt]
            assert (
                v.get("controller.lambda2", 0.15),
                v.get("controller.integral_scale", 1.0),
            ) in cells


def test_every_discretization_rule_is_crossed_with_lambda2_lambda1_and_gamma():
    """Each of the IAC's rules (integral_rule, adaptation_rule) is swept alone and crossed
    with λ₂ (≥ 3 decades), λ₁ (≥ 3 decades) and Γ (≥ 3 decades), each non-default rule at
    both rates."""
    for name, key in (("rules_cross", "integral_rule"), ("adaptation_cross", "adaptation_rule")):
        spec, _ = load_sweep(f"reconstruction_sensitivity_{name}")
        assert spec.grid[f"controller.{key}"] == ["backward", "trapezoid"]
        assert spec.grid["simulation.dt"] == list(rec.RATES)
        assert _decades(set(spec.zip["controller.lambda2"])) >= 3
        assert _decades(set(spec.zip["controller.lambda1"])) >= 3
        assert _decades({g[0] for g in spec.zip["controller.gamma"]}) >= 3
    alone, _ = load_sweep("reconstruction_sensitivity_rules_iac")
    assert {"backward", "trapezoid"} <= set(alone.zip["controller.integral_rule"])
    assert {"backward", "trapezoid"} <= set(alone.zip["controller.adaptation_rule"])


STUDY_DOCS = README.parent / "_study"


def test_the_criterion_and_the_studys_size_in_the_docs_are_generated():
    """docs/studies.md includes the driver's five files; the criterion and the size there are
    what the package computes now (the criterion's constants, the shipped sweep files)."""
    from impedance_lab.studies.reconstruction.cli import DOC_FILES
    from impedance_lab.studies.reconstruction.text import criterion_markdown, size_markdown

    page = README.read_text(encoding="utf-8")
    for name in DOC_FILES:
        assert f"```{{include}} _study/{name}" in page, name
    assert (STUDY_DOCS / "reconstruction_criterion.inc").read_text() == criterion_markdown()
    assert (STUDY_DOCS / "reconstruction_size.inc").read_text() == size_markdown()
    assert page.index("reconstruction_criterion.inc") < page.index("reconstruction_table.inc")
