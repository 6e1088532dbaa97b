"""Speed of the paper's experiment on both engines, side by side, medians over repeats.

Prints, measured in the same process (the machine is shared and noisy: read the ratios):

1. whole runs, µs per control step, Python engine against compiled engine, and the ratio
   (paper DAC, IAC and baseline at T_s = 1 ms, 3000 steps; the UR5's 6-D IAC on 36 base
   parameters); for the compiled engine also the C++ loop alone (without tabulating the
   profiles in Python and building the Result);
2. ``impedance-lab reproduce`` end to end in a fresh process (imports, six runs, table and
   figure), seconds;
3. what a user would compare with: a MuJoCo loop on the same 2-link arm (RK4 at 1 ms, the wall
   force and a joint PD stand-in controller computed in Python every step), µs per step. Needs
   ``pip install 'impedance_lab[bench]'``; skipped without mujoco;
4. the Python engine's stages (plant RK4 step, sampling, outer loop, each controller);
5. a Python controller (README's TaskPD) on the Python engine and hosted in the compiled loop;
6. ``simulation.plant: mujoco`` beside the Pinocchio plant (paper DAC and IAC, 1 ms): on the
   Python loop the whole run, the plant alone (its calls of a run replayed) and MuJoCo's floor
   (the same states through ``mj_forward`` and ``mj_step`` alone); on the compiled engine the
   whole run and the C++ loop alone (MuJoCo's plant driven from C++), µs per step.

Run:  python benchmarks/bench_paper.py [--repeats 5] [--no-reproduce] [--only 6]
"""

from __future__ import annotations

import argparse
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from impedance_lab.config import build_experiment, load_config
from impedance_lab.signals import Sample
from impedance_lab.simulation.compiled import engine_module, prepare, unsupported_reason

ROOT = Path(__file__).resolve().parents[1]
#: The timer: wall time (perf_counter), or with --clock cpu this process's CPU time
#: (process_time), which a shared, loaded machine disturbs far less.
CLOCK = time.perf_counter
CONFIGS = ROOT / "configs"
RUNS = ("paper/dac_1ms", "paper/iac_1ms", "paper/baseline_1ms", "ur5/iac")


def per_call_us(fn, calls: int, repeats: int) -> float:
    """Median over ``repeats`` of the mean time of ``calls`` calls [µs]."""
    times = []
    for _ in range(repeats):
        t0 = CLOCK()
        for _ in range(calls):
            fn()
        times.append((CLOCK() - t0) / calls * 1e6)
    return statistics.median(times)


def experiment(name: str, engine: str):
    path = CONFIGS / f"{name}.yaml"
    return build_experiment(load_config(path, [f"simulation.engine={engine}"]), str(path))


def engines(reps: int) -> None:
    print("1. whole runs, median µs per control step (same process, interleaved repeats)")
    if engine_module() is None:
        print(
            "   compiled engine not available:", unsupported_reason(experiment(RUNS[0], "compiled"))
        )
        return
    header = f"   {'run':<20} {'python':>9} {'compiled':>9} {'C++ loop':>9} {'speed-up':>9} {'real time':>10}"
    print(header)
    for name in RUNS:
        py, comp, loop = [], [], []
        e_py, e_c = experiment(name, "python"), experiment(name, "compiled")
        steps = e_py.steps + 1
        module = engine_module()
        assert module is not None
        for _ in range(reps):
            t0 = CLOCK()
            e_py.run()
            py.append((CLOCK() - t0) / steps * 1e6)
            t0 = CLOCK()
            result = e_c.run()
            comp.append((CLOCK() - t0) / steps * 1e6)
            assert result.meta["engine"] == "compiled"
            prepared = prepare(e_c)
            assert not isinstance(prepared, str)
            log = module.loop.simulate(prepared.loop)
            loop.append(log.loop_seconds / steps * 1e6)
        p, c, lo = statistics.median(py), statistics.median(comp), statistics.median(loop)
        rtf = e_c.dt * 1e6 / c
        print(f"   {name:<20} {p:9.1f} {c:9.2f} {lo:9.2f} {p / c:8.1f}x {rtf:9.0f}x")


