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
