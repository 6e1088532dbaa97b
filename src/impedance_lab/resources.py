"""The configs and URDFs shipped with the package, by name, from anywhere.

A wheel carries the top-level ``configs/`` and ``urdf/`` folders as package data under
``impedance_lab/_data/`` (copied at build time, see ``setup.py``); a source checkout or an
editable install reads them in place. Shipped configs are named by their path below
``configs/`` without ``.yaml``: ``paper/iac_1ms``, ``ur5/dac``. Studies (sweep files) live in
the package itself, ``impedance_lab/studies/``, named by file stem; tune files in its
subfolders, named ``<study>/<stem>`` (``tuned_comparison/dac``).
"""

from __future__ import annotations

import importlib.resources
import os
from collections.abc import Callable
from pathlib import Path

from .catalog import (
    describe_file,
    resolve_study,
    resolve_tune,
    shipped_studies,
    shipped_tunes,
    studies_dir,
    study_description,
    tune_description,
    tunes_dir,
)
from .exceptions import ConfigError, ImpedanceLabError

__all__ = [
    "check_runnable",
    "config_beside",
    "config_files",
    "config_name",
    "configs_dir",
    "data_root",
    "describe_file",
    "display_source",
    "extended_by",
    "resolve_config",
    "resolve_study",
    "resolve_tune",
    "shipped_config",
    "shipped_config_name",
    "shipped_configs",
    "shipped_studies",
    "shipped_tunes",
    "shipped_urdf",
    "shipped_urdf_name",
    "similar_config_names",
    "studies_dir",
    "study_description",
    "tune_description",
    "tunes_dir",
    "urdf_dir",
]


#: data_root's answer, found once per process: where the running package's data lies does not
#: move under it (a run, a sweep's or a tune's cell asks for it several times).
_DATA_ROOT: list[Path] = []
#: Resolved folders (the shipped configs' root), by the folder asked for.
_RESOLVED: dict[Path, Path] = {}


def data_root() -> Path:
    """The folder holding ``configs/`` and ``urdf/`` (package data, else the source tree).

    Raises:
        ImpedanceLabError: Neither exists (a broken install).
    """
    if _DATA_ROOT:
        return _DATA_ROOT[0]
    packaged = Path(str(importlib.resources.files("impedance_lab"))) / "_data"
    if (packaged / "configs").is_dir():
        _DATA_ROOT.append(packaged)
        return packaged
    source = Path(__file__).resolve().parents[2]
    if (source / "configs" / "paper").is_dir():
        _DATA_ROOT.append(source)
        return source
    raise ImpedanceLabError(
        "the shipped configs are missing from this install: reinstall impedance_lab"
    )


def configs_dir() -> Path:
    """The shipped ``configs/`` folder."""
    return data_root() / "configs"


def _resolved_configs_dir() -> Path:
    """:func:`configs_dir`, resolved (once per folder: the package's data does not move)."""
    root = configs_dir()
    found = _RESOLVED.get(root)
    if found is None:
        found = _RESOLVED[root] = root.resolve()
    return found


def shipped_configs(fragments: bool = False) -> list[tuple[str, Path, str]]:
    """(name, path, description) of the shipped configs, sorted by name.

    The description is the first sentence of the file's leading comment. Files starting with
    ``_`` are fragments that others extend (``extends: paper/_base``), not runs: listed only
    with ``fragments=True``, and then alone.

    Args:
        fragments: List the ``_`` fragments instead of the runnable configs.
    """
    root = configs_dir()
    return [
        (config_name(path, root), path, describe_file(path))
        for path in config_files(root)
        if path.name.startswith("_") == fragments
    ]


def config_files(root: Path | None = None) -> list[Path]:
    """Every YAML file below the shipped ``configs/`` folder (or ``root``), in any subfolder
    (``zoo/tuned/iac.yaml`` too), sorted by name."""
    root = configs_dir() if root is None else root
    return sorted(root.glob("*/**/*.yaml"), key=lambda p: config_name(p, root))


def config_name(path: Path, root: Path | None = None) -> str:
    """A shipped config's name: its path below ``configs/`` without ``.yaml``
    (``paper/iac_1ms``, ``zoo/tuned/iac``)."""
    root = configs_dir() if root is None else root
    return path.relative_to(root).with_suffix("").as_posix()


