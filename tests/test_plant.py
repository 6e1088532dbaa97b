"""The plant's joint friction from the URDF's own ``<dynamics damping friction>``
(``robot.urdf_dynamics``, config/plant.py and simulation/plant.py): what Pinocchio reads, the
energy it dissipates, the regularized Coulomb law, ``ignore``, the precedence of
``robot.joint_friction``, the reduced (locked) model and what metrics.json lists."""

from __future__ import annotations

import json
import re

import numpy as np
import pinocchio as pin
import pytest

from impedance_lab.config import build_experiment, build_plant, load_config
from impedance_lab.robot import RobotModel
from impedance_lab.robot.loading import stock_robot_urdf
from impedance_lab.simulation import Plant

from .conftest import CONFIGS, ROOT

DYN_URDF = ROOT / "tests" / "data" / "urdf" / "puma560_planar_dynamics.urdf"
B_URDF, TC_URDF = np.array([0.8, 0.5]), np.array([0.4, 0.2])  # as the file declares
SLIP = 0.01  # [rad/s], robot.joint_friction.slip_speed's default
PAPER_IAC = CONFIGS / "paper" / "iac_1ms.yaml"
PANDA_IAC = CONFIGS / "panda" / "iac.yaml"
SHORT = ["task.position.duration=3.0", "task.force.duration=3.0"]  # the paper's profiles
PANDA_Q9 = (
    "initial_state.q=[0.0,-0.7853981633974483,0.0,-2.356194490192345,0.0,"
    "1.5707963267948966,0.7853981633974483,0.02,0.02]"
)


def _experiment(path, overrides=()):
    return build_experiment(load_config(path, list(overrides)), str(path))


def _plant(path, overrides=()):
    """The plant robot and its joint friction as the config builds them."""
    return _experiment(path, overrides).plant


def test_pinocchio_reads_the_panda_dynamics_and_its_aba_ignores_them():
    """Pinocchio reads the Panda's damping="0.003" (arm) and "0.3" (fingers) into
    model.damping and friction="0.0" into model.friction, and its ABA does not apply either:
    the plant's joint friction is the only place they act (no double counting)."""
    model = pin.buildModelFromXML(stock_robot_urdf("panda").read_text())
    np.testing.assert_array_equal(model.damping, [0.003] * 7 + [0.3, 0.3])
    np.testing.assert_array_equal(model.friction, np.zeros(9))
    frictionless = pin.Model(model)
    frictionless.damping[:] = 0.0
    q, v, tau = pin.neutral(model), np.linspace(-2.0, 2.0, 9), np.zeros(9)
    a = pin.aba(model, model.createData(), q, v, tau)
    a0 = pin.aba(frictionless, frictionless.createData(), q, v, tau)
    np.testing.assert_array_equal(a, a0)


def test_a_free_swinging_arm_loses_energy_at_the_urdf_friction_power():
    """The unactuated arm of a URDF declaring damping c and friction τ_c swings freely (no
    wall): E(0) − E(T) = ∫ Σ (c q̇² + τ_c q̇²/sqrt(q̇² + ω_s²)) dt along the run, to the
    integration accuracy (relative 1e-7), and the dissipated energy is substantial."""
    plant = _plant(PAPER_IAC, [f"robot.urdf={DYN_URDF}"])
    robot, jf = plant.robot, plant.joint_friction
    free = Plant(robot, None, 1, jf)
    dt, steps = 5e-4, 4000
    y = np.array([-1.0, 1.2, 0.0, 0.0])
    energy, power = [], []
    for k in range(steps + 1):
        q, dq = y[:2], y[2:]
        energy.append(robot.kinetic_energy(q, dq) + robot.potential_energy(q))
        power.append(float(-dq @ jf.torque(dq)))  # dissipated [W]
        if k < steps:
            y = free.step(k * dt, y, np.zeros(2), dt)
    p = np.array(power)
    dissipated = dt / 3.0 * (p[0] + p[-1] + 4.0 * p[1:-1:2].sum() + 2.0 * p[2:-1:2].sum())
    lost = energy[0] - energy[-1]
    assert dissipated > 10.0  # [J]: the friction matters over the 2 s swing (17 J)
    assert abs(lost - dissipated) <= 1e-7 * dissipated, (lost, dissipated)


