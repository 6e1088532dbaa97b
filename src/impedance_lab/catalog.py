"""The shipped studies (sweep files) and tune files, by name, and the one-line description of
any shipped file (its ``description:``, else its first sentence of comment).

Studies live in the package itself, ``impedance_lab/studies/``, named by file stem; tune files
in its subfolders, named ``<study>/<stem>`` (``tuned_comparison/dac``).
"""

from __future__ import annotations

import re
from pathlib import Path

from .exceptions import ConfigError, ImpedanceLabError

__all__ = [
    "describe_file",
    "resolve_study",
    "resolve_tune",
    "shipped_studies",
    "shipped_tunes",
    "studies_dir",
    "study_description",
    "tune_description",
    "tunes_dir",
]


_SENTENCE_END = re.compile(r"(?<=[.?!])\s+(?=[A-Z(`'\"])")


def describe_file(path: Path) -> str:
    """The first sentence of a YAML file's leading comment block (the whole sentence, however
    many comment lines it takes), or "" when the file starts with no comment."""
    block: list[str] = []
    for line in path.read_text(encoding="utf-8").splitlines():
        stripped = line.strip()
        if not stripped.startswith("#"):
            break
        block.append(stripped.lstrip("#").strip())
    text = " ".join(b for b in block if b)
    if not text:
        return ""
    first = _SENTENCE_END.split(text, maxsplit=1)[0].strip()
    return first[:-1] + "." if first.endswith(":") else first


def studies_dir() -> Path:
    """The shipped studies (sweep files), ``impedance_lab/studies/``."""
    return Path(__file__).resolve().parent / "studies"


def shipped_studies() -> list[tuple[str, Path]]:
    """(name, path) of every shipped study, sorted."""
    return [(p.stem, p) for p in sorted(studies_dir().glob("*.yaml"))]


def study_description(path: Path) -> str:
    """A sweep file's ``description:`` (its first sentence of comment when it has none)."""
    from .config.yaml_io import read_yaml_text

    try:
        data = read_yaml_text(path.read_bytes(), str(path))
    except ImpedanceLabError:
        data = None
    text = data.get("description") if isinstance(data, dict) else None
    return text.strip() if isinstance(text, str) and text.strip() else describe_file(path)


def tunes_dir() -> Path:
    """The shipped tune files' folder: ``impedance_lab/studies/``, one subfolder per study
    (``studies/tuned_comparison/dac.yaml`` is the tune file ``tuned_comparison/dac``)."""
    return studies_dir()


def _tune_names() -> dict[str, Path]:
    """Name -> path of every shipped tune file (``studies/<study>/<name>.yaml``), sorted."""
    return {f"{p.parent.name}/{p.stem}": p for p in sorted(tunes_dir().glob("*/*.yaml"))}


def shipped_tunes() -> list[tuple[str, Path, str]]:
    """(name, path, description) of every shipped tune file (``studies/<study>/<name>.yaml``),
    sorted."""
    return [(name, p, tune_description(p)) for name, p in _tune_names().items()]


def tune_description(path: Path) -> str:
    """A tune file's ``description:`` and what it tunes, read from the file itself
    ("DAC: K1, Lambda, M_d on paper/dac_1ms; 150 trials x 5 scenarios"), so the listing
    never goes stale."""
    from .config.yaml_io import read_yaml_text

    text = study_description(path)
    try:
        data = read_yaml_text(path.read_bytes(), str(path))
    except ImpedanceLabError:
        return text
    if not isinstance(data, dict):
        return text
    params = data.get("params")
    names = [str(key).rsplit(".", 1)[-1] for key in params] if isinstance(params, dict) else []
    loops = data.get("loops")
    if isinstance(loops, dict):  # a bandwidth loop: its omega (and zeta), by the loop's name
        for loop, entry in loops.items():
            zeta = isinstance(entry, dict) and entry.get("zeta") is not None
            names.append(f"{loop} omega" + (", zeta" if zeta else ""))
    if names:
        text += ": " + ", ".join(names)
    if isinstance(data.get("config"), str):
        text += f" on {data['config']}"
    trials, scenarios = data.get("trials"), data.get("scenarios")
    if isinstance(trials, int):
        n = len(scenarios) if isinstance(scenarios, list) and scenarios else 1
        text += f"; {trials} trials x {n} scenario{'s' if n != 1 else ''}"
    return text


def resolve_study(name_or_path: str | Path) -> Path:
    """A sweep file: ``name_or_path`` itself if it exists, else the shipped study of that name.

    Raises:
        ConfigError: Neither (the message lists the shipped studies).
    """
    path = Path(name_or_path)
    if path.is_file():
        return path
    if path.is_dir():
        raise ConfigError([("", f"{path} is a folder, not a sweep file")])
    name = str(name_or_path).removesuffix(".yaml")
    for study, study_path in shipped_studies():
        if study == name:
            return study_path
    listed = ", ".join(s for s, _ in shipped_studies())
    raise ConfigError(
        [("", f"sweep file {name_or_path} does not exist and is not a shipped study ({listed})")]
    )


def resolve_tune(name_or_path: str | Path) -> Path:
    """A tune file: ``name_or_path`` itself if it exists, else the shipped tune of that name
    (``tuned_comparison/dac``).

    Raises:
        ConfigError: Neither (the message lists the shipped tune files).
    """
    path = Path(name_or_path)
    if path.is_file():
        return path
    if path.is_dir():
        raise ConfigError([("", f"{path} is a folder, not a tune file")])
    name = str(name_or_path).removesuffix(".yaml")
    names = _tune_names()  # names only: reading every file's description is what is slow
    if name in names:
        return names[name]
    listed = ", ".join(names)
    raise ConfigError(
        [("", f"tune file {name_or_path} does not exist and is not a shipped tune file ({listed})")]
    )