def shipped_config(name: str) -> Path | None:
    """The shipped config named ``name`` (``paper/iac_1ms``, ``.yaml`` optional), or None."""
    name = name[: -len(".yaml")] if name.endswith(".yaml") else name
    try:
        root = _resolved_configs_dir()
        found = os.path.realpath(os.path.join(root, f"{name}.yaml"))  # Path.resolve's answer
        if os.path.isfile(found) and Path(found).is_relative_to(root):
            return Path(found)
    except (ImpedanceLabError, OSError, ValueError):
        pass
    return None


def shipped_config_name(path: str | Path) -> str | None:
    """``paper/dac_1ms`` for a file of the shipped ``configs/`` folder, or for a
    byte-identical copy of one under another ``configs/`` folder (a source checkout's beside
    an installed package's), else None."""
    try:
        root = _resolved_configs_dir()
        resolved = Path(path).resolve()
    except (ImpedanceLabError, OSError, ValueError):
        return None
    if resolved.suffix != ".yaml" or not resolved.is_file():
        return None
    if resolved.is_relative_to(root):
        return config_name(resolved, root)
    parts = resolved.parts
    if "configs" not in parts:
        return None
    name = "/".join(parts[len(parts) - parts[::-1].index("configs") :])
    shipped = shipped_config(name)
    try:
        same = shipped is not None and shipped.read_bytes() == resolved.read_bytes()
    except OSError:
        return None
    return name.removesuffix(".yaml") if same else None


def urdf_dir() -> Path:
    """The shipped URDFs' folder, ``urdf/`` beside ``configs/``."""
    return data_root() / "urdf"


def shipped_urdf(name: str) -> Path | None:
    """The shipped URDF of that file name (``puma560_planar.urdf``), or None.

    A config's ``robot.urdf`` that is not a file beside the config falls back to it, so a
    config naming a shipped URDF by its name runs from any folder and in any install.
    """
    if not name.endswith(".urdf") or "/" in name or "\\" in name or name.startswith("."):
        return None
    try:
        candidate = urdf_dir() / name
    except ImpedanceLabError:
        return None
    return candidate if candidate.is_file() else None


def shipped_urdf_name(path: str | Path) -> str | None:
    """``puma560_planar.urdf`` for the shipped URDF of that name, else None: the file in the
    package's ``urdf/`` folder, or a byte-identical copy of it (a source checkout's
    ``urdf/`` beside an installed package's)."""
    try:
        resolved = Path(path).resolve()
        shipped = shipped_urdf(resolved.name)
        if shipped is None:
            return None
        if resolved == shipped.resolve() or resolved.read_bytes() == shipped.read_bytes():
            return resolved.name
    except (ImpedanceLabError, OSError, ValueError):
        pass
    return None


def similar_config_names(name: str) -> list[str]:
    """Shipped config names (runs and fragments) a mistyped ``name`` probably meant: the
    name itself when a path's last two parts name one (``configs/paper/dac_2ms.yaml`` outside
    the clone), else up to three close matches (difflib), else none."""
    import difflib

    try:
        names = sorted(config_name(p) for p in config_files())
    except (ImpedanceLabError, OSError):
        return []
    tail = "/".join(Path(str(name).removesuffix(".yaml")).parts[-2:])
    if tail in names:
        return [tail]
    return difflib.get_close_matches(tail, names, n=3, cutoff=0.6)


def _did_you_mean(name: str, prefix: str = "") -> str:
    close = similar_config_names(name)
    if not close:
        return ""
    return "; did you mean " + " or ".join(f"'{prefix}{c}'" for c in close) + "?"


def resolve_config(name_or_path: str | Path) -> Path:
    """A config file: ``name_or_path`` itself if it exists, else the shipped config of that name.

    Raises:
        ConfigError: Neither a file nor a shipped name (the message says how to list them, and
            names the closest shipped configs: "did you mean 'paper/dac_2ms'?").
    """
    path = Path(name_or_path)
    if path.exists():
        return path
    text = str(name_or_path)
    shipped = shipped_config(text)
    if shipped is not None:
        return shipped
    hint = _did_you_mean(text)
    raise ConfigError(
        [
            (
                "",
                f"config file {text} does not exist and is not a shipped config"
                + (
                    f"{hint} ('impedance-lab configs' lists them)"
                    if hint
                    else " (e.g. paper/iac_1ms; 'impedance-lab configs' lists them)"
                ),
            )
        ]
    )


