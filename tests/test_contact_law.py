"""The contact-law interface (environment/contact_law.py): the plane wall and the curved
surfaces are ContactLaws, a user's law runs on both engines (or falls back with the reason),
the viewer draws any law, and the run's meta comes from the parts' describe()."""

from __future__ import annotations

import numpy as np
import pytest

from impedance_lab.config import build_experiment, load_config
from impedance_lab.environment import ContactLaw, Wall
from impedance_lab.environment.stiffness import ConstantStiffness
from impedance_lab.environment.surfaces import PlaneSurface, SphereSurface
from impedance_lab.simulation.experiment import run_meta

from .conftest import CONFIGS

DAC = CONFIGS / "paper" / "dac_1ms.yaml"
SPHERE = CONFIGS / "surface" / "sphere_iac.yaml"
SHORT = ["task.duration=0.1"]
SIGNALS = ("q", "dq", "tau", "x_t", "dx_t", "f_e", "f_measured")

#: A user's plug-in file: a plane as a geometry-only Surface, and a sphere written against
#: ContactLaw itself (its own force law: eq. 3 along the local normal, friction as the wall's).
USER_LAWS = '''
import numpy as np
from pydantic import Field

from impedance_lab.environment import ContactLaw
from impedance_lab.environment.surfaces import Surface
from impedance_lab.environment.wall import regularized_friction
from impedance_lab.plugins import PluginConfig


class PlaneConfig(PluginConfig):
    point: list[float] = Field(description="[m]")
    normal: list[float] = Field(description="[-]")


class MyPlane(Surface):
    Config = PlaneConfig
    turning = False

    def __init__(self, point, normal):
        self._p = np.asarray(point, float)
        self._n = np.asarray(normal, float) / np.linalg.norm(normal)

    @property
    def point(self):
        return self._p

    def signed_distance(self, position):
        return float(self._n @ (np.asarray(position, float) - self._p))

    def normal_at(self, position):
        return self._n


class BallConfig(PluginConfig):
    center: list[float] = Field(description="[m]")
    radius: float = Field(description="[m]")


class MyBall(ContactLaw):
    Config = BallConfig

    def __init__(self, center, radius):
        self.center, self.radius = np.asarray(center, float), float(radius)

    @property
    def point(self):
        return self.center + [0.0, 0.0, self.radius]

    def signed_distance(self, position):
        return float(np.linalg.norm(np.asarray(position, float) - self.center)) - self.radius

    def normal_at(self, position):
        r = np.asarray(position, float) - self.center
        return r / np.linalg.norm(r)

    def force_on_robot(self, t, position, velocity):
        n, delta = self.normal_at(position), -self.signed_distance(position)
        if delta <= 0.0:
            return np.zeros(3)
        fn = max(0.0, self.stiffness(t) * delta - self.damping * float(n @ velocity))
        return fn * n + regularized_friction(self.friction, self.slip_speed, fn, velocity, n)
'''


@pytest.fixture(scope="module")
def user_laws(tmp_path_factory):
    path = tmp_path_factory.mktemp("laws") / "mylaws.py"
    path.write_text(USER_LAWS)
    return path


def _run(path, overrides):
    return build_experiment(load_config(path, overrides), str(path)).run()


def test_both_plane_spellings_are_one_wall_law():
    """``environment.wall`` and ``environment.surface: {kind: plane}`` build the same class,
    Wall (the ContactLaw of a plane), with the same point, normal, K_e and description."""
    plane = [
        "environment.wall=null",
        "environment.surface={kind: plane, point: [0.432, 0.0, 0.0], normal: [-1.0, 0.0, 0.0]}",
    ]
    a = build_experiment(load_config(DAC, SHORT), str(DAC)).plant.wall
    b = build_experiment(load_config(DAC, SHORT + plane), str(DAC)).plant.wall
    assert PlaneSurface is Wall and type(a) is type(b) is Wall
    assert isinstance(a, ContactLaw) and not a.turning and a.plain and b.plain
    assert a.describe() == b.describe() == {
        "kind": "plane",
        "point": [0.432, 0.0, 0.0],
        "normal": [-1.0, 0.0, 0.0],
        "meta": {},
    }
    assert a.stiffness(0.3) == b.stiffness(0.3) and a.damping == b.damping


def test_the_wall_contact_is_eq3_at_a_point_inside():
    """Wall.contact_at at a point δ = 2 mm inside the paper wall moving at ṗ is f_n =
    K δ − B n·ṗ, f_e = −f_n n, δ, n (closed form), and joint_torque is f_n nᵀJ for any J."""
    wall = Wall([0.432, 0.0, 0.0], [-1.0, 0.0, 0.0], ConstantStiffness(1e4), 20.0)
    p, v = np.array([0.434, 0.1, 0.0]), np.array([0.01, 0.2, 0.0])
    fn, f_env, delta, n = wall.contact_at(0.0, p, v)
    assert delta == pytest.approx(0.002, abs=1e-15)
    assert fn == pytest.approx(1e4 * 0.002 - 20.0 * (-0.01), rel=1e-14)
    np.testing.assert_allclose(f_env, [fn, 0.0, 0.0], rtol=1e-15)
    J = np.array([[0.3, -0.2], [0.1, 0.5], [0.0, 0.0]])
    dq = np.linalg.lstsq(J, v, rcond=None)[0]
    np.testing.assert_allclose(wall.joint_torque(0.0, p, J, dq), fn * (n @ J), rtol=1e-12)


