"""Replays of run folders: in a live meshcat viewer, or as a self-contained HTML file."""

from __future__ import annotations

import csv
import math
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..config import build_plant, validate_config
from ..config.loading import read_yaml_text
from ..environment import ContactLaw
from ..exceptions import ImpedanceLabError, OutputExistsError
from ..outputs import write_text_atomic
from ..robot.model import RobotModel
from .scene import MeshcatScene

__all__ = [
    "RunData",
    "check_exit_after",
    "export_html",
    "load_run",
    "replay",
    "run_folders_in",
]


@dataclass
class RunData:
    """What a viewer needs from a run folder.

    Attributes:
        robot: The simulated robot.
        wall: The contact law (a wall, a surface), or None in free space.
        t: Sample times [s], (N,).
        q: Joint angles θ [rad], (N, nv) (a continuous joint's angle, as in trajectory.csv).
        force: Normal contact force [N], (N,).
        tool_path: Tool origin in the world [m], (N, 3).
        desired_path: Desired tool position in the world [m], (N, 3).
        name: The run's name.
    """

    robot: RobotModel
    wall: ContactLaw | None
    t: np.ndarray
    q: np.ndarray
    force: np.ndarray
    tool_path: np.ndarray
    desired_path: np.ndarray
    name: str


#: Bounds of the playback options (a frame rate of 10⁹ would never finish).
MAX_FPS = 240.0
SPEED_RANGE = (0.01, 100.0)


def check_playback(fps: float | None = None, speed: float | None = None) -> None:
    """Refuse a frame rate outside (0, 240] or a speed outside [0.01, 100] (NaN included).

    Raises:
        ImpedanceLabError: Naming ``--fps`` or ``--speed``.
    """
    if fps is not None and not (math.isfinite(fps) and 0 < fps <= MAX_FPS):
        raise ImpedanceLabError(f"--fps must be a number in (0, {MAX_FPS:g}] frames/s, got {fps}")
    lo, hi = SPEED_RANGE
    if speed is not None and not (math.isfinite(speed) and lo <= speed <= hi):
        raise ImpedanceLabError(
            f"--speed must be a number in [{lo:g}, {hi:g}] × real time, got {speed}"
        )


def _read_csv(path: Path) -> dict[str, np.ndarray]:
    """Columns of a run's trajectory.csv; a damaged file is a one-line error naming it."""

    def damaged(why: str) -> ImpedanceLabError:
        return ImpedanceLabError(f"{path} is damaged: {why} (write the run again)")

    try:
        text = path.read_bytes().decode("utf-8")
    except UnicodeDecodeError:
        raise damaged("not UTF-8 text") from None
    if "\x00" in text:
        raise damaged("binary content")
    try:
        rows = list(csv.reader(text.splitlines()))
    except csv.Error as exc:
        raise damaged(str(exc)) from None
    if not rows:
        raise damaged("empty")
    header, body = rows[0], [r for r in rows[1:] if r]
    if not header or "t" not in header:
        raise damaged("no header with a 't' column")
    if not body:
        raise damaged("a header but no samples")
    for i, row in enumerate(body, start=2):
        if len(row) != len(header):
            raise damaged(f"line {i} has {len(row)} values, the header {len(header)} (truncated?)")
    try:
        data = np.array(body, dtype=float)
    except ValueError:
        raise damaged("a value that is not a number") from None
    if not np.all(np.isfinite(data[:, header.index("t")])):
        raise damaged("non-finite times")
    return {name: data[:, i] for i, name in enumerate(header)}


def run_folders_in(folder: Path) -> list[Path]:
    """The run folders (holding config.yaml and trajectory.csv) directly inside ``folder``."""
    try:
        children = sorted(p for p in folder.iterdir() if p.is_dir())
    except OSError:
        return []
    return [
        p for p in children if (p / "config.yaml").is_file() and (p / "trajectory.csv").is_file()
    ]


def _check_samples(path: Path, t: np.ndarray, columns: dict[str, np.ndarray]) -> None:
    """Times strictly increasing, and every value drawn finite (a run writes no NaN: even a
    diverged run keeps only its good samples), else a one-line error naming the line."""
    if len(t) > 1 and not np.all(np.diff(t) > 0):
        k = int(np.argmax(~(np.diff(t) > 0))) + 1
        raise ImpedanceLabError(
            f"{path} is damaged: time goes backwards or stands still at line {k + 2} "
            f"(t = {t[k]:g} s after {t[k - 1]:g} s)"
        )
    for name, values in columns.items():
        bad = ~np.isfinite(values)
        if bad.any():
            k = int(np.argmax(bad))
            raise ImpedanceLabError(
                f"{path} is damaged: column {name} is {values[k]} at line {k + 2} (t = {t[k]:g} s)"
            )


