"""MuJoCo's plant (``simulation.plant: mujoco``) against the Pinocchio plant and eq. 3."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from impedance_lab.config import load_config
from impedance_lab.config.build import build_experiment
from impedance_lab.runner import run_config
from impedance_lab.simulation.plant import JointFriction, Plant

from .conftest import CONFIGS

mujoco = pytest.importorskip("mujoco", reason="the mujoco extra is not installed")

from impedance_lab.simulation.mujoco_plant import (  # noqa: E402
    MATCHED_IMPEDANCE,
    MujocoPlant,
)


def _experiment(name: str, **sets):
    overrides = [f"{k}={v}" for k, v in sets.items()]
    return build_experiment(load_config(CONFIGS / name, overrides=overrides))


@pytest.mark.parametrize(
    "name", ["paper/dac_1ms.yaml", "ur5/iac.yaml", "panda/iac.yaml", "kinova/iac.yaml"]
)
def test_free_space_equals_the_pinocchio_plant(name):
    """In free space, 300 RK4 periods of 1 ms under seeded random torques give the same state
    on both plants to 1e-9 (the same bodies, gravity, armature and joint damping; the Kinova
    has continuous joints, the Panda URDF damping)."""
    exp = _experiment(name)
    robot = exp.plant.robot
    ours = Plant(robot, None, 1, exp.plant.joint_friction)
    theirs = MujocoPlant(robot, None, 1, exp.plant.joint_friction)
    y_ours, worst = _random_torques(exp, ours, theirs, seed=7)
    assert np.max(np.abs(y_ours[robot.nq :])) > 0.1  # the arm really moved
    assert worst < 1e-9


def _random_torques(exp, ours, theirs, seed: int, steps: int = 300):
    """Both plants from the experiment's initial state under the same seeded random torques
    (3 N·m rms, 1 ms held): (our last state, the largest |difference| of the states)."""
    robot = exp.plant.robot
    rng = np.random.default_rng(seed)
    y_ours = y_theirs = np.concatenate([exp.q0, exp.dq0])
    worst = 0.0
    for k in range(steps):
        tau = rng.normal(scale=3.0, size=robot.nv)  # [N·m]
        y_ours = ours.step(k * 1e-3, y_ours, tau, 1e-3)
        y_theirs = theirs.step(k * 1e-3, y_theirs, tau, 1e-3)
        worst = max(worst, float(np.max(np.abs(y_ours - y_theirs))))
    return y_ours, worst


def _press(exp, plant, force: float, seconds: float):
    """Hold τ = g(q) + J_linᵀ (−F n + k_t P_t (p₀ − p)) (gravity compensated, pressing F [N]
    into the wall, a 2000 N/m spring along it) and return the last contact reading."""
    robot = plant.robot
    model, data = robot.model, robot.model.createData()
    n = np.asarray(exp.plant.wall.normal, float)
    y = np.concatenate([exp.q0, np.zeros(robot.nv)])
    along = np.eye(3) - np.outer(n, n)  # P_t [-], (3, 3)
    start = robot.tool_pose(exp.q0).position_tool_in_world
    dt = 1e-3
    for k in range(int(seconds / dt)):
        q = y[: robot.nq]
        J = pin.computeFrameJacobian(model, data, q, robot.tool_frame_id, pin.LOCAL_WORLD_ALIGNED)
        p = data.oMf[robot.tool_frame_id].translation
        f = -force * n + 2000.0 * along @ (start - p)  # [N], (3,)
        tau = pin.computeGeneralizedGravity(model, data, q) + J[:3].T @ f
        plant.contact(k * dt, q, y[robot.nq :])
        y = plant.step(k * dt, y, tau, dt)
    return plant.contact(seconds, y[: robot.nq], y[robot.nq :]), y


def test_matched_contact_presses_like_eq_3_at_rest():
    """With contact: matched, the paper's arm pressing 20 N into the wall (constant K_e, joint
    damping to settle) comes to rest with MuJoCo's normal force equal to eq. 3's K_e δ to
    1e-4 relative, and to the 20 N pressed."""
    exp = _experiment(
        "paper/dac_1ms.yaml", **{"environment.stiffness": "{kind: constant, value: 5000.0}"}
    )
    damping = JointFriction(np.full(2, 40.0), np.zeros(2), 0.01)
    plant = MujocoPlant(exp.plant.robot, exp.plant.wall, 1, damping)
    contact, y = _press(exp, plant, 20.0, 4.0)
    assert np.max(np.abs(y[2:])) < 1e-6  # at rest
    k_e = exp.plant.wall.stiffness(4.0)
    assert contact.normal_force == pytest.approx(k_e * contact.penetration, rel=1e-4)
    assert contact.normal_force == pytest.approx(20.0, rel=1e-4)
    solref = plant.model.pair_solref[0]
    scale = (1.0 - MATCHED_IMPEDANCE) * plant.inverse_weight
    assert solref == pytest.approx([-k_e * scale, -exp.plant.wall.damping * scale], rel=1e-15)


def test_the_sensor_reads_the_contact_force_in_world_axes():
    """On a wall with friction, the force the sensor reads (world axes) maps through the
    contact point's Jacobian transpose onto MuJoCo's joint-space constraint force,
    qfrc_constraint = J_cᵀ f, to 1e-9; it has a tangential part and pushes the tool out."""
    exp = _experiment("contact/friction_dac.yaml")
    plant = MujocoPlant(exp.plant.robot, exp.plant.wall, 1, exp.plant.joint_friction)
    robot = plant.robot
    y = np.concatenate([exp.q0, np.zeros(robot.nv)])
    n = np.asarray(exp.plant.wall.normal, float)
    tangent = np.cross([0.0, 0.0, 1.0], n)
    model, data = robot.model, robot.model.createData()
    for k in range(100):  # press 20 N and slide along the wall (in contact at 0.1 s)
        q = y[: robot.nq]
        J = pin.computeFrameJacobian(model, data, q, robot.tool_frame_id, pin.LOCAL_WORLD_ALIGNED)
        push = -20.0 * n + 15.0 * tangent
        tau = pin.computeGeneralizedGravity(model, data, q) + J[:3].T @ push
        y = plant.step(k * 1e-3, y, tau, 1e-3)
    contact = plant.contact(0.1, y[: robot.nq], y[robot.nq :])
    on_robot = -contact.force_on_environment  # [N], (3,)
    mj, m, d = plant._mj, plant.model, plant.data
    assert d.ncon == 1
    jac = np.zeros((3, m.nv))
    mj.mj_jac(m, d, jac, None, d.contact[0].pos, plant._tool_body)
    assert np.allclose(d.qfrc_constraint, jac.T @ on_robot, atol=1e-9, rtol=0)
    assert on_robot @ n > 1.0 and abs(on_robot @ tangent) > 0.1


@pytest.mark.parametrize("period", ["1ms", "2ms"])
@pytest.mark.parametrize("controller", ["dac", "iac"])
def test_table_1_on_the_mujoco_plant(tmp_path, controller, period):
    """Table 1's cell on MuJoCo's plant (matched contact) is within 5 % of the Pinocchio
    plant's, in SSE of both the force and the position errors."""
    config = CONFIGS / "paper" / f"{controller}_{period}.yaml"
    ours = run_config(config, plot=False)
    theirs = run_config(config, ["simulation.plant=mujoco"], plot=False)
    assert ours.result.status == theirs.result.status == "ok"
    for key in ("sse_force", "sse_position"):
        mine, other = getattr(ours.metrics, key), getattr(theirs.metrics, key)
        assert other == pytest.approx(mine, rel=0.05), key


