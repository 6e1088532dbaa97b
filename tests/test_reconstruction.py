"""The reconstruction study (studies/reconstruction.py): its criterion, its sweeps, and the
conclusion table the docs print (docs/studies.md)."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from impedance_lab.studies import reconstruction as rec
from impedance_lab.sweep.spec import load_sweep

README = Path(__file__).resolve().parents[1] / "docs" / "studies.md"  # the conclusion table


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


def _readme_rows():
    rows = rec.parse_table(README.read_text(encoding="utf-8"))
    assert rows and rows[0].parameter == "default"
    return rows


@pytest.mark.slow
def test_docs_conclusion_table_is_reproduced():
    """Re-running the cells behind every row of README's conclusion table in docs/studies.md (compiled engine)
    gives its IAC/DAC ratios to 1e-6 (noise-free rows) or its mean inside the printed 95 %
    interval, with the same interval to 1e-6 (noisy rows, same seeds)."""
    rows = _readme_rows()
    explanations = rec.collect(rec.run_subset(rec.selector(rows)))
    by_label = {(e.parameter, rec._value_text(e)): e for e in explanations}
    for row in rows:
        e = by_label[(row.parameter, row.value)]
        for (ratio, ci), pair in zip(row.ratios, e.rates, strict=True):
            if math.isnan(ratio):
                assert not pair.ok, row
                continue
            assert pair.ok, row
            if pair.seeds > 1:
                assert abs(pair.ratio - ratio) <= ci and pair.ci == pytest.approx(ci, abs=1e-6)
            else:
                assert pair.ratio == pytest.approx(ratio, abs=1e-6), row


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


# The listed choices that no axis of the study varies, each with its reason in the table; a
# choice newly listed without an axis fails test_every_listed_choice_has_a_study_axis until it
# gets one (or is added here, with its reason in the table).
UNSWEPT = {
    "robot.urdf (inertia, tool frame)",
    "robot.joint_friction",
    "target integration",
    "simulation.substeps",
    "controller.parameters",
    "Δf subspace",
    "Table 1's columns",
}
DERIVED = {"noise_density"}  # a pairing of the noise sweep's cells, not a key of its own


def test_every_listed_choice_has_a_study_axis():
    """Each choice of studies/reconstruction_choices.py has an axis that a sweep of the
    reconstruction study varies, except the pinned UNSWEPT ones, each of which says why."""
    from impedance_lab.studies.reconstruction_choices import CHOICES

    swept = {k for name in rec.STUDIES for k in rec._swept(name)}
    for choice in CHOICES:
        if choice.key in UNSWEPT:
            assert not choice.axes and choice.not_swept, choice.key
            continue
        assert choice.axes, f"{choice.key}: listed, but no axis of the study varies it"
        for axis in choice.axes:
            assert axis.parameter in swept | DERIVED, f"{choice.key}: {axis.parameter} not swept"
    assert UNSWEPT <= {c.key for c in CHOICES}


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
def test_a_backward_force_integral_with_lambda2_4_5_passes_at_both_rates():
    """Crossed with λ₂, the ∫Δf rule decides: with integral_rule backward and λ₂ = 4.5
    m/(N·s²) the IAC/DAC SSE(f_e) ratio is 0.834 at 1 ms and at 2 ms (Table 1: 0.813, 0.821)
    and the criterion passes at both rates; with the forward rule the same λ₂ passes at 1 ms
    only (the 2 ms loop rings: ratio > 5)."""
    ours = rec.Explanation(
        "default", None, "ours", tuple(_rate_pair(dt, []) for dt in rec.RATES), (None, None)
    )
    lam = ["controller.lambda2=4.5"]
    backward = rec.Explanation(
        "cross", "b", "b",
        tuple(_rate_pair(dt, [*lam, "controller.integral_rule=backward"]) for dt in rec.RATES),
        ("b", "b"),
    )  # fmt: skip
    assert backward.failures(ours) == []
    assert [round(p.ratio, 3) for p in backward.rates] == [0.834, 0.834]
    forward = rec.Explanation(
        "cross", "f", "f", tuple(_rate_pair(dt, lam) for dt in rec.RATES), ("f", "f")
    )
    assert forward.passes_at(0, ours) and not forward.passes_at(1, ours)
    assert forward.rates[1].ratio > 5