def test_a_users_plane_plugin_matches_the_wall(user_laws):
    """A plane written as a user's Surface plug-in (geometry only) runs the paper's DAC like
    the shipped wall, every signal to 1e-12; it has no C++ law, so the compiled engine falls
    back to Python and says why in meta["engine"]."""
    wall = _run(DAC, [*SHORT, "simulation.engine=python"])
    user = _run(
        DAC,
        [
            *SHORT,
            "environment.wall=null",
            f"environment.surface={{kind: '{user_laws}:MyPlane', point: [0.432, 0.0, 0.0], "
            "normal: [-1.0, 0.0, 0.0]}",
        ],
    )
    assert user.meta["engine"].startswith("python (") and "no C++ contact law" in user.meta["engine"]
    assert user.status == wall.status == "ok"
    for key in SIGNALS:
        np.testing.assert_allclose(getattr(user, key), getattr(wall, key), rtol=0, atol=1e-12)


def test_a_users_contact_law_sphere_matches_the_shipped_sphere(user_laws):
    """A sphere written against ContactLaw itself (its own force law) runs the shipped sphere
    config like the built-in SphereSurface, every signal and the turning push direction to
    1e-12 (Python engine, the fall-back)."""
    shipped = _run(SPHERE, [*SHORT, "simulation.engine=python"])
    user = _run(SPHERE, [*SHORT, f"environment.surface.kind={user_laws}:MyBall"])
    assert user.meta["engine"].startswith("python (")
    for key in (*SIGNALS, "push", "f_friction"):
        np.testing.assert_allclose(getattr(user, key), getattr(shipped, key), rtol=0, atol=1e-12)


def test_the_viewer_draws_any_contact_law(user_laws):
    """The viewer's shape of a law comes from describe(): the shipped sphere is a sphere of
    its radius at its center, the paper wall a slab on its plane, and a user's law with no
    shape of its own (or whose describe() fails) a marker at its point; never an error."""
    g = pytest.importorskip("meshcat.geometry")
    from impedance_lab.viz.shapes import MARKER_RADIUS, SceneStyle, contact_shape

    style = SceneStyle()
    ball, T = contact_shape(g, SphereSurface([0.5, 0.0, 0.1], 0.2), style, 1.0)
    assert isinstance(ball, g.Sphere) and ball.radius == 0.2
    np.testing.assert_array_equal(T[:3, 3], [0.5, 0.0, 0.1])
    slab, T = contact_shape(g, Wall([0.432, 0.0, 0.0], [-1.0, 0.0, 0.0]), style, 1.0)
    assert isinstance(slab, g.Box)
    np.testing.assert_allclose(T[:3, 3], [0.432 + style.wall_thickness / 2, 0.0, 0.0])

    import importlib.util

    spec = importlib.util.spec_from_file_location("mylaws_view", user_laws)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    plane = module.MyPlane([0.4, 0.1, 0.0], [-1.0, 0.0, 0.0])

    class Broken(module.MyBall):
        def describe(self):
            raise RuntimeError("no description")

    for law, point in ((plane, [0.4, 0.1, 0.0]), (Broken([0.1, 0.0, 0.0], 0.2), [0.1, 0.0, 0.2])):
        marker, T = contact_shape(g, law, style, 1.0)
        assert isinstance(marker, g.Sphere) and marker.radius == MARKER_RADIUS
        np.testing.assert_allclose(T[:3, 3], point, rtol=0, atol=1e-15)


def _old_meta(exp) -> dict:
    """run_meta as it was written before describe(): the reference the new one must equal."""
    plant, wall = exp.plant, exp.plant.wall
    meta: dict = {"name": exp.name}
    faults = []
    if hasattr(exp.sensor, "stages"):
        faults.append(f"sensor: {exp.sensor.describe()}")
    if exp.actuator is not None:
        faults.append(f"actuator: {exp.actuator.describe()}")
    if plant.joint_friction is not None:
        jf = plant.joint_friction
        origin = " (the URDF's <dynamics>)" if "urdf" in jf.sources else ""
        faults.append(
            f"joint friction{origin}: viscous {jf.viscous.tolist()} N·m·s/rad, coulomb "
            f"{jf.coulomb.tolist()} N·m"
        )
    if wall is not None and getattr(wall, "turning", False):
        meta["surface"] = f"{type(wall).__name__}: friction mu {wall.friction:g}, S turning"
    elif wall is not None and not wall.plain:
        faults.append(
            f"wall: friction mu {wall.friction:g}, {len(wall.features)} surface features, "
            f"{'moving' if wall.moving else 'fixed'}"
        )
    if faults:
        meta["faults"] = faults
    if plant.disturbances:
        meta["disturbances"] = [
            f"wrench at {push.frame!r}, force "
            f"{type(push.force).__name__ if push.force is not None else 'none'}, torque "
            f"{type(push.torque).__name__ if push.torque is not None else 'none'}"
            for push in plant.disturbances
        ]
    meta["joint_friction"] = run_meta(exp)["joint_friction"]
    info = exp.controller.info()
    if info:
        meta["controller_info"] = info
    return meta


SHIPPED = sorted(p for p in CONFIGS.rglob("*.yaml") if not p.name.startswith("_"))


def test_run_meta_from_describe_equals_the_old_sniffing_on_every_shipped_config():
    """On every shipped config, run_meta (built from the parts' describe()) equals the meta
    the old attribute-sniffing code wrote, key for key and in the same key order."""
    assert len(SHIPPED) > 40
    for path in SHIPPED:
        exp = build_experiment(load_config(path, []), str(path))
        new, old = run_meta(exp), _old_meta(exp)
        assert new == old and list(new) == list(old), path
