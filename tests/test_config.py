"""YAML loading, extends, overrides and validation messages."""

from __future__ import annotations

import numpy as np
import pytest
import yaml

from impedance_lab.config import build_experiment, load_config, load_raw
from impedance_lab.exceptions import ConfigError, FrameNotFound

from .conftest import CONFIGS

DAC = CONFIGS / "paper" / "dac_1ms.yaml"


def _error(overrides, path=DAC) -> ConfigError:
    with pytest.raises(ConfigError) as info:
        build_experiment(load_config(path, overrides))
    return info.value


def test_paper_configs_follow_the_spec():
    """Every paper config resolves to the spec's values (Section 5 and the reconstruction)."""
    for ctrl in ("dac", "iac"):
        for ms in (1, 2, 4):
            cfg = load_config(CONFIGS / "paper" / f"{ctrl}_{ms}ms.yaml")
            assert cfg.simulation.dt == pytest.approx(ms / 1000)
            assert cfg.impedance.M_d == [2.5, 2.5] and cfg.impedance.K_d == [250, 250]
            assert cfg.environment.wall.point == [0.432, 0, 0] and cfg.environment.damping == 5
            assert cfg.task.force.magnitude == 50 and cfg.task.duration == 3
            assert cfg.controller.kind == ctrl
    iac = load_config(CONFIGS / "paper" / "iac_1ms.yaml").controller
    assert iac.gamma == [0.02, 0.02, 0.02, 0.002, 0.002] and iac.p0 == [3.0, 1.6, 0.4, 70.0, 12.0]
    assert (iac.lambda1, iac.lambda2, iac.K_D) == (30, 0.15, [1500, 1500])
    dac = load_config(DAC).controller
    assert (dac.K1, dac.Lambda, dac.alpha0, dac.alpha1, dac.beta) == ([3500, 3500], 30, 0.001, 0, 1)


def test_unknown_key_names_dotted_path_and_valid_keys():
    """A misspelt key is reported with its dotted path and the keys valid at that place."""
    err = _error(["controller.K2=[1, 2]"])
    assert err.problems[0][0] == "controller.K2"
    assert "K1" in err.problems[0][1] and "Lambda" in err.problems[0][1]


def test_wrong_vector_length_says_what_was_expected():
    """A gain of the wrong length names the key and the expected count per task axis."""
    err = _error(["controller.K1=[1, 2, 3]"])
    assert err.problems == [("controller.K1", "expected 2 numbers (one per task axis x, y), got 3")]


def test_wrong_value_type_and_range():
    """A negative dt and a non-number are reported under their dotted keys."""
    assert _error(["simulation.dt=-0.001"]).problems[0][0] == "simulation.dt"
    err = _error(["controller.K1=[1, fast]"])
    assert err.problems[0][0] == "controller.K1[1]"


def test_unknown_controller_kind_lists_the_kinds():
    """kind: pid is refused with the list of known controllers."""
    err = _error(["controller.kind=pid"])
    assert (
        err.problems[0][0] == "controller"
        and "'dac'" in err.problems[0][1]
        and "'baseline'" in err.problems[0][1]
    )


def test_dt_must_divide_the_duration():
    """T_s = 0.7 ms does not divide 3 s into whole steps."""
    assert _error(["simulation.dt=0.0007"]).problems[0][0] == "simulation.dt"


def test_unknown_tool_frame_lists_frames():
    """A tool frame that is not in the URDF gives FrameNotFound with the frames."""
    with pytest.raises(FrameNotFound, match="link2"):
        build_experiment(load_config(DAC, ["robot.tool_frame=hand"]))


def test_extends_merges_deeply_and_overrides_apply(tmp_path):
    """A child file overrides one nested key and keeps its siblings; --set wins over both."""
    child = tmp_path / "child.yaml"
    child.write_text(f"extends: {DAC}\nname: child\ncontroller:\n  Lambda: 20\n")
    raw = load_raw(child)
    assert raw["controller"]["Lambda"] == 20 and raw["controller"]["K1"] == [3500.0, 3500.0]
    cfg = load_config(child, ["controller.Lambda=25", "impedance.B_d=[40, 40]"])
    assert cfg.controller.Lambda == 25 and cfg.impedance.B_d == [40, 40] and cfg.name == "child"


