"""The paper's reproduction (`impedance-lab reproduce`)."""

from __future__ import annotations

import json

from impedance_lab.paper import TABLE1
from impedance_lab.runner import reproduce


def test_reproduction_lands_within_a_factor_two_of_table1(tmp_path):
    """Every SSE cell of Table 1 (DAC and IAC at 1 and 2 ms) is within ×2 of the paper;
    the IAC is still stable at 4 ms; the folder holds table1.json/.md and figure4.png."""
    dest, rows = reproduce(tmp_path / "rep")
    assert {"table1.json", "table1.md", "figure4.png"} <= {p.name for p in dest.iterdir()}
    by_name = {r["name"]: r for r in rows}
    assert json.loads((dest / "table1.json").read_text()) == rows
    for (ctrl, dt), ref in TABLE1.items():
        row = by_name[f"{ctrl}_{round(dt * 1000)}ms"]
        assert row["status"] == "ok"
        for key in ("sse_position", "sse_velocity", "sse_force"):
            ratio = row[key] / ref[key]
            assert 0.5 <= ratio <= 2.0, (row["name"], key, ratio)
    assert by_name["iac_4ms"]["status"] == "ok"
    assert by_name["iac_4ms"]["max_abs_position_error_mm"] < 0.3
    assert "| dac_1ms | ok |" in (dest / "table1.md").read_text()


def test_run_result_and_metrics_print_as_one_short_line():
    """repr of Run, Result and Metrics is one line of under 400 characters naming the run,
    its status and step count (not the config or the arrays)."""
    from impedance_lab.runner import run_config

    run = run_config(
        "paper/iac_4ms",
        ["task.duration=0.2", "task.position.duration=3.0", "task.force.duration=3.0"],
    )
    for obj in (run, run.result, run.metrics):
        text = repr(obj)
        assert "\n" not in text and len(text) < 400, text
        assert "ok" in text and f"steps={run.metrics.steps}" in text
    assert repr(run).startswith("Run('iac_4ms', iac, ok")
    assert "array(" not in repr(run.result)


def test_run_config_reloads_an_edited_urdf(tmp_path):
    """Robots are reused across run_config calls only per URDF version: after the second link's
    mass is doubled in the file, the next run moves differently (the cache never serves the old
    model), and a third run of the edited file equals the second bit for bit."""
    from pathlib import Path

    import numpy as np

    from impedance_lab.resources import resolve_config
    from impedance_lab.runner import run_config

    src = Path(resolve_config("paper/iac_1ms")).parents[2] / "urdf" / "puma560_planar.urdf"
    if not src.is_file():
        from impedance_lab.resources import data_root

        src = Path(data_root()) / "urdf" / "puma560_planar.urdf"
    urdf = tmp_path / "arm.urdf"
    text = src.read_text()
    urdf.write_text(text)
    sets = [f"robot.urdf={urdf}", "task.duration=0.01"]
    first = run_config("paper/iac_1ms", sets).result
    assert 'value="11.36"' in text
    urdf.write_text(text.replace('value="11.36"', 'value="22.72"'))
    second = run_config("paper/iac_1ms", sets).result
    again = run_config("paper/iac_1ms", sets).result
    assert np.max(np.abs(first.q - second.q)) > 1e-9  # [rad]
    np.testing.assert_array_equal(second.q, again.q)
