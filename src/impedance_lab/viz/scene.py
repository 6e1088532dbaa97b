"""A meshcat scene of one experiment: robot (URDF visuals), wall, paths and force arrow.

The robot is drawn by Pinocchio's ``MeshcatVisualizer`` from the URDF's visual geometry
(primitives and meshes, ``package://`` URIs resolved). Everything sits under one root node
rotated so that gravity points down the screen (meshcat's −z).

meshcat 0.3.2's own server listens on every network interface; :class:`MeshcatScene` instead
starts meshcat's server class through :mod:`impedance_lab.viz.server`, bound to ``host``
(127.0.0.1 unless the user asks otherwise), and ends that process by its id in
:meth:`MeshcatScene.close` (also on garbage collection and at interpreter exit), so no server
outlives its command.
"""

from __future__ import annotations

import atexit
import contextlib
import io
import os
import signal
import subprocess
import sys
import tempfile
import threading
import time
from dataclasses import dataclass
from typing import Any

import numpy as np
import pinocchio as pin

from ..environment import Wall
from ..exceptions import ViewerError, VizUnavailable
from ..robot.model import RobotModel

__all__ = ["MeshcatScene", "SceneStyle"]

ROOT = "impedance_lab"


def _import_meshcat():
    try:
        import meshcat
        import meshcat.geometry as g
        import meshcat.transformations as tf
        from pinocchio.visualize import MeshcatVisualizer
    except ImportError as exc:  # pragma: no cover - depends on the environment
        raise VizUnavailable(str(exc)) from None
    return meshcat, g, tf, MeshcatVisualizer


@dataclass(frozen=True)
class SceneStyle:
    """Colours and sizes of the scene.

    Attributes:
        wall_rgb: Wall colour (0xRRGGBB); drawn translucent.
        wall_opacity: 0 … 1.
        wall_size: Edge of the square slab [m].
        wall_thickness: Slab thickness [m].
        force_rgb: Force arrow colour.
        force_scale: Arrow length per newton [m/N].
        force_radius: Arrow shaft radius [m].
        path_rgb: Colour of the tool's actual path.
        desired_rgb: Colour of the desired path.
    """

    wall_rgb: int = 0x2E8B57
    wall_opacity: float = 0.35
    wall_size: float = 1.4
    wall_thickness: float = 0.03
    force_rgb: int = 0xE0119D
    force_scale: float = 0.008
    force_radius: float = 0.012
    path_rgb: int = 0x1F77B4
    desired_rgb: int = 0xFFA500


def start_server(host: str = "127.0.0.1", timeout: float = 20.0):
    """Start a meshcat server bound to ``host``; returns (process, zmq_url, web_url).

    Raises:
        ViewerError: The server did not start (its own message is included).
    """
    log = tempfile.TemporaryFile()
    proc = subprocess.Popen(
        [sys.executable, "-u", "-m", "impedance_lab.viz.server", "--host", host],
        stdout=subprocess.PIPE,
        stderr=log,
        stdin=subprocess.DEVNULL,
        start_new_session=True,
    )
    assert proc.stdout is not None
    urls: dict[str, str] = {}
    deadline = time.monotonic() + timeout
    while len(urls) < 2:
        line = proc.stdout.readline().decode("utf-8", "replace").strip()
        if "=" in line:
            key, _, value = line.partition("=")
            urls[key] = value
        if (not line and proc.poll() is not None) or time.monotonic() > deadline:
            with contextlib.suppress(ProcessLookupError):
                proc.kill()
            proc.wait()
            log.seek(0)
            detail = log.read().decode("utf-8", "replace").strip().splitlines()
            raise ViewerError(
                f"the meshcat server on {host} did not start"
                + (f": {detail[-1]}" if detail else "")
            )
    log.close()
    return proc, urls["zmq_url"], urls["web_url"]