def test_extends_cycle_and_missing_file(tmp_path):
    """A file extending itself, or a missing parent, is a ConfigError under 'extends'."""
    a = tmp_path / "a.yaml"
    a.write_text("extends: a.yaml\n")
    with pytest.raises(ConfigError, match="cycle"):
        load_raw(a)
    b = tmp_path / "b.yaml"
    b.write_text("extends: nothere.yaml\n")
    with pytest.raises(ConfigError, match=r"nothere\.yaml"):
        load_raw(b)


def test_yaml_syntax_error_gives_the_line(tmp_path):
    """Broken YAML is reported with its line number."""
    bad = tmp_path / "bad.yaml"
    bad.write_text("name: x\ncontroller: [1, 2\n")
    with pytest.raises(ConfigError, match="line"):
        load_config(bad)


def test_missing_section_is_reported(tmp_path):
    """A config with no controller section names the missing key."""
    raw = load_raw(DAC)
    del raw["controller"]
    path = tmp_path / "x.yaml"
    path.write_text(yaml.safe_dump(raw))
    err = _error([], path)
    assert ("controller", "missing required key") in err.problems


def test_set_without_equals_is_explained():
    """--set needs KEY=VALUE."""
    with pytest.raises(ConfigError, match="KEY=VALUE"):
        load_config(DAC, ["controller.K1"])


def test_a_missing_extends_target_suggests_the_shipped_name(tmp_path):
    """`extends: ../configs/paper/_base.yaml` from a folder where it does not resolve names
    the shipped fragment to use instead: 'extends: paper/_base'."""
    path = tmp_path / "mine.yaml"
    path.write_text("extends: ../configs/paper/_base.yaml\nname: mine\n")
    with pytest.raises(ConfigError, match=r"did you mean 'extends: paper/_base'\?"):
        load_config(path)


def test_the_readme_snippet_config_extends_a_shipped_name_and_names_its_run(tmp_path):
    """A config beside nothing but itself runs `extends: paper/_base` by name, and its
    `name:` names the run."""
    path = tmp_path / "mine.yaml"
    path.write_text("extends: paper/_base\nname: task_pd\ncontroller: {kind: baseline}\n")
    cfg = load_config(path)
    assert cfg.name == "task_pd" and cfg.controller.kind == "baseline"


def test_a_config_without_an_environment_section_is_free_space():
    """Leaving out `environment` altogether validates as free space (no wall, no surface, no
    disturbances, the exact sensor): the same experiment, bit for bit, as `wall: null`."""
    from impedance_lab.config.build import build_experiment
    from impedance_lab.config.loading import load_raw, validate_config

    path = CONFIGS / "free" / "paper_iac.yaml"
    raw = load_raw(path)
    raw = raw[0] if isinstance(raw, tuple) else raw
    assert raw["environment"]["wall"] is None
    bare = {k: v for k, v in raw.items() if k != "environment"}
    cfg = validate_config(bare)
    env = cfg.environment
    assert env.wall is None and env.surface is None and env.disturbances == []
    a = build_experiment(validate_config(raw), str(path)).run()
    b = build_experiment(cfg, str(path)).run()
    assert a.free_space and b.free_space
    assert np.array_equal(a.q, b.q) and np.array_equal(a.tau, b.tau)


def test_null_environment_and_null_disturbances_mean_none():
    """`environment: null` validates as the empty section (free space) and
    `environment.disturbances: null` as no disturbances, as `wall: null` means no wall."""
    from impedance_lab.config.loading import validate_config

    raw = load_raw(CONFIGS / "free" / "paper_iac.yaml")
    raw = raw[0] if isinstance(raw, tuple) else raw
    cfg = validate_config({**raw, "environment": None})
    assert cfg.environment.wall is None and cfg.environment.disturbances == []
    push = load_raw(CONFIGS / "push" / "ur5_impedance.yaml")
    push = push[0] if isinstance(push, tuple) else push
    cfg = validate_config({**push, "environment": {**push["environment"], "disturbances": None}})
    assert cfg.environment.disturbances == []


