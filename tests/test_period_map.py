"""State in and out (issue 30, item 1): every stateful part's state vector and the loop's
one-period map ``step_from`` (``impedance_lab.simulation.period_map``)."""

from __future__ import annotations

import numpy as np
import pytest

from impedance_lab.config import build_experiment, load_config
from impedance_lab.exceptions import ConfigError, StateSizeError
from impedance_lab.simulation import simulate
from impedance_lab.simulation.period_map import GROUPS, period_map

from .conftest import CONFIGS

FAULTY = [
    "environment.sensor_faults=[{kind: lowpass, cutoff: 80.0}, {kind: delay, samples: 1}, "
    "{kind: dropout, probability: 0.1, seed: 7}]",
    "simulation.actuator_faults=[{kind: rate_limit, rate: [4000.0, 4000.0]}]",
    "environment.sensor.noise_std=0.2",
    "task.duration=0.6",
]
#: name, overrides: the configs whose map is checked period by period.
CASES = {
    "dac": ("paper/dac_1ms", ["task.duration=1.5"]),
    "dac_trapezoid": ("paper/dac_1ms", ["task.duration=0.6", "controller.adaptation_rule=trapezoid"]),
    "iac": ("paper/iac_1ms", ["task.duration=1.5"]),
    "iac_trapezoid": (
        "paper/iac_1ms",
        ["task.duration=0.6", "controller.integral_rule=trapezoid",
         "controller.adaptation_rule=trapezoid"],
    ),
    "seraji_colbert": ("zoo/seraji_colbert", ["controller.integral_rule=trapezoid"]),
    "hybrid": ("zoo/hybrid", ["controller.integral_rule=trapezoid", "task.duration=0.6"]),
    "iac_held_integral": (
        "paper/iac_1ms",
        ["task.duration=0.6", "controller.integral_rule=trapezoid",
         "controller.integral_hold_below=20.0"],
    ),
    "admittance": ("zoo/admittance", ["controller.integral_rule=trapezoid"]),
    "sensor_faults_rate_limit": ("paper/dac_1ms", FAULTY),
    "command_delay": (
        "paper/dac_1ms",
        ["environment.sensor_faults=[{kind: lowpass, cutoff: 200.0}]", "task.duration=0.6",
         "simulation.actuator_faults=[{kind: delay, samples: 1}]"],
    ),
}  # fmt: skip


def _experiment(name: str, overrides: list[str]):
    path = CONFIGS / f"{name}.yaml"
    exp = build_experiment(load_config(path, overrides), str(path))
    exp.engine = "python"
    return exp


def _every_state(pm, stride: int):
    ks = range(0, pm.steps, stride)
    times = sorted({k * pm.dt for k in ks} | {(k + 1) * pm.dt for k in ks})
    samples = pm.states_at(times)
    return {round(t / pm.dt): z for t, z in zip(samples.times, samples.z, strict=True)}, samples


