"""The tuned comparison's shipped results (studies/results/tuned_comparison.json): the configs
reproduce them, the docs are computed from them (issue 26, items 5 and 6)."""

from __future__ import annotations

import json
import math
import re
from pathlib import Path

import pytest

from impedance_lab.studies import tuned_comparison_driver as drv
from impedance_lab.tune.search import best_history

DOCS = Path(__file__).resolve().parents[1] / "docs"
RESULTS = json.loads(drv.RESULTS.read_text()) if drv.RESULTS.is_file() else None
pytestmark = pytest.mark.skipif(RESULTS is None, reason="no shipped results")


def _entries():
    for c, e in (RESULTS or {"controllers": {}})["controllers"].items():
        for pr in ("A", "B"):
            if pr in e and e[pr].get("best_seed") is not None:
                yield c, pr


def test_results_are_consistent_with_their_own_histories():
    """Each seed's J is the minimum of its stored history (the best-so-far's last value), the
    best seed is the argmin over seeds, and both protocols cover every controller with seeds 0
    and 1 at least (the seeds run are listed in the results)."""
    assert RESULTS is not None
    for c, e in RESULTS["controllers"].items():
        for pr in ("A", "B"):
            seeds = e[pr]["seeds"]
            assert set(map(int, seeds)) <= set(RESULTS["seeds"]) and {"0", "1"} <= set(seeds)
            for s, entry in seeds.items():
                h = best_history(entry["history"])
                assert len(h) == entry["trials"]
                want = h[-1] if math.isfinite(h[-1]) else None
                assert entry["value"] == want, (c, pr, s)
            done = {s: v["value"] for s, v in seeds.items() if v["value"] is not None}
            assert str(e[pr]["best_seed"]) == min(done, key=done.get), (c, pr)


@pytest.mark.slow
@pytest.mark.parametrize(("name", "protocol"), list(_entries()))
def test_shipped_tuned_config_reproduces_its_recorded_j(name, protocol):
    """configs/zoo/<tuned|tuned_robust>/<name>.yaml, run under each of its protocol's scenarios
    and judged by the tune file's objective, gives the J recorded for its best seed (to
    1e-9), and every scenario row's errors equal the recorded ones."""
    from impedance_lab.config.loading import load_raw
    from impedance_lab.resources import configs_dir, shipped_tunes
    from impedance_lab.tune import load_tune

    tune = {n.split("/", 1)[1]: p for n, p, _ in shipped_tunes()}[name]
    if protocol == "B":
        tune = drv.protocol_b_tune(name, tune, Path(__import__("tempfile").mkdtemp()))
    setup = load_tune(tune)
    raw = load_raw(configs_dir() / "zoo" / drv.ZOO[protocol] / f"{name}.yaml")
    rows, j, _ = drv.evaluate_raw(setup, drv.scenario_raws(setup, raw))
    p = RESULTS["controllers"][name][protocol]
    best = p["seeds"][str(p["best_seed"])]
    assert j == pytest.approx(best["value"], rel=1e-9, abs=1e-12)
    for got, want in zip(rows, best["rows"], strict=True):
        assert got["max_abs_force_error"] == pytest.approx(want["max_abs_force_error"], rel=1e-9)


@pytest.mark.slow
@pytest.mark.parametrize(("name", "protocol"), list(_entries()))
def test_largest_stable_ts_is_the_edge_of_the_grid(name, protocol):
    """The recorded largest stable T_s of the shipped config: its nominal run ends ok there,
    and at the next grid period (0.5 ms more) it does not, unless it is the grid's end."""
    from impedance_lab.config.loading import apply_overrides, load_raw
    from impedance_lab.resources import configs_dir
    from impedance_lab.tune import load_tune

    setup = load_tune(f"tuned_comparison/{name}")
    raw = load_raw(configs_dir() / "zoo" / drv.ZOO[protocol] / f"{name}.yaml")
    p = RESULTS["controllers"][name][protocol]
    ts = p["seeds"][str(p["best_seed"])]["stable_ts"]
    assert ts is not None
    ok = drv._cell(setup, apply_overrides(raw, [f"simulation.dt={ts}"]))
    assert ok["status"] == "ok"
    i = drv.TS_GRID.index(ts)
    if i + 1 < len(drv.TS_GRID):
        nxt = drv._cell(setup, apply_overrides(raw, [f"simulation.dt={drv.TS_GRID[i + 1]}"]))
        assert nxt["status"] != "ok"


def test_docs_tuned_comparison_is_the_generated_include():
    """docs/studies.md's tuned-comparison section takes its tables, ranking and the paper's
    claims from the generated include (the driver's markdown of the shipped results), and the
    section's own prose states no number: every digit there is in a key, a file name or the
    protocol's definition."""
    text = (DOCS / "studies.md").read_text()
    start = text.index("### Every controller tuned alike")
    end = text.index("\n## ", start) if "\n## " in text[start:] else len(text)
    section = text[start:end]
    assert "```{include} _generated/tuned_comparison.inc" in section
    prose = re.sub(r"```.*?```", "", section, flags=re.S)
    prose = re.sub(r"`[^`]*`", "", prose)
    prose = re.sub(r"\(\.\./[^)]*\)", "", prose)
    # the protocol's definition (scenarios, weights, ranges, budget rule), never a result
    allowed = {"0", "1", "2", "3", "4", "5", "6", "8", "10", "12", "20", "48", "100", "200",
               "0.1", "0.5"}  # fmt: skip
    numbers = set(re.findall(r"(?<![\w.])\d+(?:\.\d+)?", prose))
    assert numbers <= allowed, numbers - allowed


def test_the_claims_are_computed_from_the_results():
    """Each of the paper's three claims is decided from the shipped numbers: force (IAC's
    worst-scenario max force error below the DAC's), position (DAC's below the IAC's) and the
    sample period (IAC's largest stable T_s above the DAC's under both protocols); the docs'
    include prints each verdict."""
    claims = drv.claims(RESULTS)
    assert len(claims) == 3
    d, i = (
        drv.stats(RESULTS["controllers"]["dac"]["A"]),
        drv.stats(RESULTS["controllers"]["iac"]["A"]),
    )
    assert claims[0][1] == (i["force"] < d["force"])
    assert claims[1][1] == (d["position"] < i["position"])
    ts = [
        (drv.stats(RESULTS["controllers"]["iac"][p])["stable_ts"],
         drv.stats(RESULTS["controllers"]["dac"][p])["stable_ts"]) for p in ("A", "B")
    ]  # fmt: skip
    assert claims[2][1] == all(a > b for a, b in ts)
    md = drv.markdown(RESULTS)
    for claim, holds, _ in claims:
        assert f"- {claim}: **{'holds' if holds else 'does not hold'}**" in md