def test_the_plant_is_a_sweep_axis_like_any_other(tmp_path):
    """A sweep over simulation.plant gives, per cell, the metrics of run_config with the same
    --set, bit for bit, on both plants."""
    from impedance_lab.sweep import run_sweep

    sweep = tmp_path / "plants.yaml"
    sweep.write_text(
        "configs: [paper/iac_1ms]\nset: [task.duration=0.5]\n"
        "grid:\n  simulation.plant: [pinocchio, mujoco]\n"
    )
    rows = run_sweep(sweep, tmp_path / "out", workers=1, progress=False).rows
    assert [r["simulation.plant"] for r in rows] == ["pinocchio", "mujoco"]
    for row in rows:
        sets = ["task.duration=0.5", f"simulation.plant={row['simulation.plant']}"]
        alone = run_config(CONFIGS / "paper" / "iac_1ms.yaml", sets, plot=False).metrics
        assert row["sse_force"] == alone.sse_force and row["sse_position"] == alone.sse_position


def test_rank_changes_names_exactly_the_pairs_ordered_the_other_way():
    """rank_changes lists each pair whose J order differs between the two plants (the one
    ahead on the reference first), and skips ties and diverged (infinite) controllers."""
    from impedance_lab.studies.plant_comparison import rank_changes

    reference = {"a": 1.0, "b": 2.0, "c": 3.0, "d": float("inf")}
    other = {"a": 2.5, "b": 2.0, "c": 3.0, "d": 0.1}
    assert rank_changes(reference, other) == [("a", "b")]
    assert rank_changes(reference, reference) == []