def display_source(source: str | Path) -> str:
    """How messages name a file: a shipped config by its name (``paper/dac_2ms``), a shipped
    study or tune file by its name (``payload_robustness``, ``tuned_comparison/dac``), never by
    the install's absolute path; any other file as given."""
    text = str(source)
    if not text or text.startswith("<") or text.startswith("--"):
        return text
    shipped = shipped_config_name(text)
    if shipped is not None:
        return shipped
    try:
        resolved = Path(text).resolve()
        studies = studies_dir().resolve()
    except (OSError, ValueError):
        return text
    if resolved.suffix == ".yaml" and resolved.is_relative_to(studies):
        relative = resolved.relative_to(studies).with_suffix("")
        if len(relative.parts) <= 2:
            return relative.as_posix()
    return text


def _extends_of(path: Path) -> list[Path]:
    """The files ``path`` names in ``extends:`` (relative to it, or shipped names)."""
    from .config.yaml_io import read_yaml_text

    try:
        data = read_yaml_text(path.read_bytes(), str(path))
    except (ImpedanceLabError, OSError):
        return []
    parents = data.get("extends", []) if isinstance(data, dict) else []
    parents = [parents] if isinstance(parents, str) else parents
    out = []
    for parent in parents if isinstance(parents, list) else []:
        if not isinstance(parent, str):
            continue
        candidate = path.parent / parent
        if not candidate.is_file():
            try:
                candidate = resolve_config(parent)
            except ConfigError:
                continue
        out.append(candidate.resolve())
    return out


def extended_by(path: str | Path) -> list[str]:
    """The shipped runnable configs that extend ``path`` (directly or through other
    fragments), by name, sorted."""
    target = Path(path).resolve()
    parents = {p.resolve(): _extends_of(p) for p in config_files()}

    def reaches(p: Path, seen: frozenset = frozenset()) -> bool:
        if p in seen:
            return False
        return any(q == target or reaches(q, seen | {p}) for q in parents.get(p, []))

    root = configs_dir()
    return [
        config_name(p, root)
        for p in config_files(root)
        if not p.name.startswith("_") and reaches(p.resolve())
    ]


def check_runnable(path: str | Path) -> None:
    """Refuse a shipped fragment (``paper/_base``) as a run: it says what to run instead.

    Raises:
        ConfigError: ``path`` is a shipped ``_`` fragment.
    """
    if not os.path.basename(os.path.realpath(path)).startswith("_"):
        return  # not a fragment (a shipped config's name ends in its resolved file's name)
    name = shipped_config_name(path)
    if name is None or not Path(name).name.startswith("_"):
        return
    folder = name.rsplit("/", 1)[0] + "/"
    users = sorted(extended_by(path), key=lambda u: (not u.startswith(folder), u))
    shown = ", ".join(users[:12]) + (f" and {len(users) - 12} more" if len(users) > 12 else "")
    raise ConfigError(
        [
            (
                "",
                f"{name} is a fragment that other configs extend, not a run"
                + (f"; run one of the configs that extend it: {shown}" if users else "")
                + " ('impedance-lab configs' lists them)",
            )
        ]
    )


def config_beside(
    config: str, base_dir: str | Path, beside: str, fail: Callable[[str], Exception]
) -> Path:
    """The ``config`` entry of a sweep or tune file: the file ``base_dir / config`` if there is
    one, else the shipped config of that name. Never a file of the working folder: a relative
    entry means the spec file's folder, whatever folder the command runs in.

    Args:
        config: The entry, a path relative to the spec file (or absolute) or a shipped name.
        base_dir: The spec file's folder.
        beside: What the spec file is, for the message (e.g. ``the sweep``).
        fail: Makes the caller's error from the one-line message.

    Raises:
        Exception: ``fail(message)`` when it is neither.
    """
    candidate = Path(base_dir) / config
    if candidate.is_file():
        return candidate
    shipped = shipped_config(config) if not Path(config).is_absolute() else None
    if shipped is not None:
        return shipped
    raise fail(
        f"{config!r} is neither a file beside {beside} nor a shipped config" + _did_you_mean(config)
    )