def test_libyaml_and_pure_python_loaders_read_every_shipped_config_alike():
    """The loader (libyaml's parser where PyYAML has it) gives the same tree as PyYAML's pure
    Python parser with the same YAML 1.2 float rule, on every shipped config file."""
    from impedance_lab.config.yaml_io import YAML12_FLOAT, read_yaml_text
    from impedance_lab.resources import config_files

    class PurePython(yaml.SafeLoader):
        pass

    PurePython.add_implicit_resolver("tag:yaml.org,2002:float", YAML12_FLOAT, list("-+0123456789."))
    files = config_files(CONFIGS)
    assert len(files) > 40
    for path in files:
        data = path.read_bytes()
        assert read_yaml_text(data, str(path)) == yaml.load(data.decode(), Loader=PurePython), path
    assert read_yaml_text(b"a: 1e-9", "x")["a"] == 1e-9  # a number, as YAML 1.2 reads it


def test_an_edited_config_file_is_read_again(tmp_path):
    """Parsed files are reused per file version only: after an edit (new size or time) the
    next load sees the new value, and a caller mutating its mapping never changes the next."""
    cfg = tmp_path / "mine.yaml"
    cfg.write_text("extends: paper/iac_1ms\ncontroller:\n  lambda1: 20.0\n")
    first = load_raw(cfg)
    first["controller"]["lambda1"] = -1.0  # the caller's own copy
    assert load_raw(cfg)["controller"]["lambda1"] == 20.0
    cfg.write_text("extends: paper/iac_1ms\ncontroller:\n  lambda1: 25.0\n")
    assert load_raw(cfg)["controller"]["lambda1"] == 25.0
    assert load_config(cfg).controller.lambda1 == 25.0


_IAC_SUBCLASS = '''
from impedance_lab.controllers.iac import PassivityAdaptiveController


class PaperIAC(PassivityAdaptiveController):
    """The paper's IAC under another name (a user's subclass, its Config the IAC's)."""
'''


def test_an_import_path_subclass_of_the_iac_keeps_the_extended_configs_gains(
    tmp_path, monkeypatch
):
    """A config that `extends: paper/iac_1ms` and names an import-path subclass of the IAC as
    its controller keeps every IAC key of the parent (the new kind's Config is the IAC's), and
    its run matches paper/iac_1ms to 1e-9 on both engines."""
    (tmp_path / "paper_iac_subclass.py").write_text(_IAC_SUBCLASS)
    monkeypatch.syspath_prepend(str(tmp_path))
    cfg = tmp_path / "mine.yaml"
    cfg.write_text(
        "extends: paper/iac_1ms\nname: iac_1ms\n"
        "controller:\n  kind: paper_iac_subclass:PaperIAC\n"
    )
    parent = load_config(CONFIGS / "paper" / "iac_1ms.yaml")
    child = load_config(cfg)
    assert child.controller.kind == "paper_iac_subclass:PaperIAC"
    kept = child.controller.model_dump(exclude={"kind"})
    assert kept == parent.controller.model_dump(exclude={"kind"})
    for engine in ("python", "compiled"):
        overrides = [f"simulation.engine={engine}"]
        a = build_experiment(load_config(CONFIGS / "paper" / "iac_1ms.yaml", overrides)).run()
        b = build_experiment(load_config(cfg, overrides)).run()
        assert a.ok and b.ok and a.steps == b.steps
        for name in ("q", "dq", "tau", "f_e", "x"):
            np.testing.assert_allclose(getattr(b, name), getattr(a, name), rtol=0, atol=1e-9)


def test_a_kind_change_to_an_unrelated_kind_still_replaces_the_section(tmp_path):
    """A config that `extends:` the IAC's and switches to the baseline controller (whose
    Config is not the IAC's) gets the baseline's defaults, none of the IAC's keys."""
    cfg = tmp_path / "mine.yaml"
    cfg.write_text("extends: paper/iac_1ms\ncontroller:\n  kind: baseline\n")
    raw = load_raw(cfg)
    assert raw["controller"] == {"kind": "baseline"}
