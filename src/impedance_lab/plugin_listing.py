"""The listing of a registry's plug-ins (``impedance-lab list``, the reference pages): each
kind's origin, summary and keys with their readable types, defaults and descriptions."""

from __future__ import annotations

from typing import Annotated, Any, Literal, Union

__all__ = ["describe", "summary", "type_name"]


def describe(registry: Any) -> list[dict]:
    """For listings, one entry per kind of ``registry`` (a :class:`~impedance_lab.plugins.Registry`):
    kind, origin, summary and each key's type, default and description."""
    out = []
    for kind in registry.kinds():
        cls = registry._get(kind)
        keys = []
        for name, f in cls.Config.model_fields.items():
            constraints = [m for m in f.metadata]
            annotation = Annotated[(f.annotation, *constraints)] if constraints else f.annotation
            default = (
                "required" if f.is_required() else repr(f.get_default(call_default_factory=True))
            )
            keys.append(
                {
                    "key": name,
                    "type": type_name(annotation),
                    "default": default,
                    "description": f.description or "",
                }
            )
        out.append(
            {
                "kind": kind,
                "origin": registry._origin.get(kind, ""),
                "summary": summary(cls.__doc__),
                "keys": keys,
            }
        )
    return out


def summary(doc: str | None) -> str:
    """A docstring's first paragraph on one line (its whole first sentence, never cut)."""
    paragraph = (doc or "").strip().split("\n\n", 1)[0]
    text = " ".join(paragraph.split())
    return text[:-1] if text.endswith("::") else text  # a reST literal-block marker


def type_name(annotation: Any) -> str:
    """A readable type: ``float > 0 | list[float > 0]``, ``'paper' | 'base'``."""
    import typing

    origin, args = typing.get_origin(annotation), typing.get_args(annotation)
    if annotation is type(None):
        return "None"
    if origin is Annotated:
        inner = type_name(args[0])
        bounds = []
        for meta in args[1:]:
            for attr, sign in (("gt", ">"), ("ge", ">="), ("lt", "<"), ("le", "<=")):
                value = getattr(meta, attr, None)
                if value is not None:
                    bounds.append(f"{sign} {value:g}")
            for item in getattr(meta, "metadata", []):
                for attr, sign in (("gt", ">"), ("ge", ">="), ("lt", "<"), ("le", "<=")):
                    value = getattr(item, attr, None)
                    if value is not None:
                        bounds.append(f"{sign} {value:g}")
        return f"{inner} {' '.join(bounds)}".strip()
    if origin is Literal:
        return " | ".join(repr(a) for a in args)
    if origin is Union or type(annotation).__name__ == "UnionType":
        return " | ".join(type_name(a) for a in args)
    if origin is list:
        return f"list[{type_name(args[0])}]" if args else "list"
    return getattr(annotation, "__name__", str(annotation))