def test_the_plant_comparisons_docs_text_is_generated_from_its_numbers():
    """docs/_study/plant_comparison.inc (the verdicts and the table docs/plants.md shows) is
    exactly what the study driver writes from the numbers stored beside it."""
    import json

    from impedance_lab.studies.plant_comparison import markdown

    from .conftest import ROOT

    study = ROOT / "docs" / "_study"
    summary = json.loads((study / "plant_comparison.json").read_text())
    assert markdown(summary) == (study / "plant_comparison.inc").read_text()


def _wrench_on(robot, frame: str, force, torque):
    from impedance_lab.environment.disturbances import ConstantWrench, WrenchDisturbance

    fid = robot.model.getFrameId(frame)
    return WrenchDisturbance(frame, fid, ConstantWrench(force), ConstantWrench(torque))


def test_a_wrench_maps_onto_the_joints_as_the_frame_jacobian_transpose():
    """xfrc_applied on the disturbed frame's massless body (its centre of mass is the frame's
    origin) gives MuJoCo the generalized force J_linᵀ f + J_angᵀ m of Pinocchio's frame
    Jacobian (LOCAL_WORLD_ALIGNED) at a random configuration, to 1e-12 N·m: the wrench acts
    at the frame's origin, not at its link's centre of mass (no moment shift is missing)."""
    exp = _experiment("push/ur5_impedance.yaml")
    robot = exp.plant.robot
    push = _wrench_on(robot, "tool0", [3.0, -2.0, 5.0], [0.4, 0.3, -0.2])
    plant = MujocoPlant(robot, None, 1, None, None, [push])
    q = np.random.default_rng(3).uniform(-2.0, 2.0, robot.nq)
    mj, m, d = plant._mj, plant.model, plant.data
    plant._load(0.0, q, np.zeros(robot.nv))
    mj.mj_forward(m, d)
    without = d.qfrc_smooth.copy()
    plant._push(0.0)
    mj.mj_forward(m, d)
    data = robot.model.createData()
    J6 = pin.computeFrameJacobian(robot.model, data, q, push.frame_id, pin.LOCAL_WORLD_ALIGNED)
    expected = J6.T @ push.wrench(0.0)  # [N·m], (nv,)
    assert np.max(np.abs(expected)) > 0.5  # a real generalized force
    assert np.allclose(d.qfrc_smooth - without, expected, atol=1e-12, rtol=0)
    # the tool link's centre of mass is 8 cm away: a wrench applied there unshifted is not it
    link = m.body(f"b{robot.model.frames[push.frame_id].parentJoint}").id
    assert np.linalg.norm(d.xipos[plant._pushes[0][0]] - d.xipos[link]) > 0.05


@pytest.mark.parametrize("frame", ["tool0", "wrist_2_link"])
def test_a_constant_wrench_in_free_space_equals_the_pinocchio_plant(frame):
    """Under a constant wrench (world axes) at a frame of the UR5, 300 RK4 periods of 1 ms
    with seeded random torques give the same state on both plants to 1e-9: f(t), m(t) are
    then the same at every RK4 stage whether taken once a step (MuJoCo) or at each stage's
    time (Pinocchio), and MuJoCo's massless body applies it at the frame's origin at every
    stage's configuration, as J(q)ᵀ w does — the same ODE, the same RK4."""
    exp = _experiment("push/ur5_impedance.yaml")
    robot = exp.plant.robot
    push = _wrench_on(robot, frame, [3.0, -2.0, 5.0], [0.4, 0.3, -0.2])
    ours = Plant(robot, None, 1, None, [push])
    theirs = MujocoPlant(robot, None, 1, None, None, [push])
    y_ours, worst = _random_torques(exp, ours, theirs, seed=11)
    assert np.max(np.abs(y_ours[robot.nq :])) > 0.1  # the arm really moved
    assert worst < 1e-9


