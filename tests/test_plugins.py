"""Plug-ins: one file adds a controller or a profile, chosen from YAML; the registry's errors."""

from __future__ import annotations

import json
import os
import re
import subprocess
import sys
import textwrap
import typing

import numpy as np
import pytest

from impedance_lab.cli import main
from impedance_lab.config import experiment_model, load_config
from impedance_lab.exceptions import ConfigError, PluginConflict
from impedance_lab.plugins import CONTROLLERS, REGISTRIES
from impedance_lab.runner import run_config

from .conftest import CONFIGS, ROOT

BASE = CONFIGS / "paper" / "_base.yaml"

# A controller in one new file: exact gravity and contact compensation, τ = g(q) + Jᵀ f_e.
HOLD_CONTROLLER = '''
from pydantic import Field
from impedance_lab.controllers import Controller
from impedance_lab.plugins import PluginConfig


class HoldConfig(PluginConfig):
    gain: float = Field(1.0, gt=0, description="scale of the compensation [-]")


class Hold(Controller):
    """τ = gain · (g(q) + Jᵀ f_e): the arm at rest stays at rest."""

    name = "hold"
    Config = HoldConfig

    def __init__(self, robot, dt, gain=1.0):
        super().__init__(robot, dt)
        self.gain = gain

    def compute(self, sample, target):
        J = sample.kinematics.jacobian
        return self.gain * (self.robot.gravity_torque(sample.q) + J.T @ sample.force)
'''


def _cli(args, cwd=None, pythonpath=None):
    env = dict(os.environ)
    if pythonpath is not None:
        env["PYTHONPATH"] = os.pathsep.join([str(pythonpath), env.get("PYTHONPATH", "")])
    return subprocess.run(
        [sys.executable, "-m", "impedance_lab.cli", *args],
        capture_output=True,
        text=True,
        cwd=cwd,
        env=env,
        timeout=120,
    )


def _write_config(tmp_path, kind, extra="", name="hold_run"):
    cfg = tmp_path / "exp.yaml"
    cfg.write_text(
        f"extends: {BASE}\nname: {name}\ntask: {{duration: 0.2}}\n"
        f"controller:\n  kind: {kind!r}\n{extra}"
    )
    return cfg


def test_one_new_file_controller_runs_from_yaml_by_import_path(tmp_path):
    """A controller written in one new file (module ``hold_ctrl`` in the test's folder, no
    other edit anywhere) runs from YAML by import path, and its law holds: with τ = g(q) + Jᵀ f_e
    the arm that starts at rest, touching the wall with zero force, stays at rest (to 1e-9 m)."""
    (tmp_path / "hold_ctrl.py").write_text(HOLD_CONTROLLER)
    cfg = _write_config(tmp_path, "hold_ctrl:Hold", "  gain: 1.0\n")
    out = tmp_path / "out"
    proc = _cli(["run", str(cfg), "--out", str(out), "--no-plot"], pythonpath=tmp_path)
    assert proc.returncode == 0, proc.stderr
    metrics = json.loads((out / "metrics.json").read_text())
    assert metrics["status"] == "ok" and metrics["controller"] == "hold"
    data = np.genfromtxt(out / "trajectory.csv", delimiter=",", names=True)
    assert np.max(np.abs(data["x"] - 0.432)) < 1e-9 and np.max(np.abs(data["y"] + 0.432)) < 1e-9
    assert np.max(np.abs(data["f_e"])) < 1e-6


def test_plugin_file_beside_the_config_is_found_from_any_folder(tmp_path):
    """``kind: ./file.py:Class`` is resolved against the YAML's folder, not the working one."""
    (tmp_path / "hold_file.py").write_text(HOLD_CONTROLLER)
    cfg = _write_config(tmp_path, "./hold_file.py:Hold")
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    proc = _cli(["run", str(cfg), "--out", str(tmp_path / "o"), "--no-plot"], cwd=elsewhere)
    assert proc.returncode == 0, proc.stderr


