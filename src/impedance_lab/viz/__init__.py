"""3-D views of runs in meshcat: replay, live view, self-contained HTML export.

Needs the ``viz`` extra (``pip install 'impedance_lab[viz]'``); nothing here is imported by the
core package, and meshcat itself is imported only when a scene is created.
"""

from .live import LiveViewer
from .replay import RunData, export_html, load_run, replay
from .scene import MeshcatScene, SceneStyle

__all__ = [
    "LiveViewer",
    "MeshcatScene",
    "RunData",
    "SceneStyle",
    "export_html",
    "load_run",
    "replay",
]