def _rotation_taking(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """A rotation matrix R with R a = b for unit vectors a, b."""
    a = a / np.linalg.norm(a)
    b = b / np.linalg.norm(b)
    v = np.cross(a, b)
    c = float(a @ b)
    if np.linalg.norm(v) < 1e-12:
        if c > 0:
            return np.eye(3)
        # 180°: any axis orthogonal to a.
        axis = np.cross(a, [1.0, 0.0, 0.0])
        if np.linalg.norm(axis) < 1e-6:
            axis = np.cross(a, [0.0, 1.0, 0.0])
        return pin.exp3(np.pi * axis / np.linalg.norm(axis))
    return pin.exp3(v / np.linalg.norm(v) * np.arctan2(np.linalg.norm(v), c))


def _homogeneous(R: np.ndarray, p: np.ndarray) -> np.ndarray:
    T = np.eye(4)
    T[:3, :3] = R
    T[:3, 3] = p
    return T


class MeshcatScene:
    """Draws one robot and its wall in a meshcat server started on loopback.

    Args:
        robot: Robot to draw (its URDF text and package folders are used for the visuals).
        wall: The wall, or None.
        style: Colours and sizes.
        host: Address the viewer's web server binds (default loopback only).
    """

    def __init__(
        self,
        robot: RobotModel,
        wall: Wall | None,
        style: SceneStyle | None = None,
        host: str = "127.0.0.1",
    ):
        meshcat, g, tf, MeshcatVisualizer = _import_meshcat()
        self._g, self._tf = g, tf
        self.robot = robot
        self.wall = wall
        self.style = style or SceneStyle()
        self._server_proc: subprocess.Popen | None = None
        proc, zmq_url, _ = start_server(host)
        self._server_proc = proc
        self.clients = 0  # browser pages connected now
        self.ever_connected = threading.Event()
        threading.Thread(target=self._read_clients, args=(proc,), daemon=True).start()
        atexit.register(self.close)
        try:
            with contextlib.redirect_stdout(io.StringIO()):  # meshcat prints the URL itself
                self.vis = meshcat.Visualizer(zmq_url=zmq_url)
            self._build(robot, MeshcatVisualizer)
        except BaseException:
            self.close()
            raise

    def _read_clients(self, proc: subprocess.Popen) -> None:
        """Follow the server's ``clients=N`` lines (a daemon thread; ends with the server)."""
        stream = proc.stdout
        if stream is None:
            return
        with contextlib.suppress(ValueError, OSError):
            for raw in iter(stream.readline, b""):
                key, _, value = raw.decode("utf-8", "replace").strip().partition("=")
                if key == "clients" and value.isdigit():
                    self.clients = int(value)
                    if self.clients:
                        self.ever_connected.set()

    def wait_for_client(self, timeout: float | None = None) -> bool:
        """Block until a browser page has connected (True), or ``timeout`` seconds passed."""
        return self.ever_connected.wait(timeout)

    def _build(self, robot: RobotModel, MeshcatVisualizer) -> None:
        self.root = self.vis[ROOT]
        # Gravity down the screen: map −ĝ to meshcat's +z.
        g_dir = robot.gravity if np.linalg.norm(robot.gravity) > 0 else np.array([0, 0, -1.0])
        self.R_view = _rotation_taking(-g_dir, np.array([0.0, 0.0, 1.0]))
        self.root.set_transform(_homogeneous(self.R_view, np.zeros(3)))

        model = robot.model
        if robot.urdf_xml is None:
            raise VizUnavailable("the robot was not built from URDF, nothing to draw")
        try:
            self.visual_model = pin.buildGeomFromUrdfString(
                model, robot.urdf_xml, pin.GeometryType.VISUAL, package_dirs=robot.package_dirs
            )
            self.viz = MeshcatVisualizer(model, pin.GeometryModel(), self.visual_model)
            self.viz.initViewer(viewer=self.root)
            self.viz.loadViewerModel(rootNodeName="robot")
        except Exception as exc:  # an unreadable or corrupt mesh file
            lines = [ln.strip() for ln in str(exc).strip().splitlines() if ln.strip()]
            said = [ln[len("message:") :].strip() for ln in lines if ln.startswith("message:")]
            text = said[0] if said else (lines[0] if lines else type(exc).__name__)
            raise ViewerError(f"cannot draw {robot.source}: {text}") from None
        self._data = model.createData()
        self._visual_data = pin.GeometryData(self.visual_model)
        self._draw_wall()
        self._draw_force_arrow()

    # ------------------------------------------------------------------ static parts
    def _draw_wall(self, centre: np.ndarray | None = None, size: float | None = None) -> None:
        """The wall as a translucent slab whose surface lies on the wall plane.

        Args:
            centre: A point near which to centre the slab (projected onto the plane) [m];
                default the wall's own point.
            size: Edge of the square slab [m]; default the style's.
        """
        if self.wall is None:
            return
        g, s = self._g, self.style
        size = s.wall_size if size is None else size
        if getattr(self.wall, "turning", False):
            self._draw_curved(size, centre)
            return
        n = self.wall.normal
        on_plane = (
            self.wall.point
            if centre is None
            else centre - n * float(n @ (centre - self.wall.point))
        )
        R = _rotation_taking(np.array([1.0, 0.0, 0.0]), n)  # box x along the normal
        self.root["wall"].set_object(
            g.Box([s.wall_thickness, size, size]),
            g.MeshLambertMaterial(color=s.wall_rgb, opacity=s.wall_opacity, transparent=True),
        )
        self.root["wall"].set_transform(_homogeneous(R, on_plane - n * (s.wall_thickness / 2)))

    def _draw_curved(self, size: float, centre: np.ndarray | None) -> None:
        """A sphere or a cylinder (``size`` [m] long, centred at ``centre``'s foot on the
        axis) as a translucent solid."""
        g, s = self._g, self.style
        material = g.MeshLambertMaterial(color=s.wall_rgb, opacity=s.wall_opacity, transparent=True)
        wall: Any = self.wall
        if hasattr(wall, "center"):  # a sphere
            self.root["wall"].set_object(g.Sphere(wall.radius), material)
            self.root["wall"].set_transform(_homogeneous(np.eye(3), wall.center))
            return
        u = wall.axis
        foot = wall.axis_point
        if centre is not None:
            foot = foot + u * float(u @ (np.asarray(centre, float) - foot))
        R = _rotation_taking(np.array([0.0, 1.0, 0.0]), u)  # meshcat cylinders are along y
        self.root["wall"].set_object(g.Cylinder(size, wall.radius), material)
        self.root["wall"].set_transform(_homogeneous(R, foot))

    def _normal(self, point: np.ndarray) -> np.ndarray:
        """The wall's normal, or a curved surface's at the point nearest ``point`` [m]."""
        wall: Any = self.wall
        if getattr(wall, "turning", False):
            return np.asarray(wall.normal_at(point), float)
        return np.asarray(wall.normal, float)

    def fit_wall_to(self, points: np.ndarray) -> None:
        """Centre and size the wall slab on the tool's path (world points [m], (N, 3)), so that
        it shows where the contact happens without cutting through the robot."""
        points = np.asarray(points, float)
        centre = 0.5 * (points.min(axis=0) + points.max(axis=0))
        extent = float(np.max(points.max(axis=0) - points.min(axis=0)))
        self._draw_wall(centre, max(0.5, 2.0 * extent))

    def _draw_force_arrow(self) -> None:
        g, s = self._g, self.style
        material = g.MeshLambertMaterial(color=s.force_rgb)
        arrow = self.root["force"]
        # Along the node's +y (meshcat cylinders are along y): a unit shaft scaled to the
        # force's length, and a cone head moved to its tip.
        self._head_length = 5.0 * s.force_radius
        arrow["shaft"].set_object(g.Cylinder(1.0, s.force_radius), material)
        arrow["head"].set_object(
            g.Cylinder(self._head_length, radiusTop=0.0, radiusBottom=2.5 * s.force_radius),
            material,
        )
        self._place_arrow(self.root, 1e-6)

    def _place_arrow(self, node, length: float) -> None:
        """Shaft from 0 to ``length`` [m] and head beyond it, on a live node or animation frame."""
        mid, tip = [0.0, length / 2, 0.0], [0.0, length + self._head_length / 2, 0.0]
        if hasattr(node["force/shaft"], "set_object"):  # live viewer
            node["force/shaft"].set_transform(
                self._tf.translation_matrix(mid) @ np.diag([1.0, length, 1.0, 1.0])
            )
            node["force/head"].set_transform(self._tf.translation_matrix(tip))
        else:  # animation frame: position and scale tracks
            node["force/shaft"].set_property("position", "vector3", mid)
            node["force/shaft"].set_property("scale", "vector3", [1.0, length, 1.0])
            node["force/head"].set_property("position", "vector3", tip)

    def draw_paths(self, tool_path: np.ndarray, desired_path: np.ndarray | None = None) -> None:
        """Lines through the tool's actual and desired positions in the world [m], (N, 3)."""
        g, s = self._g, self.style
        if len(tool_path) > 1:
            self.root["paths/tool"].set_object(
                g.Line(
                    g.PointsGeometry(np.asarray(tool_path, float).T),
                    g.LineBasicMaterial(color=s.path_rgb, linewidth=3),
                )
            )
        if desired_path is not None and len(desired_path) > 1:
            self.root["paths/desired"].set_object(
                g.Line(
                    g.PointsGeometry(np.asarray(desired_path, float).T),
                    g.LineBasicMaterial(color=s.desired_rgb, linewidth=2),
                )
            )

    def arm_points(self, qs: np.ndarray) -> np.ndarray:
        """World positions [m] of every joint and of the tool at each configuration of ``qs``
        (joint angles θ or configurations, one per row): what the camera must keep in view."""
        model, data = self.robot.model, self._data
        points = []
        for q in np.atleast_2d(np.asarray(qs, float)):
            q = self._configuration(q)
            pin.forwardKinematics(model, data, q)
            points += [data.oMi[i].translation.copy() for i in range(1, model.njoints)]
            points.append(self.robot.tool_pose(q).position_tool_in_world)
        return np.array(points)

    def frame_arm(self, qs: np.ndarray) -> None:
        """Point the default camera so the whole arm, at every configuration of ``qs``, fills
        most of the view (the wall behind it only where the arm is)."""
        points = self.arm_points(qs)
        low, high = points.min(axis=0), points.max(axis=0)
        self.set_camera(0.5 * (low + high), float(np.linalg.norm(high - low)), fit=True)

    def set_camera(self, target: np.ndarray, extent: float, fit: bool = False) -> None:
        """Point the default camera at ``target`` (world [m]) from a distance set by ``extent``.

        A planar arm (all joint axes parallel) is seen along its joint axis; others diagonally.
        With ``fit``, ``extent`` [m] is the diameter of what must fit in meshcat's 75° field of
        view (with a margin); else a rough size of the scene.
        """
        target_view = self.R_view @ np.asarray(target, float)
        J = self.robot.jacobian_world_aligned(pin.neutral(self.robot.model))[3:]
        axes = [c / np.linalg.norm(c) for c in J.T if np.linalg.norm(c) > 1e-9]
        planar = len(axes) > 0 and all(abs(abs(a @ axes[0]) - 1.0) < 1e-6 for a in axes)
        if planar:
            direction = self.R_view @ axes[0]
            if direction @ np.array([0.0, -1.0, 0.0]) < 0:
                direction = -direction
            # Slightly from above, and from the robot's side of the wall to see its face.
            side = np.zeros(3)
            if self.wall is not None:
                side = self.R_view @ self._normal(self.wall.point)
                side = side - (side @ direction) * direction
            direction = direction + (0.1 if fit else 0.5) * side + np.array([0.0, 0.0, 0.25])
        else:
            direction = np.array([1.0, -1.4, 0.8])
        direction = direction / np.linalg.norm(direction)
        if fit:  # a sphere of diameter extent, seen whole: r / sin(37.5°), plus 15 %
            distance = max(extent, 0.3) * 0.5 / np.sin(np.radians(37.5)) * 1.15
        else:
            distance = max(extent, 0.3) * (1.7 if planar else 2.4)
        offset = direction * distance  # meshcat world frame
        if fit:
            # meshcat 0.3.2's orbit controls always look at the world origin, wherever the
            # camera node is: move the scene so that the target sits there instead, and hide
            # the grid and axes that would then cut through the arm.
            self.root.set_transform(_homogeneous(self.R_view, -target_view))
            self.vis["/Cameras/default"].set_transform(np.eye(4))
            self.vis["/Grid"].set_property("visible", False)
            self.vis["/Axes"].set_property("visible", False)
        else:
            self.vis["/Cameras/default"].set_transform(self._tf.translation_matrix(target_view))
        # The camera's own frame is y-up: (x, y, z)_cam = (x, z, −y)_world.
        self.vis["/Cameras/default/rotated/<object>"].set_property(
            "position", [float(offset[0]), float(offset[2]), float(-offset[1])]
        )

    # ------------------------------------------------------------------ moving parts
    def _force_transform(self, tool: np.ndarray, force: float) -> tuple[np.ndarray, float]:
        """Arrow pose (world, before R_view) and its length [m]: the wall's push on the robot."""
        n = self._normal(tool) if self.wall is not None else np.array([1.0, 0.0, 0.0])
        R = _rotation_taking(np.array([0.0, 1.0, 0.0]), n)
        length = max(abs(force) * self.style.force_scale, 1e-6)
        if force < 0:
            R = R @ np.diag([1.0, -1.0, -1.0])
        return _homogeneous(R, tool), length

    def _configuration(self, q: np.ndarray) -> np.ndarray:
        """Pinocchio's q from joint angles θ (nv, as logged) or from q itself (nq)."""
        q = np.asarray(q, float)
        robot = self.robot
        if not robot.vector_space and q.shape == (robot.nv,):
            return robot.configuration(q)
        return q

    def visual_transforms(self, q: np.ndarray) -> dict[str, np.ndarray]:
        """Homogeneous transform of each robot visual at ``q`` (joint angles θ, nv, or a
        configuration, nq), by viewer node name."""
        model, data = self.robot.model, self._data
        q = self._configuration(q)
        pin.forwardKinematics(model, data, q)
        pin.updateGeometryPlacements(model, data, self.visual_model, self._visual_data)
        out = {}
        for i, obj in enumerate(self.visual_model.geometryObjects):
            T = self._visual_data.oMg[i].homogeneous.copy()
            scale = np.asarray(obj.meshScale, float)
            if not np.allclose(scale, 1.0):
                T[:3, :3] = T[:3, :3] @ np.diag(scale)
            out[self.viz.getViewerNodeName(obj, pin.GeometryType.VISUAL)] = T
        return out

    def show(self, q: np.ndarray, force: float = 0.0, t: float | None = None) -> None:
        """Place the robot at ``q`` [rad] (joint angles θ, nv, or a configuration, nq) and the
        force arrow for ``force`` [N]; ``t`` [s], when given, is the time the caption shows."""
        q = self._configuration(q)
        self.viz.display(q)
        tool = self.robot.tool_pose(q).position_tool_in_world
        T, length = self._force_transform(tool, force)
        self.root["force"].set_transform(T)
        self._place_arrow(self.root, length)
        if t is not None:  # the caption's clock (impedance_lab.viz.hud): its x is the time
            self.vis["/hud/clock"].set_transform(self._tf.translation_matrix([float(t), 0, 0]))

    def legend(self) -> list[list[str]]:
        """The caption's legend: ``[label, "#rrggbb", "line" | "solid"]`` per drawn thing."""
        s = self.style
        items = [
            ["tool path", f"#{s.path_rgb:06x}", "line"],
            ["desired path", f"#{s.desired_rgb:06x}", "line"],
            ["contact force on the tool", f"#{s.force_rgb:06x}", "line"],
        ]
        if self.wall is not None:
            items.insert(2, ["wall" if not getattr(self.wall, "turning", False) else "surface",
                             f"#{s.wall_rgb:06x}", "solid"])  # fmt: skip
        return items

    def set_caption(self, name: str, t0: float = 0.0, t: float | None = None, live: bool = False):
        """The caption over the view (:mod:`impedance_lab.viz.hud`): the run's ``name``, the
        time and the legend.

        Args:
            name: The run's name.
            t0: Time [s] of the run's first sample (an animation's clock starts there).
            t: Time [s] of the still shown before (or without) playing; default ``t0``.
            live: The time follows :meth:`show`'s ``t`` (a live view or a replay).
        """
        info = {
            "name": str(name),
            "t0": float(t0),
            "t": float(t0 if t is None else t),
            "live": bool(live),
            "legend": self.legend(),
        }
        self.vis["/hud"].set_property("userdata", info)
        self.vis["/hud/clock"].set_transform(self._tf.translation_matrix([info["t"], 0, 0]))

    def animate(
        self,
        t: np.ndarray,
        q: np.ndarray,
        force: np.ndarray,
        fps: float = 30.0,
        repetitions: int = 1,
        play: bool = True,
    ):
        """Load a meshcat Animation of the run, sampled at ``fps`` frames per second of run time.

        Args:
            t: Sample times [s], (N,).
            q: Joint angles θ [rad], (N, nv), as logged (interpolated in θ, so a continuous
                joint turns along its circle).
            force: Normal contact force [N], (N,).
            fps: Frames per second.
            repetitions: How many times the browser plays it.
            play: Start playing when the page opens (else it waits for the Play control).

        Returns:
            The number of frames.
        """
        from meshcat.animation import Animation

        anim = Animation(default_framerate=fps)
        frames = max(int(np.floor((t[-1] - t[0]) * fps)) + 1, 1)
        for k in range(frames):
            tk = t[0] + k / fps
            qk = np.array([np.interp(tk, t, q[:, j]) for j in range(q.shape[1])])
            fk = float(np.interp(tk, t, force))
            with anim.at_frame(self.root, k) as frame:
                for node, T in self.visual_transforms(qk).items():
                    frame[node].set_transform(T)
                tool = self.robot.tool_pose(self._configuration(qk)).position_tool_in_world
                T, length = self._force_transform(tool, fk)
                frame["force"].set_transform(T)
                self._place_arrow(frame, length)
        self.root.set_animation(anim, play=play, repetitions=repetitions)
        return frames

    # ------------------------------------------------------------------ output
    @property
    def url(self) -> str:
        """Address of the viewer page (loopback)."""
        return self.vis.url()

    def static_html(self) -> str:
        """meshcat's self-contained HTML of the current scene, animation included, with the
        caption box (:meth:`set_caption`)."""
        from .hud import inject_hud

        return inject_hud(self.vis.static_html())

    def close(self) -> None:
        """End the meshcat server process this scene started (by its process id)."""
        proc = self._server_proc
        self._server_proc = None
        if proc is None:
            return
        with contextlib.suppress(AttributeError, ValueError, TypeError):
            atexit.unregister(self.close)
        if proc.poll() is None:
            with contextlib.suppress(ProcessLookupError):
                os.kill(proc.pid, signal.SIGTERM)
            try:
                proc.wait(timeout=5)
            except subprocess.TimeoutExpired:
                with contextlib.suppress(ProcessLookupError):
                    os.kill(proc.pid, signal.SIGKILL)
                proc.wait(timeout=5)
        with contextlib.suppress(Exception):
            self.vis.window.zmq_socket.close(linger=0)
        if proc.stdout is not None:
            proc.stdout.close()

    @property
    def server_pid(self) -> int | None:
        """Process id of the meshcat server (None once closed)."""
        return self._server_proc.pid if self._server_proc is not None else None

    def __enter__(self) -> MeshcatScene:
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    def __del__(self) -> None:  # pragma: no cover - best effort
        with contextlib.suppress(Exception):
            self.close()
