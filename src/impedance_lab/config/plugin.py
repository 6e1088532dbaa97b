"""Building one plug-in section of a config by its own ``from_config``."""

from __future__ import annotations

from typing import Any

from ..plugin_guard import build_plugin
from ..plugins import REGISTRIES, BuildContext

__all__ = ["plugin"]


def plugin(ctx: BuildContext, section: str, config: Any) -> Any:
    """Build the plug-in configured at ``section`` by its own ``from_config`` (a user's
    plug-in inside the guard of :mod:`impedance_lab.plugin_guard`)."""
    return build_plugin(REGISTRIES[section], config, section, ctx.at(section))
