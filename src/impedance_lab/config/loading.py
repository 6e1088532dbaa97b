"""Loading experiment YAML: files, ``extends:``, ``--set`` overrides, validation.

A config file is a mapping; ``extends: other.yaml`` (or a list) deep-merges this file over the
named ones (paths relative to this file). ``--set a.b=VALUE`` overrides parse VALUE as YAML.
Relative paths (URDF files, ``./plugin.py:Class`` kinds) are resolved against the folder of
the file that set them (the working folder for ``--set``); a URDF that is not there but names a
shipped one (``robot.urdf: puma560_planar.urdf``) is the shipped one.

YAML is read with a ``SafeLoader`` only (no Python objects), must be UTF-8, and may not expand through aliases to
more than :data:`MAX_YAML_VALUES` values (a "billion laughs" document is refused at once).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import yaml
from pydantic import ValidationError

from ..exceptions import ConfigError
from ..plugins import ITEM_REGISTRIES, LIST_REGISTRIES, REGISTRIES
from .errors import format_errors, short_repr
from .memo import merged_config, not_kept, parsed_override, probe
from .memo import tree_copy as _tree_copy
from .schema import ExperimentConfig, experiment_model
from .yaml_io import MAX_YAML_VALUES, read_yaml_text

__all__ = [
    "MAX_YAML_VALUES",
    "apply_overrides",
    "config_to_yaml",
    "load_config",
    "load_raw",
    "parse_override",
    "read_yaml_text",
    "validate_config",
]

_PATH_KEYS = (("robot", "urdf"), ("robot", "controller_urdf"))


#: Parsed config files of this process by (resolved path, size, modification time): a sweep, a
#: tune or a loop of ``run_config`` reads the same few files over and over. Each use gets its
#: own copy; an edited file has a new size or time and is parsed again.
_PARSED: dict[tuple, dict] = {}  # (path, size, mtime) -> the parsed mapping
_PARSED_LIMIT = 512


def _read_yaml(path: Path) -> dict:
    if not path.exists():
        raise ConfigError([("", f"config file {path} does not exist")])
    if not path.is_file():
        raise ConfigError([("", f"{path} is a folder, not a YAML config file")])
    try:
        raw_bytes = path.read_bytes()
    except OSError as exc:
        raise ConfigError([("", f"cannot read {path}: {exc.strerror or exc}")]) from None
    data = read_yaml_text(raw_bytes, str(path))
    if data is None:
        data = {}
    if not isinstance(data, dict):
        raise ConfigError(
            [("", f"top level must be a mapping, got {type(data).__name__}")], str(path)
        )
    return data


def _read_config_file(path: Path) -> dict:
    """``path``'s mapping, parsed once per file version, with its paths made absolute on
    every call (what a relative path names can change while the file does not: a URDF put
    beside the config later)."""
    sig = probe("stat", str(path))
    key = None if sig is None else (str(path), *sig)  # None: let _read_yaml report it
    if key is not None and key in _PARSED:
        return _absolutize(_PARSED[key], path.parent)  # _absolutize copies
    data = _read_yaml(path)
    if key is not None:
        if len(_PARSED) >= _PARSED_LIMIT:
            _PARSED.clear()
        _PARSED[key] = _tree_copy(data)
    return _absolutize(data, path.parent)


def _deep_merge(base: dict, over: dict, at: str = "") -> dict:
    """``over`` merged into ``base``. A plug-in section that names another ``kind`` replaces
    the base's section whole (the old kind's keys mean nothing to the new one), unless the new
    kind keeps them (:func:`_kind_keeps_keys`: e.g. a subclass of a built-in controller, its
    Config the built-in's): then the sections merge as any other."""
    out = _tree_copy(base)
    for key, value in over.items():
        old = out.get(key)
        dotted = f"{at}.{key}" if at else str(key)
        if (
            isinstance(value, dict)
            and isinstance(old, dict)
            and "kind" in value
            and "kind" in old
            and value["kind"] != old["kind"]
            and not _kind_keeps_keys(dotted, old, value["kind"])
        ):
            out[key] = _tree_copy(value)
        elif isinstance(value, dict) and isinstance(old, dict):
            out[key] = _deep_merge(out[key], value, dotted)
        else:
            out[key] = _tree_copy(value)
    return out


def _kind_keeps_keys(dotted: str, old: dict, new_kind: Any) -> bool:
    """True when the plug-in section at ``dotted`` changes from ``old``'s kind to
    ``new_kind`` and the new kind's Config accepts the old section's keys: its Config is a
    subclass of the old kind's Config, or its class a subclass of the old kind's class whose
    Config has every old key. False when either kind does not resolve (the check of the kinds
    reports that later, on the merged config) or safe mode refuses it."""
    from ..plugins import REGISTRIES

    registry = REGISTRIES.get(dotted)
    if registry is None or not isinstance(new_kind, str) or not isinstance(old["kind"], str):
        return False
    if ":" in new_kind or ":" in old["kind"]:
        not_kept()  # an import path's class (a file's) may change; a registered kind's does not
    try:
        old_cls = registry.get(old["kind"], f"{dotted}.kind")
        new_cls = registry.get(new_kind, f"{dotted}.kind")
    except ConfigError:
        return False
    old_config, new_config = getattr(old_cls, "Config", None), getattr(new_cls, "Config", None)
    if not (isinstance(old_config, type) and isinstance(new_config, type)):
        return False
    if issubclass(new_config, old_config):
        return True
    fields = getattr(new_config, "model_fields", {})
    return issubclass(new_cls, old_cls) and all(k in fields for k in old if k != "kind")


def _section(raw: dict, dotted: str) -> Any:
    node: Any = raw
    for part in dotted.split("."):
        node = node.get(part) if isinstance(node, dict) else None
    return node


def _absolute_plugin_path(kind: Any, base_dir: Path) -> Any:
    """``./x.py:Class`` → ``/abs/x.py:Class`` (module import paths are left alone)."""
    if isinstance(kind, str) and ":" in kind:
        module, _, attr = kind.rpartition(":")
        if module.endswith(".py") and not Path(module).is_absolute():
            not_kept()
            return f"{(base_dir / module).resolve()}:{attr}"
    return kind


def _urdf_path(value: str, base_dir: Path) -> str:
    """A relative ``robot.urdf``: the file beside the config, else the shipped URDF of that
    name (``puma560_planar.urdf``: what a tune's ``best.yaml`` writes, portable between
    installs), else the path beside the config (which the robot loader then reports missing)."""
    beside = probe("resolve", str(base_dir / value))
    if not probe("exists", beside):
        shipped = probe("shipped urdf", value)
        if shipped is not None:
            return probe("resolve", shipped)
    return beside


def _absolutize(data: dict, base_dir: Path) -> dict:
    """Resolve this file's relative paths against its folder."""
    data = _tree_copy(data)
    for section, key in _PATH_KEYS:
        node = data.get(section)
        if isinstance(node, dict) and isinstance(node.get(key), str):
            if not Path(node[key]).is_absolute():
                node[key] = _urdf_path(node[key], base_dir)
    for dotted in REGISTRIES:
        node = _section(data, dotted)
        if isinstance(node, dict) and "kind" in node:
            node["kind"] = _absolute_plugin_path(node["kind"], base_dir)
    for dotted in LIST_REGISTRIES:
        items = _section(data, dotted)
        for item in items if isinstance(items, list) else []:
            if isinstance(item, dict) and "kind" in item:
                item["kind"] = _absolute_plugin_path(item["kind"], base_dir)
    for dotted, key, _registry in ITEM_REGISTRIES:
        items = _section(data, dotted)
        for item in items if isinstance(items, list) else []:
            node = item.get(key) if isinstance(item, dict) else None
            if isinstance(node, dict) and "kind" in node:
                node["kind"] = _absolute_plugin_path(node["kind"], base_dir)
    return data


def load_raw(path: str | Path) -> dict:
    """The merged mapping of ``path`` and everything it ``extends``, paths made absolute (an
    own copy; merged once while its files and what they name are unchanged, see
    :mod:`.memo`).

    Raises:
        ConfigError: A missing or unreadable file, bad YAML, or an ``extends`` cycle.
    """
    return _tree_copy(merged_config(path))


def _load_raw(path: str | Path, _seen: tuple[Path, ...] = ()) -> dict:
    path = Path(probe("resolve", str(path)))
    if path in _seen:
        chain = " -> ".join(p.name for p in (*_seen, path))
        raise ConfigError([("extends", f"cycle: {chain}")], str(path))
    if len(_seen) > 32:
        raise ConfigError([("extends", "more than 32 levels of extends")], str(path))
    data = _read_config_file(path)
    parents = data.pop("extends", [])
    if isinstance(parents, str):
        parents = [parents]
    if not isinstance(parents, list) or not all(isinstance(p, str) for p in parents):
        raise ConfigError([("extends", "expected a file name or a list of file names")], str(path))
    merged: dict = {}
    for parent in parents:
        parent_path = path.parent / parent
        if not probe("is_file", str(parent_path)) and not parent.startswith("."):
            shipped = probe("shipped config", parent)  # a shipped config by name: paper/_base
            if shipped is not None:
                parent_path = Path(shipped)
        if not probe("is_file", str(parent_path)):
            raise ConfigError(
                [
                    (
                        "extends",
                        f"{parent_path} does not exist (nor a shipped config {parent!r})"
                        + _suggest_shipped(parent),
                    )
                ],
                str(path),
            )
        merged = _deep_merge(merged, _load_raw(parent_path, (*_seen, path)))
    return _deep_merge(merged, data)


def _suggest_shipped(parent: str) -> str:
    """``; did you mean 'extends: paper/_base'?`` for a path whose tail names a shipped config
    (or fragment), else the closest shipped names, else "" (the same matcher as a mistyped
    config name on the command line)."""
    from ..resources import similar_config_names

    close = similar_config_names(parent)
    if close:
        return "; did you mean " + " or ".join(f"'extends: {c}'" for c in close) + "?"
    return ""


def parse_override(item: str) -> tuple[list[str], Any]:
    """``"a.b=VALUE"`` → (["a", "b"], VALUE parsed as YAML; once per item, see
    :func:`.memo.parsed_override`)."""
    return parsed_override(item, _parse_override)


def _parse_override(item: str) -> tuple[list[str], Any]:
    if not isinstance(item, str) or "=" not in item:
        raise ConfigError(
            [("--set", f"{short_repr(item)}: expected KEY=VALUE, e.g. controller.K1=[4000,4000]")]
        )
    key, raw = item.split("=", 1)
    parts = key.strip().split(".")
    if not all(p.strip() for p in parts):
        raise ConfigError([("--set", f"{short_repr(key)} is not a dotted key")])
    try:
        value = read_yaml_text(raw.encode("utf-8", "surrogateescape"), f"--set {key}")
    except ConfigError as exc:
        raise ConfigError(
            [(key, f"value {short_repr(raw)} is not valid YAML: {exc.problems[0][1]}")]
        ) from None
    return [p.strip() for p in parts], value


def _absolute_paths_in(parts: list[str], value: Any, base: Path) -> Any:
    """``value`` set at ``parts`` with its relative paths resolved against ``base``, by the same
    rules as a file's (:func:`_absolutize`): the value is nested under its key, resolved, and
    taken back out. A value without a string (a number, a list of numbers) has no path."""
    if not _has_string(value):
        return value
    nested: Any = value
    for part in reversed(parts):
        nested = {part: nested}
    node: Any = _absolutize(nested, base)
    for part in parts:
        node = node[part]
    return node


def _has_string(node: Any) -> bool:
    if isinstance(node, str):
        return True
    if isinstance(node, dict):
        return any(_has_string(v) for v in node.values())  # paths are values, never keys
    if isinstance(node, list):
        return any(_has_string(v) for v in node)
    return False


def apply_overrides(raw: dict, overrides: list[str], cwd: Path | None = None) -> dict:
    """Apply ``KEY=VALUE`` overrides (VALUE parsed as YAML) to a raw mapping."""
    out = _tree_copy(raw)
    base = cwd or Path.cwd()
    for item in overrides:
        parts, value = parse_override(item)
        node = out
        for i, part in enumerate(parts[:-1]):
            nxt = node.get(part)
            if nxt is None:
                nxt = node[part] = {}
            if not isinstance(nxt, dict):
                where = ".".join(parts[: i + 1])
                raise ConfigError(
                    [(where, f"is a value, not a section; cannot set {'.'.join(parts)}")]
                )
            node = nxt
        value = _absolute_paths_in(parts, value, base)
        node[parts[-1]] = value
    return out


def _check_kinds(raw: dict, source: str | None) -> None:
    """Every plug-in section names a registered kind, or an import path that imports."""
    problems: list[tuple[str, str]] = []
    sections: list[tuple[str, Any, Any]] = [
        (dotted, registry, _section(raw, dotted)) for dotted, registry in REGISTRIES.items()
    ]
    for dotted, registry in LIST_REGISTRIES.items():
        items = _section(raw, dotted)
        for i, item in enumerate(items if isinstance(items, list) else []):
            sections.append((f"{dotted}[{i}]", registry, item))
    for dotted, key, registry in ITEM_REGISTRIES:
        items = _section(raw, dotted)
        for i, item in enumerate(items if isinstance(items, list) else []):
            if isinstance(item, dict):
                sections.append((f"{dotted}[{i}].{key}", registry, item.get(key)))
    for dotted, registry, node in sections:
        if not isinstance(node, dict):
            continue  # missing or not a mapping: the schema says so
        kind = node.get("kind", registry.default_kind)
        if kind is None:
            listed = ", ".join(repr(k) for k in registry.builtin_kinds())
            problems.append((dotted, f"needs a 'kind' key: one of {listed}, or an import path"))
        elif not isinstance(kind, str):
            problems.append((f"{dotted}.kind", f"must be a string, got {short_repr(kind)}"))
        elif ":" in kind:
            try:
                registry.get(kind, f"{dotted}.kind")
            except ConfigError as exc:
                problems.extend(exc.problems)
        elif kind not in registry.kinds():
            problems.append((dotted, registry.unknown_kind_message(kind)))
    if problems:
        raise ConfigError(problems, source)


def validate_config(raw: dict, source: str | None = None) -> ExperimentConfig:
    """Validate a raw mapping; raises :class:`ConfigError` listing every problem."""
    if not isinstance(raw, dict):
        raise ConfigError([("", f"top level must be a mapping, got {type(raw).__name__}")], source)
    _check_kinds(raw, source)
    model = experiment_model()
    try:
        return model.model_validate(raw)
    except ValidationError as exc:
        raise ConfigError(format_errors(exc, model), source) from None


def load_config(path: str | Path, overrides: list[str] | None = None) -> ExperimentConfig:
    """Load, merge ``extends``, apply overrides and validate a YAML experiment.

    ``path`` is a file or a shipped config's name (``paper/iac_1ms``).
    """
    from ..resources import resolve_config

    path = resolve_config(path)
    raw = apply_overrides(merged_config(path), overrides) if overrides else load_raw(path)
    return validate_config(raw, str(path))


def _kind_first(node: Any) -> Any:
    if isinstance(node, dict):
        ordered = {"kind": node["kind"]} if "kind" in node else {}
        ordered.update((k, _kind_first(v)) for k, v in node.items() if k != "kind")
        return ordered
    if isinstance(node, list):
        return [_kind_first(v) for v in node]
    return node


def config_to_yaml(cfg: ExperimentConfig) -> str:
    """The resolved configuration as YAML (what ``config.yaml`` of a run holds)."""
    return yaml.safe_dump(_kind_first(cfg.model_dump(mode="json")), sort_keys=False)
