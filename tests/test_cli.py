"""The impedance-lab command end to end, as a user runs it."""

from __future__ import annotations

import csv
import json
import subprocess
import sys

import pytest

from impedance_lab.cli import main

from .conftest import CONFIGS

PAPER = CONFIGS / "paper"


@pytest.mark.parametrize("name", ["dac_1ms", "iac_1ms", "dac_2ms", "iac_2ms"])
def test_run_meets_the_papers_error_claims(tmp_path, name, capsys):
    """`impedance-lab run` writes the run folder, and its metrics meet Section 5's claims:
    |y_d − y| < 0.3 mm and |f_d − f_e| < 0.6 N over the whole run, at 1 and 2 ms."""
    out = tmp_path / name
    assert main(["run", str(PAPER / f"{name}.yaml"), "--out", str(out)]) == 0
    assert {p.name for p in out.iterdir()} == {
        "config.yaml",
        "trajectory.csv",
        "metrics.json",
        "plot.png",
    }
    m = json.loads((out / "metrics.json").read_text())
    assert m["status"] == "ok" and m["steps"] == 3000 // int(name[4]) + 1
    assert m["max_abs_position_error_mm"] < 0.3
    assert m["max_abs_force_error"] < 0.6
    for key in (
        "controller",
        "dt",
        "sse_position",
        "sse_velocity",
        "sse_force",
        "controller_us_per_step",
        "sim_wall_s",
    ):
        assert key in m
    with open(out / "trajectory.csv") as fh:
        header = next(csv.reader(fh))
    for col in ("t", "q1", "dq1", "tau1", "x", "dy", "y_d", "dy_d", "y_t", "f_e", "f_d", "K_e"):
        assert col in header


def test_run_never_overwrites(tmp_path, capsys):
    """A second run into a used folder is refused with exit 2 and the first run is untouched."""
    out = tmp_path / "run"
    assert main(["run", str(PAPER / "iac_4ms.yaml"), "--out", str(out), "--no-plot"]) == 0
    before = (out / "metrics.json").read_bytes()
    assert main(["run", str(PAPER / "dac_4ms.yaml"), "--out", str(out)]) == 2
    assert "already exists" in capsys.readouterr().err
    assert (out / "metrics.json").read_bytes() == before


def test_diverged_run_keeps_its_log_and_says_why(tmp_path, capsys):
    """DAC at T_s = 4 ms diverges: exit 3, a message with the time and the reason, and the
    log up to the stop is written (status diverged, as many CSV rows as samples)."""
    out = tmp_path / "dac4"
    assert main(["run", str(PAPER / "dac_4ms.yaml"), "--out", str(out)]) == 3
    err = capsys.readouterr().err
    assert "t = " in err and "max_joint_speed" in err
    m = json.loads((out / "metrics.json").read_text())
    assert m["status"] == "diverged" and 1 < m["steps"] < 751
    with open(out / "trajectory.csv") as fh:
        assert sum(1 for _ in fh) == m["steps"] + 1


def test_set_override_reaches_the_run(tmp_path, capsys):
    """--set controller.K1=[4000,4000] ends up in the written config.yaml."""
    out = tmp_path / "k1"
    assert (
        main(
            [
                "run",
                str(PAPER / "dac_1ms.yaml"),
                "--out",
                str(out),
                "--no-plot",
                "--set",
                "controller.K1=[4000,4000]",
            ]
        )
        == 0
    )
    assert "- 4000.0" in (out / "config.yaml").read_text()


def test_user_errors_are_one_line_without_traceback(tmp_path):
    """A bad key, a missing file and a bad --set end with exit 2 and one 'error:' line."""
    cases = [
        [
            "run",
            str(PAPER / "dac_1ms.yaml"),
            "--set",
            "controller.K9=1",
            "--out",
            str(tmp_path / "a"),
        ],
        ["run", str(tmp_path / "missing.yaml")],
        [
            "run",
            str(PAPER / "dac_1ms.yaml"),
            "--set",
            "robot.urdf=nowhere.urdf",
            "--out",
            str(tmp_path / "b"),
        ],
    ]
    for args in cases:
        proc = subprocess.run(
            [sys.executable, "-m", "impedance_lab.cli", *args], capture_output=True, text=True
        )
        assert proc.returncode == 2, proc.stderr
        assert "Traceback" not in proc.stderr
        assert proc.stderr.startswith("impedance-lab: error:")


