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

import contextlib
import io

import numpy as np
import pinocchio as pin

from ..environment import ContactLaw
from ..exceptions import ViewerError, VizUnavailable
from ..robot.model import RobotModel
from .process import ServerProcess, start_server
from .shapes import SceneStyle, contact_shape
from .shapes import homogeneous as _homogeneous
from .shapes import rotation_taking as _rotation_taking

__all__ = ["MeshcatScene", "SceneStyle", "start_server"]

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


class MeshcatScene(ServerProcess):
    """Draws one robot and its contact law in a meshcat server started on loopback.

    The contact law is drawn from its ``describe()`` (:mod:`.shapes`: a plane, a sphere, a
    cylinder, or a marker at its point for a user's kind), and the force arrow along its
    ``normal_at`` the tool.

    Args:
        robot: Robot to draw (its URDF text and package folders are used for the visuals).
        wall: The contact law (a wall, a surface), or None.
        style: Colours and sizes.
        host: Address the viewer's web server binds (default loopback only).
    """

    def __init__(
        self,
        robot: RobotModel,
        wall: ContactLaw | None,
        style: SceneStyle | None = None,
        host: str = "127.0.0.1",
    ):
        meshcat, g, tf, MeshcatVisualizer = _import_meshcat()
        self._g, self._tf = g, tf
        self.robot = robot
        self.wall = wall
        self.style = style or SceneStyle()
        zmq_url = self._start_server(host)
        try:
            with contextlib.redirect_stdout(io.StringIO()):  # meshcat prints the URL itself
                self.vis = meshcat.Visualizer(zmq_url=zmq_url)
            self._build(robot, MeshcatVisualizer)
        except BaseException:
            self.close()
            raise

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
        """The contact law as a translucent solid (:func:`.shapes.contact_shape`): a plane's
        slab with its surface on the plane, a sphere, a cylinder, or a marker.

        Args:
            centre: A point near which to centre a slab or a cylinder [m]; default the law's.
            size: Edge of the square slab, or the cylinder's length [m]; default the style's.
        """
        if self.wall is None:
            return
        g, s = self._g, self.style
        shape = contact_shape(g, self.wall, s, s.wall_size if size is None else size, centre)
        if shape is None:
            return
        material = g.MeshLambertMaterial(color=s.wall_rgb, opacity=s.wall_opacity, transparent=True)
        self.root["wall"].set_object(shape[0], material)
        self.root["wall"].set_transform(shape[1])

    def _normal(self, point: np.ndarray) -> np.ndarray:
        """The contact law's outward normal at the surface point nearest ``point`` [m]."""
        assert self.wall is not None
        return np.asarray(self.wall.normal_at(point), float)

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
            label = "surface" if self.wall.turning else "wall"
            items.insert(2, [label, f"#{s.wall_rgb:06x}", "solid"])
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