def test_shipped_example_plugin_runs_from_its_yaml(tmp_path):
    """examples/custom_controller.yaml selects the example's TaskPD by file and runs ok; its
    stiff PD tracks y within the paper's 0.3 mm."""
    run = run_config(ROOT / "examples" / "custom_controller.yaml", ["task.duration=1.0"])
    assert run.metrics.status == "ok" and run.metrics.controller == "task_pd"
    assert run.metrics.max_abs_position_error_mm < 0.3


def test_profile_plugin_by_import_path_is_used(tmp_path):
    """A stiffness profile in one new file, K_e(t) = 5000 + 2000 t, is what the run logs."""
    (tmp_path / "ramp_stiffness.py").write_text(
        textwrap.dedent(
            '''
            from pydantic import Field
            from impedance_lab.environment import StiffnessProfile
            from impedance_lab.plugins import PluginConfig

            class RampConfig(PluginConfig):
                start: float = Field(description="K_e(0) [N/m]")
                rate: float = Field(description="dK_e/dt [N/(m·s)]")

            class Ramp(StiffnessProfile):
                """K_e(t) = start + rate·t."""
                Config = RampConfig
                def __init__(self, start, rate):
                    self.start, self.rate = start, rate
                def __call__(self, t):
                    return self.start + self.rate * t
            '''
        )
    )
    cfg = tmp_path / "ramp.yaml"
    cfg.write_text(
        f"extends: {CONFIGS / 'paper' / 'iac_1ms.yaml'}\ntask: {{duration: 0.1}}\n"
        "environment:\n  stiffness: {kind: ./ramp_stiffness.py:Ramp, start: 5000.0, rate: 2000.0}\n"
    )
    result = run_config(cfg).result
    np.testing.assert_allclose(result.stiffness, 5000.0 + 2000.0 * result.t, rtol=0, atol=1e-9)


@pytest.mark.parametrize(
    ("kind", "expected"),
    [
        ("no_such_module_xyz:Foo", "cannot import controller 'no_such_module_xyz:Foo'"),
        ("collections:OrderedDict", "is not a Controller subclass"),
        ("impedance_lab.controllers.controller:Controller", "is abstract: implement compute"),
        ("impedance_lab.controllers:NoSuchName", "AttributeError"),
    ],
)
def test_bad_import_path_is_one_line_naming_key_and_path(tmp_path, kind, expected):
    """An import path that does not import, or names no concrete Controller: exit 2, one line
    naming controller.kind and the path tried."""
    cfg = _write_config(tmp_path, kind)
    proc = _cli(["run", str(cfg), "--out", str(tmp_path / "o")])
    assert proc.returncode == 2 and "Traceback" not in proc.stderr
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and "controller.kind" in lines[0] and kind in lines[0], lines
    assert expected in lines[0]
    assert not (tmp_path / "o").exists()


def _fake_distribution(root, name, group, entries):
    info = root / f"{name}-0.1.dist-info"
    info.mkdir(parents=True)
    (info / "METADATA").write_text(f"Metadata-Version: 2.1\nName: {name}\nVersion: 0.1\n")
    body = "\n".join(f"{k} = {v}" for k, v in entries.items())
    (info / "entry_points.txt").write_text(f"[{group}]\n{body}\n")


def test_two_plugins_claiming_one_kind_is_an_error_naming_both(tmp_path):
    """An installed package registering another class as 'dac' is refused, naming both
    claimants; the CLI says it in one line with exit 2."""
    _fake_distribution(
        tmp_path, "rival_pkg", "impedance_lab.controllers", {"dac": "rival_pkg.ctrl:RivalDAC"}
    )
    sys.path.insert(0, str(tmp_path))
    try:
        CONTROLLERS.reload()
        with pytest.raises(PluginConflict) as info:
            CONTROLLERS.kinds()
        text = str(info.value)
        assert "'dac'" in text and "impedance_lab.controllers.dac:DirectAdaptiveController" in text
        assert "rival_pkg.ctrl:RivalDAC" in text
    finally:
        sys.path.remove(str(tmp_path))
        CONTROLLERS.reload()
    proc = _cli(["list"], pythonpath=tmp_path)
    assert proc.returncode == 2 and len(proc.stderr.strip().splitlines()) == 1
    assert "rival_pkg" in proc.stderr and "two controller plug-ins" in proc.stderr


