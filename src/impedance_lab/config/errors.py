"""Dotted-key error messages from pydantic's validation errors.

Every problem becomes ``(dotted_key, message)``: the key as the user writes it in YAML or
``--set`` (``controller.K1[1]``, without pydantic's union tags), and a message saying what was
expected: the valid keys at that place for an unknown key, the registered kinds for an unknown
kind. Bad values are shown as a truncated repr, never whole (a YAML alias bomb stays small).
"""

from __future__ import annotations

import typing
from typing import Any

from pydantic import BaseModel, ValidationError

__all__ = ["format_errors", "short_repr"]


def short_repr(value: Any, limit: int = 80) -> str:
    """``repr(value)`` cut to ``limit`` characters (containers are not expanded past it)."""
    if isinstance(value, (dict, list, tuple)) and len(value) > 20:
        return f"<{type(value).__name__} of {len(value)} items>"
    try:
        text = repr(value)
    except Exception:  # pragma: no cover - exotic objects
        text = f"<{type(value).__name__}>"
    return text if len(text) <= limit else text[: limit - 3] + "..."


def _models_in(annotation: Any) -> list[type[BaseModel]]:
    """Every pydantic model class inside an annotation (through Optional, unions, Annotated)."""
    if isinstance(annotation, type) and issubclass(annotation, BaseModel):
        return [annotation]
    out: list[type[BaseModel]] = []
    for arg in typing.get_args(annotation):
        out.extend(_models_in(arg))
    return out


def _with_kind(members: list[type[BaseModel]], tag: Any) -> list[type[BaseModel]]:
    return [
        m
        for m in members
        if "kind" in m.model_fields and tag in typing.get_args(m.model_fields["kind"].annotation)
    ]


def _walk(model: type[BaseModel], loc: tuple) -> tuple[str, type[BaseModel] | None]:
    """(dotted key, section model reached) of an error location.

    Discriminated unions put the member's tag in the location ('controller', 'dac', ...): the
    tag picks the member with that ``kind`` and is left out of the key, as are the branch
    names of a leaf's union ('float', 'list[float]').
    """
    shown: list[str] = []
    current: type[BaseModel] | None = model
    members: list[type[BaseModel]] = []
    leaf = False
    for part in loc:
        if isinstance(part, int):
            shown.append(f"[{part}]")
            continue
        if members:
            tagged = _with_kind(members, part)
            members = []
            if tagged:
                current = tagged[0]
                continue
        if leaf:
            continue  # a branch name of a leaf's union
        shown.append(str(part))
        field = current.model_fields.get(part) if current is not None else None
        if field is None:
            current, leaf = None, True
            continue
        found = _models_in(field.annotation)
        if not found:
            current, leaf = None, True
            continue
        current = found[0]
        members = [m for m in found if "kind" in m.model_fields]
    return ".".join(shown).replace(".[", "["), current


def format_errors(exc: ValidationError, model: type[BaseModel]) -> list[tuple[str, str]]:
    """One ``(dotted_key, message)`` per problem of ``exc`` (raised validating ``model``)."""
    problems = []
    for err in exc.errors(include_url=False):
        loc = tuple(err["loc"])
        key, _ = _walk(model, loc)
        kind = err["type"]
        if kind == "extra_forbidden":
            _, parent = _walk(model, loc[:-1])
            valid = sorted(parent.model_fields) if parent is not None else []
            msg = "unknown key" + (f"; valid keys here: {', '.join(valid)}" if valid else "")
        elif kind == "missing":
            msg = "missing required key"
        elif kind == "union_tag_invalid":
            ctx = err.get("ctx", {})
            msg = f"unknown kind {short_repr(ctx.get('tag'))}; expected one of {ctx.get('expected_tags')}"
        elif kind == "union_tag_not_found":
            msg = f"needs a 'kind' key, one of {err.get('ctx', {}).get('discriminator')}"
        else:
            msg = err["msg"]
            if msg.startswith("Value error, "):
                msg = msg[len("Value error, ") :]
            value = err.get("input")
            if isinstance(value, dict):
                pass  # a whole section failed a check of its own: the message says which
            elif "input" in err and kind not in ("model_type", "dict_type"):
                msg = f"{msg} (got {short_repr(value)})"
            elif "input" in err:
                msg = f"{msg} (got {type(value).__name__})"
        problems.append((key, msg))
    # A value failing every branch of a union gives one error per branch: merge them.
    merged: dict[str, list[str]] = {}
    for key, msg in problems:
        merged.setdefault(key, [])
        if msg not in merged[key]:
            merged[key].append(msg)
    # A union branch that failed deeper (``alpha0[1]``) says more than the branch that failed
    # at the top (``alpha0``): keep the deeper one.
    keys = list(merged)
    deeper = {k for k in keys if any(o != k and o.startswith((k + "[", k + ".")) for o in keys)}
    return [(key, " or ".join(msgs)) for key, msgs in merged.items() if key not in deeper]