def hosted(reps: int) -> None:
    print("5. README's TaskPD (a Python controller): Python engine vs hosted in the compiled loop")
    path = ROOT / "examples" / "custom_controller.yaml"
    if engine_module() is None:
        return
    runs = {}
    for engine in ("python", "compiled"):
        runs[engine] = build_experiment(
            load_config(path, [f"simulation.engine={engine}"]), str(path)
        )
    steps = runs["python"].steps + 1
    times: dict[str, list[float]] = {"python": [], "compiled": []}
    for _ in range(reps):
        for engine, exp in runs.items():
            t0 = CLOCK()
            result = exp.run()
            times[engine].append((CLOCK() - t0) / steps * 1e6)
            assert result.meta["engine"] == engine
    p, c = statistics.median(times["python"]), statistics.median(times["compiled"])
    print(f"   task_pd: python {p:.1f} µs/step, compiled (hosted) {c:.1f} µs/step, {p / c:.1f}x")


def reproduce(reps: int) -> None:
    print("2. `impedance-lab reproduce` end to end in a fresh process (median s)")
    times = []
    for _ in range(reps):
        with tempfile.TemporaryDirectory() as tmp:
            t0 = time.perf_counter()  # wall time always: the work is in a child process
            subprocess.run(
                [sys.executable, "-m", "impedance_lab.cli", "reproduce", "--out", f"{tmp}/r"],
                check=True,
                capture_output=True,
            )
            times.append(time.perf_counter() - t0)
    print(
        f"   reproduce: {statistics.median(times):.2f} s (of {', '.join(f'{t:.2f}' for t in times)})"
    )


MJCF = """
<mujoco model="puma560_planar">
  <option timestep="0.001" integrator="RK4" gravity="0 -9.81 0"/>
  <worldbody>
    <body name="link1">
      <joint name="q1" type="hinge" axis="0 0 1"/>
      <inertial pos="0.216 0 0" mass="15.91" diaginertia="1e-9 0.24743232 0.24743232"/>
      <body name="link2" pos="0.432 0 0">
        <joint name="q2" type="hinge" axis="0 0 1"/>
        <inertial pos="0.216 0 0" mass="11.36" diaginertia="1e-9 0.17667072 0.17667072"/>
        <site name="tool" pos="0.432 0 0"/>
      </body>
    </body>
  </worldbody>
</mujoco>
"""


def mujoco_loop(reps: int) -> None:
    print("3. MuJoCo on the same 2-link arm: RK4 at 1 ms, wall force + PD stand-in from Python")
    try:
        import mujoco
    except ImportError:
        print("   skipped: pip install 'impedance_lab[bench]' (mujoco)")
        return
    model = mujoco.MjModel.from_xml_string(MJCF)
    data = mujoco.MjData(model)
    site = model.site("tool").id
    normal, offset, K, B = np.array([1.0, 0.0, 0.0]), 0.8, 1.0e4, 5.0  # wall x ≤ 0.8 m
    q_ref, Kp, Kd = np.array([-0.6, 1.6]), 400.0, 40.0
    jacp = np.zeros((3, model.nv))

    def step() -> None:
        mujoco.mj_jacSite(model, data, jacp, None, site)
        p = data.site_xpos[site]
        v = jacp @ data.qvel
        delta = offset - float(normal @ p)
        f = 0.0
        if delta > 0.0:
            f = max(0.0, K * delta - B * float(normal @ v))  # eq. 3 [N]
        tau = Kp * (q_ref - data.qpos) - Kd * data.qvel  # stand-in controller [N·m]
        data.qfrc_applied[:] = tau + jacp.T @ (f * normal)
        mujoco.mj_step(model, data)

    data.qpos[:] = [-0.5, 1.5]
    us = per_call_us(step, 3000, reps)
    print(f"   mujoco {mujoco.__version__}: {us:.2f} µs per step ({1000.0 / us:.0f}x real time)")