def test_schema_union_is_generated_from_the_registry():
    """The schema's controller, profile and sensor sections have exactly one member per
    registered kind, each member's ``kind`` a literal of that name."""
    model = experiment_model()
    sections = {
        "controller": model.model_fields["controller"],
        "environment.stiffness": model.model_fields["environment"].annotation.model_fields[
            "stiffness"
        ],
        "task.position": model.model_fields["task"].annotation.model_fields["position"],
    }
    for dotted, field in sections.items():
        annotation = field.annotation
        if type(None) in typing.get_args(annotation):  # optional (stiffness: free space)
            (annotation,) = [a for a in typing.get_args(annotation) if a is not type(None)]
            annotation = typing.get_args(annotation)[0]  # inside its Annotated
        members = typing.get_args(annotation) or (annotation,)
        kinds = sorted(typing.get_args(m.model_fields["kind"].annotation)[0] for m in members)
        assert kinds == REGISTRIES[dotted].kinds()  # import paths resolved so far included


def test_unknown_kind_lists_the_registered_ones():
    """An unknown stiffness kind names the section and every registered kind."""
    with pytest.raises(ConfigError) as info:
        load_config(CONFIGS / "paper" / "dac_1ms.yaml", ["environment.stiffness.kind=spring"])
    (key, msg), *_ = info.value.problems
    assert key == "environment.stiffness"
    assert all(repr(k) in msg for k in ("constant", "paper", "table")) and "import path" in msg


def test_listing_shows_every_plugin_key_default_and_unit(capsys):
    """`impedance-lab list` prints every registered kind of every section, and each key with
    its default and a description carrying a unit in brackets."""
    assert main(["list"]) == 0
    out = capsys.readouterr().out
    for dotted, registry in REGISTRIES.items():
        assert dotted in out
        for item in registry.describe():
            assert f"  {item['kind']}:" in out
            for key in item["keys"]:
                assert re.search(
                    rf"\b{re.escape(key['key'])}\s+{re.escape(key['description'])}", out
                )
                assert re.search(r"\[[^\]]+\]", key["description"]), (item["kind"], key)
                assert f"default {key['default']}" in out


# --------------------------------------------------------------------------- issue 21: the
# guard around a user's plug-in, and the trust model (--safe)
MARKER_PLUGIN = """
from pathlib import Path
Path(__file__).with_name("imported.marker").write_text("ran")

from impedance_lab.controllers import Controller


class Hold(Controller):
    name = "hold"

    def compute(self, sample, target):
        return self.robot.gravity_torque(sample.q)
"""


def _marker_config(tmp_path, extra=""):
    (tmp_path / "marked.py").write_text(MARKER_PLUGIN)
    cfg = tmp_path / "exp.yaml"
    cfg.write_text(f"extends: {BASE}\ncontroller: {{kind: './marked.py:Hold'}}\n{extra}")
    return cfg


def test_a_named_file_runs_even_when_the_config_is_then_refused(tmp_path, capsys):
    """The trust model as README states it: a config naming ./file.py:Class runs that file's
    code while it is validated, even though another key makes the config refused (exit 2)."""
    cfg = _marker_config(tmp_path, "simulation: {dt: -1}\n")
    assert main(["run", str(cfg), "--out", str(tmp_path / "out")]) == 2
    assert (tmp_path / "imported.marker").read_text() == "ran"
    assert not (tmp_path / "out").exists()


