"""Reading YAML safely: UTF-8 only, ``SafeLoader`` only (no Python objects), YAML 1.2 floats,
and a bound on how far a document may expand through aliases ("billion laughs")."""

from __future__ import annotations

import re
from typing import Any

import yaml

from ..exceptions import ConfigError

__all__ = ["MAX_YAML_VALUES", "YAML12_FLOAT", "read_yaml_text"]

#: Largest number of values a YAML document may expand to (aliases counted each time used).
MAX_YAML_VALUES = 200_000


#: libyaml's parser where PyYAML was built with it (its wheels are): the same safe constructor
#: and resolver as ``yaml.SafeLoader``, about 10× faster on the shipped configs.
_Base = getattr(yaml, "CSafeLoader", yaml.SafeLoader)


class _SafeLoader(_Base):  # type: ignore[valid-type,misc]
    """``safe_load``'s loader, with YAML 1.2's floats: ``1e-9`` is a number, not a string."""


#: YAML 1.2's float syntax (``1e-9`` is a float; YAML 1.1 wants ``1.0e-9``).
YAML12_FLOAT = re.compile(
    r"""^(?:[-+]?(?:[0-9][0-9_]*)\.[0-9_]*(?:[eE][-+]?[0-9]+)?
    |[-+]?(?:[0-9][0-9_]*)(?:[eE][-+]?[0-9]+)
    |\.[0-9_]+(?:[eE][-+]?[0-9]+)?
    |[-+]?\.(?:inf|Inf|INF)
    |\.(?:nan|NaN|NAN))$""",
    re.X,
)
_SafeLoader.add_implicit_resolver("tag:yaml.org,2002:float", YAML12_FLOAT, list("-+0123456789."))


def _expanded_size(node: Any, memo: dict[int, int], depth: int = 0) -> int:
    """Values in ``node`` with shared (aliased) parts counted once per use; memoized by id."""
    if depth > 200:
        raise ConfigError([("", "YAML nests deeper than 200 levels")])
    key = id(node)
    if key in memo:
        return memo[key]
    if isinstance(node, dict):
        size = 1 + sum(_expanded_size(v, memo, depth + 1) for v in node.values()) + len(node)
    elif isinstance(node, list):
        size = 1 + sum(_expanded_size(v, memo, depth + 1) for v in node)
    else:
        size = 1
    memo[key] = size
    return size


def read_yaml_text(data: bytes, source: str) -> Any:
    """Parse YAML bytes safely: UTF-8, ``safe_load``, bounded expansion; errors name ``source``."""
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise ConfigError(
            [("", f"not UTF-8 text (byte 0x{data[exc.start]:02x} at offset {exc.start})")], source
        ) from None
    if "\x00" in text:
        raise ConfigError([("", "contains a NUL byte: not a YAML text file")], source)
    try:
        loaded = yaml.load(text, Loader=_SafeLoader)
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f" at line {mark.line + 1}, column {mark.column + 1}" if mark else ""
        problem = getattr(exc, "problem", None) or str(exc).splitlines()[0]
        raise ConfigError([("", f"YAML syntax error{where}: {problem}")], source) from None
    except RecursionError:
        raise ConfigError([("", "YAML nests too deeply")], source) from None
    if _expanded_size(loaded, {}) > MAX_YAML_VALUES:
        raise ConfigError(
            [
                (
                    "",
                    f"YAML expands through aliases to more than {MAX_YAML_VALUES} values "
                    "(a 'billion laughs' document?); refused",
                )
            ],
            source,
        )
    return loaded