def test_the_sinusoidal_push_deflects_the_ur5_alike_on_both_plants():
    """push/ur5_impedance (a 49 N sine at 3 rad/s on the tool, free space): the largest
    deflection along x agrees to 2e-6 relative, and the sensor reads zero on both plants.
    MuJoCo holds f(t_k) over each 1 ms step where RK4 averages f over it: f(t_k + h/2) times
    sinc(ω h/2), an amplitude factor 1 − (ω h/2)²/6 = 1 − 4e-7 and a delay of h/2."""
    sets = ["task.duration=4.0"]
    ours = run_config(CONFIGS / "push" / "ur5_impedance.yaml", sets, plot=False)
    theirs = run_config(
        CONFIGS / "push" / "ur5_impedance.yaml", [*sets, "simulation.plant=mujoco"], plot=False
    )
    assert ours.result.status == theirs.result.status == "ok"
    a = ours.metrics.deflection["deflection_max_x"]
    b = theirs.metrics.deflection["deflection_max_x"]
    assert a > 0.02  # a real push (about 2.5 cm)
    assert b == pytest.approx(a, rel=2e-6)
    assert ours.metrics.sse_force == theirs.metrics.sse_force == 0.0
    assert theirs.result.meta["disturbances"] == ours.result.meta["disturbances"]


@pytest.mark.parametrize("controller", ["baseline", "dac", "iac"])
def test_the_steady_force_on_the_cylinder_is_the_pinocchio_plants(controller):
    """surface/cylinder_*: the paper's arm sliding while pressing 20 N on the cylinder (a
    cylinder geom of radius R − 1 mm on MuJoCo, the matched contact): once the force is
    ramped (t ≥ 1.5 s), the normal force equals the Pinocchio plant's eq. 3 force to 1e-4
    relative (the issue asks 1 %; measured 4e-8), and the push direction S takes from the
    normal agrees to 1e-6."""
    config = CONFIGS / "surface" / f"cylinder_{controller}.yaml"
    sets = ["task.duration=2.0"]
    ours = run_config(config, sets, plot=False).result
    theirs = run_config(config, [*sets, "simulation.plant=mujoco"], plot=False).result
    assert ours.status == theirs.status == "ok"
    late = ours.t >= 1.5
    assert np.all(ours.f_e[late] > 19.0)  # in contact, pressing about 20 N
    assert np.allclose(theirs.f_e[late], ours.f_e[late], rtol=1e-4, atol=0)
    assert np.allclose(theirs.push[late], ours.push[late], rtol=0, atol=1e-6)


def test_mujocos_contact_normal_on_the_sphere_is_the_surfaces():
    """surface/sphere_iac on MuJoCo (the UR5 pressing on a ball): at a logged state in
    contact, MuJoCo's contact normal (its contact frame's first axis, oriented from the ball
    to the tool) is the surface's outward normal n(p) at the tool to 1e-12, the plant reports
    n(p), MuJoCo's penetration −dist is δ = −s(p) to 1e-12 m, and the force the sensor reads
    (world axes) maps through the contact point's Jacobian onto qfrc_constraint to 1e-9."""
    exp = _experiment("surface/sphere_iac.yaml", **{"task.duration": 1.5})
    result = run_config(
        CONFIGS / "surface" / "sphere_iac.yaml",
        ["task.duration=1.5", "simulation.plant=mujoco"],
        plot=False,
    ).result
    plant = MujocoPlant(exp.plant.robot, exp.plant.wall, 1, exp.plant.joint_friction)
    contact = plant.contact(result.t[-1], result.q[-1], result.dq[-1])
    d, m = plant.data, plant.model
    assert d.ncon == 1 and contact.normal_force > 19.0
    n = exp.plant.wall.normal_at(contact.position_tool_in_world)
    sign = 1.0 if d.contact[0].geom1 == plant._plane else -1.0
    assert np.allclose(sign * d.contact[0].frame[:3], n, atol=1e-12, rtol=0)
    assert np.allclose(contact.normal, n, atol=1e-12, rtol=0)
    assert -d.contact[0].dist == pytest.approx(contact.penetration, abs=1e-12)
    jac = np.zeros((3, m.nv))
    plant._mj.mj_jac(m, d, jac, None, d.contact[0].pos, plant._tool_body)
    on_robot = -contact.force_on_environment
    assert np.allclose(d.qfrc_constraint, jac.T @ on_robot, atol=1e-9, rtol=0)


