"""resources.py: where the config entry of a sweep or tune file is found."""

from __future__ import annotations

import pytest

from impedance_lab.exceptions import SweepError
from impedance_lab.resources import config_beside, configs_dir
from impedance_lab.tune.spec import TuneError


def test_a_spec_config_entry_is_the_file_beside_it_else_the_shipped_one(tmp_path):
    """``config_beside`` takes the file beside the spec before a shipped config of the same
    name, the shipped config when there is no such file, and otherwise raises the caller's
    error with the one-line message naming the entry and what it is beside (the same rule for
    sweeps and tunes)."""
    beside = tmp_path / "paper" / "iac_1ms.yaml"
    beside.parent.mkdir()
    beside.write_text("name: mine\n")

    def fail(message):
        return SweepError(f"configs: {message}")

    assert config_beside("paper/iac_1ms.yaml", tmp_path, "the sweep", fail) == beside
    shipped = config_beside("paper/dac_1ms", tmp_path, "the sweep", fail)
    assert shipped == (configs_dir() / "paper" / "dac_1ms.yaml").resolve()
    with pytest.raises(
        SweepError, match=r"^configs: 'paper/nope' is neither a file beside the sweep"
    ):
        config_beside("paper/nope", tmp_path, "the sweep", fail)
    with pytest.raises(TuneError, match="beside the tune file nor a shipped config"):
        config_beside("nope", tmp_path, "the tune file", lambda m: TuneError(m))


def test_a_spec_config_entry_is_never_a_file_of_the_working_folder(tmp_path, monkeypatch):
    """A relative entry that is a file of the working folder only (not beside the spec, not a
    shipped name) is refused: the spec's folder decides, not where the command runs."""
    spec_dir, cwd = tmp_path / "spec", tmp_path / "cwd"
    spec_dir.mkdir()
    cwd.mkdir()
    (cwd / "exp.yaml").write_text("name: in_cwd\n")
    monkeypatch.chdir(cwd)
    with pytest.raises(TuneError, match=r"^'exp\.yaml' is neither a file beside the tune file"):
        config_beside("exp.yaml", spec_dir, "the tune file", lambda m: TuneError(m))
    (spec_dir / "exp.yaml").write_text("name: beside\n")
    assert config_beside("exp.yaml", spec_dir, "the tune file", TuneError) == spec_dir / "exp.yaml"


def test_a_relative_urdf_not_beside_the_config_is_the_shipped_one_of_that_name(tmp_path):
    """``robot.urdf: puma560_planar.urdf`` in a config of any folder is the shipped URDF's
    path; a file of that name beside the config wins; a name that is neither stays the
    (missing) path beside the config; only a bare shipped file name counts as a name."""
    from impedance_lab.config.loading import load_raw
    from impedance_lab.resources import shipped_urdf, shipped_urdf_name, urdf_dir

    shipped = (urdf_dir() / "puma560_planar.urdf").resolve()
    assert shipped_urdf("puma560_planar.urdf") == urdf_dir() / "puma560_planar.urdf"
    assert shipped_urdf_name(shipped) == "puma560_planar.urdf"
    assert shipped_urdf("../urdf/puma560_planar.urdf") is None
    assert shipped_urdf_name(tmp_path / "puma560_planar.urdf") is None
    config = tmp_path / "exp.yaml"
    config.write_text("robot: {urdf: puma560_planar.urdf}\n")
    assert load_raw(config)["robot"]["urdf"] == str(shipped)
    (tmp_path / "puma560_planar.urdf").write_text(shipped.read_text())
    assert load_raw(config)["robot"]["urdf"] == str((tmp_path / "puma560_planar.urdf").resolve())
    config.write_text("robot: {urdf: nope.urdf}\n")
    assert load_raw(config)["robot"]["urdf"] == str((tmp_path / "nope.urdf").resolve())