def load_run(run_dir: str | Path) -> RunData:
    """Read ``config.yaml`` and ``trajectory.csv`` of a run folder.

    Raises:
        ImpedanceLabError: The folder is not a run folder (missing files are named; a folder of
            run folders, such as a reproduction's, lists them) or one of its files is damaged.
    """
    run_dir = Path(run_dir)
    if not run_dir.is_dir():
        raise ImpedanceLabError(f"{run_dir} is not a folder (give a folder written by 'run')")
    missing = [n for n in ("config.yaml", "trajectory.csv") if not (run_dir / n).is_file()]
    inside = run_folders_in(run_dir) if missing else []
    if inside:
        shown = ", ".join(str(p) for p in inside[:20])
        more = f" and {len(inside) - 20} more" if len(inside) > 20 else ""
        raise ImpedanceLabError(
            f"{run_dir} holds {len(inside)} run folders, not a run: view one of {shown}{more}"
        )
    if missing:
        raise ImpedanceLabError(
            f"{run_dir} is not a run folder: missing {', '.join(missing)} "
            "(write one with 'impedance-lab run CONFIG --out DIR')"
        )
    config_path = run_dir / "config.yaml"
    raw = read_yaml_text(config_path.read_bytes(), str(config_path))
    cfg = validate_config(raw, str(config_path))
    setup = build_plant(cfg, str(config_path))  # no controller needed to draw
    robot = setup.plant_robot
    cols = _read_csv(run_dir / "trajectory.csv")
    nq = robot.nv  # the csv holds one angle θ per joint (a continuous joint's too)
    try:
        t = cols["t"]
        q = np.column_stack([cols[f"q{j + 1}"] for j in range(nq)])
        force = cols["f_e"]
    except KeyError as exc:
        raise ImpedanceLabError(f"{run_dir / 'trajectory.csv'} has no column {exc}") from None
    _check_samples(
        run_dir / "trajectory.csv", t, {**{f"q{j + 1}": q[:, j] for j in range(nq)}, "f_e": force}
    )
    tool = np.array([robot.tool_pose(robot.configuration(qk)).position_tool_in_world for qk in q])
    desired = tool.copy()
    for axis_i, axis in enumerate("xyz"):
        key = f"{axis}_d"
        if key in cols:
            desired[:, axis_i] = cols[key][: len(t)]
    return RunData(robot, setup.wall, t, q, force, tool, desired, cfg.name)