def test_visual_meshes_are_drawn_only_and_change_no_dynamics():
    """A stock robot with STL visuals (example-robot-data's SO-101): MuJoCo's model compiles
    with its 17 meshes as visual-only geoms (contype = conaffinity = 0: the tool sphere stays
    the only contact geom), every body's mass and inertia are those of the mesh-free model
    exactly, and in free space 300 RK4 periods under seeded random torques equal the
    Pinocchio plant's to 1e-9."""
    from impedance_lab.robot.model import RobotModel
    from impedance_lab.simulation.mujoco_plant import MujocoOptions

    robot = RobotModel.from_example_robot_data("so101", "gripper_frame_link", ("x", "y", "z"))
    drawn = MujocoPlant(robot, None)
    bare = MujocoPlant(robot, None, options=MujocoOptions(meshes=False))
    m = drawn.model
    assert m.nmesh == 17 and bare.model.nmesh == 0 and drawn.skipped_meshes == []
    visual = m.geom_type == mujoco.mjtGeom.mjGEOM_MESH
    assert visual.sum() == 17 and not np.any(m.geom_contype[visual] | m.geom_conaffinity[visual])
    assert np.array_equal(m.body_mass, bare.model.body_mass)
    assert np.array_equal(m.body_inertia, bare.model.body_inertia)
    assert np.array_equal(m.body_ipos, bare.model.body_ipos)
    ours = Plant(robot, None, 1)
    rng = np.random.default_rng(5)
    y_ours = y_theirs = np.zeros(robot.nq + robot.nv)
    worst = 0.0
    for k in range(300):
        tau = rng.normal(scale=0.05, size=robot.nv)  # [N·m] (a small arm: links of 0.1 kg)
        y_ours = ours.step(k * 1e-3, y_ours, tau, 1e-3)
        y_theirs = drawn.step(k * 1e-3, y_theirs, tau, 1e-3)
        worst = max(worst, float(np.max(np.abs(y_ours - y_theirs))))
    assert np.max(np.abs(y_ours[robot.nq :])) > 0.1  # the arm really moved
    assert worst < 1e-9


def test_a_dae_visual_is_skipped_with_a_note_in_the_runs_meta(tmp_path):
    """The UR5's visuals are COLLADA (.dae), which MuJoCo does not load: the model compiles
    without them, and the run's meta (``plant``, also in metrics.json) says how many were
    skipped and why."""
    import json

    exp = _experiment("ur5/iac.yaml", **{"simulation.plant": "mujoco"})
    plant = exp.plant
    assert plant.model.nmesh == 0 and len(plant.skipped_meshes) == 7
    assert all("MuJoCo loads .stl and .obj only" in note for note in plant.skipped_meshes)
    from impedance_lab.simulation.experiment import run_meta

    line = run_meta(exp)["plant"]
    assert "0 visual mesh(es), 7 skipped: base.dae (MuJoCo loads .stl and .obj only)" in line
    sets = ["simulation.plant=mujoco", "task.duration=0.01"]
    run_config(CONFIGS / "ur5" / "iac.yaml", sets, tmp_path / "run", write=True, plot=False)
    assert json.loads((tmp_path / "run" / "metrics.json").read_text())["plant"] == line


def test_substeps_taken_in_one_call_equal_them_one_by_one():
    """With the torque held, one mj_step call of 4 steps (the plant without disturbances)
    gives the state of 4 mj_step calls (the path a disturbance takes, here a zero wrench),
    bit for bit over 200 periods pressing on the paper's wall, readings included."""
    exp = _experiment("paper/iac_1ms.yaml")
    robot, wall = exp.plant.robot, exp.plant.wall
    zero = _wrench_on(robot, robot.tool_frame, [0.0, 0.0, 0.0], [0.0, 0.0, 0.0])
    at_once = MujocoPlant(robot, wall, 4)
    one_by_one = MujocoPlant(robot, wall, 4, None, None, [zero])
    assert not at_once._pushes and one_by_one._pushes
    y_a = y_b = np.concatenate([exp.q0, np.zeros(robot.nv)])
    n = np.asarray(wall.normal, float)
    model, data = robot.model, robot.model.createData()
    for k in range(200):
        q = y_a[: robot.nq]
        J = pin.computeFrameJacobian(model, data, q, robot.tool_frame_id, pin.LOCAL_WORLD_ALIGNED)
        tau = pin.computeGeneralizedGravity(model, data, q) + J[:3].T @ (-20.0 * n)
        c_a = at_once.contact(k * 1e-3, q, y_a[robot.nq :])
        c_b = one_by_one.contact(k * 1e-3, y_b[: robot.nq], y_b[robot.nq :])
        assert c_a.normal_force == c_b.normal_force
        y_a = at_once.step(k * 1e-3, y_a, tau, 1e-3)
        y_b = one_by_one.step(k * 1e-3, y_b, tau, 1e-3)
        assert np.array_equal(y_a, y_b)
    assert c_a.normal_force > 1.0  # it pressed on the wall
