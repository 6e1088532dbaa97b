"""Curved surfaces (environment/surfaces/): geometry against closed forms, the contact law
along the local normal (eq. 3), energy conservation, the plane kind equal to the wall, the
steady force on the shipped cylinder configs and both engines' contact laws."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from impedance_lab.config import build_experiment, build_plant, load_config
from impedance_lab.environment import ConstantStiffness
from impedance_lab.environment.surfaces import CylinderSurface, PlaneSurface, SphereSurface
from impedance_lab.simulation import Plant
from impedance_lab.simulation.compiled import engine_module
from impedance_lab.simulation.simulator import simulate

from .conftest import CONFIGS

ENGINE = engine_module()
unit = st.tuples(*[st.floats(-1, 1)] * 3).map(np.array).filter(lambda v: np.linalg.norm(v) > 0.1)
coord = st.floats(-2.0, 2.0)


def _orthonormal(u):
    """A unit vector normal to u."""
    u = np.asarray(u, float) / np.linalg.norm(u)
    helper = np.eye(3)[int(np.argmin(np.abs(u)))]
    w = helper - (helper @ u) * u
    return w / np.linalg.norm(w)


@settings(max_examples=200, deadline=None)
@given(
    center=st.tuples(coord, coord, coord),
    radius=st.floats(0.05, 1.0),
    direction=unit,
    height=st.floats(-0.04, 0.04),
)
def test_sphere_signed_distance_and_normal_closed_form(center, radius, direction, height):
    """At p = c + (R + h) u (|u| = 1), s(p) = h and n(p) = u (to 1e-12)."""
    u = direction / np.linalg.norm(direction)
    sphere = SphereSurface(center, radius)
    p = np.asarray(center) + (radius + height) * u
    assert sphere.signed_distance(p) == pytest.approx(height, abs=1e-12)
    np.testing.assert_allclose(sphere.normal_at(p), u, atol=1e-12)


@settings(max_examples=200, deadline=None)
@given(
    point=st.tuples(coord, coord, coord),
    axis=unit,
    radius=st.floats(0.05, 1.0),
    along=st.floats(-3.0, 3.0),
    angle=st.floats(0.0, 2 * math.pi),
    height=st.floats(-0.04, 0.04),
)
def test_cylinder_signed_distance_and_normal_closed_form(point, axis, radius, along, angle, height):
    """At p = a + t u + (R + h) w, w ⟂ u a unit vector, s(p) = h and n(p) = w, for any t
    along the axis (an unnormalized axis is normalized)."""
    u = axis / np.linalg.norm(axis)
    e1 = _orthonormal(u)
    e2 = np.cross(u, e1)
    w = math.cos(angle) * e1 + math.sin(angle) * e2
    cyl = CylinderSurface(point, 3.0 * axis, radius)
    p = np.asarray(point) + along * u + (radius + height) * w
    assert cyl.signed_distance(p) == pytest.approx(height, abs=1e-12)
    np.testing.assert_allclose(cyl.normal_at(p), w, atol=1e-12)


def test_plane_signed_distance_closed_form():
    """For the plane through (0.432, 0, 0) with normal −x: s(p) = 0.432 − x, n = (−1, 0, 0)."""
    plane = PlaneSurface([0.432, 0.0, 0.0], [-2.0, 0.0, 0.0])
    assert plane.signed_distance([0.4, 3.0, -1.0]) == pytest.approx(0.032, abs=1e-15)
    np.testing.assert_array_equal(plane.normal_at([0.0, 0.0, 0.0]), [-1.0, 0.0, 0.0])


@settings(max_examples=300, deadline=None)
@given(
    center=st.tuples(coord, coord, coord),
    radius=st.floats(0.05, 1.0),
    direction=unit,
    depth=st.floats(1e-6, 0.02),
    velocity=st.tuples(*[st.floats(-1.0, 1.0)] * 3),
    k=st.floats(100.0, 1e5),
    b=st.floats(0.0, 50.0),
)
def test_sphere_force_is_along_the_normal_everywhere(
    center, radius, direction, depth, velocity, k, b
):
    """For every point δ inside a frictionless sphere and any velocity, the force on the
    robot is f_n n(p) with n(p) = (p − c)/|p − c| and f_n = max(0, K δ − B n·ṗ) (eq. 3 along
    the local normal): no tangential part (|f × n| ≤ 1e-12 |f|)."""
    u = direction / np.linalg.norm(direction)
    sphere = SphereSurface(center, radius).with_contact(ConstantStiffness(k), b)
    p = np.asarray(center) + (radius - depth) * u
    v = np.asarray(velocity)
    f = sphere.force_on_robot(0.0, p, v)
    expected = max(0.0, k * depth - b * float(u @ v))
    assert float(f @ u) == pytest.approx(expected, rel=1e-9, abs=1e-12)
    assert np.linalg.norm(np.cross(f, u)) <= 1e-12 * max(1.0, np.linalg.norm(f))
    np.testing.assert_array_equal(sphere.force_on_environment(0.0, p, v), -f)


@settings(max_examples=100, deadline=None)
@given(direction=unit, depth=st.floats(1e-5, 0.01), velocity=st.tuples(*[st.floats(-1, 1)] * 3))
def test_friction_lies_in_the_local_tangent_plane(direction, depth, velocity):
    """With Coulomb friction μ on a sphere, the normal part of the force is still f_n and the
    friction part is tangent to the surface at p, of magnitude μ f_n |v_t| / sqrt(|v_t|² + v_s²)."""
    u = direction / np.linalg.norm(direction)
    mu, vs = 0.4, 1e-3
    sphere = SphereSurface([0.1, 0.2, 0.3], 0.2).with_contact(ConstantStiffness(1e4), 5.0, mu, vs)
    p = np.array([0.1, 0.2, 0.3]) + (0.2 - depth) * u
    v = np.asarray(velocity)
    fn = sphere.normal_force(0.0, p, v)
    f = sphere.force_on_robot(0.0, p, v)
    f_t = f - fn * u
    v_t = v - (u @ v) * u
    assert abs(float(f_t @ u)) <= 1e-12 * max(1.0, fn)
    assert np.linalg.norm(f_t) == pytest.approx(
        mu * fn * np.linalg.norm(v_t) / math.sqrt(v_t @ v_t + vs**2), rel=1e-9, abs=1e-9
    )


@pytest.mark.skipif(ENGINE is None, reason="the compiled engine is not built")
@settings(max_examples=100, deadline=None)
@given(
    kind=st.sampled_from(["sphere", "cylinder"]),
    direction=unit,
    depth=st.floats(-0.01, 0.01).filter(lambda x: abs(x) > 1e-9),
    velocity=st.tuples(*[st.floats(-1, 1)] * 3),
    mu=st.sampled_from([0.0, 0.3]),
)
def test_compiled_contact_laws_equal_the_python_ones(kind, direction, depth, velocity, mu):
    """SphereContact and CylinderContact (C++) give the Python law's f_n (1e-12 relative),
    force on the robot (1e-9 of its norm: the regularized friction multiplies the round-off
    of a near-zero slip by μ f_n / v_s) and normal at any point inside or outside. Points within 1 nm of the
    surface are left out: there eq. 3 with damping jumps from 0 to B_e δ̇ and the engines'
    last-bit rounding of s(p) may pick different sides."""
    k, b = 1.2e4, 4.0
    if kind == "sphere":
        surf = SphereSurface([0.5, 0.0, 0.1], 0.2)
    else:
        surf = CylinderSurface([0.55, 0.0, 0.0], [0.0, 0.3, 1.0], 0.15)
    law = surf.with_contact(ConstantStiffness(k), b, mu, 1e-3)
    opts = getattr(ENGINE.stages, f"{kind.capitalize()}ContactOptions")()
    opts.stiffness_sample = np.array([k])
    opts.stiffness_stage = np.full((1, 3), k)
    opts.damping, opts.friction, opts.slip_speed = b, mu, 1e-3
    if kind == "sphere":
        opts.center, opts.radius = surf.center, surf.radius
    else:
        opts.point, opts.axis, opts.radius, opts.side = (
            surf.axis_point,
            surf.axis,
            surf.radius,
            surf._side,
        )
    compiled = getattr(ENGINE.stages, f"{kind.capitalize()}Contact")(opts)
    compiled.at_sample(0)
    u = direction / np.linalg.norm(direction)
    if kind == "cylinder":
        u = u - (u @ surf.axis) * surf.axis
        if np.linalg.norm(u) < 1e-3:
            return
        u = u / np.linalg.norm(u)
        p = surf.axis_point + 0.7 * surf.axis + (surf.radius - depth) * u
    else:
        p = surf.center + (surf.radius - depth) * u
    v = np.asarray(velocity)
    got = compiled.force(p, v)
    assert got.normal == pytest.approx(law.normal_force(0.0, p, v), rel=1e-12, abs=1e-12)
    expected = law.force_on_robot(0.0, p, v)
    scale = max(1.0, float(np.linalg.norm(expected)))
    np.testing.assert_allclose(got.on_robot, expected, rtol=0, atol=1e-9 * scale)
    np.testing.assert_allclose(compiled.normal_at(p), law.normal_at(p), rtol=0, atol=1e-14)
    assert compiled.turning()


# --------------------------------------------------------------------------- energy
def _energy(plant: Plant, q, dq, k: float) -> float:
    """½ q̇ᵀ M(q) q̇ + ½ K δ₊² [J] (no gravity, no damping): the conserved total."""
    import pinocchio as pin

    model = plant.robot.model
    M = pin.crba(model, model.createData(), q)
    M = np.triu(M) + np.triu(M, 1).T
    p = plant.robot.tool_pose(q).position_tool_in_world
    delta = max(0.0, plant.wall.penetration(p))
    return 0.5 * float(dq @ M @ dq) + 0.5 * k * delta**2


def _energy_drift(h: float, duration: float = 0.05) -> tuple[float, float]:
    """(|E(T) − E(0)| / E(0), the angle [rad] the normal turned) for the planar arm sliding
    into the frictionless, undamped cylinder of surface/cylinder_dac.yaml with no torque and
    no gravity, RK4 at step h [s]."""
    path = CONFIGS / "surface" / "cylinder_dac.yaml"
    cfg = load_config(path, ["robot.gravity=[0.0, 0.0, 0.0]", "environment.damping=0.0"])
    robot, _, surface, q0, _ = build_plant(cfg, str(path))
    plant = Plant(robot, surface)
    p0 = robot.tool_pose(q0).position_tool_in_world
    n0 = surface.normal_at(p0)
    tangent = np.cross([0.0, 0.0, 1.0], n0)
    v0 = -0.1 * n0 + 0.25 * tangent  # 10 cm/s into the surface, 25 cm/s along it [m/s]
    J = robot.kinematics(q0, np.zeros(2)).jacobian
    dq0 = np.linalg.solve(J, v0[:2])
    k = surface.stiffness(0.0)
    y = np.concatenate([q0, dq0])
    e0 = _energy(plant, q0, dq0, k)
    steps = round(duration / h)
    for i in range(steps):
        y = plant.step(i * h, y, np.zeros(2), h)
    p1 = robot.tool_pose(y[:2]).position_tool_in_world
    assert surface.penetration(p1) > 0.0  # still in contact: the smooth branch throughout
    turned = math.acos(float(np.clip(surface.normal_at(p1) @ n0, -1, 1)))
    return abs(_energy(plant, y[:2], y[2:], k) - e0) / e0, turned


def test_energy_is_conserved_on_a_frictionless_cylinder_and_converges_with_h4():
    """Sliding into and along the undamped, frictionless cylinder with no torque and no
    gravity, kinetic + spring energy is conserved up to RK4's error: over 50 ms (the contact
    normal turns by more than 0.08 rad) the relative drift is below 1e-10 at h = 0.5 ms and
    falls by more than 12x when h halves from 1 ms (4th order: 16x; measured about 20x)."""
    coarse, turned = _energy_drift(1e-3)
    fine, _ = _energy_drift(5e-4)
    assert turned > 0.08
    assert fine < 1e-10
    assert coarse / fine > 12.0


# --------------------------------------------------------------------------- configs
def test_plane_kind_equals_the_wall_bit_for_bit():
    """``surface: {kind: plane}`` with the wall's point and normal gives the very same run as
    ``environment.wall`` (every logged signal bit for bit, Python engine)."""
    path = CONFIGS / "paper" / "dac_1ms.yaml"
    short = ["task.duration=0.3", "task.position.duration=3.0", "task.force.duration=3.0"]
    plane = [
        "environment.wall=null",
        "environment.surface={kind: plane, point: [0.432, 0.0, 0.0], normal: [-1.0, 0.0, 0.0]}",
        "simulation.engine=python",
    ]
    a = simulate(build_experiment(load_config(path, short), str(path)))
    b = simulate(build_experiment(load_config(path, short + plane), str(path)))
    for key in ("q", "dq", "tau", "x_t", "dx_t", "f_e", "f_measured"):
        np.testing.assert_array_equal(getattr(a, key), getattr(b, key), err_msg=key)


TOL = 5e-4  # [N]: the residual is 0.26 mN (DAC), 0.07 (IAC), 0.02 (baseline); with R: 0.8 mN


@pytest.mark.parametrize("name", ["cylinder_dac", "cylinder_iac", "cylinder_baseline"])
def test_steady_force_on_the_cylinder_matches_f_d(name):
    """On the shipped cylinder configs, once f_d = 20 N is held and the tool slides at full
    speed ω (t ≥ 2 s), f_e = f_d − M_d ω² r to TOL and |f_e − f_d| < 0.1 N, with r = R − δ the
    tool's radius (δ = f_e/K_e its penetration).

    The offset is what the turning S predicts: the tool runs on the circle of radius r, so the
    target's acceleration along the push direction d is the centripetal ω² r, and in the force
    subspace eq. 5 gives M_d ω² r = f_d − f_e (here 2.5 kg · 0.4² s⁻² · 0.148 m = 0.0592 N;
    with R instead of r the prediction is 0.8 mN off, beyond TOL = 0.5 mN). TOL allows for
    the joint-space transients of each controller."""
    path = CONFIGS / "surface" / f"{name}.yaml"
    cfg = load_config(path)
    result = build_experiment(cfg, str(path)).run()
    assert result.status == "ok"
    late = result.t >= 2.0
    err = result.f_e[late] - result.f_d[late]
    arc = cfg.task.position
    M_d = cfg.impedance.M_d[0]
    K_e = cfg.environment.stiffness.value  # [N/m]
    r = arc.radius - cfg.task.force.magnitude / K_e  # R − δ, δ = f_e/K_e ≈ f_d/K_e [m]
    offset = M_d * arc.angular_speed**2 * r  # [N]
    assert float(np.max(np.abs(err + offset))) < TOL
    assert float(np.max(np.abs(err))) < 0.1


def test_a_users_surface_runs_compiled_unless_it_changes_the_geometry(tmp_path):
    """A user's subclass of a shipped surface named in a config runs: compiled when it keeps
    the built-in geometry (equal to the shipped one bit for bit), on the Python engine with the
    reason when it overrides ``signed_distance`` (the C++ law would not be its geometry)."""
    from impedance_lab.runner import run_config

    (tmp_path / "mysurf.py").write_text(
        "from impedance_lab.environment.surfaces.sphere import SphereSurface\n\n\n"
        "class Same(SphereSurface):\n    pass\n\n\n"
        "class Own(SphereSurface):\n"
        "    def signed_distance(self, position):\n"
        "        return super().signed_distance(position)\n"
    )
    base = CONFIGS / "surface" / "sphere_iac.yaml"
    shipped = run_config(base, ["task.duration=0.1"], plot=False).result
    kinds = {k: f"environment.surface.kind={tmp_path / 'mysurf.py'}:{k}" for k in ("Same", "Own")}
    same = run_config(base, ["task.duration=0.1", kinds["Same"]], plot=False).result
    own = run_config(base, ["task.duration=0.1", kinds["Own"]], plot=False).result
    assert same.meta["engine"] == "compiled" and np.array_equal(same.q, shipped.q)
    assert own.meta["engine"].startswith("python") and "signed_distance" in own.meta["engine"]
    assert own.status == "ok"


@pytest.mark.parametrize("engine", ["python", "compiled"])
@pytest.mark.parametrize("axis", ["[0.0, 0.0, 1.0e300]", "[0.0, 0.0, 3.0e-300]", "[0.0, 0.0, 7.5]"])
def test_a_huge_or_tiny_cylinder_axis_runs_as_the_unit_axis_bit_for_bit(engine, axis):
    """An axis of any finite length ([0, 0, 1e300], whose norm overflows; [0, 0, 3e-300],
    whose norm underflows) is normalized to the very unit axis: the run equals the shipped
    [0, 0, 1] one in every logged signal, bit for bit, on the engine asked for (no fall-back
    to the Python engine)."""
    if engine == "compiled" and ENGINE is None:
        pytest.skip("the compiled engine is not built")
    path = CONFIGS / "surface" / "cylinder_dac.yaml"
    short = ["task.duration=0.1", f"simulation.engine={engine}"]
    a = build_experiment(load_config(path, short), str(path)).run()
    b = build_experiment(
        load_config(path, [*short, f"environment.surface.axis={axis}"]), str(path)
    ).run()
    assert a.meta["engine"] == b.meta["engine"] == engine
    for key in ("q", "dq", "tau", "x_t", "dx_t", "f_e", "f_measured", "push"):
        np.testing.assert_array_equal(getattr(a, key), getattr(b, key), err_msg=key)


@settings(max_examples=200, deadline=None)
@given(
    v=st.tuples(*[st.floats(-1e3, 1e3)] * 3).map(np.array).filter(lambda v: np.abs(v).max() > 1e-3),
    exponent=st.integers(-300, 300),
)
def test_unit_direction_is_v_over_its_norm_and_safe_at_any_scale(v, exponent):
    """unit_direction(v) is v/|v| bit for bit where |v| is an ordinary number, and for v scaled
    by 10^e (|e| ≤ 300, where |v| over- or underflows) still a unit vector along v (to 1e-15)."""
    from impedance_lab.environment.wall import unit_direction

    norm = float(np.linalg.norm(v))
    if 1e-150 <= norm <= 1e150:
        np.testing.assert_array_equal(unit_direction(v), v / norm)
    u = unit_direction(v * 10.0**exponent)
    assert abs(float(np.linalg.norm(u)) - 1.0) < 1e-15
    np.testing.assert_allclose(u, v / norm, rtol=0, atol=1e-15)
