"""A live view of a simulation while it runs (the simulator's observer)."""

from __future__ import annotations

import time
from pathlib import Path

import numpy as np

from ..config import build_plant, load_config
from ..environment import ContactLaw
from ..robot.model import RobotModel
from .replay import _left, _wait_for_browser, check_playback
from .scene import MeshcatScene

__all__ = ["LiveViewer"]


class LiveViewer:
    """Shows a simulation while it runs, throttled to ``speed`` × real time.

    Use :meth:`observe` as the simulator's observer; :meth:`close` ends the server.
    """

    def __init__(
        self,
        robot: RobotModel,
        wall: ContactLaw | None,
        speed: float = 1.0,
        fps: float = 30.0,
        host: str = "127.0.0.1",
    ):
        check_playback(fps=fps, speed=speed)
        self.scene = MeshcatScene(robot, wall, host=host)
        self.speed = float(speed)
        self.period = 1.0 / fps
        self._next = 0.0
        self._start: float | None = None
        self._path: list[np.ndarray] = []

    @classmethod
    def for_config(
        cls, config: str | Path, overrides: list[str] | None = None, **kwargs
    ) -> LiveViewer:
        """A viewer for the robot and wall of a YAML experiment."""
        cfg = load_config(config, overrides)
        name = cfg.name
        setup = build_plant(cfg, str(config))
        robot = setup.plant_robot
        viewer = cls(robot, setup.wall, **kwargs)
        reach = float(np.sum([np.linalg.norm(p.translation) for p in robot.model.jointPlacements]))
        tool = robot.tool_pose(setup.q0).position_tool_in_world
        viewer.scene.set_camera(0.5 * tool, max(reach, 0.5))
        viewer.scene.set_caption(name, live=True)
        if setup.q0 is not None:
            viewer.scene.show(setup.q0, t=0.0)
        return viewer

    @property
    def url(self) -> str:
        """Address of the viewer page."""
        return self.scene.url

    def observe(self, t: float, q: np.ndarray, force: float) -> None:
        """Simulator observer: redraw at most every frame period of run time."""
        if t + 1e-12 < self._next:
            return
        now = time.perf_counter()
        if self._start is None:
            self._start = now - t / self.speed
        self.scene.show(q, force, t=t)
        self._path.append(self.scene.robot.tool_pose(q).position_tool_in_world)
        if len(self._path) > 1 and len(self._path) % 10 == 0:
            self.scene.draw_paths(np.array(self._path))
        self._next = t + self.period
        delay = self._start + t / self.speed - time.perf_counter()
        if delay > 0:
            time.sleep(delay)

    def wait_for_browser(self, deadline: float | None = None) -> bool:
        """Block until a browser page opened :attr:`url` (True) or ``deadline`` (a
        ``time.monotonic()`` value) passed (False)."""
        return _wait_for_browser(self.scene, deadline)

    def hold(self, deadline: float | None = None) -> None:
        """Keep serving the last pose until Ctrl-C or ``deadline`` (``time.monotonic()``);
        Ctrl-C here is the normal way to stop watching and returns quietly."""
        try:
            while True:
                left = _left(deadline)
                if left is not None and left <= 0:
                    return
                time.sleep(0.25 if left is None else min(0.25, left))
        except KeyboardInterrupt:
            return

    def close(self) -> None:
        """End the meshcat server."""
        self.scene.close()