def _recorded_plant_calls(exp) -> list[tuple]:
    """The plant calls of one run of ``exp``, in order: ("contact", t, q, q̇) and
    ("step", t, y, τ, dt), copies of the arguments (replayed to time the plant alone)."""
    plant = exp.plant
    calls: list[tuple] = []
    step, contact = plant.step, plant.contact

    def record_step(t, y, tau, dt):
        calls.append(("step", t, np.array(y), np.array(tau), dt))
        return step(t, y, tau, dt)

    def record_contact(t, q, dq):
        calls.append(("contact", t, np.array(q), np.array(dq)))
        return contact(t, q, dq)

    plant.step, plant.contact = record_step, record_contact
    try:
        exp.run()
    finally:
        del plant.step, plant.contact  # the class's methods again
    return calls


def _replay(plant, calls) -> None:
    step, contact = plant.step, plant.contact
    for call in calls:
        if call[0] == "step":
            step(call[1], call[2], call[3], call[4])
        else:
            contact(call[1], call[2], call[3])


def _replay_mujoco_floor(plant, calls) -> None:
    """The same calls with MuJoCo's C functions only: the state loaded and mj_forward for a
    reading, the torque loaded and mj_step for a step (what no Python plant can go below)."""
    import mujoco

    model, data, nq = plant.model, plant.data, plant.robot.nq
    for call in calls:
        if call[0] == "step":
            data.qpos[:] = call[2][:nq]
            data.qvel[:] = call[2][nq:]
            data.qfrc_applied[:] = call[3]
            mujoco.mj_step(model, data)
        else:
            data.qpos[:] = call[2]
            data.qvel[:] = call[3]
            mujoco.mj_forward(model, data)


def _timed_compiled(exp) -> tuple[float, float]:
    """(the whole compiled run, its C++ loop alone) of ``exp`` [s], on CLOCK: the run compiles
    the experiment and builds the Result; the loop alone runs a second prepared loop."""
    module = engine_module()
    assert module is not None
    t0 = CLOCK()
    result = exp.run()
    whole = CLOCK() - t0
    assert result.meta["engine"] == "compiled", result.meta["engine"]
    prepared = prepare(exp)
    assert not isinstance(prepared, str), prepared
    t0 = CLOCK()
    module.loop.simulate(prepared.loop)
    return whole, CLOCK() - t0


def mujoco_plant(reps: int) -> None:
    print("6. simulation.plant: mujoco beside the Pinocchio plant, median µs per control step")
    print("   (Python loop: the whole run; the plant alone, its calls of that run replayed;")
    print("   MuJoCo's floor, the same states through mj_forward and mj_step only. Compiled")
    print("   engine: the whole run, and its C++ loop alone, MuJoCo's plant driven from C++)")
    try:
        import mujoco  # noqa: F401
    except ImportError:
        print("   skipped: pip install 'impedance_lab[mujoco]'")
        return
    compiled = engine_module() is not None
    header = (
        f"   {'run':<16} {'plant':<10} {'whole run':>10} {'plant alone':>12} {'MuJoCo floor':>13}"
        f" {'compiled run':>13} {'C++ loop':>9}"
    )
    print(header)
    for name in RUNS[:2]:
        plants = ("pinocchio", "mujoco")

        def build(plant: str, engine: str, name: str = name):
            path = CONFIGS / f"{name}.yaml"
            sets = [f"simulation.engine={engine}", f"simulation.plant={plant}"]
            return build_experiment(load_config(path, sets), str(path))

        built = {plant: build(plant, "python") for plant in plants}
        on_compiled = {plant: build(plant, "compiled") for plant in plants} if compiled else {}
        calls = {plant: _recorded_plant_calls(exp) for plant, exp in built.items()}
        run: dict[str, list[float]] = {plant: [] for plant in plants}
        alone: dict[str, list[float]] = {plant: [] for plant in plants}
        c_run: dict[str, list[float]] = {plant: [] for plant in plants}
        c_loop: dict[str, list[float]] = {plant: [] for plant in plants}
        floor: list[float] = []
        for _ in range(reps):  # interleaved
            for plant, exp in built.items():
                per = 1e6 / (exp.steps + 1)
                t0 = CLOCK()
                exp.run()
                run[plant].append((CLOCK() - t0) * per)
                t0 = CLOCK()
                _replay(exp.plant, calls[plant])
                alone[plant].append((CLOCK() - t0) * per)
                if plant == "mujoco":
                    t0 = CLOCK()
                    _replay_mujoco_floor(exp.plant, calls[plant])
                    floor.append((CLOCK() - t0) * per)
                if compiled:
                    whole, loop = _timed_compiled(on_compiled[plant])
                    c_run[plant].append(whole * per)
                    c_loop[plant].append(loop * per)
        for plant in plants:
            low = f"{statistics.median(floor):13.1f}" if plant == "mujoco" else f"{'':>13}"
            comp = (
                f" {statistics.median(c_run[plant]):13.1f} {statistics.median(c_loop[plant]):9.1f}"
                if compiled
                else f" {'(not built)':>13}"
            )
            print(
                f"   {name:<16} {plant:<10} {statistics.median(run[plant]):10.1f} "
                f"{statistics.median(alone[plant]):12.1f} {low}{comp}"
            )
        ratio = statistics.median(alone["mujoco"]) / statistics.median(alone["pinocchio"])
        print(f"   {name:<16} plant alone, mujoco / pinocchio: {ratio:.2f}")