@pytest.mark.parametrize("case", sorted(CASES))
def test_step_from_is_the_loops_own_period_bit_for_bit(case):
    """Along a run, step_from(z_k, t_k) equals z_{k+1} exactly (every entry, every sampled
    k ≥ 1), and the recorded plant state is the Python loop's own log."""
    name, overrides = CASES[case]
    pm = period_map(_experiment(name, overrides))
    zs, samples = _every_state(pm, max(1, pm.steps // 25))
    checked = 0
    for k in sorted(zs):
        if k >= 1 and k + 1 in zs and k < pm.steps:
            z1 = pm.step_from(zs[k], k * pm.dt)
            assert np.array_equal(z1, zs[k + 1]), (
                case,
                k,
                pm.names[int(np.argmax(z1 != zs[k + 1]))],
            )
            checked += 1
    assert checked >= 20
    reference = simulate(_experiment(name, overrides))
    assert reference.status == "ok", reference.reason
    nq, nv = pm.experiment.plant.robot.nq, pm.experiment.plant.robot.nv
    for k, z in zs.items():
        assert np.array_equal(z[:nq], reference.q[k]) and np.array_equal(
            z[nq : nq + nv], reference.dq[k]
        )
    assert set(pm.groups) <= set(GROUPS) and len(pm.names) == len(set(pm.names)) == pm.size
    assert samples.in_contact.dtype == bool and samples.in_contact.any()  # fmt: skip


def test_step_from_carries_nothing_over_and_leaves_states_at_alone():
    """Two calls of step_from from the same z give the same z' whatever ran between them
    (another step_from, a states_at), and states_at gives the same states after step_from."""
    pm = period_map(_experiment("paper/iac_1ms", ["task.duration=0.5"]))
    first = pm.states_at([0.2, 0.3])
    a = pm.step_from(first.z[0], 0.2)
    pm.step_from(first.z[1] * 1.01, 0.3)
    again = pm.states_at([0.2, 0.3])
    assert np.array_equal(again.z, first.z)
    assert np.array_equal(pm.step_from(first.z[0], 0.2), a)


def test_the_state_names_groups_and_continuous_joints():
    """The Jaco2 (nq = 9 ≠ nv = 6): the plant stores Pinocchio's q (9 entries, cos θ, sin θ
    of a continuous joint) and q̇ (6); the IAC's p̂ is in adaptation, its ∫Δf in integrals."""
    pm = period_map(_experiment("kinova/iac", ["task.duration=0.1"]))
    plant = [n for n in pm.names if n.startswith("plant.")]
    assert plant == [f"plant.q[{i}]" for i in range(9)] + [f"plant.v[{j}]" for j in range(6)]
    group = dict(zip(pm.names, pm.groups, strict=True))
    assert group["controller.p_hat[0]"] == "adaptation"
    assert group["controller.force_integral[0]"] == "integrals"
    assert group["outer_loop.x_t[0]"] == "outer_loop"
    zs, _ = _every_state(pm, 10)
    assert np.array_equal(pm.step_from(zs[10], 10 * pm.dt), zs[11])


def test_set_state_of_each_part_restores_it_and_refuses_a_wrong_size():
    """Every part with state: set_state(state()) round-trips bit for bit; a vector one entry
    short raises StateSizeError carrying the part's name, expected and got."""
    exp = _experiment("paper/dac_1ms", FAULTY)
    pm = period_map(exp)
    z = pm.states_at([0.3]).z[0]
    pm.step_from(z, 0.3)
    parts = [exp.controller, exp.outer_loop, *exp.sensor.stages, *exp.actuator.stages]
    sized = [p for p in parts if p.state_names()]
    assert len(sized) >= 5
    for part in sized:
        s = part.state()
        part.set_state(s)
        assert np.array_equal(part.state(), s) and len(s) == len(part.state_names())
        with pytest.raises(StateSizeError) as err:
            part.set_state(s[:-1])
        assert (err.value.expected, err.value.got) == ((len(s),), (len(s) - 1,))
        assert type(part).__name__ in str(err.value) and "\n" not in str(err.value)
    with pytest.raises(
        StateSizeError, match=r"period map state vector: expected shape \(\d+,\), got"
    ):
        pm.step_from(z[:-1], 0.3)


def test_a_stateless_controller_has_an_empty_state():
    """The baseline (inverse dynamics, no memory) has no controller entries; the base class's
    set_state takes the empty vector only."""
    exp = _experiment("paper/baseline_1ms", ["task.duration=0.2"])
    pm = period_map(exp)
    assert not [n for n in pm.names if n.startswith("controller.")]
    assert exp.controller.state().shape == (0,)
    with pytest.raises(StateSizeError):
        exp.controller.set_state(np.zeros(1))
    zs, _ = _every_state(pm, 20)
    assert np.array_equal(pm.step_from(zs[20], 20 * pm.dt), zs[21])


def test_times_outside_the_run_are_refused_naming_them():
    """states_at and step_from refuse a time outside the run with one line naming it."""
    pm = period_map(_experiment("paper/dac_1ms", ["task.duration=0.2"]))
    with pytest.raises(ConfigError, match=r"t = 0\.5 s is outside the run"):
        pm.states_at([0.1, 0.5])
    with pytest.raises(ConfigError, match="outside the run"):
        pm.step_from(np.zeros(pm.size), -0.1)
    with pytest.raises(ConfigError, match="engine"):
        period_map(pm.experiment, engine="rust")


# ------------------------------------------------------------------ the compiled engine
def _compiled_or_skip():
    from impedance_lab.simulation.compiled import engine_module

    module = engine_module()
    if module is None or not hasattr(module.loop, "Stepper"):
        pytest.skip("the compiled engine here has no Stepper (built from older sources)")


def _relative(a: np.ndarray, b: np.ndarray) -> float:
    """max |a − b| over max(1, max |a|) entry by entry scale: each entry against its own size."""
    scale = np.maximum(1.0, np.abs(a))
    return float(np.max(np.abs(a - b) / scale, initial=0.0))


@pytest.mark.parametrize("case", sorted(CASES))
def test_the_compiled_map_has_the_same_state_and_steps_within_1e_9(case):
    """On the compiled engine: the same names and groups; the compiled run's states equal
    the Python run's entry by entry to 1e-9 (so each part writes the same vector, in the same
    order); compiled step_from equals Python step_from from the same z to 1e-9."""
    _compiled_or_skip()
    name, overrides = CASES[case]
    python = period_map(_experiment(name, overrides))
    compiled = period_map(_experiment(name, overrides), engine="compiled")
    assert compiled.engine == "compiled"
    assert (compiled.names, compiled.groups) == (python.names, python.groups)
    times = [k * python.dt for k in range(1, python.steps, max(1, python.steps // 12))]
    a, b = python.states_at(times), compiled.states_at(times)
    assert np.array_equal(a.times, b.times) and np.array_equal(a.in_contact, b.in_contact)
    assert _relative(a.z, b.z) <= 1e-9
    for t, z in zip(a.times, a.z, strict=True):
        assert _relative(python.step_from(z, t), compiled.step_from(z, t)) <= 1e-9


def test_the_compiled_map_refuses_a_wrong_size_and_each_part_round_trips():
    """Compiled step_from refuses a z one entry short (StateSizeError, the period map named);
    the compiled parts' set_state(z) then state() give z back exactly."""
    _compiled_or_skip()
    compiled = period_map(_experiment("paper/dac_1ms", FAULTY), engine="compiled")
    z = compiled.states_at([0.3]).z[0]
    with pytest.raises(StateSizeError, match="period map state vector"):
        compiled.step_from(z[:-1], 0.3)
    stepper = compiled._stepper
    stepper.set_state(z)
    assert np.array_equal(np.asarray(stepper.state()), z)


USER_CONTROLLER = '''
import numpy as np
from impedance_lab.controllers.controller import Controller
from impedance_lab.plugins import PluginConfig
from impedance_lab.state import StateField


class PIConfig(PluginConfig):
    Kp: float = 2.5e5
    Kv: float = 1.0e3
    Ki: float = 1.0e3


class TaskPI(Controller):
    """τ = Jᵀ (K_p e + K_i ∫e + K_v ė) + f_e; ∫e summed by forward Euler; declares ∫e."""

    Config = PIConfig

    def __init__(self, robot, dt, Kp=2.5e5, Kv=1.0e3, Ki=1.0e3):
        super().__init__(robot, dt)
        self.Kp, self.Kv, self.Ki = Kp, Kv, Ki
        self.e_int = np.zeros(robot.n_task)

    def reset(self, sample, target):
        self.e_int = np.zeros(self.robot.n_task)

    def compute(self, sample, target):
        e = target.x - sample.x
        f = self.Kp * e + self.Ki * self.e_int + self.Kv * (target.dx - sample.dx)
        self.e_int = self.e_int + self.dt * e
        return sample.kinematics.jacobian.T @ (f + sample.force)

    def state_fields(self):
        return (StateField("e_int", (self.robot.n_task,), "integrals"),)

    def state_values(self):
        return [self.e_int]

    def put_state_values(self, values):
        (self.e_int,) = values
'''


def test_a_users_controller_declares_its_state_or_has_none(tmp_path):
    """A user's controller that lists its fields gets them in z (``controller.e_int[i]``,
    step_from bit for bit on Python, within 1e-9 hosted in the compiled loop); one that
    lists none has no entries and the map names it in ``stateless``."""
    from .conftest import ROOT

    (tmp_path / "pi.py").write_text(USER_CONTROLLER)
    path = ROOT / "examples" / "custom_controller.yaml"
    yaml = tmp_path / "pi.yaml"
    yaml.write_text(f"extends: {path}\ncontroller:\n  kind: {tmp_path}/pi.py:TaskPI\n")
    exp = build_experiment(load_config(yaml, ["task.duration=0.3"]), str(yaml))
    exp.engine = "python"
    pm = period_map(exp)
    assert [n for n in pm.names if n.startswith("controller.")] == [
        "controller.e_int[0]", "controller.e_int[1]"
    ] and pm.stateless == ()  # fmt: skip
    zs, _ = _every_state(pm, 10)
    assert np.array_equal(pm.step_from(zs[100], 100 * pm.dt), zs[101])
    assert np.any(zs[100][pm.names.index("controller.e_int[0]")] != 0.0)
    plain = period_map(_experiment_at(path))
    assert plain.stateless == ("controller (TaskPD)",)
    assert not [n for n in plain.names if n.startswith("controller.")]
    _compiled_or_skip()
    compiled = period_map(build_experiment(load_config(yaml, ["task.duration=0.3"]), str(yaml)),
                          engine="compiled")  # fmt: skip
    assert compiled.names == pm.names
    assert _relative(pm.step_from(zs[100], 0.1), compiled.step_from(zs[100], 0.1)) <= 1e-9


def _experiment_at(path):
    exp = build_experiment(load_config(path, ["task.duration=0.3"]), str(path))
    exp.engine = "python"
    return exp