@pytest.mark.parametrize("how", ["--safe", "IMPEDANCE_LAB_SAFE=1"])
def test_safe_mode_refuses_a_file_plugin_before_importing_it(tmp_path, monkeypatch, capsys, how):
    """--safe (or IMPEDANCE_LAB_SAFE=1) refuses a file plug-in with exit 2 and one line, and
    its code never runs (the file's import side effect does not happen)."""
    cfg = _marker_config(tmp_path)
    argv = ["run", str(cfg), "--out", str(tmp_path / "out")]
    if how == "--safe":
        argv.insert(1, "--safe")
    else:
        monkeypatch.setenv("IMPEDANCE_LAB_SAFE", "1")
    assert main(argv) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "safe mode" in err[0] and "controller.kind" in err[0]
    assert not (tmp_path / "imported.marker").exists() and not (tmp_path / "out").exists()


def test_safe_mode_allows_registered_entry_points_and_ends_with_the_command(tmp_path):
    """In safe mode a config of registered kinds only validates and builds (the same config as
    without it); after ``main(["run", "--safe", …])`` returns, safe mode is off again and the
    environment is as it was."""
    from impedance_lab.config import build_experiment
    from impedance_lab.plugins import safe_mode, set_safe_mode

    set_safe_mode(True)
    try:
        cfg = load_config(CONFIGS / "paper" / "dac_1ms.yaml")
        exp = build_experiment(cfg)
        assert type(exp.controller).__name__ == "DirectAdaptiveController"
    finally:
        set_safe_mode(False)
    assert "IMPEDANCE_LAB_SAFE" not in os.environ
    out = tmp_path / "out"
    short = ["--set", "task.duration=0.01", "--set", "task.position.duration=3"]
    short += ["--set", "task.force.duration=3", "--no-plot"]
    assert (
        main(["run", "--safe", str(CONFIGS / "paper" / "dac_1ms.yaml"), "--out", str(out), *short])
        == 0
    )
    assert (out / "metrics.json").is_file()
    assert not safe_mode() and "IMPEDANCE_LAB_SAFE" not in os.environ


def test_safe_mode_refuses_an_import_path_already_imported_in_this_process(tmp_path):
    """A kind imported earlier (by a run without --safe) is still refused in safe mode: the
    refusal is by how the kind is named, not by whether it was imported."""
    (tmp_path / "hold_ctrl2.py").write_text(HOLD_CONTROLLER)
    cfg = _write_config(tmp_path, "./hold_ctrl2.py:Hold")
    load_config(cfg)  # imports it
    from impedance_lab.plugins import set_safe_mode

    set_safe_mode(True)
    try:
        with pytest.raises(ConfigError, match="safe mode"):
            load_config(cfg)
    finally:
        set_safe_mode(False)


def test_builtins_are_never_wrapped_and_a_users_plugin_keeps_its_identity(tmp_path):
    """Every registered built-in is a package class (built unwrapped: its type is exactly the
    registered class); a user's controller is guarded yet keeps its class name, ``isinstance``
    and attributes."""
    from impedance_lab.config import build_experiment
    from impedance_lab.controllers import Controller
    from impedance_lab.plugin_guard import is_user_class

    for registry in [*REGISTRIES.values()]:
        for kind in registry.builtin_kinds():
            assert not is_user_class(registry.get(kind)), (registry.concept, kind)
    exp = build_experiment(load_config(CONFIGS / "paper" / "dac_1ms.yaml"))
    assert type(exp.controller) is CONTROLLERS.get("dac")
    (tmp_path / "hold_ctrl3.py").write_text(HOLD_CONTROLLER)
    cfg = _write_config(tmp_path, "./hold_ctrl3.py:Hold", extra="  gain: 2.0\n")
    ctrl = build_experiment(load_config(cfg)).controller
    registered = CONTROLLERS.get(f"{tmp_path / 'hold_ctrl3.py'}:Hold")
    assert type(ctrl) is not registered and isinstance(ctrl, registered)
    assert isinstance(ctrl, Controller) and type(ctrl).__name__ == "Hold" and ctrl.gain == 2.0


