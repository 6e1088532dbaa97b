"""The shipped studies (sweep files, ``*.yaml``) and the analysis of the reconstruction study.

:mod:`.reconstruction` is imported on demand (it needs the sweep machinery and, for its figure,
matplotlib); nothing here is on the core import path.
"""

__all__: list[str] = []