def test_runs_started_in_the_same_second_never_collide(tmp_path, monkeypatch):
    """Two runs without --out started together (same second, same name) get two folders, both
    complete; the first is untouched by the second."""
    monkeypatch.chdir(tmp_path)
    args = [
        sys.executable,
        "-m",
        "impedance_lab.cli",
        "run",
        str(PAPER / "iac_4ms.yaml"),
        "--no-plot",
    ]
    args += ["--set", "task.duration=0.2", "--set", "task.position.duration=3.0"]
    args += ["--set", "task.force.duration=3.0"]
    procs = [
        subprocess.Popen(args, stdout=subprocess.PIPE, stderr=subprocess.PIPE) for _ in range(2)
    ]
    assert all(p.wait(timeout=120) == 0 for p in procs)
    folders = sorted((tmp_path / "runs").iterdir())
    assert len(folders) == 2 and all((f / "metrics.json").is_file() for f in folders)


def test_no_plot_overrides_recorded_and_suffix(tmp_path, monkeypatch, capsys):
    """--no-plot writes no plot.png; --set overrides are recorded in metrics.json and at the top
    of config.yaml, and tag the default folder name (set-<hash>)."""
    monkeypatch.chdir(tmp_path)
    sets = ["simulation.dt=0.002", "task.duration=0.2", "task.position.duration=3.0"]
    argv = ["run", str(PAPER / "dac_1ms.yaml"), "--no-plot"]
    for s in sets:
        argv += ["--set", s]
    assert main(argv) == 0
    (folder,) = (tmp_path / "runs").iterdir()
    assert folder.name.startswith("dac_1ms-set-") and not (folder / "plot.png").exists()
    m = json.loads((folder / "metrics.json").read_text())
    assert m["overrides"] == sets and m["dt"] == 0.002
    head = (folder / "config.yaml").read_text().splitlines()[: 1 + len(sets)]
    assert head[1:] == [f"# --set {s}" for s in sets]


def test_stopped_run_shows_dashes_not_partial_sses(tmp_path, capsys):
    """A diverged run's summary line shows '—' for its SSEs (they cover only the truncated
    log), and says when it stopped."""
    assert (
        main(["run", str(PAPER / "dac_4ms.yaml"), "--out", str(tmp_path / "d"), "--no-plot"]) == 3
    )
    out, err = capsys.readouterr()
    assert "SSE(position)=— m²" in out and "SSE(force)=— N²" in out
    assert "run stopped at t = " in err