def python_stages(reps: int) -> None:
    print("4. the Python engine's stages, median µs per call")
    exp = experiment("paper/iac_1ms", "python")
    plant, robot = exp.plant, exp.controller_robot
    # The paper's start, touching the wall and moving into it, so the contact branch is timed.
    y = np.concatenate([exp.q0, [0.0, 0.01]])
    tau = np.array([10.0, 5.0])
    rows = [
        (
            "plant RK4 step (4 ABA + contact)",
            per_call_us(lambda: plant.step(0.1, y, tau, 1e-3), 2000, reps),
        )
    ]

    def sampling():
        c = plant.contact(0.1, y[:2], y[2:])
        return c, robot.kinematics(y[:2], y[2:])

    rows.append(("sampling (kinematics + contact)", per_call_us(sampling, 2000, reps)))
    kin = robot.kinematics(y[:2], y[2:])
    sample = Sample(0.1, y[:2], y[2:], kin.position, kin.velocity, np.array([5.0, 0.0]), kin)
    desired = exp.position_profile(0.1)
    fd = exp.force_profile(0.1) * exp.push_direction
    exp.outer_loop.reset(kin.position, kin.velocity)
    rows.append(
        (
            "outer loop (eqs. 5, 7 + integration)",
            per_call_us(lambda: exp.outer_loop.step(sample, desired, fd), 2000, reps),
        )
    )
    target = exp.outer_loop.step(sample, desired, fd)
    for name in ("paper/dac_1ms", "paper/iac_1ms", "paper/baseline_1ms"):
        e = experiment(name, "python")
        e.controller.reset(sample, target)
        rows.append(
            (
                f"controller {e.controller.name}.compute",
                per_call_us(lambda e=e: e.controller.compute(sample, target), 2000, reps),
            )
        )
    width = max(len(r[0]) for r in rows)
    for label, us in rows:
        print(f"   {label:<{width}}  {us:8.2f} µs")


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--no-reproduce", action="store_true", help="skip the fresh-process timing")
    ap.add_argument("--clock", choices=("wall", "cpu"), default="wall", help="timer (default wall)")
    ap.add_argument("--only", type=int, choices=range(1, 7), help="run one item (1-6) alone")
    args = ap.parse_args()
    global CLOCK
    if args.clock == "cpu":
        CLOCK = time.process_time
    print(f"impedance_lab benchmark, medians of {args.repeats} repeats, {args.clock} clock")
    items = {
        1: lambda: engines(args.repeats),
        5: lambda: hosted(args.repeats),
        2: lambda: None if args.no_reproduce else reproduce(max(3, args.repeats // 2)),
        3: lambda: mujoco_loop(args.repeats),
        6: lambda: mujoco_plant(args.repeats),
        4: lambda: python_stages(args.repeats),
    }
    for number, item in items.items():  # the order the items always ran in
        if args.only is None or args.only == number:
            item()


if __name__ == "__main__":
    main()