def test_urdf_coulomb_friction_is_the_regularized_law(rng):
    """The joint friction built from the URDF's damping b and friction τ_c gives
    τ_f = −b q̇ − τ_c q̇/sqrt(q̇² + ω_s²) with ω_s = 0.01 rad/s at sampled speeds (1e-15),
    which tends to −b q̇ − τ_c sign(q̇) far above ω_s."""
    jf = _plant(PAPER_IAC, [f"robot.urdf={DYN_URDF}"]).joint_friction
    np.testing.assert_array_equal(jf.viscous, B_URDF)
    np.testing.assert_array_equal(jf.coulomb, TC_URDF)
    assert jf.slip_speed == SLIP and jf.sources == ("urdf", "urdf")
    for dq in rng.uniform(-0.05, 0.05, size=(20, 2)):
        law = -B_URDF * dq - TC_URDF * dq / np.sqrt(dq**2 + SLIP**2)
        np.testing.assert_allclose(jf.torque(dq), law, rtol=1e-15, atol=0)
    fast = np.array([30.0, -40.0])
    np.testing.assert_allclose(jf.torque(fast), -B_URDF * fast - TC_URDF * np.sign(fast), rtol=1e-6)


def test_ignore_gives_exactly_the_frictionless_run(tmp_path):
    """``robot.urdf_dynamics: ignore`` on a URDF declaring damping runs bit for bit as the same
    URDF without its <dynamics> elements; ``apply`` differs from both."""
    text = DYN_URDF.read_text()
    bare = tmp_path / "bare.urdf"
    bare.write_text(re.sub(r"<dynamics[^>]*/>", "", text))
    short = ["task.duration=0.1", *SHORT]
    ignored = _experiment(
        PAPER_IAC, [f"robot.urdf={DYN_URDF}", "robot.urdf_dynamics=ignore", *short]
    )
    plain = _experiment(PAPER_IAC, [f"robot.urdf={bare}", *short])
    applied = _experiment(PAPER_IAC, [f"robot.urdf={DYN_URDF}", *short])
    assert ignored.plant.joint_friction is None and plain.plant.joint_friction is None
    a, b, c = ignored.run(), plain.run(), applied.run()
    np.testing.assert_array_equal(a.q, b.q)
    np.testing.assert_array_equal(a.f_e, b.f_e)
    np.testing.assert_array_equal(a.tau, b.tau)
    assert np.abs(c.q - a.q).max() > 0


def test_the_papers_arm_declares_no_joint_dynamics():
    """The paper's arm is frictionless: its URDF declares no damping or friction, so the paper's
    configs build no joint friction with the default ``apply`` (they do not move)."""
    plant = _plant(PAPER_IAC)
    assert plant.joint_friction is None
    assert not np.any(plant.robot.model.damping) and not np.any(plant.robot.model.friction)


def test_joint_friction_replaces_the_urdf_values_on_every_joint():
    """``robot.joint_friction`` given with a URDF that declares dynamics: the config's values
    act on every joint (the URDF's are not added), sourced ``config``; with a zero config, the
    plant is frictionless although the URDF declares friction."""
    jf = _plant(
        PAPER_IAC, [f"robot.urdf={DYN_URDF}", "robot.joint_friction={viscous: [2.0, 0.0]}"]
    ).joint_friction
    np.testing.assert_array_equal(jf.viscous, [2.0, 0.0])
    np.testing.assert_array_equal(jf.coulomb, [0.0, 0.0])
    assert jf.sources == ("config", "config")
    zero = _plant(PAPER_IAC, [f"robot.urdf={DYN_URDF}", "robot.joint_friction={}"])
    dq = np.array([0.3, -0.7])
    np.testing.assert_array_equal(zero.joint_friction.torque(dq), np.zeros(2))


def test_the_locked_panda_takes_its_remaining_joints_values(tmp_path):
    """A reduced (locked) model keeps the damping of the joints that remain, in their order:
    the Panda with its fingers locked gets 0.003 on its 7 arm joints only; with distinct values
    per joint and its joint 3 locked too, the others keep theirs; with free fingers the fingers'
    0.3 applies."""
    locked = _plant(PANDA_IAC)
    assert locked.robot.nv == 7
    np.testing.assert_array_equal(locked.joint_friction.viscous, [0.003] * 7)
    text = stock_robot_urdf("panda").read_text()
    for k in range(1, 8):
        text = re.sub(
            rf'(<joint name="panda_joint{k}".*?<dynamics[^>]*?)damping="0.003"',
            rf'\g<1>damping="0.00{k}"',
            text,
            count=1,
            flags=re.S,
        )
    urdf = tmp_path / "panda.urdf"
    urdf.write_text(text)
    robot = RobotModel.from_urdf(urdf, "panda_hand", ["x", "y", "z"], (0.0, 0.0, -9.81))
    np.testing.assert_array_equal(robot.model.damping[:7], [0.001 * k for k in range(1, 8)])
    reduced = robot.with_locked_joints(
        ["panda_joint3", "panda_finger_joint1", "panda_finger_joint2"], [0.2, 0.02, 0.02]
    )
    assert list(reduced.model.names[1:]) == [f"panda_joint{k}" for k in (1, 2, 4, 5, 6, 7)]
    np.testing.assert_array_equal(reduced.model.damping, [0.001 * k for k in (1, 2, 4, 5, 6, 7)])
    free = _plant(
        CONFIGS / "panda" / "baseline.yaml",
        ["robot.locked_joints={}", "robot.mimic=independent", PANDA_Q9],
    )
    np.testing.assert_array_equal(free.joint_friction.viscous, [0.003] * 7 + [0.3, 0.3])


