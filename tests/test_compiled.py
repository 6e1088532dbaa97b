"""The compiled engine against the Python engine (its specification) and the closed forms.

Every shipped config runs on both engines: trajectories, adaptive states and SSEs agree to
1e-9 relative, with the same status, stopping step and reason. The configs that use a part the
compiled engine does not build in are listed here with the reason, so that neither a
regression (a config silently falling back to Python) nor new support goes unnoticed.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from impedance_lab.config import build_experiment, load_config
from impedance_lab.resources import config_name
from impedance_lab.simulation.compiled import (
    engine_module,
    robot_spec,
    simulate_compiled,
    unsupported_reason,
)
from impedance_lab.simulation.simulator import simulate

from .conftest import CONFIGS
from .make_golden import shipped_configs

ENGINE = engine_module()
pytestmark = pytest.mark.skipif(ENGINE is None, reason="the compiled engine is not built")

#: Shipped configs that run on the Python engine, and the phrase that says why (none today:
#: a config listed here must fall back, any other must not).
PYTHON_ONLY: dict[str, str] = {}
NAMES = [config_name(p, CONFIGS) for p in shipped_configs(CONFIGS)]
SIGNALS = ("q", "dq", "tau", "x", "dx", "x_d", "dx_d", "x_t", "dx_t", "f_measured", "f_e", "f_d")
SSES = ("sse_position", "sse_velocity", "sse_force", "sse_orientation")


def _experiment(name: str, overrides: list[str] | None = None):
    path = CONFIGS / f"{name}.yaml"
    return build_experiment(load_config(path, overrides), str(path))


def _close(a: np.ndarray, b: np.ndarray, rel: float = 1e-9) -> float:
    """max |a − b| relative to max |a| (the signal's own scale); asserts equal shapes."""
    assert a.shape == b.shape
    scale = float(np.max(np.abs(a))) if a.size else 0.0
    return (
        float(np.max(np.abs(a - b))) / scale if scale > 0 else float(np.max(np.abs(b), initial=0))
    )


def _assert_same_run(reference, result) -> None:
    """Same status, reason and steps; every logged signal within 1e-9 of its scale."""
    assert (result.status, result.reason, result.steps) == (
        reference.status,
        reference.reason,
        reference.steps,
    )
    for key in SIGNALS:
        assert _close(getattr(reference, key), getattr(result, key)) <= 1e-9, key


@pytest.mark.parametrize("name", NAMES)
def test_both_engines_agree_on_every_shipped_config(name):
    """Status, stopping step and reason are equal; every logged signal and adaptive state and
    every SSE agree to 1e-9 relative (a config outside the compiled engine's parts runs the
    Python loop, says why, and then agrees exactly)."""
    from impedance_lab.metrics import compute_metrics

    reference = simulate(_experiment(name))
    exp = _experiment(name)
    why = unsupported_reason(exp)
    if name in PYTHON_ONLY:
        assert why is not None and PYTHON_ONLY[name] in why, why
    else:
        assert why is None, f"{name} fell back to Python: {why}"
    result = exp.run()
    assert result.meta["engine"] == ("compiled" if why is None else f"python ({why})")
    _assert_same_run(reference, result)
    assert (reference.f_friction is None) == (result.f_friction is None)
    if reference.f_friction is not None:
        assert _close(reference.f_friction, result.f_friction) <= 1e-9, "f_friction"
    assert reference.states.keys() == result.states.keys()
    for key, values in reference.states.items():
        assert _close(values, result.states[key]) <= 1e-9, key
    m_ref, m = compute_metrics(reference).as_dict(), compute_metrics(result).as_dict()
    assert m_ref.keys() == m.keys()  # free space: no force metrics, on either engine
    for key in SSES:
        if key not in m_ref:
            continue
        if m_ref[key] is None:
            assert m[key] is None, key
        else:
            # 1e-9 relative; the 1e-15 floor only matters for an SSE at round-off level (the
            # Panda baseline holds its orientation to 2e-7 rad RMS: SSE 1e-10 rad², where
            # the engines' 1e-16 round-off on rotations of order 1 is 2e-9 of it).
            assert math.isclose(m[key], m_ref[key], rel_tol=1e-9, abs_tol=1e-15), key


def test_every_shipped_config_runs_compiled():
    """The paper's runs and payload variants, the 6-D UR5, the moving/stepped/rough walls, the
    redundant arms (Panda, null-space task) and the five classic controllers are all on the
    compiled engine by default."""
    for name in NAMES:
        assert unsupported_reason(_experiment(name)) is None, name
    assert {n for n in NAMES if n.startswith("paper/payload")}
    assert {n for n in NAMES if n.startswith("ur5/")}


def test_a_custom_controller_runs_inside_the_compiled_loop_and_agrees():
    """The example plug-in controller (examples/custom_controller.py, pure Python) runs hosted
    in the compiled plant, sampling and outer loop (its base class's ``to_compiled``) and
    agrees with the Python engine to 1e-9 on every signal."""
    from .conftest import ROOT

    path = ROOT / "examples" / "custom_controller.yaml"
    exp = build_experiment(load_config(path, ["task.duration=0.3"]), str(path))
    assert unsupported_reason(exp) is None
    result = exp.run()
    assert result.meta["engine"] == "compiled"
    reference = simulate(build_experiment(load_config(path, ["task.duration=0.3"]), str(path)))
    _assert_same_run(reference, result)


def test_a_part_without_to_compiled_runs_on_python_and_says_which():
    """A sensor stage with no ``to_compiled`` sends the run to the Python engine; the reason
    names the part and says it has no ``to_compiled``."""
    from impedance_lab.environment import ForceSensorModel

    class Halve(ForceSensorModel):
        def measure(self, force):
            return 0.5 * np.asarray(force, float)

    exp = _experiment("paper/dac_1ms", ["task.duration=0.05"])
    exp.sensor = Halve()
    why = unsupported_reason(exp)
    assert why == "sensor Halve: this part has no `to_compiled`"
    assert exp.run().meta["engine"] == f"python ({why})"


@pytest.mark.parametrize(
    ("name", "joints"),
    [
        ("paper/iac_1ms", 2),
        ("planar3/iac", 3),
        ("ur5/iac", 6),
        ("double_pendulum/iac", 2),
        ("kinova/iac", 6),  # continuous joints 1, 4, 6: nq = 9
    ],
)
def test_the_compiled_robot_is_the_python_robot(name, joints, rng):
    """Rebuilt in C++ from Pinocchio's model field by field, each robot gives Pinocchio's own
    ABA, RNEA, task position, J, J̇ and Slotine–Li regressor to 1e-12 at seeded random
    states."""
    robot = _experiment(name).controller_robot
    assert robot.nv == joints
    _assert_compiled_robot_matches(robot, rng)


@pytest.mark.parametrize("name", ["paper/iac_1ms", "ur5/iac", "kinova/iac"])
def test_a_copied_compiled_robot_is_the_robot_rebuilt_from_its_spec(name, rng):
    """``Robot.copy()`` (what a group's cells get instead of building the model from its
    spec again) gives the same bits as ``Robot(spec)`` in every probe (task x, J, J̇, ABA, RNEA,
    M, C, g, the regressors, ⊖), also after the original has been used, and is its own object."""
    if not hasattr(ENGINE.robot.Robot, "copy"):
        pytest.skip("this engine predates Robot.copy")
    robot = _experiment(name).controller_robot
    spec = robot_spec(robot)
    fresh, original = ENGINE.robot.Robot(spec), ENGINE.robot.Robot(spec)
    q0 = robot.configuration(rng.uniform(-2, 2, robot.nv))
    original.kinematics(q0, rng.normal(0, 2, robot.nv))  # its data used before the copy
    copied = original.copy()
    assert copied is not original and (copied.nq, copied.nv, copied.n) == (
        fresh.nq,
        fresh.nv,
        fresh.n,
    )
    for _ in range(5):
        q = robot.configuration(rng.uniform(-2, 2, robot.nv))
        dq, tau = rng.normal(0, 2, robot.nv), rng.normal(0, 5, robot.nv)
        probes = (
            lambda r: r.kinematics(q, dq),  # noqa: B023
            lambda r: r.aba(q, dq, tau),  # noqa: B023
            lambda r: r.rnea(q, dq, tau),  # noqa: B023
            lambda r: r.mass_matrix(q),  # noqa: B023
            lambda r: r.coriolis_matrix(q, dq),  # noqa: B023
            lambda r: r.gravity_torque(q),  # noqa: B023
            lambda r: r.inertial_regressor(q, dq, dq, tau),  # noqa: B023
            lambda r: r.gravity_regressor(q),  # noqa: B023
            lambda r: r.difference(dq[: r.n], tau[: r.n]),  # noqa: B023
        )
        for probe in probes:
            a, b = probe(fresh), probe(copied)
            for x, y in zip(
                a if isinstance(a, tuple) else (a,),
                b if isinstance(b, tuple) else (b,),
                strict=True,
            ):
                assert np.asarray(x).tobytes() == np.asarray(y).tobytes()


def _bits(value) -> tuple:
    """An array's dtype, shape and bytes: equal only when bit for bit equal (−0.0 ≠ 0.0)."""
    a = np.ascontiguousarray(value)
    return a.dtype.str, a.shape, a.tobytes()


def _se3_rows(placements) -> np.ndarray:
    return np.array(
        [np.hstack([M.rotation, M.translation[:, None]]).reshape(12) for M in placements]
    )


def _inertia_rows(inertias) -> np.ndarray:
    return np.array(
        [[Y.mass, *Y.lever, *(Y.inertia[i, j] for i, j in ((0, 0), (1, 0), (1, 1), (2, 0), (2, 1), (2, 2)))]
         for Y in inertias]
    )  # fmt: skip


def _xml_vector(model, name: str) -> np.ndarray:
    """A vector of ``model`` that pinocchio's Python bindings do not expose, read from its XML
    archive."""
    import tempfile
    import xml.etree.ElementTree as ET
    from pathlib import Path

    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "model.xml"
        model.saveToXML(str(path), "model")
        node = ET.parse(path).getroot().find(f".//{name}")
    assert node is not None, name
    return np.array([float(item.text) for item in node.find("data")])


#: Every robot the shipped configs build (the paper arm, its payload variant as the plant,
#: UR5, Panda with its fingers locked, Kinova's continuous joints, the planar 3-link, the double
#: pendulum), the test URDFs (the prismatic slider, unaligned axes, continuous joints, joint
#: damping and friction), and the paper arm with armature, rotor inertia, gear ratio and an
#: operational frame carrying inertia set from Python.
COMPILED_ROBOTS = (
    "paper/iac_1ms", "paper/payload_iac_1ms plant", "ur5/iac", "panda/iac", "kinova/iac",
    "planar3/iac", "double_pendulum/iac", "slider1.urdf", "unaligned3.urdf",
    "planar2_continuous.urdf", "puma560_planar_dynamics.urdf", "paper arm with armature",
)  # fmt: skip
URDF_ROBOTS = {
    "slider1.urdf": ("tool_link", ["x"], (0.0, 0.0, -9.81)),
    "unaligned3.urdf": ("tool", ["x", "y", "z"], (0.0, 0.0, -9.81)),
    "planar2_continuous.urdf": ("tool_link", ["x", "y"], (0.0, -9.81, 0.0)),
    "puma560_planar_dynamics.urdf": ("tool", ["x", "y"], (0.0, -9.81, 0.0)),
}


def _compiled_robot(case: str):
    """The RobotModel of one of COMPILED_ROBOTS."""
    import pinocchio as pin

    from impedance_lab.robot.model import RobotModel

    from .conftest import ROOT

    if case in URDF_ROBOTS:
        return RobotModel.from_urdf(ROOT / "tests" / "data" / "urdf" / case, *URDF_ROBOTS[case])
    if case.endswith(" plant"):
        return _experiment(case.removesuffix(" plant")).plant.robot
    if case != "paper arm with armature":
        return _experiment(case).controller_robot
    armed = _experiment("paper/iac_1ms").controller_robot.copy()
    model = armed.model
    model.armature = np.array([0.013, 0.0071])
    model.rotorInertia = np.array([1e-4, 3e-5])
    model.rotorGearRatio = np.array([100.0, 50.0])
    model.addFrame(
        pin.Frame("probe", 2, 0, pin.SE3(pin.rpy.rpyToMatrix(0.1, -0.2, 0.3), np.array([0.1, 0.2, -0.3])),
                  pin.FrameType.OP_FRAME, pin.Inertia(0.3, np.array([0.01, 0.02, 0.03]), np.diag([1e-3, 2e-3, 3e-3]))),
        False,
    )  # fmt: skip
    return armed


@pytest.mark.parametrize("case", COMPILED_ROBOTS)
def test_the_compiled_model_is_the_python_model_bit_for_bit(case):
    """The C++ model built from a RobotSpec, read back field by field, equals the Python
    pinocchio.Model bit for bit in every field Pinocchio's Model::operator== compares: nq, nv,
    the joints (type, axis, id, idx_q, idx_v), names, parents, placements, inertias, every
    vector over q or v (armature, damping, dry friction, effort, velocity and position limits
    and margin, rotor inertia and gear ratio; the acceleration and jerk limits against the
    model's XML archive), gravity, nbodies, the frames (name, type, parent joint and frame,
    placement, inertia) and the structure addJoint derives (children, supports, subtrees,
    sparsity patterns, mimic lists)."""
    robot = _compiled_robot(case)
    model = robot.model
    compiled = ENGINE.robot.Robot(robot_spec(robot))
    back = compiled.model_spec()
    joints, frames = list(model.joints), list(model.frames)
    axes = np.zeros((len(joints), 3))
    for i, joint in enumerate(joints):
        if "Unaligned" in joint.shortname():
            axes[i] = joint.extract().axis
    expected = {
        "name": model.name,
        "joint_names": list(model.names),
        "joint_types": [j.shortname() for j in joints],
        "parents": np.array(list(model.parents), dtype=np.int32),
        "joint_axes": axes,
        "joint_placements": _se3_rows(model.jointPlacements),
        "inertias": _inertia_rows(model.inertias),
        "nbodies": model.nbodies,
        "gravity": np.concatenate([model.gravity.linear, model.gravity.angular]),
        "frame_names": [f.name for f in frames],
        "frame_types": np.array([int(f.type) for f in frames], dtype=np.int32),
        "frame_parent_joints": np.array([f.parentJoint for f in frames], dtype=np.int32),
        "frame_parent_frames": np.array([f.parentFrame for f in frames], dtype=np.int32),
        "frame_placements": _se3_rows(f.placement for f in frames),
        "frame_inertias": _inertia_rows(f.inertia for f in frames),
        "tool_frame": robot.tool_frame_id,
        "lin_rows": np.array(robot.translational_rows, dtype=np.int32),
        "ang_rows": np.array(robot.rotational_rows, dtype=np.int32),
        "rotation_reference": np.asarray(robot.rotation_reference, float),
    }
    for field, value in expected.items():
        got = getattr(back, field)
        if isinstance(value, np.ndarray):
            assert _bits(got) == _bits(value), field
        else:
            assert got == value, field
    vectors = {name: np.asarray(getattr(model, name), float) for name in (
        "armature", "rotorInertia", "rotorGearRatio", "lowerDryFrictionLimit",
        "upperDryFrictionLimit", "damping", "lowerEffortLimit", "upperEffortLimit",
        "lowerVelocityLimit", "upperVelocityLimit", "lowerPositionLimit", "upperPositionLimit",
        "positionLimitMargin")}  # fmt: skip
    for name in ("lowerAccelerationLimit", "upperAccelerationLimit", "lowerJerkLimit",
                 "upperJerkLimit"):  # fmt: skip
        vectors[name] = _xml_vector(model, name)
    assert sorted(back.vectors) == sorted(vectors)
    for name, value in vectors.items():
        assert _bits(back.vectors[name]) == _bits(value), name
    structure = compiled.model_structure()
    universe = 2**64 - 1  # the universe joint's id (size_t(-1))
    nested = lambda vv: [[int(i) for i in v] for v in vv]  # noqa: E731
    assert structure == {
        "nq": [[model.nq]], "nv": [[model.nv]], "nvExtended": [[model.nvExtended]],
        "njoints": [[model.njoints]], "nbodies": [[model.nbodies]], "nframes": [[model.nframes]],
        "idx_qs": [list(model.idx_qs)], "nqs": [list(model.nqs)], "idx_vs": [list(model.idx_vs)],
        "nvs": [list(model.nvs)], "idx_vExtendeds": [list(model.idx_vExtendeds)],
        "nvExtendeds": [list(model.nvExtendeds)],
        "mimicking_joints": [list(model.mimicking_joints)],
        "mimicked_joints": [list(model.mimicked_joints)],
        "children": nested(model.children), "supports": nested(model.supports),
        "subtrees": nested(model.subtrees),
        "mimic_joint_supports": nested(model.mimic_joint_supports),
        "span_indexes_vector": nested(model.span_indexes_vector),
        "sparsity_pattern_vector": nested(model.sparsity_pattern_vector),
        "joints": [[-1 if j.id == universe else j.id, j.idx_q, j.idx_v, j.nq, j.nv] for j in joints],
    }  # fmt: skip
    assert (compiled.nq, compiled.nv) == (model.nq, model.nv)


def test_a_joint_type_the_engine_does_not_build_is_refused_with_its_name():
    """A RobotSpec naming a joint type outside the compiled engine's list (a helical joint)
    is a ValueError naming the type, and an experiment with such a robot runs on the Python
    engine, which names it as the reason."""
    spec = robot_spec(_experiment("paper/iac_1ms").controller_robot)
    types = list(spec.joint_types)
    types[1] = "JointModelHx"
    spec.joint_types = types
    with pytest.raises(ValueError, match="JointModelHx"):
        ENGINE.robot.Robot(spec)

    exp = _experiment("paper/iac_1ms")
    robot = exp.controller_robot
    made = robot.compiled_spec

    def helical(engine):
        spec = made(engine)
        spec.joint_types = [spec.joint_types[0], "JointModelHx", *spec.joint_types[2:]]
        return spec

    robot.compiled_spec = helical
    assert "JointModelHx" in unsupported_reason(exp)
    assert exp.run().meta["engine"].startswith("python (")


def _assert_compiled_robot_matches(robot, rng, q_range: float = 2.0) -> None:
    compiled = ENGINE.robot.Robot(robot_spec(robot))
    nv = robot.nv
    for _ in range(10):
        q = robot.configuration(rng.uniform(-q_range, q_range, nv))  # (cos, sin): continuous
        dq, tau = rng.normal(0, 2, nv), rng.normal(0, 5, nv)
        kin = robot.kinematics(q, dq)
        x, J, dJ = compiled.kinematics(q, dq)
        np.testing.assert_allclose(
            compiled.aba(q, dq, tau), robot.forward_dynamics(q, dq, tau), rtol=1e-12, atol=1e-9
        )
        np.testing.assert_allclose(
            compiled.rnea(q, dq, tau), robot.rnea(q, dq, tau), rtol=1e-12, atol=1e-9
        )
        np.testing.assert_allclose(x, kin.position, rtol=0, atol=1e-12)
        np.testing.assert_allclose(J, kin.jacobian, rtol=0, atol=1e-12)
        np.testing.assert_allclose(dJ, kin.jacobian_dot, rtol=1e-9, atol=1e-9)
        Y = compiled.inertial_regressor(q, dq, dq, tau) + compiled.gravity_regressor(q)
        np.testing.assert_allclose(
            Y, robot.slotine_li_regressor(q, dq, dq, tau), rtol=1e-12, atol=1e-9
        )


def test_compiled_paper_arm_matches_the_closed_form(paper_robot, two_link, rng):
    """The compiled paper arm's M q̈ + C q̇ + g (ABA inverted) and J equal Spong's closed-form
    2-link formulas to 1e-9."""
    compiled = ENGINE.robot.Robot(robot_spec(paper_robot))
    for _ in range(10):
        q, dq, tau = rng.uniform(-np.pi, np.pi, 2), rng.normal(0, 2, 2), rng.normal(0, 5, 2)
        ddq = compiled.aba(q, dq, tau)
        x, J, _ = compiled.kinematics(q, dq)
        lhs = two_link.mass(q) @ ddq + two_link.coriolis(q, dq) @ dq + two_link.gravity(q)
        np.testing.assert_allclose(lhs, tau, atol=1e-9)
        np.testing.assert_allclose(J, two_link.jacobian(q), atol=1e-12)
        np.testing.assert_allclose(x, two_link.fk(q), atol=1e-12)
        Y = compiled.inertial_regressor(q, dq, dq, tau) + compiled.gravity_regressor(q)
        W = two_link.regressor(q, dq, dq, tau) @ two_link.params()
        np.testing.assert_allclose(Y @ paper_robot.standard_parameters(), W, atol=1e-9)


def test_non_finite_and_misshapen_inputs_are_refused_before_cpp():
    """NaN in the initial state, a profile of the wrong shape, and a direct call of the
    private module with wrong sizes each give a ValueError naming the input, never a crash."""
    exp = _experiment("paper/dac_1ms")
    exp.q0 = np.array([np.nan, 0.5])
    with pytest.raises(ValueError, match="q0"):
        simulate_compiled(exp)

    exp = _experiment("paper/iac_1ms")
    inner = exp.force_profile
    exp.force_profile.sample = lambda times: inner(0.0) * np.ones((len(times), 2))  # type: ignore[method-assign]
    with pytest.raises(ValueError, match=r"task\.force"):
        simulate_compiled(exp)

    spec = robot_spec(_experiment("paper/iac_1ms").controller_robot)
    robot = ENGINE.robot.Robot(spec)
    with pytest.raises(ValueError, match="q or dq"):
        robot.kinematics(np.zeros(3), np.zeros(2))
    spec.tool_frame = 10_000
    with pytest.raises(ValueError, match="tool_frame"):
        ENGINE.robot.Robot(spec)
    with pytest.raises(ValueError, match="a part"):
        ENGINE.loop.simulate(ENGINE.loop.Loop())


@pytest.mark.parametrize("controller", ["iac", "dac", "baseline"])
@pytest.mark.parametrize("check", ["on", "off"])
def test_a_singular_arm_stops_cleanly_on_both_engines(controller, check):
    """The arm started stretched out (q₂ = 0, J exactly singular; built in Python, since the
    config layer refuses such a start): with the σ_min check both engines stop at the first
    sample with the same singularity message; with it off, both stop with the same
    divergence message at the same step (J⁻¹ blows up). No crash, no exception."""
    import dataclasses

    name = "paper/baseline_1ms" if controller == "baseline" else f"paper/{controller}_1ms"
    runs = []
    for engine in (simulate, simulate_compiled):
        exp = _experiment(name)
        exp.q0, exp.dq0 = np.array([0.3, 0.0]), np.zeros(2)
        exp.limits = dataclasses.replace(
            exp.limits, min_singular_value=1e-3 if check == "on" else 0.0
        )
        runs.append(engine(exp))
    reference, result = runs
    assert result.status == reference.status == "diverged"
    assert (result.reason, result.steps) == (reference.reason, reference.steps)
    if check == "on":
        assert "near-singular" in result.reason and result.steps == 0


def test_a_run_on_the_compiled_engine_writes_the_same_outputs(tmp_path):
    """metrics.json of a compiled run records engine: compiled and the same SSEs as the
    Python run to 1e-9; trajectory.csv has the same columns."""
    import json

    from impedance_lab.runner import run_config

    path = CONFIGS / "paper" / "iac_2ms.yaml"
    a = run_config(path, ["simulation.engine=python"], out_dir=tmp_path / "py", plot=False)
    b = run_config(path, out_dir=tmp_path / "c", plot=False)
    ma = json.loads((tmp_path / "py" / "metrics.json").read_text())
    mb = json.loads((tmp_path / "c" / "metrics.json").read_text())
    assert (ma["engine"], mb["engine"]) == ("python", "compiled")
    for key in SSES:
        if ma[key] is not None:
            assert math.isclose(ma[key], mb[key], rel_tol=1e-9), key
    head = lambda p: (p / "trajectory.csv").read_text().splitlines()[0]  # noqa: E731
    assert head(tmp_path / "py") == head(tmp_path / "c")
    assert a.result.steps == b.result.steps


def test_a_joint_limit_stops_both_engines_alike(tmp_path):
    """A URDF limit the motion crosses stops both engines with status stopped, at the same
    step, with the same reason (joint, time, q)."""
    from .conftest import ROOT

    text = (ROOT / "urdf" / "planar3.urdf").read_text()
    tight = text.replace(
        '<limit lower="-3.14159265" upper="3.14159265"', '<limit lower="-1.6" upper="-1.45"', 1
    )
    urdf = tmp_path / "planar3_tight.urdf"
    urdf.write_text(tight)
    overrides = [f"robot.urdf={urdf}"]
    reference = simulate(_experiment("planar3/position_only_iac", overrides))
    result = simulate_compiled(_experiment("planar3/position_only_iac", overrides))
    assert reference.status == result.status == "stopped"
    assert (result.reason, result.steps) == (reference.reason, reference.steps)
    assert _close(reference.q, result.q) <= 1e-9


FAULTS = {
    "bias": "environment.sensor_faults=[{kind: bias, value: [0.5, -0.3, 0.0]}]",
    "lowpass": "environment.sensor_faults=[{kind: lowpass, cutoff: 40.0}]",
    "delay": "environment.sensor_faults=[{kind: delay, samples: 3}]",
    "dropout": "environment.sensor_faults=[{kind: dropout, probability: 0.3, seed: 7}]",
    "quantization": "environment.sensor_faults=[{kind: quantization, step: 0.25}]",
    "saturation": "environment.sensor_faults=[{kind: saturation, limit: 30.0}]",
    "chain": "environment.sensor_faults=[{kind: delay, samples: 1}, {kind: dropout, "
    "probability: 0.1}, {kind: lowpass, cutoff: 80.0}, {kind: quantization, step: 0.05}]",
    "torque_saturation": "simulation.actuator_faults=[{kind: saturation, limit: [60.0, 25.0]}]",
    "rate_limit": "simulation.actuator_faults=[{kind: rate_limit, rate: [400.0, 400.0]}]",
    "command_delay": "simulation.actuator_faults=[{kind: delay, samples: 2}]",
}


@pytest.mark.parametrize("controller", ["dac", "iac"])
@pytest.mark.parametrize("fault", sorted(FAULTS))
def test_fault_models_run_compiled_and_agree(fault, controller):
    """Each sensor fault (and a chain of four, with Gaussian noise before it) and each actuator
    fault runs on the compiled engine and agrees with the Python engine to 1e-9: status,
    reason, steps, every signal, the applied torque."""
    overrides = [FAULTS[fault], "environment.sensor.noise_std=0.2", "task.duration=1.0"]
    overrides += ["task.position.duration=3.0", "task.force.duration=3.0"]
    name = f"paper/{controller}_1ms"
    reference = simulate(_experiment(name, overrides))
    exp = _experiment(name, overrides)
    assert unsupported_reason(exp) is None
    result = simulate_compiled(exp)
    _assert_same_run(reference, result)
    assert (reference.tau_applied is None) == (result.tau_applied is None)
    if reference.tau_applied is not None:
        assert _close(reference.tau_applied, result.tau_applied) <= 1e-9
        assert not np.array_equal(result.tau_applied, result.tau)  # the fault acted
    else:
        assert not np.allclose(result.f_measured @ result.push_direction, result.f_e, atol=1e-3)
    assert result.meta["faults"] == reference.meta["faults"]


def test_a_profile_plugin_returning_nan_is_one_line_from_the_cli(tmp_path):
    """A user's force profile that returns NaN: the compiled run refuses it before C++, and the
    CLI says so in one line naming task.force and the time, then the user's frame (a user's
    plug-in failing: exit 4, no traceback)."""
    import subprocess
    import sys

    (tmp_path / "bad_force.py").write_text(
        "import math\n"
        "from impedance_lab.plugins import PluginConfig\n"
        "from impedance_lab.trajectories import ForceProfile\n"
        "class NaNConfig(PluginConfig):\n"
        "    magnitude: float = 10.0\n"
        "class NaNForce(ForceProfile):\n"
        "    Config = NaNConfig\n"
        "    def __init__(self, magnitude):\n"
        "        self.magnitude = magnitude\n"
        "    def __call__(self, t):\n"
        "        return math.nan if t > 0.5 else self.magnitude * min(t, 1.0)\n"
    )
    cfg = tmp_path / "run.yaml"
    cfg.write_text(
        f"extends: {CONFIGS / 'paper' / 'dac_1ms.yaml'}\n"
        "task:\n  force: {kind: './bad_force.py:NaNForce'}\n"
    )
    proc = subprocess.run(
        [sys.executable, "-m", "impedance_lab.cli", "run", str(cfg), "--out", str(tmp_path / "o")],
        capture_output=True,
        text=True,
        cwd=tmp_path,
        timeout=120,
    )
    assert proc.returncode == 4, proc.stderr
    assert "Traceback" not in proc.stderr
    first = proc.stderr.splitlines()[0]
    assert first.startswith("impedance-lab: error:") and "(task.force)" in first
    assert "got nan" in first and "t = 0.5010 s" in first and not (tmp_path / "o").exists()


# ------------------------------------------------------------------ the equivalence meta-test
# Every option of every plug-in Config, of the robot, environment (wall) and simulation
# sections and of the task's null space, as the schema declares it: each Literal value, each
# bool both ways, each optional feature (default None, an empty list or dict, a numeric 0)
# switched on, and each built-in kind. CASES says which 0.2 s case covers each; a new option
# without a case fails test_every_option_has_an_equivalence_case.
C, S, A = "impedance_lab.controllers:", "impedance_lab.sensors:", "impedance_lab.actuators:"
W = "impedance_lab.disturbance_profiles:"
K, P, F = (
    "impedance_lab.stiffness_profiles:",
    "impedance_lab.position_profiles:",
    "impedance_lab.force_profiles:",
)
PANDA_Q9 = "initial_state.q=[0.0,-0.7853981633974483,0.0,-2.356194490192345,0.0,1.5707963267948966,0.7853981633974483,0.02,0.02]"
# The Jaco2 with a 3-D task (x, y, z): three spare joints hold a posture (continuous joints
# 1, 4, 6 among them) in the null space.
KINOVA_XYZ = [
    "robot.task_axes=[x, y, z]",
    "initial_state.ik.position=[0.0, -0.45, 0.1]",
    "task.position.start=[0.0, -0.45, 0.1]",
    "task.position.goal=[0.3, -0.45, 0.1]",
    "impedance.M_d=[2.5, 2.5, 2.5]",
    "impedance.K_d=[250.0, 250.0, 250.0]",
    "task.null_space={stiffness: 2.0, damping: 0.2}",
]
WALL_BANDS = (
    "environment.wall.features=[{along: [0.0, 1.0, 0.0], start: -0.44, end: -0.4315, "
    "depth: 0.001}, {along: [0.0, 1.0, 0.0], start: -0.4315, end: -0.40}]"
)
MUJOCO = "simulation.plant=mujoco"
PUSH_TABLE = (
    "environment.disturbances=[{kind: wrench, frame: tool, force: {kind: table, times: "
    "[0.0, 0.05, 0.1], values: [[0.0, 0.0, 0.0], [10.0, -25.0, 0.0], [0.0, 5.0, 0.0]]}}, "
    "{kind: wrench, frame: link1, torque: {kind: constant, value: [0.0, 0.0, -2.0]}}]"
)
CASES: dict[str, tuple[str, list[str]]] = {
    "dac": (
        "paper/dac_1ms",
        [],
    ),
    "dac_alpha1": ("paper/dac_1ms", ["controller.alpha1=0.5"]),
    "iac_paper": (
        "paper/iac_1ms",
        [],
    ),
    "iac_base": (
        "planar3/iac",
        [],
    ),
    "iac_kd_paper": ("paper/iac_1ms", ["controller.kd_space=paper"]),
    "iac_kd_joint": ("paper/iac_1ms", ["controller.kd_space=joint"]),
    "iac_frozen": ("paper/iac_1ms", ["controller.adapt=false"]),
    "iac_leak": ("paper/iac_1ms", ["controller.integral_leak=20.0"]),
    "iac_hold": (
        "paper/iac_1ms",
        ["controller.integral_hold_below=40.0"],
    ),
    "baseline": ("paper/baseline_1ms", []),
    "impedance": (
        "zoo/impedance",
        [],
    ),
    "impedance_plain": (
        "zoo/impedance",
        ["controller.coriolis=false", "controller.force_feedforward=false"],
    ),
    "admittance": (
        "zoo/admittance",
        [],
    ),
    "parallel": (
        "zoo/parallel",
        ["controller.KF=0.0001"],
    ),
    "hybrid": ("zoo/hybrid", []),
    "seraji_colbert": (
        "zoo/seraji_colbert",
        ["controller.kp=0.0002"],
    ),
    # ---- the discretization rules (controllers/rules.py), each law, each non-default rule;
    # with a leak and with conditional integration for the IAC's ∫Δf, α_i1 ≠ 0 for the DAC's
    **{
        f"{law}_integral_{rule}": (
            f"zoo/{law}",
            [f"controller.integral_rule={rule}"],
        )
        for law in ("parallel", "hybrid", "seraji_colbert", "admittance")
        for rule in ("backward", "trapezoid")
    },
    **{
        f"iac_integral_{rule}{name}": (
            "paper/iac_1ms",
            [f"controller.integral_rule={rule}", *extra],
        )
        for rule in ("backward", "trapezoid")
        for name, extra in (
            ("", []),
            ("_leak", ["controller.integral_leak=20.0"]),
            ("_hold", ["controller.integral_hold_below=0.02"]),  # f_e crosses it at ~0.12 s
        )
    },
    **{
        f"{law}_adaptation_{rule}{name}": (
            f"paper/{law}_1ms",
            [f"controller.adaptation_rule={rule}", *extra],
        )
        for law in ("iac", "dac")
        for rule in ("backward", "trapezoid")
        for name, extra in (("", []), *((("_alpha1", ["controller.alpha1=0.5"]),) * (law == "dac")))
    },
    "noise": (
        "paper/iac_1ms",
        ["environment.sensor.noise_std=0.3", "environment.sensor.seed=3"],
    ),
    **{
        f"sensor_{kind}": (
            "paper/dac_1ms",
            [FAULTS[kind], "environment.sensor.noise_std=0.2"],
        )
        for kind in ("bias", "lowpass", "delay", "quantization", "saturation")
    },
    "sensor_dropout": (
        "paper/dac_1ms",
        [FAULTS["dropout"]],
    ),
    "actuator_saturation": (
        "paper/iac_1ms",
        [FAULTS["torque_saturation"]],
    ),
    "actuator_rate_limit": ("paper/iac_1ms", [FAULTS["rate_limit"]]),
    "actuator_delay": ("paper/iac_1ms", [FAULTS["command_delay"]]),
    "stiffness_constant": (
        "paper/dac_1ms",
        ["environment.stiffness={kind: constant, value: 8000.0}"],
    ),
    "stiffness_table": (
        "paper/iac_1ms",
        [
            "environment.stiffness={kind: table, times: [0.0, 0.1, 0.2], values: [9000.0, 12000.0, 10000.0]}"
        ],
    ),
    "constant_profiles": (
        "paper/dac_1ms",
        [
            "task.position={kind: constant, position: [0.432, -0.432]}",
            "task.force={kind: constant, value: 20.0}",
        ],
    ),
    "delayed_profiles": (
        "paper/iac_1ms",
        [
            "task.position.start_time=0.05",
            "task.position.duration=0.5",
            "task.force.start_time=0.02",
            "task.force.duration=0.3",
        ],
    ),
    "ur5": (
        "ur5/iac",
        [],
    ),
    "payload": ("paper/payload_iac_1ms", []),
    "controller_urdf": (
        "paper/payload_dac_1ms",
        [f"robot.controller_urdf={CONFIGS.parent / 'urdf' / 'puma560_planar.urdf'}"],
    ),
    "joint_friction": (
        "paper/iac_1ms",
        ["robot.joint_friction={viscous: [0.8, 0.5], coulomb: [0.4, 0.2]}"],
    ),
    "panda_locked": ("panda/iac", []),
    "panda_free_fingers": (
        "panda/baseline",
        ["robot.locked_joints={}", "robot.mimic=independent", PANDA_Q9],
    ),
    "null_space_posture": (
        "planar3/position_only_iac",
        ["task.null_space.posture=[-0.9, 1.4, -0.4]"],
    ),
    "wall_friction": ("contact/friction_dac", []),
    "wall_retreat": (
        "paper/dac_1ms",
        ["environment.wall.retreat={times: [0.0, 0.05, 0.1], values: [0.0, 0.002, 0.0]}"],
    ),
    "wall_features": (
        "paper/iac_1ms",
        [WALL_BANDS],
    ),
    "joint_limits_ignore": (
        "paper/dac_1ms",
        ["simulation.joint_limits=ignore"],
    ),
    "singularity_damped": (
        "panda/iac",
        ["simulation.singularity=damped"],
    ),
    "engine_python": ("paper/dac_1ms", ["simulation.engine=python"]),
    # ---- the URDF's joint dynamics (robot.urdf_dynamics): damping and Coulomb friction from
    # the URDF (the paper's arm with <dynamics> declared; the double pendulum's damping), the
    # switch off, and robot.joint_friction replacing the URDF's values
    "urdf_dynamics_apply": (
        "paper/iac_1ms",
        [
            f"robot.urdf={CONFIGS.parent / 'tests' / 'data' / 'urdf' / 'puma560_planar_dynamics.urdf'}"
        ],
    ),
    "urdf_dynamics_double_pendulum": ("double_pendulum/iac", []),
    "urdf_dynamics_ignore": (
        "double_pendulum/iac",
        ["robot.urdf_dynamics=ignore"],
    ),
    "urdf_dynamics_replaced": (
        "double_pendulum/dac",
        ["robot.joint_friction={viscous: [0.2, 0.1], coulomb: 0.05}"],
    ),
    # Continuous joints (nq ≠ nv): the Jaco2's joints 1, 4, 6 integrate on the manifold.
    "kinova_iac": ("kinova/iac", []),
    "kinova_baseline": ("kinova/baseline", []),
    "kinova_admittance": (  # q_r ⊕ T_s q̇_r and q_r ⊖ q in the joint PD
        "kinova/baseline",
        [
            "controller={kind: admittance, M: [2.5, 2.5, 2.5, 0.1, 0.1, 0.1], "
            "D: [50.0, 50.0, 50.0, 2.0, 2.0, 2.0], K: [250.0, 250.0, 0.0, 10.0, 10.0, 10.0]}"
        ],
    ),
    "kinova_null_space_baseline": ("kinova/baseline", KINOVA_XYZ),  # q₀ ⊖ q
    # Curved surfaces (environment.surface, issue 20 part 3): the turning S on both engines.
    "surface_cylinder_dac": (
        "surface/cylinder_dac",
        [],
    ),
    "surface_cylinder_iac": ("surface/cylinder_iac", []),
    "surface_cylinder_baseline": ("surface/cylinder_baseline", []),
    "surface_cylinder_no_ramp": ("surface/cylinder_dac", ["task.position.ramp=0.0"]),
    "surface_cylinder_friction": (
        "surface/cylinder_iac",
        ["environment.friction={mu: 0.3, slip_speed: 0.001}"],
    ),
    "surface_sphere_iac": (
        "surface/sphere_iac",
        [],
    ),
    "surface_plane": (
        "paper/dac_1ms",
        [
            "environment.wall=null",
            "environment.surface={kind: plane, point: [0.432, 0.0, 0.0], normal: [-1.0, 0.0, 0.0]}",
        ],
    ),
    # ---- free space and disturbances on the plant (issue 20, parts 1 and 2). The wall, its
    # K_e and B_e are optional now: every wall case covers them on, this one off.
    "free_space": (
        "free/paper_iac",
        [],
    ),
    "push_sine_free_space": (
        "push/ur5_impedance",
        [],
    ),
    "push_phase_and_pulse_on_the_wall": (
        "paper/dac_1ms",
        [
            "environment.disturbances=[{kind: wrench, frame: link2, force: {kind: sine, "
            "amplitude: [30.0, -20.0, 0.0], frequency: 7.0, phase: 0.4, start: 0.05}, torque: "
            "{kind: step, value: [0.0, 0.0, 3.0], start: 0.03, end: 0.12}}]",
        ],
    ),
    "push_table_substeps": (
        "paper/iac_1ms",
        [
            "simulation.substeps=3",
            PUSH_TABLE,
        ],
    ),
    # ---- MuJoCo's plant (simulation.plant: mujoco) driven from C++: DAC and IAC on the
    # matched and the native contact (K_e(t) of eq. 24 once a period), its integrators and
    # meshes, disturbances through xfrc_applied, curved surfaces, friction, a retreating wall,
    # continuous joints and free space
    "mujoco_dac_matched": ("paper/dac_1ms", [MUJOCO]),
    "mujoco_iac_matched": ("paper/iac_1ms", [MUJOCO]),
    "mujoco_dac_native": ("paper/dac_1ms", [MUJOCO, "simulation.mujoco.contact=native"]),
    "mujoco_iac_native_solref": (
        "paper/iac_1ms",
        [
            MUJOCO,
            "simulation.mujoco={contact: native, solref: [0.005, 1.0], "
            "solimp: [0.9, 0.95, 0.001, 0.5, 2]}",
        ],
    ),
    "mujoco_implicitfast_substeps": (
        "paper/iac_1ms",
        [MUJOCO, "simulation.mujoco.integrator=implicitfast", "simulation.substeps=2"],
    ),
    "mujoco_meshes_off": ("ur5/iac", [MUJOCO, "simulation.mujoco.meshes=false"]),
    "mujoco_push_table_substeps": (
        "paper/iac_1ms",
        [MUJOCO, "simulation.substeps=3", PUSH_TABLE],
    ),
    "mujoco_push_free_space": ("push/ur5_impedance", [MUJOCO]),
    "mujoco_cylinder": ("surface/cylinder_iac", [MUJOCO]),
    "mujoco_sphere": ("surface/sphere_iac", [MUJOCO]),
    "mujoco_friction": ("contact/friction_dac", [MUJOCO]),
    "mujoco_retreat": (
        "paper/dac_1ms",
        [MUJOCO, "environment.wall.retreat={times: [0.0, 0.05, 0.1], values: [0.0, 0.002, 0.0]}"],
    ),
    "mujoco_kinova": ("kinova/iac", [MUJOCO]),
    "mujoco_free_space": ("free/paper_iac", [MUJOCO]),
}


def _literals(annotation) -> list:
    import typing

    if typing.get_origin(annotation) is typing.Literal:
        return list(typing.get_args(annotation))
    return [v for arg in typing.get_args(annotation) for v in _literals(arg)]


def _submodels(annotation) -> list:
    import typing

    from pydantic import BaseModel

    if isinstance(annotation, type) and issubclass(annotation, BaseModel):
        return [annotation]
    return [m for arg in typing.get_args(annotation) for m in _submodels(arg)]


def _option_keys(model, prefix: str) -> set[str]:
    """The options of a pydantic model: Literal values, bools both ways, optional features on."""
    keys: set[str] = set()
    for name, field in model.model_fields.items():
        path, ann, default = f"{prefix}.{name}", field.annotation, field.default
        for value in _literals(ann):
            keys.add(f"{path}={str(value).lower() if isinstance(value, bool) else value}")
        if ann is bool:
            keys |= {f"{path}=true", f"{path}=false"}
        if (not field.is_required() and default is None) or field.default_factory is not None:
            keys.add(path)
        if not isinstance(default, bool) and isinstance(default, (int, float)) and default == 0:
            keys.add(f"{path}!=0")
        for sub in _submodels(ann):
            keys |= _option_keys(sub, path)
    return keys


def all_options() -> set[str]:
    """Every option the schema and the built-in plug-ins declare (see CASES)."""
    from impedance_lab import plugins
    from impedance_lab.config import schema

    keys: set[str] = set()
    for registry in (
        plugins.CONTROLLERS,
        plugins.SENSORS,
        plugins.ACTUATORS,
        plugins.STIFFNESS_PROFILES,
        plugins.POSITION_PROFILES,
        plugins.FORCE_PROFILES,
        plugins.SURFACES,
        plugins.DISTURBANCE_PROFILES,
    ):
        for kind in registry.builtin_kinds():
            prefix = f"{registry.group}:{kind}"
            keys |= {prefix} | _option_keys(registry.get(kind).Config, prefix)
    keys |= _option_keys(schema.RobotConfig, "robot")
    keys |= _option_keys(schema.EnvironmentConfig, "environment")
    keys |= _option_keys(schema.SimulationConfig, "simulation")
    keys |= {"task.null_space"} | _option_keys(schema.NullSpaceConfig, "task.null_space")
    return keys


def _values(value) -> list:
    return list(value) if isinstance(value, (list, tuple)) else [value]


def _is_on(value) -> bool:
    """An optional feature is on: set, and not an empty list, dict or all-zero vector."""
    if value is None:
        return False
    if isinstance(value, (list, tuple, dict, str)):
        return len(value) > 0
    return True


def _options_set(model, prefix: str, plugin: bool = False) -> set[str]:
    """The options a loaded config model uses (the keys of :func:`_option_keys`, read from the
    values: each Literal value it has, each bool as it is, each optional feature that is on,
    each numeric default of 0 that is not), its submodels' too; a plug-in's ``kind`` is its
    prefix, not an option."""
    keys: set[str] = set()
    for name, field in type(model).model_fields.items():
        if plugin and name == "kind":
            continue
        path, ann, default = f"{prefix}.{name}", field.annotation, field.default
        value = getattr(model, name)
        literals = _literals(ann)
        for v in _values(value):
            if not isinstance(v, bool) and any(v == lit for lit in literals):
                keys.add(f"{path}={v}")
        if ann is bool or (isinstance(value, bool) and any(isinstance(x, bool) for x in literals)):
            keys.add(f"{path}={str(bool(value)).lower()}")
        optional = (not field.is_required() and default is None) or (
            field.default_factory is not None
        )
        if optional and _is_on(value):
            keys.add(path)
        if not isinstance(default, bool) and isinstance(default, (int, float)) and default == 0:
            if value is not None and np.any(np.asarray(value, float) != 0):
                keys.add(f"{path}!=0")
        subs = tuple(_submodels(ann))
        for item in _values(value):
            if subs and isinstance(item, subs):
                keys |= _options_set(item, path)
    return keys


def _section(cfg, dotted: str):
    node = cfg
    for part in dotted.split("."):
        node = getattr(node, part, None) if node is not None else None
    return node


def options_covered(name: str, overrides: list[str]) -> set[str]:
    """Every option (see :func:`all_options`) the config ``name`` with ``overrides`` uses,
    read from its loaded config: each plug-in section's kind and options, and the options of
    the robot, environment, simulation and null-space sections."""
    from impedance_lab import plugins

    cfg = load_config(CONFIGS / f"{name}.yaml", overrides)
    parts = [(plugins.REGISTRIES[k], _section(cfg, k)) for k in plugins.REGISTRIES]
    parts += [
        (r, item) for k, r in plugins.LIST_REGISTRIES.items() for item in _section(cfg, k) or []
    ]
    for key, item_key, registry in plugins.ITEM_REGISTRIES:
        parts += [(registry, getattr(item, item_key, None)) for item in _section(cfg, key) or []]
    keys: set[str] = set()
    for registry, section in parts:
        if section is not None and isinstance(getattr(section, "kind", None), str):
            prefix = f"{registry.group}:{section.kind}"
            keys |= {prefix} | _options_set(section, prefix, plugin=True)
    for dotted in ("robot", "environment", "simulation", "task.null_space"):
        section = _section(cfg, dotted)
        if dotted == "task.null_space" and section is not None:
            keys.add(dotted)
        if section is not None:
            keys |= _options_set(section, dotted)
    return keys


def test_every_option_has_an_equivalence_case():
    """Each option the schema declares (a Literal value, a bool, an optional feature, a
    built-in kind) is used by the loaded config of a case of CASES (read from the config the
    case runs, not from a label): a new option without a case fails here."""
    covered = set().union(*(options_covered(name, ov) for name, ov in CASES.values()))
    missing = all_options() - covered
    assert not missing, f"options without an equivalence case: {sorted(missing)}"


@pytest.mark.parametrize("case", sorted(CASES))
def test_each_option_agrees_on_both_engines(case):
    """A 0.2 s run of the case on the compiled engine (every part compiled) and on the Python
    engine: the same status, reason and steps, every signal, adaptive state, applied torque
    and friction force within 1e-9 (the friction on the scale of the contact force)."""
    name, overrides = CASES[case]
    if MUJOCO in overrides:
        pytest.importorskip("mujoco", reason="the mujoco extra is not installed")
    overrides = [*overrides, "task.duration=0.2"]
    reference = simulate(_experiment(name, overrides))
    exp = _experiment(name, overrides)
    if exp.engine == "compiled":
        assert unsupported_reason(exp) is None
    result = exp.run()
    _assert_same_run(reference, result)
    assert reference.states.keys() == result.states.keys()
    for key, values in reference.states.items():
        assert _close(values, result.states[key]) <= 1e-9, key
    for key in ("tau_applied", "f_friction"):
        a, b = getattr(reference, key), getattr(result, key)
        assert (a is None) == (b is None), key
        if a is None:
            continue
        if key == "f_friction":  # a part of the contact force: on its scale (a frictionless
            # curved surface on MuJoCo's plant logs round-off, 1e-16 N, of f_e + f_n n)
            scale = max(float(np.max(np.abs(a), initial=0)), float(np.max(reference.f_e)))
            assert float(np.max(np.abs(a - b), initial=0)) <= 1e-9 * scale, key
        else:
            assert _close(a, b) <= 1e-9, key


def test_the_panda_with_free_fingers_runs_compiled(rng):
    """The issue's repro: the Panda with its fingers free (PrismaticUnaligned, axis 0 −1 0):
    its compiled model gives Pinocchio's ABA, RNEA, J, J̇ and regressor, and it runs 0.3 s on
    the compiled engine with status ok, as on the Python engine."""
    overrides = ["robot.locked_joints={}", "robot.mimic=independent", PANDA_Q9, "task.duration=0.3"]
    exp = _experiment("panda/baseline", overrides)
    kinds = {j.shortname() for j in exp.plant.robot.model.joints[1:]}
    assert "JointModelPrismaticUnaligned" in kinds
    _assert_compiled_robot_matches(exp.plant.robot, rng, q_range=1.0)
    result = exp.run()
    assert result.meta["engine"] == "compiled" and result.status == "ok", result.reason
    _assert_same_run(simulate(_experiment("panda/baseline", overrides)), result)


def test_unaligned_joint_axes_match_pinocchio_and_agree(tmp_path, rng):
    """A spatial arm with axes (0, 0, −1), (0, 1, 1)/√2 and an unaligned prismatic joint:
    the compiled robot gives Pinocchio's ABA, RNEA, J, J̇ and regressor, and a closed-loop
    run agrees with the Python engine to 1e-9."""
    from impedance_lab.robot.model import RobotModel

    from .conftest import ROOT

    urdf = ROOT / "tests" / "data" / "urdf" / "unaligned3.urdf"
    robot = RobotModel.from_urdf(urdf, "tool", ["x", "y", "z"], (0.0, 0.0, -9.81))
    kinds = [j.shortname() for j in robot.model.joints[1:]]
    assert kinds == ["JointModelRevoluteUnaligned"] * 2 + ["JointModelPrismaticUnaligned"]
    _assert_compiled_robot_matches(robot, rng, q_range=0.4)
    q0 = [0.3, 0.4, 0.1]
    x0 = robot.task_position(np.array(q0))
    cfg = tmp_path / "unaligned.yaml"
    cfg.write_text(
        "name: unaligned\n"
        f"robot: {{urdf: {urdf}, tool_frame: tool, task_axes: [x, y, z], gravity: [0.0, 0.0, -9.81]}}\n"
        f"initial_state: {{q: {q0}, on_wall: false}}\n"
        "environment:\n"
        f"  wall: {{point: [{x0[0] + 0.002}, 0.0, 0.0], normal: [-1.0, 0.0, 0.0]}}\n"
        "  stiffness: {kind: constant, value: 5000.0}\n"
        "  damping: 5.0\n"
        "task:\n  duration: 0.2\n"
        f"  position: {{kind: constant, position: {[float(v) for v in x0]}}}\n"
        "  force: {kind: constant, value: 5.0}\n"
        "impedance: {M_d: [1.0, 1.0, 1.0], K_d: [200.0, 200.0, 200.0]}\n"
        "controller: {kind: baseline}\n"
        "simulation: {dt: 0.001, joint_limits: ignore}\n"
    )
    build = lambda: build_experiment(load_config(cfg), str(cfg))  # noqa: E731
    result = build().run()
    assert result.meta["engine"] == "compiled", result.meta["engine"]
    reference = simulate(build())
    _assert_same_run(reference, result)
    assert np.max(result.f_e) > 0.0  # the wall was touched


def test_a_hosted_python_controller_sees_the_python_engines_sample_and_target():
    """A Python controller without a C++ law, hosted in the compiled loop (the trampoline),
    is given the same Sample (every TaskKinematics field) and Target at every period as on
    the Python engine, to 1e-9, and its states are logged under their names."""
    from impedance_lab.controllers import Controller

    class Recorder(Controller):
        name = "recorder"

        def __init__(self, inner):
            super().__init__(inner.robot, inner.dt)
            self.inner, self.seen = inner, []

        def reset(self, sample, target):
            self.inner.reset(sample, target)

        def compute(self, sample, target):
            self.seen.append((sample, target))
            return self.inner.compute(sample, target)

        def state_norms(self):
            return self.inner.state_norms()

    runs = []
    for engine in ("python", "compiled"):
        exp = _experiment("paper/dac_1ms", ["task.duration=0.05", f"simulation.engine={engine}"])
        exp.controller = Recorder(exp.controller)
        result = exp.run()
        assert result.meta["engine"] == engine
        runs.append((result, exp.controller.seen))
    (reference, seen_py), (result, seen_c) = runs
    _assert_same_run(reference, result)
    assert (
        result.states.keys()
        == reference.states.keys()
        == {"norm_f_a", "norm_A", "norm_B", "norm_K_a"}
    )
    assert len(seen_py) == len(seen_c) == reference.steps
    for (s_py, t_py), (s_c, t_c) in zip(seen_py, seen_c, strict=True):
        assert s_py.t == s_c.t
        for a, b in zip((*s_py[1:6], *s_py.kinematics), (*s_c[1:6], *s_c.kinematics), strict=True):
            np.testing.assert_allclose(b, a, rtol=1e-9, atol=1e-12)
        for a, b in zip(t_py, t_c, strict=True):
            np.testing.assert_allclose(b, a, rtol=1e-9, atol=1e-12)


def test_stop_kinds_are_one_enumeration_on_both_engines():
    """The compiled engine's StopKind (nb::enum_) and the Python engine's StopKind have the
    same names, so a stop crosses over by name (no integer map), and Result.status follows
    from the kind: ok, stopped for a joint limit, diverged otherwise."""
    from impedance_lab.simulation.stop import StopKind

    compiled = set(ENGINE.loop.StopKind.__members__)
    assert compiled == {kind.name for kind in StopKind}
    assert {k.name: k.status for k in StopKind if k is not StopKind.interrupted} == {
        "ok": "ok",
        "singular": "diverged",
        "torque_nonfinite": "diverged",
        "torque_bound": "diverged",
        "state_nonfinite": "diverged",
        "speed_bound": "diverged",
        "joint_limit": "stopped",
    }


def _package_import_graph() -> dict[str, set[str]]:
    """Every module of the package to the package modules it imports, read with ``ast``: every
    import statement anywhere in the file (inside functions and methods too), a relative one
    resolved; a module's import of ``pkg.mod`` counts as one of ``pkg`` too (its package's
    ``__init__`` runs first), except of the packages the module is itself in (they are being
    initialized already). Imports under ``if TYPE_CHECKING:`` never run and are left out."""
    import ast

    from .conftest import ROOT

    src = ROOT / "src"
    files = {
        ".".join(p.relative_to(src).with_suffix("").parts).removesuffix(".__init__"): p
        for p in (src / "impedance_lab").rglob("*.py")
    }

    def type_checking_only(tree: ast.AST) -> set[int]:
        skip: set[int] = set()
        for node in ast.walk(tree):
            if isinstance(node, ast.If) and "TYPE_CHECKING" in ast.unparse(node.test):
                skip |= {id(n) for stmt in node.body for n in ast.walk(stmt)}
        return skip

    graph: dict[str, set[str]] = {}
    for name, path in files.items():
        package = name if path.name == "__init__.py" else name.rpartition(".")[0]
        tree = ast.parse(path.read_text())
        skip = type_checking_only(tree)
        found: set[str] = set()
        for node in ast.walk(tree):
            if id(node) in skip:
                continue
            if isinstance(node, ast.Import):
                found |= {a.name for a in node.names}
            elif isinstance(node, ast.ImportFrom):
                base = node.module or ""
                if node.level:
                    parts = package.split(".")[: len(package.split(".")) - node.level + 1]
                    base = ".".join([*parts, base] if base else parts)
                found.add(base)
                found |= {f"{base}.{a.name}" for a in node.names}  # `from . import x`
        parents = {m.rsplit(".", i)[0] for m in found for i in range(1, m.count(".") + 1)}
        own = {name.rsplit(".", i)[0] for i in range(1, name.count(".") + 1)}  # initializing
        graph[name] = {m for m in found | parents if m in files and m != name and m not in own}
    return graph


def _cycles_through(graph: dict[str, set[str]], start: str) -> list[list[str]]:
    """The import paths from ``start`` back to itself through the simulation package's modules
    (depth first, each module once)."""
    out, stack = [], [(start, [start])]
    seen: set[str] = set()
    while stack:
        node, path = stack.pop()
        for nxt in graph.get(node, ()):
            if nxt == start:
                out.append([*path, start])
            elif nxt not in seen and nxt.startswith("impedance_lab.simulation"):
                seen.add(nxt)
                stack.append((nxt, [*path, nxt]))
    return out


def test_no_simulation_module_imports_itself_back_even_lazily():
    """No module of impedance_lab.simulation is on an import circle of simulation modules
    (the package's ``__init__`` included), counting imports inside functions (the old compiled.py →
    experiment.py → simulator.py → experiment.py, lazy imports in Experiment.run, is gone);
    compiled.py and simulator.py never import one another, only engines.py imports both, and
    compiled.py and its context import no concrete plug-in."""
    graph = _package_import_graph()
    sim = "impedance_lab.simulation"
    modules = [m for m in graph if m.startswith(sim + ".")]
    assert {f"{sim}.{m}" for m in ("experiment", "simulator", "compiled", "engines")} <= set(
        modules
    )
    for module in modules:
        assert _cycles_through(graph, module) == [], module
    importers = {m for m in modules if {f"{sim}.simulator", f"{sim}.compiled"} <= graph[m]}
    assert importers == {f"{sim}.engines"}
    assert f"{sim}.simulator" not in graph[f"{sim}.compiled"]
    assert f"{sim}.compiled" not in graph[f"{sim}.simulator"]
    concrete = ("controllers", "environment", "actuators", "trajectories", "robot.parameters")
    for module in (f"{sim}.compiled", f"{sim}.context"):
        assert not {m for m in graph[module] if any(f"impedance_lab.{c}" in m for c in concrete)}


def test_the_import_graph_reader_sees_an_import_inside_a_function():
    """The graph behind the circle test counts imports inside functions: experiment.py's own
    lazy imports (e.g. of the robot model) appear in it, so a lazy engine import would too."""
    graph = _package_import_graph()
    lazy = {
        m for m in graph["impedance_lab.config.loading"] if m.startswith("impedance_lab.plugins")
    }
    assert lazy == {"impedance_lab.plugins"}  # _kind_keeps_keys imports it in its body


# ------------------------------------------------------------------ continuous joints (nq ≠ nv)
@pytest.mark.parametrize("name", ["kinova/iac", "kinova/baseline"])
def test_the_kinova_runs_compiled_and_equals_python(name):
    """The Jaco2 (continuous joints, nq = 9 ≠ nv = 6) runs its whole 3 s on the compiled
    engine (no fallback), status ok, and every signal equals the Python engine's to 1e-9."""
    exp = _experiment(name)
    assert exp.plant.robot.nq == 9 and unsupported_reason(exp) is None
    result = exp.run()
    assert result.meta["engine"] == "compiled" and result.status == "ok", result.reason
    _assert_same_run(simulate(_experiment(name)), result)


# ------------------------------------------------------------------ the stubs
def test_the_engine_stubs_are_what_stubgen_makes_of_the_built_engine(tmp_path):
    """src/impedance_lab/_engine/*.pyi are exactly what nanobind's stubgen writes for the
    built engine (``python -m nanobind.stubgen -m impedance_lab._engine -r -O DIR``, the
    command docs/architecture.md gives): a binding changed without regenerating them, or
    stubs edited by hand, fail here, naming the file and its first differing line. (An engine
    built from older sources than the checkout's fails too: rebuild it.)"""
    import difflib
    import subprocess
    import sys

    from .conftest import ROOT

    pytest.importorskip("nanobind.stubgen")
    if engine_module() is None:
        pytest.skip("the compiled engine is not built here")
    subprocess.run(
        [sys.executable, "-m", "nanobind.stubgen", "-m", "impedance_lab._engine", "-r", "-q",
         "-O", str(tmp_path)],
        check=True, capture_output=True, text=True, timeout=300,
    )  # fmt: skip
    made = {p.name: p.read_text() for p in (tmp_path / "_engine").glob("*.pyi")}
    kept = {p.name: p.read_text() for p in (ROOT / "src/impedance_lab/_engine").glob("*.pyi")}
    assert sorted(made) == sorted(kept)
    for name, text in kept.items():
        diff = list(difflib.unified_diff(text.splitlines(), made[name].splitlines(), lineterm=""))
        lines = [d for d in diff[2:] if d[:1] in "+-"]
        hint = (
            "the built engine lacks what the stubs declare: it was built from older sources, "
            "rebuild it (pip install -e . --no-build-isolation)"
            if lines and all(d.startswith("-") for d in lines)
            else "regenerate the stubs: python -m nanobind.stubgen -m impedance_lab._engine -r "
            "-O src/impedance_lab"
        )
        assert not diff, f"_engine/{name} differs from stubgen's output ({hint}):\n" + "\n".join(
            diff[:12]
        )