def test_plugin_failure_keeps_only_the_users_frames_and_pickles():
    """user_frames drops this package's, numpy's and the standard library's frames and keeps a
    frame of a file outside them; a PluginFailure survives pickling (a sweep's worker sends
    it) with its message, plug-in, hook and frames."""
    import pickle
    import tempfile
    import traceback

    from impedance_lab.exceptions import PluginFailure
    from impedance_lab.plugin_guard import user_frames

    with tempfile.TemporaryDirectory() as d:
        path = os.path.join(d, "user_code.py")
        with open(path, "w") as fh:
            fh.write("import numpy as np\ndef f():\n    np.linalg.inv(np.zeros((2, 2)))\n")
        namespace: dict = {}
        exec(compile(open(path).read(), path, "exec"), namespace)
        try:
            namespace["f"]()  # raises inside numpy's Python code
        except np.linalg.LinAlgError as exc:
            frames = user_frames(exc.__traceback__)
            everything = traceback.extract_tb(exc.__traceback__)
        assert any("numpy" in f.filename for f in everything)
        names = [(os.path.basename(f.filename), f.name) for f in frames]
        assert names == [
            ("test_plugins.py", "test_plugin_failure_keeps_only_the_users_frames_and_pickles"),
            ("user_code.py", "f"),
        ]
        failure = PluginFailure("msg", "user_code.py:X", "compute", frames)
        back = pickle.loads(pickle.dumps(failure))
        assert (str(back), back.plugin, back.hook) == ("msg", "user_code.py:X", "compute")
        assert back.format_frames() == "".join(traceback.format_list(frames))


FORCE_SUBCLASS = '''
from impedance_lab.trajectories.cycloidal_force import CycloidalForce


class Doubled(CycloidalForce):
    """f_d(t) twice the cycloidal one: overrides __call__ only (not the array sample)."""

    def __call__(self, t):
        return 2.0 * super().__call__(t)
'''


def test_a_profile_subclass_overriding_call_only_is_the_same_on_both_engines(tmp_path):
    """A user's subclass of a built-in profile that overrides only ``__call__`` is what both
    engines use: the compiled engine's tabulated f_d equals the Python engine's, and both are
    twice the built-in profile's (not the inherited array ``sample`` of the parent)."""
    from impedance_lab.config import build_experiment

    (tmp_path / "doubled.py").write_text(FORCE_SUBCLASS)
    cfg = tmp_path / "exp.yaml"
    cfg.write_text(
        f"extends: {CONFIGS / 'paper' / 'dac_1ms.yaml'}\n"
        "task: {duration: 0.2, force: {kind: './doubled.py:Doubled', magnitude: 50.0, "
        "duration: 3.0}, position: {duration: 3.0}}\n"
    )
    runs = {}
    for engine in ("python", "compiled"):
        exp = build_experiment(load_config(cfg, [f"simulation.engine={engine}"]))
        runs[engine] = exp.run()
    assert runs["compiled"].meta["engine"] == "compiled"
    base = build_experiment(
        load_config(cfg, ["task.force.kind=cycloidal", "simulation.engine=python"])
    ).force_profile
    t = runs["python"].t
    expected = 2.0 * np.array([base(v) for v in t])
    np.testing.assert_allclose(runs["python"].f_d, expected, rtol=0, atol=1e-12)
    np.testing.assert_allclose(runs["compiled"].f_d, runs["python"].f_d, rtol=0, atol=1e-9)
    np.testing.assert_allclose(runs["compiled"].q, runs["python"].q, rtol=0, atol=1e-9)


def test_workers_beyond_the_cores_is_a_warning(capsys, monkeypatch):
    """--workers more than the cores this process may use prints one warning line on stderr
    naming both numbers; at most the core count prints nothing."""
    from impedance_lab import cli, cli_options

    monkeypatch.setattr(cli_options, "_cpu_count", lambda: 2)
    cli._warn_workers(2)
    cli._warn_workers(None)
    assert capsys.readouterr().err == ""
    cli._warn_workers(64)
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "warning: --workers 64" in err[0] and "2 CPU cores" in err[0]
