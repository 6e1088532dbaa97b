"""The configuration reference, generated from the pydantic schema and the plug-in registries.

The documentation's config page is this module's output (the docs build calls
:func:`config_reference_markdown`), so it cannot drift from the code: every key of every
section with its type, default, unit and constraints, and every registered plug-in kind of
every plug-in section with its keys.
"""

from __future__ import annotations

import re
import typing
from typing import Annotated, Any, NamedTuple, Union

from pydantic import BaseModel
from pydantic.fields import FieldInfo

from .plugins import LIST_REGISTRIES, REGISTRIES, Registry, _type_name

__all__ = [
    "KeyDoc",
    "config_keys",
    "config_reference_markdown",
    "key_block",
    "plugin_kinds_markdown",
    "plugin_sections",
    "registered_kinds",
]

_UNIT = re.compile(r"\s*\[([^\[\]]*)\]\s*$")


class KeyDoc(NamedTuple):
    """One documented key.

    Attributes:
        key: Dotted path of the key, e.g. ``simulation.dt``.
        type: Readable type with its bounds (``float > 0``).
        default: ``required`` or the default's repr.
        unit: SI unit from the description's trailing ``[...]`` ("" where none is given).
        description: The description without its unit.
    """

    key: str
    type: str
    default: str
    unit: str
    description: str


def _split_unit(description: str) -> tuple[str, str]:
    match = _UNIT.search(description)
    if match is None or description.count("[") > 1:  # several units: they stay in the text
        return description.strip(), ""
    return description[: match.start()].strip(), match.group(1).strip()


def _models_in(annotation: Any) -> list[type[BaseModel]]:
    """The pydantic models an annotation holds (``Model``, ``Model | None``, ``list[Model]``)."""
    origin, args = typing.get_origin(annotation), typing.get_args(annotation)
    if isinstance(annotation, type) and issubclass(annotation, BaseModel):
        return [annotation]
    if origin is Annotated:
        return _models_in(args[0])
    if origin in (list, Union) or type(annotation).__name__ == "UnionType":
        return [m for a in args for m in _models_in(a)]
    return []


def _field_type(f: FieldInfo) -> str:
    annotation: Any = f.annotation
    if f.metadata:
        annotation = Annotated[(annotation, *f.metadata)]
    models = _models_in(f.annotation)
    if models:
        name = _type_name(annotation)
        return name.replace(models[0].__name__, "mapping")
    return _type_name(annotation)


def _default(f: FieldInfo) -> str:
    if f.is_required():
        return "required"
    return repr(f.get_default(call_default_factory=True))


def _walk(model: type[BaseModel], prefix: str, out: list[KeyDoc]) -> None:
    for name, f in model.model_fields.items():
        dotted = f"{prefix}{name}"
        description, unit = _split_unit(f.description or "")
        if dotted in REGISTRIES or dotted in LIST_REGISTRIES:
            listed = dotted in LIST_REGISTRIES
            registry = (LIST_REGISTRIES if listed else REGISTRIES)[dotted]
            kinds = ", ".join(registry.builtin_kinds())
            shape = f"list of {registry.concept}s" if listed else registry.concept
            if listed:
                default = "[]"
            elif registry.default_kind is not None:
                default = f"kind {registry.default_kind}"
            else:
                default = _default(f)
            out.append(KeyDoc(dotted, f"{shape} (kind: {kinds})", default, unit, description))
            continue
        out.append(KeyDoc(dotted, _field_type(f), _default(f), unit, description))
        for sub in dict.fromkeys(_models_in(f.annotation)):
            _walk(sub, f"{dotted}.", out)


def config_keys() -> list[KeyDoc]:
    """Every key of an experiment config outside the plug-in sections, in schema order."""
    from .config.schema import ExperimentConfig

    out: list[KeyDoc] = []
    _walk(ExperimentConfig, "", out)
    return out


def plugin_sections() -> list[tuple[str, Registry]]:
    """(dotted section, registry) of every plug-in section; list sections end in ``[]``."""
    return [*REGISTRIES.items(), *((f"{k}[]", r) for k, r in LIST_REGISTRIES.items())]