def test_reader_that_stops_early_gets_no_error_line():
    """`impedance-lab configs | head -1`: the closed pipe ends the listing quietly (exit
    128 + SIGPIPE, as Unix tools do), with nothing on stderr."""
    import signal

    proc = subprocess.Popen(
        [sys.executable, "-m", "impedance_lab.cli", "configs"],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    assert proc.stdout is not None and proc.stderr is not None
    proc.stdout.close()  # the reader is gone before the listing is written
    err = proc.stderr.read()
    code = proc.wait(timeout=60)
    assert err == ""
    assert code == 128 + signal.SIGPIPE


def test_sweep_ends_with_the_cells_not_ok_first_ten_and_the_count():
    """The sweep's closing list names each cell that is not ok by index, swept values,
    status and reason: the first 10 of 12 and the count, and the cells without a row."""
    from impedance_lab.cli import _not_ok_lines

    rows = [
        {"config": "paper/dac_1ms", "simulation.dt": 0.001 * (i + 1), "repeat": 0,
         "status": "ok" if i % 2 else "diverged", "reason": "" if i % 2 else f"why {i}",
         "cell": i, "key": f"k{i}"}
        for i in range(24)
    ]  # fmt: skip
    lines = _not_ok_lines(rows, total=26)
    assert lines[0] == "cells not ok (first 10 of 12):" and len(lines) == 12
    assert lines[1] == "  cell 0 (paper/dac_1ms, simulation.dt=0.001): diverged: why 0"
    assert lines[10].startswith("  cell 18 ") and lines[-1].startswith("2 cells have no row")
    assert _not_ok_lines([r for r in rows if r["status"] == "ok"], total=12) == []


def test_configs_lists_every_shipped_file_in_its_section_with_a_whole_sentence(capsys):
    """`configs` has the sections configs, fragments, studies and tune files; every shipped
    config, _ fragment, study and tune file is listed once under its own section, each with a
    description (configs and fragments: a whole sentence, never cut)."""
    from impedance_lab.resources import (
        config_files,
        config_name,
        shipped_studies,
        shipped_tunes,
    )

    assert main(["configs"]) == 0
    out = capsys.readouterr().out
    titles = [line.split(" (")[0] for line in out.splitlines() if line and not line[0].isspace()]
    assert titles[:4] == ["configs", "fragments", "studies", "tune files"]
    rows = [line.split(None, 1) for line in out.splitlines() if line.startswith("  ")]
    rows = [r for r in rows if not r[0].startswith("(")]  # "(none shipped)"
    described = {name: about for name, about in (r for r in rows if len(r) == 2)}
    files = config_files()
    names = [config_name(p) for p in files] + [s for s, _ in shipped_studies()]
    names += [t for t, _, _ in shipped_tunes()]
    assert sorted(described) == sorted(names)
    config_names = {config_name(p) for p in files}
    for name, about in described.items():
        assert about.strip(), name
        if name in config_names:  # configs and fragments: a whole first sentence of their comment
            assert about.rstrip().endswith((".", "?", ")")), (name, about)
    fragments = out.split("fragments (", 1)[1].split("studies (", 1)[0]
    assert "paper/_base" in fragments and "paper/dac_1ms" not in fragments


def test_list_help_names_all_ten_sections_it_accepts(capsys):
    """`list --help` names every section that `list SECTION` accepts (the 6 single plug-in
    sections, the 2 list sections and the 2 profiles of a disturbance)."""
    from impedance_lab.plugins import LIST_REGISTRIES, REGISTRIES

    with pytest.raises(SystemExit):
        main(["list", "--help"])
    text = " ".join(capsys.readouterr().out.split())
    sections = [*REGISTRIES, *LIST_REGISTRIES]
    assert len(sections) == 10
    for section in sections:
        assert section in text, section
        assert main(["list", section]) == 0


def test_list_summaries_are_whole_first_paragraphs(capsys):
    """Each kind's summary in `list` is its class docstring's whole first paragraph."""
    from impedance_lab.plugins import LIST_REGISTRIES, REGISTRIES

    assert main(["list"]) == 0
    out = capsys.readouterr().out
    for registry in {id(r): r for r in [*REGISTRIES.values(), *LIST_REGISTRIES.values()]}.values():
        for kind in registry.kinds():
            doc = " ".join((registry.get(kind).__doc__ or "").strip().split("\n\n")[0].split())
            doc = doc.removesuffix(":") if doc.endswith("::") else doc
            assert f"  {kind}: {doc}\n" in out, kind


@pytest.mark.parametrize(
    "config, key, vector",
    [
        ("paper/dac_1ms", "controller.K1", "[3000, 3000]"),
        ("paper/iac_1ms", "controller.K_D", "[3000, 3000]"),
        ("paper/iac_1ms", "impedance.K_d", "[300, 300]"),
        ("zoo/impedance", "controller.D", "[300, 300]"),
    ],
)
def test_a_scalar_per_axis_gain_means_every_axis(config, key, vector):
    """`--set KEY=3000` on a per-axis gain gives exactly the run of `KEY=[3000, 3000]`."""
    from impedance_lab.runner import run_config

    value = vector.strip("[]").split(",")[0].strip()
    short = ["task.duration=0.3", "task.position.duration=3.0", "task.force.duration=3.0"]
    scalar = run_config(config, [*short, f"{key}={value}"]).metrics
    listed = run_config(config, [*short, f"{key}={vector}"]).metrics
    assert scalar.sse_force == listed.sse_force and scalar.sse_position == listed.sse_position


def _subcommands() -> dict:
    import argparse

    from impedance_lab.cli import _parser

    sub = next(a for a in _parser()._actions if isinstance(a, argparse._SubParsersAction))
    return dict(sub.choices)


def test_every_subcommand_help_has_a_description_an_example_exit_codes_and_docs(capsys):
    """`impedance-lab COMMAND --help`, for every subcommand: a description line after the
    usage, an `examples:` section whose lines run that very subcommand, an `exit codes:`
    section listing 0 and 2 (1 too: an internal error is always possible), and a `docs:` line
    naming pages that exist in docs/."""
    from pathlib import Path

    docs = Path(__file__).resolve().parents[1] / "docs"
    commands = _subcommands()
    assert set(commands) >= {"run", "reproduce", "view", "list", "configs", "sweep", "tune"}
    for name in commands:
        with pytest.raises(SystemExit) as stop:
            main([name, "--help"])
        assert stop.value.code == 0
        text = capsys.readouterr().out
        blocks = text.split("\n\n")
        assert blocks[0].startswith(f"usage: impedance-lab {name}"), name
        assert blocks[1].strip() and not blocks[1].startswith(("positional", "options")), name
        examples = text.split("\nexamples:\n", 1)[1].split("\n\n", 1)[0].splitlines()
        assert examples and all(
            e.startswith(f"  impedance-lab {name} ") or e == f"  impedance-lab {name}"
            for e in examples
        ), name
        codes = text.split("\nexit codes:\n", 1)[1].split("\n\n", 1)[0].splitlines()
        numbers = {int(line.split()[0]) for line in codes}
        assert {0, 1, 2} <= numbers, name
        (docs_line,) = [ln for ln in text.splitlines() if ln.startswith("docs: ")]
        pages = [w.rstrip(",") for w in docs_line.split() if w.rstrip(",").endswith(".md")]
        assert pages and all((docs.parent / p).is_file() for p in pages), (name, pages)


def test_sweep_via_the_cli_prints_no_dask_info_lines_unless_verbose(tmp_path):
    """A two-cell sweep run by the CLI prints no `distributed.` INFO line on stdout or
    stderr; with --verbose, Dask's own INFO lines (its workers starting) are there."""
    import os

    sweep = tmp_path / "tiny.yaml"
    sweep.write_text(
        "configs: [paper/iac_4ms]\n"
        "set: [task.duration=0.2, task.position.duration=3.0, task.force.duration=3.0]\n"
        "grid: {environment.stiffness.scale: [1, 2]}\n"
    )
    env = {k: v for k, v in os.environ.items() if not k.startswith("DASK_")}

    def sweep_output(*extra: str) -> str:
        proc = subprocess.run(
            [sys.executable, "-m", "impedance_lab.cli", "sweep", str(sweep), "--workers", "1"]
            + ["--no-progress", *extra],
            capture_output=True,
            text=True,
            timeout=600,
            env=env,
            cwd=tmp_path,
        )
        assert proc.returncode == 0, proc.stderr[-2000:]
        return proc.stdout + proc.stderr

    quiet = sweep_output("--out", str(tmp_path / "a"))
    assert "sweep: 2 cells" in quiet
    assert [ln for ln in quiet.splitlines() if "distributed." in ln and "INFO" in ln] == []
    loud = sweep_output("--out", str(tmp_path / "b"), "--verbose")
    assert any("distributed." in ln and "INFO" in ln for ln in loud.splitlines())


def test_event_loop_errors_are_silenced_only_after_an_interrupt(caplog):
    """An event loop's "Exception in callback" record (tornado's or asyncio's logger) reaches
    the log while no signal is recorded, and is dropped once Ctrl-C is recorded: Dask's
    clean-up racing an interrupt must not print a traceback after "interrupted"."""
    import logging

    from impedance_lab import interrupts

    interrupts.clear()
    interrupts.quiet_teardown()
    interrupts.quiet_teardown()  # idempotent: one filter per logger
    try:
        for name in interrupts.LOOP_LOGGERS:
            assert (
                sum(
                    isinstance(f, interrupts._AfterInterrupt)
                    for f in logging.getLogger(name).filters
                )
                == 1
            )
        with caplog.at_level(logging.ERROR):
            logging.getLogger("tornado.application").error("Exception in callback before")
            with pytest.raises(KeyboardInterrupt):
                interrupts.on_sigint(2, None)
            logging.getLogger("tornado.application").error("Exception in callback after")
            logging.getLogger("asyncio").error("Exception in callback after")
        messages = [r.getMessage() for r in caplog.records]
        assert messages == ["Exception in callback before"]
    finally:
        interrupts.clear()