def test_the_payload_keeps_the_urdf_friction():
    """A payload (a copy of the model with a heavier last body) keeps the URDF's joint
    dynamics."""
    jf = _plant(
        CONFIGS / "paper" / "payload_iac_1ms.yaml", [f"robot.urdf={DYN_URDF}"]
    ).joint_friction
    np.testing.assert_array_equal(jf.viscous, B_URDF)
    np.testing.assert_array_equal(jf.coulomb, TC_URDF)


def test_metrics_json_lists_the_applied_friction_per_joint(tmp_path):
    """metrics.json lists, per joint name of the plant, the viscous and Coulomb values applied
    and their source: ``urdf`` from the URDF, ``config`` from robot.joint_friction, ``none``
    when ignored."""
    from impedance_lab.cli import main

    def listed(name, *sets):
        out = tmp_path / name
        args = ["run", str(PAPER_IAC), "--out", str(out), "--no-plot"]
        for s in ("task.duration=0.01", *SHORT, f"robot.urdf={DYN_URDF}", *sets):
            args += ["--set", s]
        assert main(args) == 0
        return json.loads((out / "metrics.json").read_text())["joint_friction"]

    assert listed("urdf") == {
        "joint1": {"viscous": 0.8, "coulomb": 0.4, "source": "urdf"},
        "joint2": {"viscous": 0.5, "coulomb": 0.2, "source": "urdf"},
    }
    assert listed("config", "robot.joint_friction={viscous: 1.5}") == {
        "joint1": {"viscous": 1.5, "coulomb": 0.0, "source": "config"},
        "joint2": {"viscous": 1.5, "coulomb": 0.0, "source": "config"},
    }
    assert listed("ignore", "robot.urdf_dynamics=ignore") == {
        "joint1": {"viscous": 0.0, "coulomb": 0.0, "source": "none"},
        "joint2": {"viscous": 0.0, "coulomb": 0.0, "source": "none"},
    }


def test_the_panda_run_lists_its_arm_joints_from_the_urdf():
    """The Panda with fingers locked: the run's meta lists its 7 arm joints with the URDF's
    0.003 N·m·s/rad, and no finger."""
    from impedance_lab.simulation.experiment import run_meta

    listed = run_meta(_experiment(PANDA_IAC))["joint_friction"]
    assert listed == {
        f"panda_joint{k}": {"viscous": 0.003, "coulomb": 0.0, "source": "urdf"} for k in range(1, 8)
    }


def test_a_urdf_with_negative_damping_is_refused(tmp_path):
    """A URDF damping < 0 is refused under robot.urdf (one problem naming the joint) with the
    default ``apply``, and accepted with ``ignore``. (Pinocchio's parser itself refuses a NaN
    damping and a negative friction.)"""
    from impedance_lab.exceptions import ConfigError

    urdf = tmp_path / "bad.urdf"
    urdf.write_text(DYN_URDF.read_text().replace('damping="0.5"', 'damping="-0.1"'))
    with pytest.raises(ConfigError) as info:
        build_plant_and_friction(urdf, [])
    assert len(info.value.problems) == 1
    key, message = info.value.problems[0]
    assert key == "robot.urdf" and message.startswith("joint 'joint2' declares <dynamics damping=")
    assert build_plant_and_friction(urdf, ["robot.urdf_dynamics=ignore"]) is None


def build_plant_and_friction(urdf, overrides):
    """The joint friction the config of the paper's IAC with ``urdf`` builds."""
    from impedance_lab.config.plant import joint_friction, setup

    cfg = load_config(PAPER_IAC, [f"robot.urdf={urdf}", *overrides])
    (plant_robot, *_), ctx = setup(cfg, str(PAPER_IAC))
    assert build_plant(cfg) is not None
    return joint_friction(cfg, ctx, plant_robot)
