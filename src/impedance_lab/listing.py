"""``impedance-lab list``: every registered plug-in with its keys, defaults and units."""

from __future__ import annotations

from .plugins import LIST_REGISTRIES, REGISTRIES

__all__ = ["format_listing"]


def format_listing(section: str | None = None) -> str:
    """Plain text: per config section, each kind with its origin, summary and keys.

    Args:
        section: Only this dotted section (``controller``, ``task.position``, ...).
    """
    lines: list[str] = []
    sections: dict[str, tuple] = {}
    for dotted, registry in [*REGISTRIES.items(), *LIST_REGISTRIES.items()]:
        names, _ = sections.get(registry.group, ([], registry))
        names.append(dotted + ("[]" if dotted in LIST_REGISTRIES else ""))
        sections[registry.group] = (names, registry)
    for names, registry in sections.values():
        if section is not None and section not in [n.rstrip("[]") for n in names]:
            continue
        default = f"; default kind {registry.default_kind}" if registry.default_kind else ""
        lines.append(
            f"{', '.join(names)}: {registry.concept}s (entry points {registry.group}{default})"
        )
        for item in registry.describe():
            lines.append(f"  {item['kind']}: {item['summary']}")
            lines.append(f"      from {item['origin']}")
            width = max([len(k["key"]) for k in item["keys"]] + [3])
            for k in item["keys"]:
                lines.append(
                    f"      {k['key']:<{width}}  {k['description']}  "
                    f"({k['type']}, default {k['default']})"
                )
            if not item["keys"]:
                lines.append("      (no keys)")
        lines.append("")
    return "\n".join(lines).rstrip() + "\n"
