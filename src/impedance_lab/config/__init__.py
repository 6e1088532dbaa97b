"""YAML experiments, one module per role.

* :mod:`.schema`: the shared schema (pydantic, strict); plug-in sections generated from the
  registries of :mod:`impedance_lab.plugins`;
* :mod:`.loading`: YAML files, ``extends:``, ``--set`` overrides, validation;
* :mod:`.errors`: pydantic errors as dotted-key messages;
* :mod:`.build`: an :class:`~impedance_lab.simulation.Experiment` from a validated config;
* :mod:`.groups`: a cell built from its group's shared parts (sweeps, tunes, repeated runs).
"""

from .build import PlantSetup, build_experiment, build_plant
from .groups import build_cell
from .loading import (
    apply_overrides,
    config_to_yaml,
    load_config,
    load_raw,
    validate_config,
)
from .schema import ExperimentConfig, experiment_model

__all__ = [
    "ExperimentConfig",
    "PlantSetup",
    "apply_overrides",
    "build_cell",
    "build_experiment",
    "build_plant",
    "config_to_yaml",
    "experiment_model",
    "load_config",
    "load_raw",
    "validate_config",
]
