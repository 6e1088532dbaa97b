"""
A custom robot from your own URDF
=================================

A new robot needs a URDF and a YAML file, no code. This example writes a URDF of its own (a
planar 2-link arm, 0.5 m + 0.4 m, 6 kg + 3 kg, uniform rods) and a config that reuses the
paper's experiment by name (``extends: paper/_dac``), places the wall at x = 0.4 m, starts the
tool on it by inverse kinematics, and runs the DAC (at T_s = 0.5 ms) and the exact-model
baseline.

``python examples/custom_robot.py [--out DIR]`` writes the URDF, the YAML files and the two
run folders into ``DIR`` (default: a new ``runs/custom-robot-<time>``).
"""

import argparse
from pathlib import Path

from impedance_lab.outputs import default_out_dir
from impedance_lab.plotting import plot_comparison
from impedance_lab.runner import run_config

parser = argparse.ArgumentParser(description="a 2-link arm from its own URDF")
parser.add_argument("--out", help="folder to create (default runs/custom-robot-<time>)")
args = parser.parse_args()
out = default_out_dir("custom-robot") if args.out is None else Path(args.out)
out.mkdir(parents=True, exist_ok=True)


def rod(name: str, length: float, mass: float, rgba: str) -> str:
    """A link as a uniform slender rod along its x axis: CoM at l/2, I = m l²/12."""
    inertia = mass * length**2 / 12.0
    return f"""
  <link name="{name}">
    <inertial>
      <origin xyz="{length / 2} 0 0"/>
      <mass value="{mass}"/>
      <inertia ixx="1e-6" ixy="0" ixz="0" iyy="{inertia}" iyz="0" izz="{inertia}"/>
    </inertial>
    <visual>
      <origin xyz="{length / 2} 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.025" length="{length}"/></geometry>
      <material name="{name}_colour"><color rgba="{rgba}"/></material>
    </visual>
  </link>"""


# %%
# The URDF: two revolute joints about z (the arm moves in the vertical x–y plane) and a
# ``tool`` frame at the tip.
urdf = f"""<?xml version="1.0"?>
<robot name="my_arm">
  <link name="base_link"/>{rod("link1", 0.5, 6.0, "0.9 0.5 0.1 1")}{rod("link2", 0.4, 3.0, "0.2 0.4 0.9 1")}
  <link name="tool"/>
  <joint name="joint1" type="revolute">
    <parent link="base_link"/><child link="link1"/>
    <axis xyz="0 0 1"/><limit lower="-3.14" upper="3.14" effort="500" velocity="10"/>
  </joint>
  <joint name="joint2" type="revolute">
    <parent link="link1"/><child link="link2"/><origin xyz="0.5 0 0"/>
    <axis xyz="0 0 1"/><limit lower="-3.14" upper="3.14" effort="500" velocity="10"/>
  </joint>
  <joint name="tool_joint" type="fixed">
    <parent link="link2"/><child link="tool"/><origin xyz="0.4 0 0"/>
  </joint>
</robot>
"""
_ = (out / "my_arm.urdf").write_text(urdf)

# %%
# The config: everything of the paper's experiment, with this robot, wall and path. The tool
# starts on the wall (x = 0.4 m, y = −0.5 m: link 1 down, link 2 level) and slides up 0.8 m
# while pressing with the paper's cycloidal force.
shared = """\
# My own 2-link arm (my_arm.urdf beside this file) on the paper's task, without a controller.
extends: paper/_base
description: my own 2-link arm (0.5 m + 0.4 m) pressing on a wall
robot: {urdf: my_arm.urdf}
initial_state:
  q: null
  ik: {position: [0.4, -0.5], elbow: 1}
environment:
  wall: {point: [0.4, 0.0, 0.0], normal: [-1.0, 0.0, 0.0]}
task:
  position: {kind: cycloidal, start: [0.4, -0.5], goal: [0.4, 0.3]}
simulation: {dt: 0.001}
"""
_ = (out / "_my_arm.yaml").write_text(shared)
# Each run: a shipped controller fragment, then the arm over it (later files win).
# The DAC has no model: with the paper's gains it diverges at T_s = 1 ms on this lighter
# arm (joint 2 exceeds 50 rad/s within 10 ms) and tracks at 0.5 ms.
(out / "my_arm_dac.yaml").write_text(
    "# The paper's DAC on my own arm, at T_s = 0.5 ms.\n"
    "extends: [paper/_dac, _my_arm.yaml]\nname: my_arm_dac\nsimulation: {dt: 0.0005}\n"
)
(out / "my_arm_baseline.yaml").write_text(
    "# The exact-model baseline on my own arm.\n"
    "extends: [paper/baseline_1ms, _my_arm.yaml]\nname: my_arm_baseline\n"
)

results = {}
for name in ("my_arm_dac", "my_arm_baseline"):
    run = run_config(out / f"{name}.yaml", out_dir=out / name)
    print(run)
    results[name] = run.result

# %%
# Both controllers on the new arm: tangent error [mm] and force error [N].
fig = plot_comparison(results, out / "compare.png")
