"""The compiled engine's MuJoCo plant (``_engine.loop.MujocoPlant``) against the Python one,
its specification (``simulation/mujoco_plant.py``): the same MuJoCo calls in the same order
with the same arithmetic. The whole runs' agreement to 1e-9 on both engines is in
``tests/test_compiled.py`` (its ``mujoco_*`` cases)."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from impedance_lab.config import build_experiment, load_config
from impedance_lab.simulation.compiled import engine_module, prepare, unsupported_reason
from impedance_lab.simulation.simulator import simulate

from .conftest import CONFIGS

ENGINE = engine_module()
pytestmark = pytest.mark.skipif(ENGINE is None, reason="the compiled engine is not built")
mujoco = pytest.importorskip("mujoco", reason="the mujoco extra is not installed")

MUJOCO = "simulation.plant=mujoco"


def _experiment(name: str, overrides: list[str]):
    path = CONFIGS / f"{name}.yaml"
    return build_experiment(load_config(path, [MUJOCO, *overrides]), str(path))


@pytest.mark.parametrize(
    ("name", "overrides"),
    [
        ("paper/dac_1ms", []),  # matched, K_e(t) of eq. 24 once a period
        ("paper/iac_1ms", ["simulation.mujoco.contact=native"]),
        ("paper/iac_1ms", ["simulation.substeps=3", "simulation.mujoco.integrator=implicitfast"]),
        ("contact/friction_dac", []),  # friction cone: the tangential force
        ("surface/cylinder_iac", []),  # a cylinder: the tool is geom 1
        ("surface/sphere_iac", []),
        (
            "paper/dac_1ms",
            [
                "simulation.substeps=2",
                "environment.wall.retreat={times: [0.0, 0.05, 0.1], values: [0.0, 0.002, 0.0]}",
                "environment.disturbances=[{kind: wrench, frame: link2, force: {kind: sine, "
                "amplitude: [30.0, -20.0, 0.0], frequency: 7.0, start: 0.02}}, {kind: wrench, "
                "frame: tool, torque: {kind: constant, value: [0.0, 0.0, 1.0]}}]",
            ],
        ),
        ("kinova/iac", []),  # continuous joints: (cos θ, sin θ) ↔ θ
    ],
)
def test_the_compiled_stage_is_the_python_plant_bit_for_bit(name, overrides):
    """Fed the states and torques of a Python-loop run (0.3 s, through the wall's contact),
    the compiled stage's contact force (normal and vector) and next state equal the Python
    plant's bit for bit at every period, on copies of the same model and data."""
    overrides = [*overrides, "task.duration=0.3"]
    reference = simulate(_experiment(name, overrides))
    exp = _experiment(name, overrides)
    prepared = prepare(exp)
    assert not isinstance(prepared, str), prepared
    stage, plant = prepared.loop.plant, exp.plant
    assert type(stage).__name__ == "MujocoPlant"
    tau = reference.tau_applied if reference.tau_applied is not None else reference.tau
    nq, touching = plant.robot.nq, 0
    y = np.concatenate([exp.q0, exp.dq0])
    for k in range(reference.steps):
        t = k * exp.dt
        q, dq = y[:nq].copy(), y[nq:].copy()
        ours = plant.contact(t, q, dq)
        fn, on_robot, _ = stage.sample(k, q, dq)
        assert fn == ours.normal_force and np.array_equal(-on_robot, ours.force_on_environment)
        touching += fn > 0.0
        y = plant.step(t, y, tau[k], exp.dt)
        q_next, dq_next = stage.step(k, exp.dt, q, dq, tau[k])
        assert np.array_equal(np.concatenate([q_next, dq_next]), y), k
    assert touching > 0 or name == "kinova/iac"


def test_an_engine_without_mujocos_headers_runs_the_python_loop_and_says_why(monkeypatch):
    """An engine built without MuJoCo's headers (mujoco_header_version 0) or with another
    version's sends the run to the Python loop, its meta saying why, with the same log as
    engine: python, bit for bit."""
    sets = ["task.duration=0.1"]
    python = simulate(_experiment("paper/iac_1ms", sets))
    for version, phrase in [
        (0, "built without MuJoCo's headers"),
        (3_001_002, "built with MuJoCo 3.1.2's headers"),
    ]:
        monkeypatch.setattr(ENGINE.loop, "mujoco_header_version", lambda v=version: v)
        exp = _experiment("paper/iac_1ms", sets)
        why = unsupported_reason(exp)
        assert why is not None and phrase in why and "MujocoPlant" in why, why
        result = exp.run()
        assert result.meta["engine"] == f"python ({why})"
        assert np.array_equal(result.q, python.q) and np.array_equal(result.f_e, python.f_e)


def test_the_stage_refuses_what_it_cannot_check_with_one_line():
    """Built by hand, the stage refuses a library that this process has not loaded and an
    mjData whose qpos is not where the engine's headers put it (another MuJoCo's layout):
    a ValueError naming the problem."""
    exp = _experiment("paper/dac_1ms", ["task.duration=0.05"])
    from impedance_lab.simulation.mujoco_compiled import mujoco_library

    prepared = prepare(exp)
    loop, plant = ENGINE.loop, exp.plant
    model, data = plant.model, mujoco.MjData(plant.model)

    def options(**changes):
        o = loop.MujocoPlantOptions()
        o.library, o.model, o.data = mujoco_library(mujoco), model._address, data._address
        o.qpos = data.qpos.__array_interface__["data"][0]
        o.dt, o.site = exp.dt, plant._site
        o.coord_q = np.arange(plant.robot.nq, dtype=np.int32)
        o.coord_nq = np.ones(plant.robot.nq, np.int32)
        for key, value in changes.items():
            setattr(o, key, value)
        return o

    compiled_robot = prepared.ctx.robot(plant.robot)
    loop.MujocoPlant(compiled_robot, None, options(), (model, data))  # as given: it builds
    with pytest.raises(ValueError, match="is not loaded in this process"):
        loop.MujocoPlant(compiled_robot, None, options(library="/nonexistent/libmujoco.so"), ())
    with pytest.raises(ValueError, match="mjData's layout differs"):
        loop.MujocoPlant(compiled_robot, None, options(qpos=8), ())


def test_cells_sharing_one_mujoco_plant_run_at_once_bit_for_bit():
    """Two experiments sharing one Python MujocoPlant (as a sweep group's cells do) compile
    to loops on copies of its model and data: run at once on 2 C++ threads, each log equals
    that of a loop run alone, bit for bit."""
    if not hasattr(ENGINE.loop, "simulate_batch"):
        pytest.skip("the engine predates simulate_batch")
    first = _experiment("paper/dac_1ms", ["task.duration=0.2"])
    second = dataclasses.replace(first)
    assert second.plant is first.plant
    loops = [prepare(e).loop for e in (first, second)]
    together = ENGINE.loop.simulate_batch(loops, 2)
    alone = ENGINE.loop.simulate(prepare(_experiment("paper/dac_1ms", ["task.duration=0.2"])).loop)
    for log in together:
        for key in ("q", "dq", "tau", "f_e", "f_measured"):
            assert (
                np.asarray(getattr(log, key)).tobytes() == np.asarray(getattr(alone, key)).tobytes()
            )