def _inline(text: str) -> str:
    """Text on one line, safe in a Markdown paragraph (``|`` and ``*`` kept literal)."""
    return " ".join(str(text).split()).replace("|", "\\|").replace("*", "\\*")


def _code(text: str) -> str:
    """An inline literal (backtick fences long enough for backticks inside)."""
    text = " ".join(str(text).split())
    if not text:
        return "—"
    fence = "``" if "`" in text else "`"
    return f"{fence}{text}{fence}" if fence == "`" else f"{fence} {text} {fence}"


def key_block(key: str, type_: str, default: str, unit: str, description: str) -> list[str]:
    """One key as a MyST definition-list item: the key, then a line with its type, default and
    unit, then its meaning (each key a block of its own, so nothing is cut off in a column)."""
    facts = f"type {_code(type_)} · default {_code(default)}" + (
        f" · unit {_inline(unit)}" if unit else ""
    )
    lines = [f"`{key}`", f": {facts}"]
    if description:
        lines += ["", f"  {_inline(description)}"]
    return [*lines, ""]


def _keys_container(blocks: list[str]) -> list[str]:
    """Key blocks inside a ``config-keys`` container (the docs' stylesheet lays them out)."""
    return ["::::{container} config-keys", "", *blocks, "::::", ""]


def registered_kinds(registry: Registry) -> list[dict]:
    """:meth:`Registry.describe` of the registered kinds only (entry points and names given
    by ``register``): a kind named by a file or import path that some code happened to load in
    this process (a gallery example's ``./custom_controller.py:TaskPD``) is not a kind of the
    package, and its name is a machine path."""
    return [item for item in registry.describe() if ":" not in item["kind"]]


def plugin_kinds_markdown(section: str, level: int = 4) -> str:
    """Markdown for each registered kind of one plug-in section: a heading per kind (at
    ``level``), its summary and origin, and one block per key (type, default, unit, meaning).

    Args:
        section: A dotted plug-in section, e.g. ``controller`` (``environment.sensor_faults[]``
            for a list section).
        level: Heading level of each kind.
    """
    registry = dict(plugin_sections())[section]
    hashes = "#" * level
    lines: list[str] = []
    for item in registered_kinds(registry):
        lines += [
            f"{hashes} `{section.removesuffix('[]')}` kind `{item['kind']}`",
            "",
            f"{item['summary'] or '(no summary)'} — from `{item['origin']}`.",
            "",
        ]
        if not item["keys"]:
            lines += ["No keys besides `kind`.", ""]
            continue
        blocks: list[str] = []
        for key in item["keys"]:
            description, unit = _split_unit(key["description"])
            blocks += key_block(key["key"], key["type"], key["default"], unit, description)
        lines += _keys_container(blocks)
    return "\n".join(lines).rstrip() + "\n"


def config_reference_markdown() -> str:
    """The whole reference as Markdown (MyST): the sections' keys, then each plug-in kind's."""
    lines = [
        "# Configuration reference",
        "",
        "Generated from the pydantic schema (`impedance_lab.config.schema`) and the plug-in",
        "registries (`impedance_lab.plugins`) at every docs build; `impedance-lab list` prints",
        "the plug-in part in the terminal. Unknown keys are errors; types are strict (`dt: true`",
        "is refused). Units are SI; `[m | rad]` means metres on translational task axes and",
        "radians on rotational ones.",
        "",
        "## Experiment keys",
        "",
    ]
    blocks: list[str] = []
    for k in config_keys():
        blocks += key_block(k.key, k.type, k.default, k.unit, k.description)
    lines += _keys_container(blocks)
    lines += ["", "## Plug-in sections", ""]
    for dotted, registry in plugin_sections():
        listed = dotted.endswith("[]")
        lines += [
            f"### `{dotted}`: {registry.concept}s",
            "",
            (
                "A list; each item is one of these kinds, applied in order."
                if listed
                else "One of these kinds, chosen by `kind:`"
                + (f" (default `{registry.default_kind}`)." if registry.default_kind else ".")
            )
            + f" Entry-point group `{registry.group}`.",
            "",
        ]
        lines += plugin_kinds_markdown(dotted, level=4).splitlines() + [""]
    return "\n".join(lines).rstrip() + "\n"