def _scene_for(data: RunData, host: str = "127.0.0.1", live: bool = False) -> MeshcatScene:
    scene = MeshcatScene(data.robot, data.wall, host=host)
    scene.draw_paths(data.tool_path, data.desired_path)
    scene.fit_wall_to(data.tool_path)
    # The camera frames the whole arm over the run (every joint, about 50 poses), not the wall.
    scene.frame_arm(data.q[:: max(1, len(data.q) // 50)])
    scene.set_caption(data.name, t0=float(data.t[0]), live=live)
    scene.show(data.q[0], float(data.force[0]), t=float(data.t[0]) if live else None)
    return scene


def export_html(
    run_dir: str | Path,
    html_path: str | Path,
    fps: float = 30.0,
    at: float | None = None,
    autoplay: bool = True,
    host: str = "127.0.0.1",
) -> Path:
    """Write a self-contained HTML animation of a run (meshcat's static HTML, offline).

    Args:
        run_dir: A run folder.
        html_path: The file to write.
        fps: Animation frames per second of run time.
        at: Time [s] of the still the page shows before (or without) playing; default the start.
        autoplay: Play (looping) as soon as the page opens; False waits for the Play control.
        host: Address of the temporary meshcat server used to build the page.

    The meshcat server used to build it is ended before returning.
    """
    html_path = Path(html_path)
    check_playback(fps=fps)
    if html_path.exists():
        raise OutputExistsError(str(html_path), "HTML file")
    data = load_run(run_dir)
    if at is not None and not (math.isfinite(at) and data.t[0] <= at <= data.t[-1]):
        raise ImpedanceLabError(f"--at {at} s is outside the run [{data.t[0]:g}, {data.t[-1]:g}] s")
    with _scene_for(data, host) as scene:
        scene.animate(data.t, data.q, data.force, fps=fps, repetitions=1000, play=autoplay)
        if at is not None:
            q_at = np.array([np.interp(at, data.t, data.q[:, j]) for j in range(data.q.shape[1])])
            scene.show(q_at, float(np.interp(at, data.t, data.force)))
            scene.set_caption(data.name, t0=float(data.t[0]), t=at)
        html = scene.static_html()
    html_path.parent.mkdir(parents=True, exist_ok=True)
    write_text_atomic(html_path, html)
    return html_path


def check_exit_after(exit_after: float | None) -> None:
    """Refuse an ``--exit-after`` that is not a finite number of seconds ≥ 0.

    Raises:
        ImpedanceLabError: Naming ``--exit-after``.
    """
    if exit_after is not None and not (math.isfinite(exit_after) and exit_after >= 0):
        raise ImpedanceLabError(
            f"--exit-after must be a finite number of seconds >= 0, got {exit_after}"
        )


def _left(deadline: float | None) -> float | None:
    return None if deadline is None else max(0.0, deadline - time.monotonic())


def _wait_for_browser(scene: MeshcatScene, deadline: float | None) -> bool:
    """Wait (Ctrl-C-able, in short slices) until a page connected; False at the deadline."""
    while True:
        left = _left(deadline)
        if scene.wait_for_client(0.25 if left is None else min(0.25, left)):
            return True
        if left is not None and left <= 0:
            return False


def replay(
    run_dir: str | Path,
    speed: float = 1.0,
    loop: bool = False,
    fps: float = 30.0,
    announce: Callable[[str], None] = print,
    host: str = "127.0.0.1",
    exit_after: float | None = None,
) -> None:
    """Play a run in a meshcat server bound to ``host`` (loopback by default) at ``speed`` ×
    real time, and keep serving while someone can watch.

    Without ``loop`` it waits for a browser page to open the printed URL, plays the run once
    and returns; with ``loop`` it replays until Ctrl-C. Works without a display. Ends the
    server on return or Ctrl-C.

    Args:
        run_dir: A run folder.
        speed: Playback speed, 0.01 to 100 [-].
        loop: Replay until interrupted.
        fps: Frames per second of run time, up to 240 [1/s].
        announce: Where the URL and what happens next are printed.
        host: Address the viewer binds.
        exit_after: End after this many seconds [s] whatever happened (for tests and scripts);
            None waits as described above.
    """
    check_playback(fps=fps, speed=speed)
    check_exit_after(exit_after)
    data = load_run(run_dir)
    deadline = None if exit_after is None else time.monotonic() + exit_after
    with _scene_for(data, host, live=True) as scene:
        plan = (
            "replaying until Ctrl-C"
            if loop
            else "the replay starts when a browser opens it and ends after playing once; "
            "Ctrl-C stops"
        )
        if exit_after is not None:
            plan += f"; ends after {exit_after:g} s at most"
        announce(
            f"meshcat: {scene.url}  ({data.name}, {data.t[-1]:.2f} s at {speed:g}x) "
            f"- open it in a browser: {plan}"
        )
        if not loop and not _wait_for_browser(scene, deadline):
            announce(f"no browser opened {scene.url} within {exit_after:g} s: done")
            return
        while _play_once(scene, data, speed, fps, deadline):
            if not loop:
                announce("replayed once: done")
                return
        announce(f"--exit-after {exit_after:g} s reached: done")


def _play_once(
    scene: MeshcatScene, data: RunData, speed: float, fps: float, deadline: float | None
) -> bool:
    """Show the run once at ``speed`` × real time, ``fps`` frames per second of run time;
    False when ``deadline`` (a ``time.monotonic()`` value) came first."""
    start = time.perf_counter()
    frame_times = np.arange(data.t[0], data.t[-1] + 1e-12, 1.0 / fps)
    for tk in frame_times:
        qk = np.array([np.interp(tk, data.t, data.q[:, j]) for j in range(data.q.shape[1])])
        scene.show(qk, float(np.interp(tk, data.t, data.force)), t=float(tk))
        delay = start + (tk - data.t[0]) / speed - time.perf_counter()
        left = _left(deadline)
        if left is not None and left <= max(delay, 0.0):
            if left > 0:
                time.sleep(left)
            return False
        if delay > 0:
            time.sleep(delay)
    return True
