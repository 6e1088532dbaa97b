"""A corpus of malformed inputs, as a careless or a hostile user would give them.

Every case is one ``impedance-lab`` command. Each must end with exit code 2, exactly one line
on stderr (``impedance-lab: error: …``), no traceback, nothing written to disk, within 10 s.
"""

from __future__ import annotations

import hashlib
import os
import re
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from impedance_lab.cli import main

from .conftest import CONFIGS, PAPER_URDF

DAC = str(CONFIGS / "paper" / "dac_1ms.yaml")
IAC = str(CONFIGS / "paper" / "iac_1ms.yaml")
PLANAR3 = str(CONFIGS / "planar3" / "iac.yaml")


# --------------------------------------------------------------------------- helpers
def _file(d: Path, name: str, content: str | bytes) -> str:
    path = d / name
    path.parent.mkdir(parents=True, exist_ok=True)
    if isinstance(content, bytes):
        path.write_bytes(content)
    else:
        path.write_text(content, encoding="utf-8")
    return str(path)


def _config(d: Path, body: str, base: str = DAC) -> str:
    return _file(d, "exp.yaml", f"extends: {base}\n{body}")


def _urdf(d: Path, edit) -> str:
    """The paper's URDF with one edit, and a config that uses it."""
    text = edit(PAPER_URDF.read_text())
    urdf = _file(d, "robot/urdf/robot.urdf", text)
    return _config(d, f"robot: {{urdf: {urdf}}}\n")


def _link2_inertial(mass: str, inertia: str):
    def edit(text: str) -> str:
        # link2's inertial element is the second one in the file.
        parts = re.split(r"(<inertial>.*?</inertial>)", text, flags=re.S)
        idx = [i for i, p in enumerate(parts) if p.startswith("<inertial>")][1]
        parts[idx] = (
            f'<inertial><origin xyz="0.216 0 0"/><mass value="{mass}"/>'
            f"<inertia {inertia}/></inertial>"
        )
        return "".join(parts)

    return edit


def _mesh(filename: str):
    def edit(text: str) -> str:
        deco = (
            f'<link name="deco"><visual><geometry><mesh filename="{filename}"/></geometry>'
            '</visual></link><joint name="deco_j" type="fixed"><parent link="link2"/>'
            '<child link="deco"/></joint></robot>'
        )
        return text.replace("</robot>", deco)

    return edit


@pytest.fixture(scope="module")
def good_run(tmp_path_factory) -> Path:
    """A short, valid run folder to damage."""
    from impedance_lab.runner import run_config

    out = tmp_path_factory.mktemp("good") / "run"
    run_config(
        CONFIGS / "paper" / "iac_2ms.yaml",
        ["task.duration=0.1", "task.position.duration=3.0", "task.force.duration=3.0"],
        out_dir=out,
        plot=False,
    )
    return out


def _run_with_broken_mesh(d: Path) -> str:
    """A run folder whose robot has a visual mesh file that is not a mesh."""
    from impedance_lab.runner import run_config

    mesh = d / "robot" / "meshes" / "broken.obj"
    mesh.parent.mkdir(parents=True)
    mesh.write_bytes(b"garbage\x00\x01 not a mesh")
    config = _urdf(d, _mesh(str(mesh)))
    out = d / "run"
    run_config(
        config,
        ["task.duration=0.05", "task.position.duration=3.0", "task.force.duration=3.0"],
        out_dir=out,
        plot=False,
    )
    return str(out)


def _damaged(d: Path, good: Path, csv: bytes | None = None, config: str | None = None) -> str:
    run = d / "run"
    shutil.copytree(good, run)
    if csv is not None:
        (run / "trajectory.csv").write_bytes(csv)
    if config is not None:
        (run / "config.yaml").write_text(config)
    return str(run)


def _truncated(good: Path) -> bytes:
    data = (good / "trajectory.csv").read_bytes()
    return data[: len(data) // 2 + 7]


def _header_only(good: Path) -> bytes:
    return (good / "trajectory.csv").read_bytes().split(b"\n")[0] + b"\n"


BOMB = "a: &a [x, x, x, x, x, x, x, x, x]\n" + "".join(
    f"{c}: &{c} [*{p}, *{p}, *{p}, *{p}, *{p}, *{p}, *{p}, *{p}, *{p}]\n"
    for p, c in zip("abcdefgh", "bcdefghi", strict=True)
)

# Each case: (id, function(inputs_dir, work_dir, good_run) -> argv, text expected in the line).
CASES = [
    # ---- files and YAML
    ("config-missing", lambda d, w, g: ["run", str(d / "nope.yaml")], "does not exist"),
    ("config-is-folder", lambda d, w, g: ["run", str(d)], "is a folder"),
    (
        "config-not-utf8",
        lambda d, w, g: ["run", _file(d, "x.yaml", b"name: \xff\xfe\n")],
        "not UTF-8",
    ),
    (
        "extends-not-utf8",
        lambda d, w, g: [
            "run",
            _file(d, "c.yaml", "extends: " + _file(d, "p.yaml", b"a: \xe9") + "\n"),
        ],
        "not UTF-8",
    ),
    ("yaml-syntax", lambda d, w, g: ["run", _file(d, "x.yaml", "a: [1, 2\n")], "YAML syntax error"),
    ("yaml-top-list", lambda d, w, g: ["run", _file(d, "x.yaml", "- 1\n- 2\n")], "mapping"),
    ("yaml-top-scalar", lambda d, w, g: ["run", _file(d, "x.yaml", "42\n")], "mapping"),
    ("yaml-empty", lambda d, w, g: ["run", _file(d, "x.yaml", "")], "missing required key"),
    ("yaml-nul-byte", lambda d, w, g: ["run", _file(d, "x.yaml", b"name: a\x00b\n")], "NUL"),
    ("yaml-billion-laughs", lambda d, w, g: ["run", _file(d, "x.yaml", BOMB)], "billion laughs"),
    (
        "yaml-deep-nesting",
        lambda d, w, g: ["run", _file(d, "x.yaml", "a: " + "[" * 400 + "]" * 400)],
        "deep",
    ),
    (
        "yaml-python-object",
        lambda d, w, g: ["run", _file(d, "x.yaml", "a: !!python/object/apply:os.system [ls]\n")],
        "YAML",
    ),
    ("extends-cycle", lambda d, w, g: ["run", _file(d, "a.yaml", "extends: a.yaml\n")], "cycle"),
    (
        "extends-missing",
        lambda d, w, g: ["run", _file(d, "a.yaml", "extends: gone.yaml\n")],
        "gone.yaml",
    ),
    ("extends-not-names", lambda d, w, g: ["run", _file(d, "a.yaml", "extends: 5\n")], "extends"),
    ("shipped-name-unknown", lambda d, w, g: ["run", "paper/no_such_run"], "shipped config"),
    ("shipped-name-traversal", lambda d, w, g: ["run", "../../../etc/passwd"], "does not exist"),
    (
        "shipped-name-typo",
        lambda d, w, g: ["run", "paper/dac_2m"],
        "did you mean 'paper/dac_2ms'",
    ),
    (
        "shipped-path-outside-the-clone",
        lambda d, w, g: ["run", "configs/paper/dac_2ms.yaml"],
        "did you mean 'paper/dac_2ms'?",
    ),
    (
        "shipped-fragment-run",
        lambda d, w, g: ["run", "paper/_base"],
        "paper/_base is a fragment that other configs extend, not a run; run one of the "
        "configs that extend it: paper/baseline_1ms, paper/dac_1ms",
    ),
    (
        "shipped-fragment-run-view",
        lambda d, w, g: ["run", "paper/_base", "--view", "--exit-after", "0"],
        "paper/_base is a fragment",
    ),
    (
        "shipped-config-quoted-by-name",
        lambda d, w, g: ["run", "paper/dac_2ms", "--set", "controller.K9=1"],
        "invalid configuration in paper/dac_2ms: controller.K9: unknown key",
    ),
    # ---- keys, types, values
    ("unknown-top-key", lambda d, w, g: ["run", DAC, "--set", "colour=red"], "colour: unknown key"),
    (
        "unknown-nested-key",
        lambda d, w, g: ["run", DAC, "--set", "controller.K2=1"],
        "valid keys here",
    ),
    ("dt-bool", lambda d, w, g: ["run", DAC, "--set", "simulation.dt=true"], "simulation.dt"),
    ("dt-negative", lambda d, w, g: ["run", DAC, "--set", "simulation.dt=-0.001"], "simulation.dt"),
    ("dt-string", lambda d, w, g: ["run", DAC, "--set", "simulation.dt=fast"], "simulation.dt"),
    ("dt-nan", lambda d, w, g: ["run", DAC, "--set", "simulation.dt=.nan"], "simulation.dt"),
    ("dt-inf", lambda d, w, g: ["run", DAC, "--set", "simulation.dt=.inf"], "simulation.dt"),
    (
        "dt-not-dividing",
        lambda d, w, g: ["run", DAC, "--set", "simulation.dt=0.0007"],
        "whole steps",
    ),
    ("max-steps", lambda d, w, g: ["run", DAC, "--set", "simulation.dt=1e-9"], "max_steps"),
    (
        "substeps-zero",
        lambda d, w, g: ["run", DAC, "--set", "simulation.substeps=0"],
        "simulation.substeps",
    ),
    (
        "substeps-float",
        lambda d, w, g: ["run", DAC, "--set", "simulation.substeps=2.5"],
        "simulation.substeps",
    ),
    (
        "k1-length",
        lambda d, w, g: ["run", DAC, "--set", "controller.K1=[1,2,3]"],
        "expected 2 numbers",
    ),
    (
        "k1-element",
        lambda d, w, g: ["run", DAC, "--set", "controller.K1=[1,fast]"],
        "controller.K1[1]",
    ),
    (
        "k1-bool",
        lambda d, w, g: ["run", DAC, "--set", "controller.K1=[true,1]"],
        "controller.K1[0]",
    ),
    (
        "alpha-length",
        lambda d, w, g: ["run", DAC, "--set", "controller.alpha0=[1,2]"],
        "f_a, A, B, K_a",
    ),
    ("kind-unknown", lambda d, w, g: ["run", DAC, "--set", "controller.kind=pid"], "'dac'"),
    ("kind-number", lambda d, w, g: ["run", DAC, "--set", "controller.kind=5"], "must be a string"),
    (
        "kind-import-fails",
        lambda d, w, g: ["run", DAC, "--set", "controller.kind=nowhere_mod:X"],
        "cannot import",
    ),
    (
        "kind-not-controller",
        lambda d, w, g: ["run", DAC, "--set", "controller.kind=pathlib:Path"],
        "not a Controller",
    ),
    (
        "kind-missing",
        lambda d, w, g: ["run", DAC, "--set", "environment.stiffness={value: 1.0}"],
        "needs a 'kind'",
    ),
    (
        "stiffness-table-lengths",
        lambda d, w, g: [
            "run",
            DAC,
            "--set",
            "environment.stiffness={kind: table, times: [0, 1], values: [1]}",
        ],
        "same length",
    ),
    (
        "stiffness-table-order",
        lambda d, w, g: [
            "run",
            DAC,
            "--set",
            "environment.stiffness={kind: table, times: [1, 0], values: [1, 2]}",
        ],
        "increasing",
    ),
    (
        "damping-negative",
        lambda d, w, g: ["run", DAC, "--set", "environment.damping=-5"],
        "environment.damping",
    ),
    (
        "wall-normal-zero",
        lambda d, w, g: ["run", DAC, "--set", "environment.wall.normal=[0,0,0]"],
        "non-zero",
    ),
    (
        "wall-point-length",
        lambda d, w, g: ["run", DAC, "--set", "environment.wall.point=[1,2]"],
        "expected 3 numbers",
    ),
    (
        "wall-moved-into-tool",
        lambda d, w, g: ["run", DAC, "--set", "environment.wall.point=[0.4,0,0]"],
        "inside the wall",
    ),
    (
        "wall-moved-away",
        lambda d, w, g: ["run", DAC, "--set", "environment.wall.point=[0.5,0,0]"],
        "off the wall",
    ),
    (
        "start-off-profile",
        lambda d, w, g: ["run", DAC, "--set", "task.position.start=[0.432,-0.40]"],
        "task.position's start",
    ),
    (
        "sensor-noise-negative",
        lambda d, w, g: ["run", DAC, "--set", "environment.sensor.noise_std=-1"],
        "noise_std",
    ),
    (
        "gravity-length",
        lambda d, w, g: ["run", DAC, "--set", "robot.gravity=[0,-9.81]"],
        "robot.gravity",
    ),
    (
        "task-axis-invalid",
        lambda d, w, g: ["run", DAC, "--set", "robot.task_axes=[x,w]"],
        "robot.task_axes",
    ),
    (
        "task-axis-duplicate",
        lambda d, w, g: ["run", DAC, "--set", "robot.task_axes=[x,x]"],
        "duplicate",
    ),
    (
        "task-axes-too-many",
        lambda d, w, g: ["run", DAC, "--set", "robot.task_axes=[x,y,z]"],
        "task axes",
    ),
    (
        "tool-frame-missing",
        lambda d, w, g: ["run", DAC, "--set", "robot.tool_frame=hand"],
        "frames are",
    ),
    (
        "urdf-missing",
        lambda d, w, g: ["run", DAC, "--set", "robot.urdf=nowhere.urdf"],
        "no such file",
    ),
    ("urdf-and-stock", lambda d, w, g: ["run", DAC, "--set", "robot.stock=ur5"], "exactly one"),
    (
        "stock-unknown",
        lambda d, w, g: ["run", _config(d, "robot: {urdf: null, stock: robo9000}\n")],
        "available",
    ),
    (
        "urdf-not-xml",
        lambda d, w, g: ["run", _config(d, f"robot: {{urdf: {_file(d, 'x.urdf', 'not xml')}}}\n")],
        "malformed XML",
    ),
    (
        "urdf-negative-mass",
        lambda d, w, g: [
            "run",
            _urdf(
                d,
                _link2_inertial("-11.36", 'ixx="0" ixy="0" ixz="0" iyy="0.17" iyz="0" izz="0.17"'),
            ),
        ],
        "negative",
    ),
    (
        "urdf-triangle",
        lambda d, w, g: [
            "run",
            _urdf(
                d,
                _link2_inertial("11.36", 'ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.5"'),
            ),
        ],
        "triangle",
    ),
    (
        "urdf-not-psd",
        lambda d, w, g: [
            "run",
            _urdf(
                d,
                _link2_inertial(
                    "11.36", 'ixx="-0.1" ixy="0" ixz="0" iyy="0.17" iyz="0" izz="0.17"'
                ),
            ),
        ],
        "semi-definite",
    ),
    (
        "urdf-massless-moving",
        lambda d, w, g: [
            "run",
            _urdf(d, _link2_inertial("0", 'ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"')),
        ],
        "moves no mass",
    ),
    (
        "urdf-mass-nan",
        lambda d, w, g: [
            "run",
            _urdf(
                d, _link2_inertial("nan", 'ixx="0" ixy="0" ixz="0" iyy="0.17" iyz="0" izz="0.17"')
            ),
        ],
        "link",
    ),
    (
        "urdf-mesh-package-escape",
        lambda d, w, g: ["run", _urdf(d, _mesh("package://../../../../tmp/x/secret.obj"))],
        "leaves the robot's package folders",
    ),
    (
        "urdf-mesh-absolute-escape",
        lambda d, w, g: ["run", _urdf(d, _mesh("/etc/passwd"))],
        "leaves the robot's package folders",
    ),
    (
        "urdf-mesh-relative-escape",
        lambda d, w, g: ["run", _urdf(d, _mesh("../../../../../etc/hosts"))],
        "leaves the robot's package folders",
    ),
    ("name-nul", lambda d, w, g: ["run", _config(d, 'name: "a\\0b"\n')], "name"),
    ("name-slash", lambda d, w, g: ["run", DAC, "--set", "name=a/b"], "name"),
    (
        "q-and-ik",
        lambda d, w, g: ["run", DAC, "--set", "initial_state.ik={position: [0.432, -0.432]}"],
        "exactly one",
    ),
    (
        "q-length",
        lambda d, w, g: ["run", DAC, "--set", "initial_state.q=[0,0,0]"],
        "initial_state.q",
    ),
    (
        "iac-p0-and-scale",
        lambda d, w, g: ["run", IAC, "--set", "controller.p0_scale=1.0"],
        "exactly one of p0",
    ),
    (
        "iac-gamma-length",
        lambda d, w, g: ["run", IAC, "--set", "controller.gamma=[1,2]"],
        "one per parameter",
    ),
    (
        "iac-paper-params-on-3r",
        lambda d, w, g: [
            "run",
            PLANAR3,
            "--set",
            "controller.parameters=paper",
            "--set",
            "controller.gamma=1.0",
        ],
        "parameters: base",
    ),
    (
        "payload-negative",
        lambda d, w, g: ["run", DAC, "--set", "robot.payload={mass: -2}"],
        "robot.payload.mass",
    ),
    (
        "bd-bad-literal",
        lambda d, w, g: ["run", DAC, "--set", "impedance.B_d=overdamped"],
        "impedance.B_d",
    ),
    (
        "orientation-ref-bad",
        lambda d, w, g: ["run", DAC, "--set", "robot.orientation_reference=[1,2]"],
        "orientation_reference",
    ),
    (
        "friction-negative",
        lambda d, w, g: ["run", DAC, "--set", "environment.friction={mu: -0.3}"],
        "environment.friction.mu",
    ),
    (
        "sensor-delay-float",
        lambda d, w, g: [
            "run",
            DAC,
            "--set",
            "environment.sensor_faults=[{kind: delay, samples: 1.5}]",
        ],
        "sensor_faults[0].samples",
    ),
    (
        "sensor-cutoff-nyquist",
        lambda d, w, g: [
            "run",
            DAC,
            "--set",
            "environment.sensor_faults=[{kind: lowpass, cutoff: 600}]",
        ],
        "Nyquist",
    ),
    (
        "sensor-dropout-probability",
        lambda d, w, g: [
            "run",
            DAC,
            "--set",
            "environment.sensor_faults=[{kind: dropout, probability: 1.5}]",
        ],
        "probability",
    ),
    (
        "sensor-fault-unknown",
        lambda d, w, g: ["run", DAC, "--set", "environment.sensor_faults=[{kind: drift}]"],
        "sensor_faults[0]",
    ),
    (
        "sensor-bias-length",
        lambda d, w, g: [
            "run",
            DAC,
            "--set",
            "environment.sensor_faults=[{kind: bias, value: [1]}]",
        ],
        "expected 3 numbers",
    ),
    (
        "actuator-rate-length",
        lambda d, w, g: [
            "run",
            DAC,
            "--set",
            "simulation.actuator_faults=[{kind: rate_limit, rate: [1, 2, 3]}]",
        ],
        "one per joint",
    ),
    (
        "actuator-saturation-negative",
        lambda d, w, g: [
            "run",
            DAC,
            "--set",
            "simulation.actuator_faults=[{kind: saturation, limit: -5}]",
        ],
        "positive",
    ),
    (
        "retreat-order",
        lambda d, w, g: [
            "run",
            DAC,
            "--set",
            "environment.wall.retreat={times: [1, 0], values: [0, 0]}",
        ],
        "increasing",
    ),
    (
        "feature-along-normal",
        lambda d, w, g: [
            "run",
            DAC,
            "--set",
            "environment.wall.features=[{along: [1, 0, 0], start: 0, end: 0.1}]",
        ],
        "along the wall normal",
    ),
    (
        "joint-friction-negative",
        lambda d, w, g: ["run", DAC, "--set", "robot.joint_friction={viscous: -1}"],
        "non-negative",
    ),
    (
        "zoo-negative-integral",
        lambda d, w, g: [
            "run",
            str(CONFIGS / "zoo" / "parallel.yaml"),
            "--set",
            "controller.KI=-0.001",
        ],
        "controller.KI",
    ),
    (
        "zoo-zero-admittance-mass",
        lambda d, w, g: [
            "run",
            str(CONFIGS / "zoo" / "admittance.yaml"),
            "--set",
            "controller.M=[0, 2.5]",
        ],
        "controller.M[0]",
    ),
    (
        "zoo-stiffness-length",
        lambda d, w, g: [
            "run",
            str(CONFIGS / "zoo" / "impedance.yaml"),
            "--set",
            "controller.K=[1, 2, 3]",
        ],
        "expected 2 numbers",
    ),
    (
        "zoo-negative-damping",
        lambda d, w, g: ["run", str(CONFIGS / "zoo" / "hybrid.yaml"), "--set", "controller.Kv=-40"],
        "controller.Kv",
    ),
    # ---- discretization rules (controllers/rules.py): an unknown rule names its key
    (
        "iac-integral-rule-unknown",
        lambda d, w, g: ["run", IAC, "--set", "controller.integral_rule=midpoint"],
        "controller.integral_rule",
    ),
    (
        "iac-adaptation-rule-unknown",
        lambda d, w, g: ["run", IAC, "--set", "controller.adaptation_rule=euler"],
        "controller.adaptation_rule",
    ),
    (
        "dac-adaptation-rule-unknown",
        lambda d, w, g: ["run", DAC, "--set", "controller.adaptation_rule=Backward"],
        "controller.adaptation_rule",
    ),
    (
        "dac-integral-rule-not-a-key",
        lambda d, w, g: ["run", DAC, "--set", "controller.integral_rule=forward"],
        "controller.integral_rule",
    ),
    *(
        (
            f"{name}-integral-rule-unknown",
            lambda d, w, g, name=name: [
                "run",
                str(CONFIGS / "zoo" / f"{name}.yaml"),
                "--set",
                "controller.integral_rule=5",
            ],
            "controller.integral_rule",
        )
        for name in ("parallel", "hybrid", "seraji_colbert", "admittance")
    ),
    (
        "null-posture-length",
        lambda d, w, g: [
            "run",
            str(CONFIGS / "planar3" / "position_only_iac.yaml"),
            "--set",
            "task.null_space={posture: [0, 0]}",
        ],
        "task.null_space.posture",
    ),
    (
        "null-stiffness-zero",
        lambda d, w, g: [
            "run",
            str(CONFIGS / "planar3" / "position_only_iac.yaml"),
            "--set",
            "task.null_space={stiffness: 0}",
        ],
        "task.null_space.stiffness",
    ),
    (
        "null-damping-negative",
        lambda d, w, g: [
            "run",
            str(CONFIGS / "planar3" / "position_only_iac.yaml"),
            "--set",
            "task.null_space={damping: [-1, 1, 1]}",
        ],
        "task.null_space.damping",
    ),
    (
        "zoo-on-redundant-arm",
        lambda d, w, g: [
            "run",
            str(CONFIGS / "planar3" / "position_only_iac.yaml"),
            "--set",
            "controller={kind: hybrid, KF: 0, KI: 5, Kv: 40}",
        ],
        "redundant arm",
    ),
    (
        "locked-joint-unknown",
        lambda d, w, g: ["run", DAC, "--set", "robot.locked_joints={elbow: 0.0}"],
        "joints are",
    ),
    (
        "joint-limits-word",
        lambda d, w, g: ["run", DAC, "--set", "simulation.joint_limits=warn"],
        "simulation.joint_limits",
    ),
    (
        "engine-unknown",
        lambda d, w, g: ["run", DAC, "--set", "simulation.engine=fast"],
        "simulation.engine: Input should be 'compiled' or 'python'",
    ),
    (
        "k1-scalar-negative",
        lambda d, w, g: ["run", DAC, "--set", "controller.K1=-1"],
        "controller.K1",
    ),
    (
        "k1-scalar-word",
        lambda d, w, g: ["run", DAC, "--set", "controller.K1=stiff"],
        "controller.K1",
    ),
    ("kd-scalar-zero", lambda d, w, g: ["run", IAC, "--set", "controller.K_D=0"], "controller.K_D"),
    (
        "md-scalar-negative",
        lambda d, w, g: ["run", DAC, "--set", "impedance.M_d=-2"],
        "impedance.M_d",
    ),
    (
        "engine-not-a-word",
        lambda d, w, g: ["run", DAC, "--set", "simulation.engine=[compiled]"],
        "simulation.engine",
    ),
    # ---- --set syntax
    ("set-no-equals", lambda d, w, g: ["run", DAC, "--set", "controller.K1"], "KEY=VALUE"),
    ("set-empty-key", lambda d, w, g: ["run", DAC, "--set", "controller..K1=1"], "dotted key"),
    ("set-bad-yaml", lambda d, w, g: ["run", DAC, "--set", "controller.K1=[1,"], "not valid YAML"),
    ("set-into-value", lambda d, w, g: ["run", DAC, "--set", "simulation.dt.x=1"], "not a section"),
    # ---- outputs
    (
        "out-not-empty",
        lambda d, w, g: ["run", DAC, "--out", str(Path(_file(d, "full/f.txt", "x")).parent)],
        "already exists",
    ),
    ("out-is-file", lambda d, w, g: ["run", DAC, "--out", _file(d, "afile", "x")], "is a file"),
    # ---- view
    ("view-missing", lambda d, w, g: ["view", str(d / "nothing")], "not a folder"),
    ("view-not-run", lambda d, w, g: ["view", str(d)], "missing config.yaml"),
    (
        "view-csv-empty",
        lambda d, w, g: ["view", _damaged(d, g, csv=b""), "--html", str(w / "x.html")],
        "empty",
    ),
    (
        "view-csv-truncated",
        lambda d, w, g: ["view", _damaged(d, g, csv=_truncated(g)), "--html", str(w / "x.html")],
        "truncated",
    ),
    (
        "view-csv-header-only",
        lambda d, w, g: ["view", _damaged(d, g, csv=_header_only(g)), "--html", str(w / "x.html")],
        "no samples",
    ),
    (
        "view-csv-binary",
        lambda d, w, g: [
            "view",
            _damaged(d, g, csv=os.urandom(512) + b"\x00"),
            "--html",
            str(w / "x.html"),
        ],
        "damaged",
    ),
    (
        "view-config-syntax",
        lambda d, w, g: ["view", _damaged(d, g, config="robot: [\n"), "--html", str(w / "x.html")],
        "YAML syntax error",
    ),
    ("view-fps-zero", lambda d, w, g: ["view", str(g), "--fps", "0"], "--fps"),
    ("view-fps-negative", lambda d, w, g: ["view", str(g), "--fps", "-5"], "--fps"),
    (
        "view-fps-huge",
        lambda d, w, g: ["view", str(g), "--html", str(w / "x.html"), "--fps", "1e9"],
        "--fps",
    ),
    ("view-fps-nan", lambda d, w, g: ["view", str(g), "--fps", "nan"], "--fps"),
    ("view-speed-negative", lambda d, w, g: ["view", str(g), "--speed", "-1"], "--speed"),
    ("view-speed-nan", lambda d, w, g: ["view", str(g), "--speed", "nan"], "--speed"),
    ("view-speed-word", lambda d, w, g: ["view", str(g), "--speed", "fast"], "--speed"),
    (
        "view-exit-after-negative",
        lambda d, w, g: ["view", str(g), "--exit-after", "-1"],
        "--exit-after",
    ),
    (
        "view-exit-after-nan",
        lambda d, w, g: ["view", str(g), "--exit-after", "nan"],
        "--exit-after",
    ),
    (
        "view-at-outside",
        lambda d, w, g: ["view", str(g), "--html", str(w / "x.html"), "--at", "99"],
        "--at",
    ),
    (
        "view-html-exists",
        lambda d, w, g: ["view", str(g), "--html", _file(d, "old.html", "<html/>")],
        "already exists",
    ),
    # ---- commands
    ("unknown-command", lambda d, w, g: ["frobnicate"], "invalid choice"),
    ("run-no-config", lambda d, w, g: ["run"], "required"),
    ("unknown-option", lambda d, w, g: ["run", DAC, "--colour"], "unrecognized"),
    ("list-unknown-section", lambda d, w, g: ["list", "robot"], "takes plug-ins"),
    (
        "reproduce-configs-missing",
        lambda d, w, g: ["reproduce", "--configs", str(d / "none"), "--out", str(w / "r")],
        "does not exist",
    ),
]


# --------------------------------------------------------------------------- tune files
def _tune(
    d: Path, params: str = "", scenarios: str = "[{}]", objective: str = "", extra: str = ""
) -> str:
    """A tune file of the DAC (a valid one when every argument is left out)."""
    params = params or "  controller.Lambda: {low: 10, high: 60}\n"
    objective = objective or "{metric: max_abs_force_error}"
    return _file(
        d,
        "tune.yaml",
        f"config: {DAC}\nset: [task.duration=0.2]\ntrials: 2\nparams:\n{params}"
        f"scenarios: {scenarios}\nobjective: {objective}\n{extra}",
    )


def _taken_by_another_tune(d: Path, w: Path) -> list[str]:
    """A tune folder whose tune.yaml records another tune, and whose study.db is gone."""
    out = d / "taken"
    out.mkdir()
    (out / "tune.yaml").write_text(
        "tune:\n  description: ''\n  config: x\n  sampler: {kind: tpe, seed: 99}\n"
    )
    return ["tune", _tune(d), "--out", str(out)]


CASES += [
    ("tune-missing", lambda d, w, g: ["tune", str(d / "none.yaml"), "--out", str(w / "t")],
     "does not exist"),
    ("tune-unknown-top-key", lambda d, w, g: ["tune", _tune(d, extra="budget: 3\n"), "--out",
     str(w / "t")], "budget: unknown key"),
    ("tune-low-not-below-high", lambda d, w, g: ["tune", _tune(
        d, "  controller.Lambda: {low: 60, high: 10}\n"), "--out", str(w / "t")],
     "params.controller.Lambda: needs low < high"),
    ("tune-log-nonpositive-low", lambda d, w, g: ["tune", _tune(
        d, "  controller.Lambda: {low: 0, high: 10, log: true}\n"), "--out", str(w / "t")],
     "params.controller.Lambda: log: true needs 0 < low"),
    ("tune-unknown-param-key", lambda d, w, g: ["tune", _tune(
        d, "  controller.Lamda: {low: 1, high: 10}\n"), "--out", str(w / "t")],
     "params.controller.Lamda: controller.Lamda is not a key"),
    ("tune-param-unknown-bound-key", lambda d, w, g: ["tune", _tune(
        d, "  controller.Lambda: {low: 1, hi: 10}\n"), "--out", str(w / "t")],
     "params.controller.Lambda.hi: unknown key"),
    ("tune-vector-without-axes", lambda d, w, g: ["tune", _tune(
        d, "  controller.K1: {low: 1000, high: 9000}\n"), "--out", str(w / "t")],
     "params.controller.K1.axes"),
    ("tune-param-refused-at-bound", lambda d, w, g: ["tune", _tune(
        d, "  controller.beta: {low: -1, high: 2}\n"), "--out", str(w / "t")],
     "params.controller.beta: the config refuses it at its low bound"),
    ("tune-empty-scenarios", lambda d, w, g: ["tune", _tune(d, scenarios="[]"), "--out",
     str(w / "t")], "scenarios"),
    ("tune-scenario-refused", lambda d, w, g: ["tune", _tune(
        d, scenarios="[{}, {simulation.dt: -1}]"), "--out", str(w / "t")], "scenarios[1]"),
    ("tune-constraint-min-unreachable", lambda d, w, g: ["tune", _tune(
        d, extra="constraints: {min: {stability_margin: 1.5}}\n"), "--out", str(w / "t")],
     "constraints.min.stability_margin: no run can meet stability_margin >= 1.5: it is at most 1"),
    ("tune-constraint-min-not-a-number", lambda d, w, g: ["tune", _tune(
        d, extra="constraints: {min: {stability_margin: high}}\n"), "--out", str(w / "t")],
     "constraints.min.stability_margin: expected a finite number, the least value allowed"),
    ("tune-constraint-min-unknown-metric", lambda d, w, g: ["tune", _tune(
        d, extra="constraints: {min: {margin: 0.1}}\n"), "--out", str(w / "t")],
     "constraints.min.margin: unknown metric 'margin'"),
    ("tune-unknown-metric", lambda d, w, g: ["tune", _tune(
        d, objective="{metric: max_force}"), "--out", str(w / "t")],
     "objective.metric: unknown metric 'max_force'"),
    ("tune-timing-metric", lambda d, w, g: ["tune", _tune(
        d, objective="{metric: sim_wall_s}"), "--out", str(w / "t")],
     "objective.metric: 'sim_wall_s' is a wall-clock cost"),
    ("tune-bad-aggregate", lambda d, w, g: ["tune", _tune(
        d, objective="{metric: sse_force, aggregate: median}"), "--out", str(w / "t")],
     "objective"),
    ("tune-three-objectives", lambda d, w, g: ["tune", _tune(
        d, objective="[{metric: sse_force}, {metric: sse_position}, {metric: steps}]"),
     "--out", str(w / "t")], "objective"),
    ("tune-unknown-sampler", lambda d, w, g: ["tune", _tune(
        d, extra="sampler: {kind: grid}\n"), "--out", str(w / "t")], "sampler.kind"),
    ("tune-constraint-unknown-metric", lambda d, w, g: ["tune", _tune(
        d, extra="constraints: {max: {bounces: 0}}\n"), "--out", str(w / "t")],
     "constraints.max.bounces"),
    ("tune-trials-zero", lambda d, w, g: ["tune", _tune(d), "--out", str(w / "t"), "--trials",
     "0"], "--trials: must be at least 1"),
    ("tune-file-trials-zero", lambda d, w, g: ["tune", _file(d, "t0.yaml", Path(_tune(
        d)).read_text().replace("trials: 2", "trials: 0")), "--out", str(w / "t")], "trials"),
    ("tune-config-unknown", lambda d, w, g: ["tune", _file(d, "tc.yaml", Path(_tune(
        d)).read_text().replace(f"config: {DAC}", "config: paper/nope")), "--out", str(w / "t")],
     "config: 'paper/nope' is neither a file"),
    ("tune-set-bad-value", lambda d, w, g: ["tune", _file(d, "ts.yaml", Path(_tune(
        d)).read_text().replace("set: [task.duration=0.2]", "set: [task.duration=-1]")),
     "--out", str(w / "t")], "task.duration"),
    ("tune-int-without-integer", lambda d, w, g: ["tune", _tune(
        d, "  controller.Lambda: {low: 10.2, high: 10.7, int: true}\n"), "--out", str(w / "t")],
     "params.controller.Lambda: int: true needs an integer"),
    ("tune-sampler-seed-text", lambda d, w, g: ["tune", _tune(
        d, extra="sampler: {kind: tpe, seed: abc}\n"), "--out", str(w / "t")], "sampler.seed"),
    ("tune-workers-zero", lambda d, w, g: ["tune", _tune(d), "--out", str(w / "t"),
     "--workers", "0"], "--workers: must be at least 1"),
    ("tune-folder-of-another-tune", lambda d, w, g: _taken_by_another_tune(d, w),
     "study.db is missing beside the tune's tune.yaml"),
    ("tune-folder-not-a-tune", lambda d, w, g: ["tune", _tune(d), "--out", str(g)],
     "is not a tune folder"),
]  # fmt: skip

# Continuous joints (nq ≠ nv): the user writes one angle per joint; other nq ≠ nv joints are
# refused at load.
CASES += [
    ("kinova-q-as-cos-sin", lambda d, w, g: ["run", _config(
        d, "initial_state: {q: [1.0, 0.0, 4.4, 1.7, 1.0, 0.0, 1.3, 1.0, 0.0], ik: null}\n",
        str(CONFIGS / "kinova" / "baseline.yaml"))],
     "initial_state.q: expected 6 numbers (one angle per joint in rad: a continuous joint's θ"),
    ("controller-urdf-continuous-where-plant-revolute", lambda d, w, g: ["run", _config(
        d, "robot: {controller_urdf: " + _file(d, "c.urdf", PAPER_URDF.read_text().replace(
            'type="revolute"', 'type="continuous"')) + "}\n")],
     "robot.controller_urdf: has nq = 4, nv = 2 (continuous: joint1, joint2) where the plant "
     "has nq = 2, nv = 2 (continuous: none)"),
    ("urdf-planar-joint", lambda d, w, g: ["run", _urdf(
        d, lambda t: t.replace('type="revolute"', 'type="planar"', 1))],
     "joint 'joint1' is a JointModelPlanar (nq=4, nv=3); supported joints are revolute, "
     "prismatic and continuous"),
]  # fmt: skip
# Curved surfaces (environment.surface) and the arc position profile (issue 20, part 3).
CYLINDER = str(CONFIGS / "surface" / "cylinder_dac.yaml")
SPHERE = str(CONFIGS / "surface" / "sphere_iac.yaml")
CASES += [
    ("surface-sphere-radius-zero",
     lambda d, w, g: ["run", SPHERE, "--set", "environment.surface.radius=0.0"],
     "environment.surface.radius: must be positive"),
    ("surface-sphere-radius-negative",
     lambda d, w, g: ["run", SPHERE, "--set", "environment.surface.radius=-0.2"],
     "environment.surface.radius: must be positive"),
    ("surface-cylinder-zero-axis",
     lambda d, w, g: ["run", CYLINDER, "--set", "environment.surface.axis=[0.0, 0.0, 0.0]"],
     "environment.surface.axis: must be non-zero"),
    ("surface-cylinder-radius-zero",
     lambda d, w, g: ["run", CYLINDER, "--set", "environment.surface.radius=0.0"],
     "environment.surface.radius: must be positive"),
    ("surface-start-inside-cylinder",
     lambda d, w, g: ["run", CYLINDER, "--set", "environment.surface.radius=0.16"],
     "mm inside the cylinder"),
    ("surface-start-inside-sphere",
     lambda d, w, g: ["run", SPHERE, "--set", "environment.surface.center=[0.5, 0.0, 0.11]"],
     "mm inside the sphere"),
    ("surface-and-wall-together",
     lambda d, w, g: ["run", DAC, "--set",
                      "environment.surface={kind: sphere, center: [1.0, 0.0, 0.0], radius: 0.5}"],
     "not both"),
    ("surface-unknown-kind",
     lambda d, w, g: ["run", CYLINDER, "--set", "environment.surface.kind=torus"],
     "environment.surface"),
    ("surface-plane-zero-normal",
     lambda d, w, g: ["run", DAC, "--set", "environment.wall=null", "--set",
                      "environment.surface={kind: plane, point: [0.432, 0.0, 0.0], "
                      "normal: [0.0, 0.0, 0.0]}"],
     "environment.surface.normal: must be non-zero"),
    ("surface-cylinder-unknown-key",
     lambda d, w, g: ["run", CYLINDER, "--set", "environment.surface.height=1.0"],
     "environment.surface"),
    ("surface-normal-outside-task",
     lambda d, w, g: ["run", CYLINDER, "--set", "environment.surface.axis=[0.0, 1.0, 0.0]",
                      "--set", "environment.surface.point=[0.4261996577635483, 0.0, 0.15]"],
     "environment.surface"),
    ("arc-plane-not-a-task-axis",
     lambda d, w, g: ["run", CYLINDER, "--set", "task.position.plane=[x, z]"],
     "task.position.plane: 'z' is not a task axis"),
    ("arc-radius-zero",
     lambda d, w, g: ["run", CYLINDER, "--set", "task.position.radius=0.0"],
     "task.position.radius"),
    ("arc-negative-ramp",
     lambda d, w, g: ["run", CYLINDER, "--set", "task.position.ramp=-1.0"],
     "task.position.ramp"),
    ("surface-sphere-center-two-numbers",
     lambda d, w, g: ["run", SPHERE, "--set", "environment.surface.center=[0.5, 0.0]"],
     "environment.surface.center"),
    ("surface-cylinder-point-not-numbers",
     lambda d, w, g: ["run", CYLINDER, "--set", "environment.surface.point=[a, b, c]"],
     "environment.surface.point"),
    ("arc-center-wrong-length",
     lambda d, w, g: ["run", CYLINDER, "--set", "task.position.center=[0.55, 0.0, 0.0]"],
     "task.position.center"),
    ("arc-angular-speed-missing",
     lambda d, w, g: ["run", CYLINDER, "--set", "task.position={kind: arc, center: [0.55, 0.0], "
                      "radius: 0.15}"],
     "task.position.angular_speed"),
    ("arc-start-angle-not-a-number",
     lambda d, w, g: ["run", CYLINDER, "--set", "task.position.start_angle=half"],
     "task.position.start_angle"),
]  # fmt: skip
# ---- free space and disturbances on the plant (issue 20, parts 1 and 2)
_FREE = str(CONFIGS / "free" / "paper_iac.yaml")
_PUSH = "environment.disturbances=[{kind: wrench, frame: %s, force: %s}]"
CASES += [
    ("disturbance-frame-missing", lambda d, w, g: ["run", DAC, "--set", _PUSH % (
        "nope", "{kind: constant, value: [1.0, 0.0, 0.0]}")],
     "environment.disturbances[0].frame: no frame 'nope' in the plant's model; its frames: "
     "'base_link'"),
    ("disturbance-frame-fixed-to-the-world", lambda d, w, g: ["run", DAC, "--set", _PUSH % (
        "base_link", "{kind: constant, value: [1.0, 0.0, 0.0]}")],
     "environment.disturbances[0].frame: 'base_link' is fixed to the world (no joint moves "
     "it): a wrench there moves nothing; one of the moving frames: 'joint1'"),
    ("disturbance-sine-negative-frequency", lambda d, w, g: ["run", DAC, "--set", _PUSH % (
        "tool", "{kind: sine, amplitude: [1.0, 0.0, 0.0], frequency: -1.0}")],
     "environment.disturbances[0].force.frequency: Input should be greater than or equal to 0"),
    ("disturbance-table-not-increasing", lambda d, w, g: ["run", DAC, "--set", _PUSH % (
        "tool", "{kind: table, times: [0.0, 1.0, 1.0], values: [[0, 0, 0], [1, 0, 0], [2, 0, 0]]}")],
     "environment.disturbances[0].force: times must be strictly increasing"),
    ("disturbance-profile-unknown-kind", lambda d, w, g: ["run", DAC, "--set", _PUSH % (
        "tool", "{kind: tabel, times: [0.0]}")],
     "environment.disturbances[0].force: unknown disturbance profile kind 'tabel'"),
    ("disturbance-unknown-kind", lambda d, w, g: ["run", DAC, "--set",
     "environment.disturbances=[{kind: push, frame: tool}]"],
     "environment.disturbances[0].kind: Input should be 'wrench'"),
    ("disturbance-vector-of-two", lambda d, w, g: ["run", DAC, "--set", _PUSH % (
        "tool", "{kind: constant, value: [1.0, 0.0]}")],
     "environment.disturbances[0].force.value"),
    ("free-space-with-task-force", lambda d, w, g: ["run", _FREE, "--set",
     "task.force={kind: constant, value: 10.0}"],
     "task.force: is given in free space (no environment.wall or environment.surface)"),
    ("free-space-with-stiffness", lambda d, w, g: ["run", _FREE, "--set",
     "environment.stiffness={kind: constant, value: 10000.0}"],
     "environment.stiffness: K_e is given but there is no environment.wall or "
     "environment.surface"),
    ("free-space-on-wall-true", lambda d, w, g: ["run", _FREE, "--set", "initial_state.on_wall=true"],
     "initial_state.on_wall: is true but there is no environment.wall or environment.surface"),
    ("wall-without-damping", lambda d, w, g: ["run", DAC, "--set", "environment.damping=null"],
     "environment.damping: is required with a wall or a surface"),
    ("wall-without-task-force", lambda d, w, g: ["run", DAC, "--set", "task.force=null"],
     "task.force: is required with a wall or a surface"),
]  # fmt: skip


# ---- impedance-lab stability (issue 30)
_STATELESS = str(CONFIGS.parent / "examples" / "custom_controller.yaml")
CASES += [
    ("stability-time-outside-run", lambda d, w, g: ["stability", DAC, "--at", "0.5,3.5", "--out",
     str(w / "s")], "--at: time 3.5 s is outside the run: 0 < t < 3 s"),
    ("stability-time-negative", lambda d, w, g: ["stability", DAC, "--at=-0.1", "--out",
     str(w / "s")], "--at: time -0.1 s is outside the run"),
    ("stability-time-not-a-number", lambda d, w, g: ["stability", DAC, "--at", "0.5,soon",
     "--out", str(w / "s")], "--at: expected comma-separated numbers [s], got 'soon'"),
    ("stability-every-beyond-run", lambda d, w, g: ["stability", DAC, "--every", "5", "--out",
     str(w / "s")], "--every: 5 s leaves no time inside the run"),
    ("stability-every-negative", lambda d, w, g: ["stability", DAC, "--every=-1", "--out",
     str(w / "s")], "--every must be a positive number of seconds"),
    ("stability-periods-empty", lambda d, w, g: ["stability", DAC, "--periods=", "--out",
     str(w / "s")], "--periods: give at least one sample period [s]"),
    ("stability-periods-negative", lambda d, w, g: ["stability", DAC, "--periods=0.001,-0.002",
     "--out", str(w / "s")], "--periods: each period must be a positive number of s, got -0.002"),
    ("stability-periods-zero", lambda d, w, g: ["stability", DAC, "--periods", "0", "--out",
     str(w / "s")], "--periods: each period must be a positive number of s, got 0"),
    ("stability-window-negative", lambda d, w, g: ["stability", DAC, "--window=-1", "--out",
     str(w / "s")], "--window must be at least 0 periods"),
    ("stability-no-out", lambda d, w, g: ["stability", DAC], "--out"),
    ("stability-out-taken", lambda d, w, g: ["stability", DAC, "--out", str(g)], "already"),
    ("stability-engine-unknown", lambda d, w, g: ["stability", DAC, "--engine", "fast", "--out",
     str(w / "s")], "invalid choice"),
    ("stability-bad-set", lambda d, w, g: ["stability", DAC, "--set", "controller.K1=[1,", "--out",
     str(w / "s")], "not valid YAML"),
    ("stability-stateless-controller", lambda d, w, g: ["stability", _STATELESS, "--out",
     str(w / "s")], "controller.kind: TaskPD declares no state"),
]  # fmt: skip


def _snapshot(folder: Path) -> dict[str, str]:
    out = {}
    for path in sorted(folder.rglob("*")):
        rel = str(path.relative_to(folder))
        out[rel] = hashlib.sha1(path.read_bytes()).hexdigest() if path.is_file() else "dir"
    return out


class _Timeout(Exception):
    pass


def _alarm(signum, frame):
    raise _Timeout("the command took more than 10 s")


def test_corpus_is_large_and_covers_every_class():
    """At least 60 distinct malformed inputs."""
    assert len(CASES) >= 60 and len({c[0] for c in CASES}) == len(CASES)


@pytest.mark.parametrize(("case", "make", "expected"), CASES, ids=[c[0] for c in CASES])
def test_malformed_input_is_one_line_exit_2_and_leaves_nothing(
    case, make, expected, tmp_path, good_run, monkeypatch, capsys
):
    """Exit code 2; exactly one stderr line, ``impedance-lab: error: …`` saying what was
    wrong; no traceback; nothing written (working folder still empty, inputs untouched);
    within 10 s."""
    inputs, work = tmp_path / "inputs", tmp_path / "work"
    inputs.mkdir()
    work.mkdir()
    argv = make(inputs, work, good_run)
    before = _snapshot(inputs)
    good_before = _snapshot(good_run)
    monkeypatch.chdir(work)
    previous = signal.signal(signal.SIGALRM, _alarm)
    signal.alarm(10)
    start = time.monotonic()
    try:
        try:
            code = main(argv)
        except SystemExit as exc:  # argparse usage errors
            code = exc.code
    finally:
        signal.alarm(0)
        signal.signal(signal.SIGALRM, previous)
    elapsed = time.monotonic() - start
    err = capsys.readouterr().err
    lines = err.strip().splitlines()
    assert code == 2, err
    assert len(lines) == 1, lines
    assert lines[0].startswith("impedance-lab: error:") and "Traceback" not in err
    assert expected in lines[0], lines[0]
    assert len(lines[0]) < 2100
    assert elapsed < 10
    assert _snapshot(work) == {}, "something was written"
    assert _snapshot(inputs) == before and _snapshot(good_run) == good_before


@pytest.mark.parametrize("engine", ["python", "compiled"])
def test_sigterm_removes_the_half_written_run(tmp_path, engine):
    """SIGTERM during a run, in the Python loop or inside the compiled one, ends it with exit
    143 and leaves no run or staging folder."""
    if engine == "python":
        args = [sys.executable, "-m", "impedance_lab.cli", "run", IAC, "--set", "task.duration=30"]
        args += ["--set", "simulation.engine=python"]
    else:  # long enough in C++ (200 RK4 substeps per period) to be caught inside the loop
        args = [sys.executable, "-m", "impedance_lab.cli", "run", IAC.replace("iac", "dac")]
        args += ["--set", "task.duration=60", "--set", "simulation.substeps=200"]
    args += ["--set", "task.position.duration=3", "--set", "task.force.duration=3"]
    proc = subprocess.Popen(args, cwd=tmp_path, stderr=subprocess.PIPE, text=True)
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline:  # wait until it has imported, built and is simulating
        with open(f"/proc/{proc.pid}/stat") as fh:
            fields = fh.read().rsplit(")", 1)[1].split()
        if (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK") > 4.0:
            break
        time.sleep(0.1)
    proc.send_signal(signal.SIGTERM)
    _, err = proc.communicate(timeout=30)
    assert proc.returncode == 143, err
    assert "Traceback" not in err and err.strip().splitlines() == ["impedance-lab: terminated"]
    leftovers = list((tmp_path / "runs").rglob("*")) if (tmp_path / "runs").exists() else []
    assert leftovers == []


def test_yaml_stays_safe_load(tmp_path):
    """A YAML tag constructing a Python object is refused, not executed."""
    marker = tmp_path / "pwned"
    cfg = _file(tmp_path, "x.yaml", f"a: !!python/object/apply:os.system ['touch {marker}']\n")
    proc = subprocess.run(
        [sys.executable, "-m", "impedance_lab.cli", "run", cfg],
        capture_output=True,
        text=True,
        cwd=tmp_path,
        timeout=60,
    )
    assert proc.returncode == 2 and not marker.exists()


# =========================================================================== sweeps (issue 21)
# Sweep and sweep-plot mistakes: the same rule (exit 2, one line, nothing written, < 10 s).
_HELD: list = []  # lock files held open by a case while it runs


def _sweep(d: Path, body: str, name: str = "sweep.yaml") -> str:
    sets = "set: [task.duration=0.2, task.position.duration=3.0, task.force.duration=3.0]\n"
    return _file(d, name, sets + body)


def _huge_sweep(d: Path) -> str:
    keys = ", ".join(
        f"controller.lambda{i}: [10, 11, 12, 13, 14, 15, 16, 17, 18, 19]" for i in (1, 2)
    )
    keys += ", " + ", ".join(
        f"robot.payload.x{i}: [0, 1, 2, 3, 4, 5, 6, 7, 8, 9]" for i in range(7)
    )
    return _sweep(d, f"configs: [{IAC}]\ngrid: {{{keys}}}\n")


def _sweep_folder(d: Path, sweep_yaml: str) -> str:
    _file(d, "old/cells/.keep", "")
    return str(Path(_file(d, "old/sweep.yaml", sweep_yaml)).parent)


def _busy_folder(d: Path) -> str:
    import fcntl

    lock = Path(_file(d, "busy/.lock", "4242\n"))
    fh = open(lock)
    fcntl.flock(fh, fcntl.LOCK_EX)
    _HELD.append(fh)
    return str(lock.parent)


def _closed_port() -> int:
    import socket

    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _results(d: Path) -> str:
    """A small sweep folder's results.parquet: config × simulation.dt × stiffness scale."""
    import pyarrow as pa
    import pyarrow.parquet as pq

    rows = [
        {"config": "paper/dac_1ms", "simulation.dt": dt, "environment.stiffness.scale": k,
         "repeat": 0, "status": "ok", "reason": "", "sse_force": dt * k, "cell": i, "key": f"k{i}"}
        for i, (dt, k) in enumerate([(0.001, 1.0), (0.001, 2.0), (0.002, 1.0), (0.002, 2.0)])
    ]  # fmt: skip
    folder = d / "sw"
    folder.mkdir()
    pq.write_table(pa.Table.from_pylist(rows), folder / "results.parquet")
    return str(folder)


_OK_SWEEP = f"configs: [{DAC}]\ngrid: {{simulation.dt: [0.001, 0.002]}}\n"

SWEEP_CASES = [
    ("sweep-metrics-unknown", lambda d, w: ["sweep", _sweep(d, _OK_SWEEP + "metrics: [stability]\n"),
     "--out", str(w / "o")], "metrics[0]: 'stability' is not a metric computed on request; one of "
     "stability_margin", {}),
    ("sweep-metrics-not-a-list", lambda d, w: ["sweep", _sweep(d, _OK_SWEEP + "metrics: 5\n"),
     "--out", str(w / "o")], "metrics", {}),
    ("sweep-too-many-cells", lambda d, w: ["sweep", _huge_sweep(d), "--out", str(w / "o")],
     "1,000,000,000 cells, more than --max-cells 1,000,000", {}),
    ("sweep-past-max-cells-option",
     lambda d, w: ["sweep", _sweep(d, _OK_SWEEP), "--out", str(w / "o"), "--max-cells", "1"],
     "more than --max-cells 1", {}),
    ("sweep-random-seed-negative",
     lambda d, w: ["sweep", _sweep(d, "configs: [paper/dac_1ms]\nrandom: {samples: 2, seed: -1, "
                   "keys: {robot.payload.mass: {low: 0, high: 1}}}\n"), "--out", str(w / "o")],
     "random.seed", {}),
    ("sweep-max-cells-zero",
     lambda d, w: ["sweep", _sweep(d, _OK_SWEEP), "--max-cells", "0"], "--max-cells", {}),
    ("sweep-workers-zero",
     lambda d, w: ["sweep", _sweep(d, _OK_SWEEP), "--workers", "0"], "--workers", {}),
    ("sweep-connect-timeout-zero",
     lambda d, w: ["sweep", _sweep(d, _OK_SWEEP), "--connect-timeout", "0"], "--connect-timeout",
     {}),
    ("sweep-yaml-damaged",
     lambda d, w: ["sweep", _sweep(d, _OK_SWEEP), "--out", _sweep_folder(d, "sweep: [\n")],
     "sweep.yaml is damaged", {}),
    ("sweep-yaml-empty",
     lambda d, w: ["sweep", _sweep(d, _OK_SWEEP), "--out", _sweep_folder(d, "")],
     "sweep.yaml is damaged", {}),
    ("sweep-yaml-not-mapping",
     lambda d, w: ["sweep", _sweep(d, _OK_SWEEP), "--out", _sweep_folder(d, "- 1\n- 2\n")],
     "sweep.yaml is damaged", {}),
    ("sweep-out-busy",
     lambda d, w: ["sweep", _sweep(d, _OK_SWEEP), "--out", _busy_folder(d)],
     "in use by another sweep (process 4242)", {}),
    ("sweep-scheduler-garbage",
     lambda d, w: ["sweep", _sweep(d, _OK_SWEEP), "--out", str(w / "o"), "--scheduler", "garbage"],
     "--scheduler 'garbage': not a scheduler address", {}),
    ("sweep-scheduler-scheme",
     lambda d, w: ["sweep", _sweep(d, _OK_SWEEP), "--out", str(w / "o"), "--scheduler",
                   "foo://127.0.0.1:8786"],
     "unknown scheme 'foo'", {}),
    ("sweep-scheduler-colons",
     lambda d, w: ["sweep", _sweep(d, _OK_SWEEP), "--out", str(w / "o"), "--scheduler", "::::"],
     "not a scheduler address", {}),
    ("sweep-scheduler-port",
     lambda d, w: ["sweep", _sweep(d, _OK_SWEEP), "--out", str(w / "o"), "--scheduler",
                   "tcp://127.0.0.1:99999"],
     "port 99999", {}),
    ("sweep-scheduler-closed",
     lambda d, w: ["sweep", _sweep(d, _OK_SWEEP), "--out", str(w / "o"), "--scheduler",
                   f"tcp://127.0.0.1:{_closed_port()}", "--connect-timeout", "3"],
     "cannot connect", {}),
    ("sweep-env-scheduler-garbage",
     lambda d, w: ["sweep", _sweep(d, _OK_SWEEP), "--out", str(w / "o")],
     "DASK_SCHEDULER_ADDRESS 'not an address'", {"DASK_SCHEDULER_ADDRESS": "not an address"}),
    ("sweep-plot-x-is-y",
     lambda d, w: ["sweep-plot", _results(d), "--x", "simulation.dt", "--y", "simulation.dt"],
     "both 'simulation.dt'", {}),
    ("sweep-plot-text-metric",
     lambda d, w: ["sweep-plot", _results(d), "--x", "simulation.dt", "--y",
                   "environment.stiffness.scale", "--metric", "reason"],
     "not a numeric column", {}),
    ("sweep-plot-silent-average",
     lambda d, w: ["sweep-plot", _results(d), "--x", "simulation.dt"],
     "combine cells over environment.stiffness.scale", {}),
    ("sweep-plot-agg-unknown",
     lambda d, w: ["sweep-plot", _results(d), "--x", "simulation.dt", "--agg", "median"],
     "invalid choice", {}),
    ("sweep-plot-where-no-rows",
     lambda d, w: ["sweep-plot", _results(d), "--x", "simulation.dt", "--where",
                   "environment.stiffness.scale=3"],
     "leaves no rows", {}),
]  # fmt: skip


@pytest.mark.parametrize(
    ("case", "make", "expected", "env"), SWEEP_CASES, ids=[c[0] for c in SWEEP_CASES]
)
def test_sweep_mistake_is_one_line_exit_2_and_leaves_nothing(
    case, make, expected, env, tmp_path, monkeypatch, capsys
):
    """Exit code 2; exactly one stderr line naming the mistake; no traceback; nothing written
    (working folder empty, inputs untouched); within 10 s."""
    inputs, work = tmp_path / "inputs", tmp_path / "work"
    inputs.mkdir()
    work.mkdir()
    monkeypatch.delenv("DASK_SCHEDULER_ADDRESS", raising=False)
    for k, v in env.items():
        monkeypatch.setenv(k, v)
    try:
        argv = make(inputs, work)
        before = _snapshot(inputs)
        monkeypatch.chdir(work)
        previous = signal.signal(signal.SIGALRM, _alarm)
        signal.alarm(10)
        start = time.monotonic()
        try:
            try:
                code = main(argv)
            except SystemExit as exc:  # argparse usage errors
                code = exc.code
        finally:
            signal.alarm(0)
            signal.signal(signal.SIGALRM, previous)
        elapsed = time.monotonic() - start
    finally:
        while _HELD:
            _HELD.pop().close()
    err = capsys.readouterr().err
    lines = err.strip().splitlines()
    assert code == 2, err
    assert len(lines) == 1, lines
    assert lines[0].startswith("impedance-lab: error:") and "Traceback" not in err
    assert expected in lines[0], lines[0]
    assert elapsed < 10
    assert _snapshot(work) == {}, "something was written"
    assert _snapshot(inputs) == before


# =========================================================================== issue 27, item 5:
# everything a tune checks before anything is written — seeds, the sampler, --trials, the
# scheduler, objectives and constraints no run can use, --safe. Same rules as above: one line,
# exit 2, nothing written (the cases without --out check that no runs/<tune>-<time> is
# reserved either).
_TWO = "  controller.Lambda: {low: 10, high: 60}\n  controller.alpha0: {low: 0.5, high: 2.0}\n"
_FREE_SPACE = ("{environment.wall: null, environment.stiffness: null, environment.damping: null, "
               "task.force: null}")  # fmt: skip


def _tune27(
    d: Path,
    objective: str = "{metric: max_abs_force_error}",
    extra: str = "",
    config: str = DAC,
    params: str = "  controller.Lambda: {low: 10, high: 60}\n",
    scenarios: str = "[{}]",
    sets: str = "[task.duration=0.2]",
) -> str:
    """A tune file (valid when every argument is left out) of ``config``, cut to 0.2 s."""
    return _file(
        d,
        "tune27.yaml",
        f"config: {config}\nset: {sets}\ntrials: 2\nparams:\n{params}scenarios: {scenarios}\n"
        f"objective: {objective}\n{extra}",
    )


def _free_tune(d: Path, objective: str, extra: str = "") -> str:
    """A tune of the paper's IAC in free space (no wall: no force metrics)."""
    return _tune27(
        d, objective, extra, _FREE, "  impedance.K_d: {low: 100, high: 600, axes: tied}\n"
    )


TUNE_CASES = [
    # ---- seeds: 0 … 2³²−1, in the file and on the command line
    ("tune-seed-file-negative", lambda d, w: ["tune", _tune27(d, extra="sampler: {seed: -1}\n"),
     "--out", str(w / "t")], "sampler.seed: Input should be greater than or equal to 0", {}),
    ("tune-seed-file-2-to-the-32", lambda d, w: ["tune", _tune27(
        d, extra="sampler: {seed: 4294967296}\n"), "--out", str(w / "t")],
     "sampler.seed: Input should be less than or equal to 4294967295", {}),
    ("tune-seed-file-boolean", lambda d, w: ["tune", _tune27(d, extra="sampler: {seed: true}\n"),
     "--out", str(w / "t")], "sampler.seed", {}),
    ("tune-seed-cli-negative", lambda d, w: ["tune", _tune27(d), "--out", str(w / "t"), "--seed",
     "-1"], "--seed: must be in 0..4294967295", {}),
    ("tune-seed-cli-2-to-the-32", lambda d, w: ["tune", _tune27(d), "--seed", "4294967296"],
     "--seed: must be in 0..4294967295", {}),
    ("tune-seed-cli-text", lambda d, w: ["tune", _tune27(d), "--seed", "abc"],
     "argument --seed: invalid int value: 'abc'", {}),
    # ---- the sampler and the budget
    ("tune-cmaes-two-objectives", lambda d, w: ["tune", _tune27(
        d, "[{metric: sse_force}, {metric: sse_position}]", "sampler: {kind: cmaes}\n",
        params=_TWO), "--out", str(w / "t")], "sampler.kind: cmaes optimizes one objective", {}),
    ("tune-cmaes-one-param", lambda d, w: ["tune", _tune27(d, extra="sampler: {kind: cmaes}\n"),
     "--out", str(w / "t")], "sampler.kind: cmaes needs at least two tuned parameters", {}),
    ("tune-trials-beyond-cap", lambda d, w: ["tune", _tune27(d), "--out", str(w / "t"),
     "--trials", "1000001"], "--trials: at most 1000000 (got 1000001)", {}),
    ("tune-file-trials-beyond-cap", lambda d, w: ["tune", _file(d, "cap.yaml", Path(_tune27(
        d)).read_text().replace("trials: 2", "trials: 1000001")), "--out", str(w / "t")],
     "trials: Input should be less than or equal to 1000000", {}),
    ("tune-trials-negative", lambda d, w: ["tune", _tune27(d), "--trials", "-3"],
     "--trials: must be at least 1 (got -3)", {}),
    # ---- the scheduler: malformed or closed, refused before the folder exists
    ("tune-scheduler-garbage", lambda d, w: ["tune", _tune27(d), "--out", str(w / "t"),
     "--scheduler", "garbage"], "--scheduler 'garbage': not a scheduler address", {}),
    ("tune-scheduler-scheme", lambda d, w: ["tune", _tune27(d), "--out", str(w / "t"),
     "--scheduler", "foo://127.0.0.1:8786"], "unknown scheme 'foo'", {}),
    ("tune-scheduler-port", lambda d, w: ["tune", _tune27(d), "--out", str(w / "t"),
     "--scheduler", "tcp://127.0.0.1:99999"], "port 99999 is not in 1..65535", {}),
    ("tune-scheduler-closed", lambda d, w: ["tune", _tune27(d), "--out", str(w / "t"),
     "--scheduler", f"tcp://127.0.0.1:{_closed_port()}"], "cannot connect", {}),
    ("tune-scheduler-closed-default-out", lambda d, w: ["tune", _tune27(d), "--scheduler",
     f"127.0.0.1:{_closed_port()}"], "cannot connect", {}),
    ("tune-env-scheduler-garbage", lambda d, w: ["tune", _tune27(d), "--out", str(w / "t")],
     "DASK_SCHEDULER_ADDRESS 'not an address'", {"DASK_SCHEDULER_ADDRESS": "not an address"}),
    # ---- a metric the config never produces
    ("tune-force-objective-in-free-space", lambda d, w: ["tune", _free_tune(
        d, "{metric: max_abs_force_error}"), "--out", str(w / "t")],
     "objective.metric: max_abs_force_error is not a metric of scenarios[0]: it is in free "
     "space", {}),
    ("tune-force-constraint-in-free-space", lambda d, w: ["tune", _free_tune(
        d, "{metric: sse_position}", "constraints: {max: {contact_losses: 0}}\n")],
     "constraints.max.contact_losses: contact_losses is not a metric of scenarios[0]", {}),
    ("tune-force-objective-free-space-scenario", lambda d, w: ["tune", _tune27(
        d, "{metric: {sse_force: 1.0, sse_position: 1.0}}", scenarios=f"[{{}}, {_FREE_SPACE}]"),
     "--out", str(w / "t")],
     "objective.metric.sse_force: sse_force is not a metric of scenarios[1]: it is in free "
     "space", {}),
    ("tune-deflection-z-on-xy-task", lambda d, w: ["tune", _tune27(
        d, "{metric: deflection_max_z}"), "--out", str(w / "t")],
     "objective.metric: deflection_max_z is not a metric of scenarios[0]: its task axes are "
     "x, y", {}),
    ("tune-deflection-rz-in-a-sum", lambda d, w: ["tune", _tune27(
        d, "{metric: {sse_force: 1.0, deflection_rms_rz: 2.0}}"), "--out", str(w / "t")],
     "objective.metric.deflection_rms_rz: deflection_rms_rz is not a metric", {}),
    ("tune-deflection-z-constraint", lambda d, w: ["tune", _tune27(
        d, extra="constraints: {max: {deflection_max_z: 0.01}}\n"), "--out", str(w / "t")],
     "constraints.max.deflection_max_z: deflection_max_z is not a metric", {}),
    ("tune-second-objective-not-produced", lambda d, w: ["tune", _free_tune(
        d, "[{metric: sse_position}, {metric: peak_force}]")],
     "objective[1].metric: peak_force is not a metric of scenarios[0]", {}),
    # ---- a text, boolean, timing or constant metric
    ("tune-text-metric", lambda d, w: ["tune", _tune27(d, "{metric: status}"), "--out",
     str(w / "t")], "objective.metric: 'status' is text", {}),
    ("tune-text-constraint", lambda d, w: ["tune", _tune27(
        d, extra="constraints: {max: {reason: 1}}\n"), "--out", str(w / "t")],
     "constraints.max.reason: 'reason' is text", {}),
    ("tune-boolean-metric", lambda d, w: ["tune", _tune27(d, "{metric: free_space}"), "--out",
     str(w / "t")], "objective.metric: 'free_space' is a boolean", {}),
    ("tune-timing-metric-in-a-sum", lambda d, w: ["tune", _tune27(
        d, "{metric: {sse_force: 1.0, controller_us_mean: 1.0}}"), "--out", str(w / "t")],
     "objective.metric.controller_us_mean: 'controller_us_mean' is a wall-clock cost", {}),
    ("tune-constant-steps", lambda d, w: ["tune", _tune27(d, "{metric: steps}"), "--out",
     str(w / "t")], "objective.metric: steps is the same in every trial", {}),
    ("tune-constant-dt", lambda d, w: ["tune", _tune27(d, "{metric: {sse_force: 1.0, dt: 1.0}}"),
     "--out", str(w / "t")], "objective.metric.dt: dt is the same in every trial", {}),
    ("tune-constant-t-end-constraint", lambda d, w: ["tune", _tune27(
        d, extra="constraints: {max: {t_end: 0.1}}\n"), "--out", str(w / "t")],
     "constraints.max.t_end: t_end is the same in every trial", {}),
    ("tune-sse-orientation-without-rotation", lambda d, w: ["tune", _tune27(
        d, "{metric: sse_orientation}"), "--out", str(w / "t")],
     "objective.metric: sse_orientation is 0 in every run", {}),
    # ---- weights: finite and positive
    ("tune-weight-zero", lambda d, w: ["tune", _tune27(
        d, "{metric: {sse_force: 0, sse_position: 1}}"), "--out", str(w / "t")],
     "objective.metric.sse_force: weight 0: a weight must be a finite positive number", {}),
    ("tune-weight-negative", lambda d, w: ["tune", _tune27(d, "{metric: {sse_force: -1.5}}"),
     "--out", str(w / "t")], "objective.metric.sse_force: weight -1.5", {}),
    ("tune-weight-nan", lambda d, w: ["tune", _tune27(d, "{metric: {sse_force: .nan}}"), "--out",
     str(w / "t")], "objective.metric.sse_force: weight nan", {}),
    ("tune-weight-inf", lambda d, w: ["tune", _tune27(d, "{metric: {sse_force: .inf}}"), "--out",
     str(w / "t")], "objective.metric.sse_force: weight inf", {}),
    ("tune-weight-boolean", lambda d, w: ["tune", _tune27(d, "{metric: {sse_force: true}}"),
     "--out", str(w / "t")], "objective.metric.sse_force: weight True", {}),
    ("tune-weight-text", lambda d, w: ["tune", _tune27(d, "{metric: {sse_force: heavy}}")],
     "objective.metric.sse_force: weight 'heavy'", {}),
    ("tune-weight-zero-second-objective", lambda d, w: ["tune", _tune27(
        d, "[{metric: sse_force}, {metric: {sse_position: 0.0}}]"), "--out", str(w / "t")],
     "objective[1].metric.sse_position: weight 0", {}),
    ("tune-objective-unknown-key", lambda d, w: ["tune", _tune27(d, "{metrc: sse_force}"),
     "--out", str(w / "t")], "objective.metrc: unknown key", {}),
    # ---- a constraint no run can meet (a bound below the metric's least possible value)
    ("tune-constraint-negative-count", lambda d, w: ["tune", _tune27(
        d, extra="constraints: {max: {contact_losses: -1}}\n"), "--out", str(w / "t")],
     "constraints.max.contact_losses: no run can meet contact_losses <= -1: it is at least 0", {}),
    ("tune-constraint-negative-error", lambda d, w: ["tune", _tune27(
        d, extra="constraints: {max: {max_abs_position_error_mm: -0.5}}\n"), "--out", str(w / "t")],
     "constraints.max.max_abs_position_error_mm: no run can meet", {}),
    ("tune-constraint-dt-zero-while-tuned", lambda d, w: ["tune", _tune27(
        d, "{metric: sse_force}", "constraints: {max: {dt: 0.0}}\n",
        params="  simulation.dt: {low: 0.0005, high: 0.001}\n"), "--out", str(w / "t")],
     "constraints.max.dt: no run can meet dt <= 0: it is above 0", {}),
    ("tune-constraint-nan", lambda d, w: ["tune", _tune27(
        d, extra="constraints: {max: {sse_force: .nan}}\n"), "--out", str(w / "t")],
     "constraints.max.sse_force: expected a finite number", {}),
    ("tune-constraint-inf", lambda d, w: ["tune", _tune27(
        d, extra="constraints: {max: {sse_force: .inf}}\n"), "--out", str(w / "t")],
     "constraints.max.sse_force: expected a finite number", {}),
    # ---- --safe, as on run, sweep and view
    ("tune-safe-refuses-file-plugin", lambda d, w: ["tune", "--safe", _tune27(d, config=(
        _plugin_config(d, "controller", "Anything", _SYS_EXIT_AT_IMPORT)),
        params="  controller.K: {low: 100, high: 200, axes: tied}\n", sets="[]")],
     "safe mode", {}),
    ("tune-safe-refuses-import-path-in-set", lambda d, w: ["tune", "--safe", _tune27(
        d, sets="[controller.kind=pathlib:Path]"), "--out", str(w / "t")],
     "'pathlib:Path' names code by file or import path", {}),
]  # fmt: skip

# ---- issue 26, item 4: bandwidth spaces (loops) and the search block (widening, budget)
_ALPHA = "  controller.alpha0: {low: 0.0001, high: 0.01}\n"
_DACLOOP = "loops:\n  position: {transform: dac_sliding, omega: {low: 30, high: 3000}, zeta: %s}\n"
TUNE_CASES += [
    ("tune-loop-unknown-transform", lambda d, w: ["tune", _tune27(d, extra=(
        "loops:\n  force: {transform: nope, omega: {low: 10, high: 100}}\n")), "--out", str(w / "t")],
     "loops.force.transform: unknown transform 'nope'", {}),
    ("tune-loop-negative-bandwidth", lambda d, w: ["tune", _tune27(d, extra=(
        "loops:\n  force: {transform: target_mass, omega: {low: -5, high: 100}}\n")),
        "--out", str(w / "t")], "loops.force.omega.low: must be a finite number > 0", {}),
    ("tune-loop-zero-bandwidth-high", lambda d, w: ["tune", _tune27(d, extra=(
        "loops:\n  force: {transform: target_mass, omega: {low: 5, high: 0}}\n")),
        "--out", str(w / "t")], "loops.force.omega.high: must be a finite number > 0", {}),
    ("tune-loop-zeta-zero", lambda d, w: ["tune", _tune27(d, params=_ALPHA, extra=(
        _DACLOOP % "{low: 0, high: 2}")), "--out", str(w / "t")],
     "loops.position.zeta.low: must be a finite number > 0", {}),
    ("tune-loop-zeta-negative", lambda d, w: ["tune", _tune27(d, params=_ALPHA, extra=(
        _DACLOOP % "{low: -1, high: 2}")), "--out", str(w / "t")],
     "loops.position.zeta.low: must be a finite number > 0", {}),
    ("tune-loop-zeta-missing", lambda d, w: ["tune", _tune27(d, params=_ALPHA, extra=(
        "loops:\n  position: {transform: dac_sliding, omega: {low: 30, high: 3000}}\n")),
        "--out", str(w / "t")], "loops.position.zeta: missing: transform dac_sliding has a damping", {}),
    ("tune-loop-zeta-without-damping", lambda d, w: ["tune", _tune27(d, extra=(
        "loops:\n  force: {transform: target_mass, omega: {low: 5, high: 500}, "
        "zeta: {low: 0.5, high: 2}}\n")), "--out", str(w / "t")],
     "loops.force.zeta: transform target_mass has no damping ratio", {}),
    ("tune-loop-transform-of-another-kind", lambda d, w: ["tune", _tune27(d, extra=(
        "loops:\n  force: {transform: parallel_force, omega: {low: 1, high: 100}}\n")),
        "--out", str(w / "t")], "loops.force.transform: parallel_force is a transform of parallel", {}),
    ("tune-loop-gain-also-in-params", lambda d, w: ["tune", _tune27(d, extra=(
        _DACLOOP % "{low: 1, high: 5}")), "--out", str(w / "t")],
     "loops.position.transform: dac_sliding sets controller.Lambda, which params also tunes", {}),
    ("tune-search-cap-inside-range", lambda d, w: ["tune", _tune27(d, extra=(
        "search: {step: 1, cap: 2, widen: {controller.Lambda: [20, 60]}}\n")), "--out", str(w / "t")],
     "search.widen.controller.Lambda: cap [20, 60] is inside the range [10, 60]", {}),
    ("tune-search-cap-inside-range-high", lambda d, w: ["tune", _tune27(d, extra=(
        "search: {step: 1, cap: 2, widen: {controller.Lambda: [1, 50]}}\n")), "--out", str(w / "t")],
     "search.widen.controller.Lambda: cap [1, 50] is inside the range [10, 60]", {}),
    ("tune-search-widen-unknown-param", lambda d, w: ["tune", _tune27(d, extra=(
        "search: {step: 1, cap: 2, widen: {controller.K9: [1, 100]}}\n")), "--out", str(w / "t")],
     "search.widen.controller.K9: not a tuned parameter", {}),
    ("tune-search-widen-not-a-pair", lambda d, w: ["tune", _tune27(d, extra=(
        "search: {step: 1, cap: 2, widen: {controller.Lambda: 100}}\n")), "--out", str(w / "t")],
     "search.widen.controller.Lambda: expected [lowest, highest]", {}),
    ("tune-search-cap-below-step", lambda d, w: ["tune", _tune27(d, extra=(
        "search: {step: 5, cap: 2}\n")), "--out", str(w / "t")],
     "search.cap: must be at least search.step", {}),
]  # fmt: skip


def test_tune_checks_block_is_large():
    """At least 30 distinct tune inputs refused before anything is written, with ids distinct
    from each other and from every other table here."""
    ids = [c[0] for c in TUNE_CASES]
    assert len(ids) >= 30 and len(set(ids)) == len(ids)
    assert not set(ids) & {c[0] for c in [*CASES, *SWEEP_CASES]}


@pytest.mark.parametrize(
    ("case", "make", "expected", "env"), TUNE_CASES, ids=[c[0] for c in TUNE_CASES]
)
def test_tune_mistake_is_one_line_exit_2_and_leaves_nothing(
    case, make, expected, env, tmp_path, monkeypatch, capsys
):
    """The sweep table's property for a tune: exit 2, one stderr line naming the mistake, no
    traceback, nothing written (no --out folder, no default runs/ folder, inputs untouched),
    within 10 s."""
    monkeypatch.setattr(sys, "dont_write_bytecode", True)  # no __pycache__ beside a plug-in
    test_sweep_mistake_is_one_line_exit_2_and_leaves_nothing(
        case, make, expected, env, tmp_path, monkeypatch, capsys
    )


# =========================================================================== issue 21: single
# runs — user plug-ins failing (exit 4), nonsense refused, negative seeds, the trust model
# (--safe). Same rules as above: one line (a plug-in failure: one line, then only the user's
# own frames), the documented exit code, nothing written.


def _edit_joint(name: str, old: str, new: str):
    """An edit of the paper's URDF: ``old`` replaced by ``new`` inside joint ``name``."""

    def edit(text: str) -> str:
        start = text.index(f'<joint name="{name}"')
        end = text.index("</joint>", start)
        block = text[start:end]
        assert old in block
        return text[:start] + block.replace(old, new) + text[end:]

    return edit


def _csv_edit(good: Path, column: str, row: int, value: str) -> bytes:
    """The good run's trajectory.csv with one value replaced (``row`` counts samples from 0)."""
    lines = (good / "trajectory.csv").read_text().splitlines()
    header = lines[0].split(",")
    cells = lines[row + 1].split(",")
    cells[header.index(column)] = value
    lines[row + 1] = ",".join(cells)
    return ("\n".join(lines) + "\n").encode()


def _plugin_config(d: Path, section: str, kind: str, source: str, extra: str = "") -> str:
    """A file plug-in ``plug.py`` beside a short paper config that uses it at ``section``."""
    import textwrap

    _file(d, "plug.py", textwrap.dedent(source))
    short = "task: {duration: 0.05, position: {duration: 3.0}, force: {duration: 3.0}}\n"
    body = {
        "controller": f"controller: {{kind: './plug.py:{kind}'{extra}}}\n",
        "sensor": f"environment: {{sensor: {{kind: './plug.py:{kind}'{extra}}}}}\n",
        "sensor_faults": f"environment: {{sensor_faults: [{{kind: './plug.py:{kind}'{extra}}}]}}\n",
        "actuator": f"simulation: {{actuator_faults: [{{kind: './plug.py:{kind}'{extra}}}]}}\n",
        "stiffness": f"environment: {{stiffness: {{kind: './plug.py:{kind}'{extra}}}}}\n",
        "position": (
            "task: {duration: 0.05, position: {kind: './plug.py:"
            f"{kind}', start: [0.432, -0.432], goal: [0.432, 0.432], duration: 3.0{extra}}}, "
            "force: {duration: 3.0}}\n"
        ),
        "force": (
            "task: {duration: 0.05, position: {duration: 3.0}, force: {kind: './plug.py:"
            f"{kind}', magnitude: 50.0, duration: 3.0{extra}}}}}\n"
        ),
    }[section]
    text = short + body if section not in ("position", "force") else body
    base = CONFIGS / "paper" / "_base.yaml" if section == "controller" else DAC
    return _file(d, "exp.yaml", f"extends: {base}\n{text}")


_SYS_EXIT_AT_IMPORT = """
import sys
sys.exit(0)
"""

CASES_21B = [
    # ---- 6a: negative seeds, every seeded stage
    (
        "seed-sensor-negative",
        lambda d, w, g: ["run", DAC, "--set", "environment.sensor.seed=-1"],
        "environment.sensor.seed",
    ),
    (
        "seed-dropout-negative",
        lambda d, w, g: [
            "run",
            DAC,
            "--set",
            "environment.sensor_faults=[{kind: dropout, probability: 0.1, seed: -3}]",
        ],
        "environment.sensor_faults[0].seed",
    ),
    (
        "seed-fault-gaussian-negative",
        lambda d, w, g: [
            "run",
            DAC,
            "--set",
            "environment.sensor_faults=[{kind: gaussian, noise_std: 0.1, seed: -7}]",
        ],
        "environment.sensor_faults[0].seed",
    ),
    # ---- 8: nonsense in the URDF
    (
        "urdf-mimic-joint",
        lambda d, w, g: [
            "run",
            _urdf(d, _edit_joint("joint2", "<axis", '<mimic joint="joint1"/><axis')),
        ],
        "'joint2' is a <mimic> joint",
    ),
    (
        "robot-mimic-unknown-word",
        lambda d, w, g: ["run", DAC, "--set", "robot.mimic=couple"],
        "robot.mimic",
    ),
    (
        "urdf-axis-zero",
        lambda d, w, g: [
            "run",
            _urdf(d, _edit_joint("joint1", '<axis xyz="0 0 1"/>', '<axis xyz="0 0 0"/>')),
        ],
        "'joint1' has axis (0, 0, 0)",
    ),
    (
        "urdf-axis-nan",
        lambda d, w, g: [
            "run",
            _urdf(d, _edit_joint("joint2", '<axis xyz="0 0 1"/>', '<axis xyz="0 nan 1"/>')),
        ],
        "joint 'joint2': axis",
    ),
    (
        "urdf-joint-origin-nan",
        lambda d, w, g: [
            "run",
            _urdf(d, _edit_joint("joint2", 'xyz="0.432 0 0"', 'xyz="0.432 nan 0"')),
        ],
        "joint 'joint2': origin xyz='0.432 nan 0' is not finite",
    ),
    (
        "urdf-joint-rpy-inf",
        lambda d, w, g: [
            "run",
            _urdf(d, _edit_joint("joint1", 'rpy="0 0 0"', 'rpy="0 inf 0"')),
        ],
        "origin rpy='0 inf 0' is not finite",
    ),
    # ---- 8: nonsense in the config
    (
        "locked-joint-beyond-limit",
        lambda d, w, g: ["run", DAC, "--set", "robot.locked_joints={joint2: 4.0}"],
        "robot.locked_joints.joint2: 4 is outside the joint's URDF limits",
    ),
    (
        "null-space-on-square-arm",
        lambda d, w, g: ["run", DAC, "--set", "task.null_space={stiffness: 10.0}"],
        "task.null_space: the arm has no spare joint",
    ),
    (
        "sensor-delay-longer-than-run",
        lambda d, w, g: [
            "run",
            DAC,
            "--set",
            "environment.sensor_faults=[{kind: delay, samples: 5000}]",
        ],
        "environment.sensor_faults[0].samples: a delay of 5000 periods",
    ),
    (
        "sensor-delay-as-long-as-run",
        lambda d, w, g: [
            "run",
            DAC,
            "--set",
            "task.duration=0.05",
            "--set",
            "environment.sensor_faults=[{kind: lowpass, cutoff: 50}, {kind: delay, samples: 50}]",
        ],
        "environment.sensor_faults[1].samples",
    ),
    (
        "actuator-delay-longer-than-run",
        lambda d, w, g: [
            "run",
            DAC,
            "--set",
            "simulation.actuator_faults=[{kind: delay, samples: 3001}]",
        ],
        "simulation.actuator_faults[0].samples",
    ),
    (
        "feature-along-zero",
        lambda d, w, g: [
            "run",
            DAC,
            "--set",
            "environment.wall.features=[{along: [0, 0, 0], start: 0, end: 0.1}]",
        ],
        "environment.wall.features[0].along: must be a unit vector (its length is 0)",
    ),
    (
        "feature-along-not-unit",
        lambda d, w, g: [
            "run",
            DAC,
            "--set",
            "environment.wall.features=[{along: [0, 2, 0], start: 0, end: 0.1}]",
        ],
        "its length is 2",
    ),
    (
        "payload-beyond-reach",
        lambda d, w, g: ["run", DAC, "--set", "robot.payload={mass: 1.0, offset: [3.0, 0, 0]}"],
        "beyond the arm's reach 0.864 m",
    ),
    # ---- 8: view of a damaged trajectory.csv
    (
        "view-csv-nan-joint",
        lambda d, w, g: [
            "view",
            _damaged(d, g, csv=_csv_edit(g, "q1", 20, "nan")),
            "--html",
            str(w / "x.html"),
        ],
        "column q1 is nan at line 22",
    ),
    (
        "view-csv-inf-force",
        lambda d, w, g: [
            "view",
            _damaged(d, g, csv=_csv_edit(g, "f_e", 3, "inf")),
            "--html",
            str(w / "x.html"),
        ],
        "column f_e is inf",
    ),
    (
        "view-csv-time-backwards",
        lambda d, w, g: [
            "view",
            _damaged(d, g, csv=_csv_edit(g, "t", 10, "0.001")),
            "--html",
            str(w / "x.html"),
        ],
        "time goes backwards",
    ),
    (
        "view-csv-time-repeated",
        lambda d, w, g: [
            "view",
            _damaged(d, g, csv=_csv_edit(g, "t", 1, "0")),
            "--html",
            str(w / "x.html"),
        ],
        "stands still at line 3",
    ),
    # ---- 5: a plug-in file that calls sys.exit while it is imported
    (
        "plugin-sys-exit-at-import",
        lambda d, w, g: [
            "run",
            _plugin_config(d, "controller", "Anything", _SYS_EXIT_AT_IMPORT),
        ],
        "it called sys.exit(0) while being imported",
    ),
    (
        "plugin-sys-exit-at-import-sensor",
        lambda d, w, g: [
            "run",
            _plugin_config(d, "sensor_faults", "Anything", "import sys\nsys.exit('bye')\n"),
        ],
        "environment.sensor_faults[0].kind: cannot import sensor model",
    ),
    # ---- 10: --safe refuses file and import-path plug-ins
    (
        "safe-refuses-file-plugin",
        lambda d, w, g: [
            "run",
            "--safe",
            _plugin_config(d, "controller", "Anything", _SYS_EXIT_AT_IMPORT),
        ],
        "safe mode",
    ),
    (
        "safe-refuses-import-path",
        lambda d, w, g: ["run", DAC, "--safe", "--set", "controller.kind=pathlib:Path"],
        "controller.kind: 'pathlib:Path' names code by file or import path",
    ),
    (
        "safe-refuses-import-path-in-a-list",
        lambda d, w, g: [
            "run",
            DAC,
            "--safe",
            "--set",
            "simulation.actuator_faults=[{kind: 'os:system'}]",
        ],
        "simulation.actuator_faults[0].kind",
    ),
    # ---- the URDF's joint dynamics (robot.urdf_dynamics)
    (
        "robot-urdf-dynamics-unknown-word",
        lambda d, w, g: ["run", DAC, "--set", "robot.urdf_dynamics=add"],
        "robot.urdf_dynamics",
    ),
    (
        "robot-urdf-dynamics-not-a-string",
        lambda d, w, g: ["run", DAC, "--set", "robot.urdf_dynamics=[apply]"],
        "robot.urdf_dynamics",
    ),
    (
        "urdf-negative-damping",
        lambda d, w, g: [
            "run",
            _urdf(d, _edit_joint("joint2", "<axis", '<dynamics damping="-0.5"/><axis')),
        ],
        "robot.urdf: joint 'joint2' declares <dynamics damping=\"-0.5\">",
    ),
    (
        "urdf-negative-friction",
        lambda d, w, g: [
            "run",
            _urdf(d, _edit_joint("joint1", "<axis", '<dynamics friction="-2"/><axis')),
        ],
        "Some components of min_dry_friction are greater than max_dry_friction",
    ),
]


def test_issue21_corpus_block_is_large():
    """At least 25 new exit-2 inputs, with ids distinct from each other and from the corpus."""
    ids = [c[0] for c in CASES_21B]
    assert len(ids) >= 25 and len(set(ids)) == len(ids)
    assert not set(ids) & {c[0] for c in CASES}


@pytest.mark.parametrize(("case", "make", "expected"), CASES_21B, ids=[c[0] for c in CASES_21B])
def test_issue21_nonsense_is_one_line_exit_2_and_leaves_nothing(
    case, make, expected, tmp_path, good_run, monkeypatch, capsys
):
    """The same property as the corpus above: exit 2, one stderr line saying what was wrong,
    no traceback, nothing written, inputs untouched."""
    test_malformed_input_is_one_line_exit_2_and_leaves_nothing(
        case, make, expected, tmp_path, good_run, monkeypatch, capsys
    )


# ---- 5: a user's plug-in failing, in every family: exit 4, one line, then the user's frames
_CONTROLLER = """
import sys
import numpy as np
from impedance_lab.controllers import Controller


class Bad(Controller):
    name = "bad"

    def compute(self, sample, target):
        tau = self.robot.gravity_torque(sample.q)
        if sample.t > 0.0025:
            return {result}
        return tau
"""

_CONTROLLER_RAISES = """
from impedance_lab.controllers import Controller


def helper(t):
    return 1.0 / (t - t)


class Bad(Controller):
    name = "bad"

    def compute(self, sample, target):
        if sample.t > 0.0025:
            return helper(sample.t)
        return self.robot.gravity_torque(sample.q)
"""

_CONTROLLER_INIT = """
from pydantic import Field
from impedance_lab.controllers import Controller
from impedance_lab.plugins import PluginConfig


class BadConfig(PluginConfig):
    gain: float = Field(1.0, description="[-]")


class Bad(Controller):
    name = "bad"
    Config = BadConfig

    def __init__(self, robot, dt):
        super().__init__(robot, dt)

    def compute(self, sample, target):
        return self.robot.gravity_torque(sample.q)
"""

_CONTROLLER_RESET = """
from impedance_lab.controllers import Controller


class Bad(Controller):
    name = "bad"

    def reset(self, sample, target):
        self.state = [][0]

    def compute(self, sample, target):
        return self.robot.gravity_torque(sample.q)
"""

_SENSOR = """
import numpy as np
from pydantic import Field
from impedance_lab.environment.sensors.sensor import ForceSensorModel
from impedance_lab.plugins import PluginConfig


class BadConfig(PluginConfig):
    noise_std: float = Field(0.0, description="unused [N]")


class Bad(ForceSensorModel):
    Config = BadConfig

    def __init__(self, noise_std=0.0):
        self.k = 0

    def measure(self, force):
        self.k += 1
        if self.k > 4:
            return {result}
        return force
"""

_SENSOR_INIT = """
from pydantic import Field
from impedance_lab.environment.sensors.sensor import ForceSensorModel
from impedance_lab.plugins import PluginConfig


class BadConfig(PluginConfig):
    gain: float = Field(1.0, description="[-]")


class Bad(ForceSensorModel):
    Config = BadConfig

    def measure(self, force):
        return force
"""

_ACTUATOR = """
import sys
import numpy as np
from impedance_lab.actuators.actuator import ActuatorModel


class Bad(ActuatorModel):
    def __init__(self):
        self.k = 0

    def apply(self, tau):
        self.k += 1
        if self.k > 2:
            return {result}
        return tau
"""

_STIFFNESS = """
import math
from impedance_lab.environment.stiffness.profile import StiffnessProfile


class Bad(StiffnessProfile):
    def __call__(self, t):
        if t > 0.0104:
            return {result}
        return 1.0e4
"""

_POSITION = """
import numpy as np
from impedance_lab.trajectories.cycloidal_position import CycloidalPosition


class Bad(CycloidalPosition):
    def __call__(self, t):
        m = super().__call__(t)
        if t > 0.01:
            return {result}
        return m
"""

_FORCE = """
import numpy as np
from impedance_lab.trajectories.cycloidal_force import CycloidalForce


class Bad(CycloidalForce):
    def __call__(self, t):
        if t > 0.02:
            return {result}
        return super().__call__(t)
"""

# (id, section, source, YAML keys of the plug-in, engine, texts expected in the first line,
#  whether the user's own frame (a line of plug.py) must follow)
PLUGIN_CASES = [
    (
        "controller-raises",
        "controller",
        _CONTROLLER_RAISES,
        "",
        "python",
        [
            "controller plug-in plug.py:Bad (controller) failed at step 3 (t = 0.0030 s) in compute()",
            "ZeroDivisionError",
            "expected τ [N·m]: a numpy float array of shape (2,), finite",
        ],
        True,
    ),
    (
        "controller-wrong-shape",
        "controller",
        _CONTROLLER.format(result="np.zeros(3)"),
        "",
        "python",
        ["at step 3", "got an array of shape (3,)", "shape (2,)"],
        True,
    ),
    (
        "controller-none",
        "controller",
        _CONTROLLER.format(result="None"),
        "",
        "python",
        ["compute()", "got None"],
        True,
    ),
    (
        "controller-list",
        "controller",
        _CONTROLLER.format(result="[1.0, 2.0]"),
        "",
        "python",
        ["got a list [1.0, 2.0]"],
        True,
    ),
    (
        "controller-nan",
        "controller",
        _CONTROLLER.format(result="tau * np.nan"),
        "",
        "python",
        ["got a non-finite value nan at index 0"],
        True,
    ),
    (
        "controller-sys-exit",
        "controller",
        _CONTROLLER.format(result="sys.exit(0)"),
        "",
        "python",
        ["it called sys.exit(0)"],
        True,
    ),
    (
        "controller-init-key",
        "controller",
        _CONTROLLER_INIT,
        ", gain: 2.0",
        "python",
        [
            "failed while being built in from_config()",
            "unexpected keyword argument 'gain'",
            "__init__ to take every key of its Config (gain)",
        ],
        True,
    ),
    (
        "controller-reset-raises",
        "controller",
        _CONTROLLER_RESET,
        "",
        "python",
        ["at step 0 (t = 0.0000 s) in reset()", "IndexError"],
        True,
    ),
    (
        "sensor-wrong-shape",
        "sensor",
        _SENSOR.format(result="force[:2]"),
        "",
        "python",
        ["sensor model plug-in plug.py:Bad (environment.sensor)", "at step 4", "shape (3,)"],
        True,
    ),
    (
        "sensor-nan",
        "sensor_faults",
        _SENSOR.format(result="force * np.nan"),
        "",
        "python",
        ["(environment.sensor_faults[0])", "non-finite"],
        True,
    ),
    (
        "sensor-raises",
        "sensor",
        _SENSOR.format(result="force.reshape(7)"),
        "",
        "python",
        ["in measure()", "ValueError"],
        True,
    ),
    (
        "actuator-none",
        "actuator",
        _ACTUATOR.format(result="None"),
        "",
        "python",
        [
            "actuator model plug-in plug.py:Bad (simulation.actuator_faults[0])",
            "at step 2",
            "in apply()",
            "got None",
        ],
        True,
    ),
    (
        "actuator-list",
        "actuator",
        _ACTUATOR.format(result="list(tau)"),
        "",
        "python",
        ["got a list"],
        True,
    ),
    (
        "stiffness-nan-python",
        "stiffness",
        _STIFFNESS.format(result="math.nan"),
        "",
        "python",
        [
            "stiffness profile plug-in plug.py:Bad (environment.stiffness)",
            "(t = 0.01",
            "in __call__()",
            "got nan",
        ],
        True,
    ),
    (
        "stiffness-raises-compiled",
        "stiffness",
        _STIFFNESS.format(result="1 / 0"),
        "",
        "compiled",
        ["failed at t = 0.01", "in __call__()", "ZeroDivisionError"],
        True,
    ),
    (
        "stiffness-string",
        "stiffness",
        _STIFFNESS.format(result="'stiff'"),
        "",
        "compiled",
        ["got a str 'stiff'", "one finite real number"],
        True,
    ),
    (
        "position-wrong-shape",
        "position",
        _POSITION.format(result="m._replace(position=m.position[:1])"),
        "",
        "python",
        [
            "position profile plug-in plug.py:Bad (task.position)",
            "position: got an array of shape (1,)",
        ],
        True,
    ),
    (
        "position-tuple",
        "position",
        _POSITION.format(result="tuple(m)[:2]"),
        "",
        "compiled",
        ["got a tuple"],
        True,
    ),
    (
        "force-none-compiled",
        "force",
        _FORCE.format(result="None"),
        "",
        "compiled",
        ["force profile plug-in plug.py:Bad (task.force)", "got None", "f_d [N]"],
        True,
    ),
    (
        "force-array-python",
        "force",
        _FORCE.format(result="np.ones(2)"),
        "",
        "python",
        ["got an array of shape (2,)"],
        True,
    ),
    (
        "controller-calls-pinocchio-wrongly",
        "controller",
        _CONTROLLER.format(
            result="__import__('pinocchio').computeGeneralizedGravity("
            "self.robot.model, self.robot.model.createData(), [1, 2])"
        ),
        "",
        "python",
        ["ArgumentError", "computeGeneralizedGravity(Model, Data, list): wrong argument types"],
        True,
    ),
    (
        "sensor-init-key",
        "sensor_faults",
        _SENSOR_INIT,
        ", gain: 2.0",
        "python",
        [
            "sensor model plug-in plug.py:Bad (environment.sensor_faults[0]) failed while "
            "being built in from_config()",
            "__init__ to take every key of its Config (gain)",
        ],
        True,
    ),
    (
        "actuator-raises",
        "actuator",
        _ACTUATOR.format(result="{}['missing']"),
        "",
        "python",
        ["at step 2 (t = 0.0020 s) in apply()", "KeyError: 'missing'", "applied τ [N·m]"],
        True,
    ),
]


def test_plugin_cases_cover_every_family():
    """The plug-in failures cover controllers, sensors, actuators and the three profiles."""
    assert {c[1] for c in PLUGIN_CASES} >= {
        "controller",
        "sensor",
        "actuator",
        "stiffness",
        "position",
        "force",
    }
    assert len(PLUGIN_CASES) >= 18


@pytest.mark.parametrize(
    ("case", "section", "source", "extra", "engine", "expected", "frame"),
    PLUGIN_CASES,
    ids=[c[0] for c in PLUGIN_CASES],
)
def test_user_plugin_failure_is_its_own_error_exit_4(
    case, section, source, extra, engine, expected, frame, tmp_path, monkeypatch, capsys
):
    """Exit 4; the first stderr line names the plug-in (file:Class), its section, the step or
    time and what was expected; every further line is a frame of the user's own file (never
    this package's, Pinocchio's C++ signature or the standard library's); nothing written."""
    inputs, work = tmp_path / "inputs", tmp_path / "work"
    inputs.mkdir()
    work.mkdir()
    config = _plugin_config(inputs, section, "Bad", source, extra)
    before = _snapshot(inputs)
    monkeypatch.chdir(inputs)  # the plug-in is named relative to the working folder
    monkeypatch.setattr(sys, "dont_write_bytecode", True)  # no __pycache__ beside plug.py
    code = main(["run", config, "--out", str(work / "run"), "--set", f"simulation.engine={engine}"])
    err = capsys.readouterr().err
    lines = err.rstrip("\n").splitlines()
    assert code == 4, err
    assert lines[0].startswith("impedance-lab: error: ") and len(lines[0]) < 2100
    for text in expected:
        assert text in lines[0], (text, lines[0])
    assert "C++ signature" not in err and "Traceback" not in err
    frames = lines[1:]  # '  File "…/plug.py", line N, in f', then its source line(s)
    assert (len(frames) >= 2) == frame, frames
    user_file = f'  File "{(inputs / "plug.py").resolve()}", line '
    for line in frames:
        assert line.startswith(user_file) or line.startswith("    "), line
    if frame:
        assert frames[0].startswith(user_file) and frames[1].strip(), frames
    assert _snapshot(work) == {} and _snapshot(inputs) == before


@pytest.mark.parametrize(
    ("edit", "expected"),
    [
        (('<parent link="link1"/>', '<parent link="nolink"/>'), "parent link [nolink]"),
        (
            (
                'xyz="0.432 0 0" rpy="0 0 0"/>\n    <axis',
                'xyz="0.432 abc 0" rpy="0 0 0"/>\n    <axis',
            ),
            "Unable to parse component [abc]",
        ),
        (
            ('<limit lower="-3.14159265" upper="3.14159265" effort="200" velocity="5"/>', ""),
            "does not specify limits",
        ),
    ],
    ids=["missing-parent", "origin-not-a-number", "revolute-without-limits"],
)
def test_urdf_parser_output_is_captured_into_the_one_line(tmp_path, edit, expected):
    """A URDF that Pinocchio's C++ parser rejects (it prints its own lines on file descriptor
    2) still gives exactly one stderr line, exit 2, which carries the parser's reason; nothing
    written. Run in a child process: only a real descriptor shows the C++ output."""
    text = PAPER_URDF.read_text()
    assert edit[0] in text
    urdf = _file(tmp_path, "robot/urdf/robot.urdf", text.replace(edit[0], edit[1], 1))
    cfg = _config(tmp_path, f"robot: {{urdf: {urdf}}}\n")
    work = tmp_path / "work"
    work.mkdir()
    proc = subprocess.run(
        [sys.executable, "-m", "impedance_lab.cli", "run", cfg],
        capture_output=True,
        text=True,
        cwd=work,
        timeout=120,
    )
    lines = proc.stderr.strip().splitlines()
    assert proc.returncode == 2 and len(lines) == 1, proc.stderr
    assert lines[0].startswith("impedance-lab: error: cannot load URDF") and expected in lines[0]
    assert list(work.iterdir()) == []


def test_captured_stderr_takes_what_native_code_writes_to_descriptor_2(capfd):
    """Bytes written straight to file descriptor 2 (as Pinocchio's C++ parser does) inside
    ``captured_stderr`` come back as its lines and never reach the real stderr; the
    descriptor works as before afterwards."""
    from impedance_lab.robot.loading import captured_stderr

    with captured_stderr() as lines:
        os.write(2, b"Error:   parent link [x] not found\n         at line 262\n")
    assert lines == ["Error:   parent link [x] not found", "         at line 262"]
    assert capfd.readouterr().err == ""
    os.write(2, b"after\n")
    assert capfd.readouterr().err == "after\n"


# =========================================================================== issue 32: a sweep
# or a tune from a plain script without ``if __name__ == "__main__":``. Dask's spawned worker
# processes import the script again, so the call is refused before anything starts: one line
# saying what to add, exit code 2, no folder made.
_SWEEP_CALL = "run_sweep('payload_robustness', out='out', workers=1, progress=False)"
_TUNE_CALL = "run_tune('tuned_comparison/dac', out='out', trials=1, workers=1, progress=False)"
SCRIPT_CASES = [
    ("script-sweep-top-level",
     f"from impedance_lab.sweep import run_sweep\n{_SWEEP_CALL}\n", "run_sweep() at the top level"),
    ("script-tune-top-level",
     f"from impedance_lab.tune import run_tune\n{_TUNE_CALL}\n", "run_tune() at the top level"),
    ("script-tune-in-unguarded-main",
     f"from impedance_lab.tune import run_tune\ndef main():\n    {_TUNE_CALL}\nmain()\n",
     "line 4"),
    ("script-sweep-under-other-if",
     f"import sys\nfrom impedance_lab.sweep import run_sweep\nif sys.argv:\n    {_SWEEP_CALL}\n",
     "run_sweep() at the top level"),
]  # fmt: skip


@pytest.mark.parametrize(("case", "source", "expected"), SCRIPT_CASES,
                         ids=[c[0] for c in SCRIPT_CASES])  # fmt: skip
def test_script_without_main_guard_is_one_line_exit_2_and_leaves_nothing(
    case, source, expected, tmp_path
):
    """``python script.py`` calling run_sweep/run_tune unguarded: exit code 2, exactly one
    stderr line naming the script and the guard to add, no traceback, nothing written (the
    script's folder holds only the script), no worker process started (within 60 s)."""
    script = tmp_path / "script.py"
    script.write_text(source)
    env = {k: v for k, v in os.environ.items() if k != "DASK_SCHEDULER_ADDRESS"}
    proc = subprocess.run(
        [sys.executable, str(script)], capture_output=True, text=True, cwd=tmp_path,
        timeout=60, env=env,
    )  # fmt: skip
    lines = proc.stderr.strip().splitlines()
    assert proc.returncode == 2, proc.stderr[-2000:]
    assert len(lines) == 1, lines
    assert lines[0].startswith("impedance-lab: error:") and expected in lines[0], lines[0]
    assert 'if __name__ == "__main__":' in lines[0] and str(script) in lines[0]
    assert sorted(p.name for p in tmp_path.iterdir()) == ["script.py"], "something was written"
# =========================================================================== tune folders
# (issue 27, items 1, 3, 4) A damaged tune folder, a study of another experiment, a folder in
# use: one line naming the file (or the key that changed), exit 2, nothing written or
# overwritten in the folder, never "internal error", never a study rebuilt silently.
_TUNE_BODY = (
    f"config: {DAC}\nset: [task.duration=0.2]\ntrials: 2\nparams:\n"
    "  controller.Lambda: {low: 10, high: 60}\nscenarios: [{}]\n"
    "objective: {metric: max_abs_force_error}\n"
)


@pytest.fixture(scope="module")
def good_study(tmp_path_factory) -> Path:
    """A real study.db (Optuna's SQLite storage) of the ``_TUNE_BODY`` tune, seed 0, with its
    fingerprint and two finished trials, as ``impedance-lab tune`` leaves it."""
    import optuna

    from impedance_lab.tune import folder as tf
    from impedance_lab.tune import load_tune

    d = tmp_path_factory.mktemp("study")
    setup = load_tune(_file(d, "tune.yaml", _TUNE_BODY))
    db = d / "study.db"
    study = optuna.create_study(
        storage=f"sqlite:///{db}", study_name="tune", directions=["minimize"]
    )
    study.set_user_attr(tf.IN_FLIGHT_KEY, 1)
    study.set_user_attr(tf.FINGERPRINT_KEY, tf.fingerprint(setup, 0))
    for value in (1.0, 2.0):
        trial = study.ask()
        trial.suggest_float("controller.Lambda", 10, 60)
        study.tell(trial, value)
    del study
    return db


def _tune_dir(
    d: Path,
    db: Path | None = None,
    *,
    db_bytes: bytes | None = None,
    files: dict[str, str] | None = None,
) -> Path:
    """A tune folder ``d/t`` holding a copy of ``db`` (or ``db_bytes``) and ``files``."""
    out = d / "t"
    out.mkdir()
    if db is not None:
        shutil.copy(db, out / "study.db")
    if db_bytes is not None:
        (out / "study.db").write_bytes(db_bytes)
    for name, text in (files or {}).items():
        (out / name).write_text(text)
    return out


def _tune_argv(d: Path, out: Path, *extra: str) -> list[str]:
    return ["tune", _file(d, "tune.yaml", _TUNE_BODY), "--out", str(out), *extra]


def _edited_fingerprint(d: Path, db: Path, edit) -> Path:
    """A copy of ``db`` whose stored fingerprint went through ``edit`` (another experiment)."""
    import json
    import sqlite3

    out = _tune_dir(d, db)
    with sqlite3.connect(out / "study.db") as con:
        (text,) = con.execute(
            "SELECT value_json FROM study_user_attributes WHERE key = ?",
            ("impedance_lab_fingerprint",),
        ).fetchone()
        fp = json.loads(text)
        edit(fp)
        con.execute(
            "UPDATE study_user_attributes SET value_json = ? WHERE key = ?",
            (json.dumps(fp), "impedance_lab_fingerprint"),
        )
    con.close()
    return out


def _truncated_db(d: Path, db: Path) -> Path:
    data = db.read_bytes()
    return _tune_dir(d, db_bytes=data[: len(data) // 3])


def _overwritten(d: Path, db: Path) -> Path:
    """The database with its second page and beyond replaced by a repeating pattern."""
    data = bytearray(db.read_bytes())
    page = int.from_bytes(data[16:18], "big")
    data[page:] = (b"\xde\xad\xbe\xef" * len(data))[: len(data) - page]
    return _tune_dir(d, db_bytes=bytes(data))


def _sqlite_of(d: Path, sql: str) -> Path:
    import sqlite3

    out = d / "t"
    out.mkdir()
    con = sqlite3.connect(out / "study.db")
    con.executescript(sql)
    con.commit()
    con.close()
    return out


def _db_with(d: Path, db: Path, sql: str) -> Path:
    import sqlite3

    out = _tune_dir(d, db)
    con = sqlite3.connect(out / "study.db")
    con.executescript(sql)
    con.commit()
    con.close()
    return out


def _read_only(path: Path, mode: int) -> Path:
    path.chmod(mode)
    return path


def _linked(d: Path, target: Path, name: str = "study.db") -> Path:
    out = _tune_dir(d)
    os.symlink(target, out / name)
    return out


def _locked_tune(d: Path, db: Path) -> Path:
    import fcntl

    out = _tune_dir(d, db, files={".lock": "4242\n"})
    fh = open(out / ".lock")
    fcntl.flock(fh, fcntl.LOCK_EX)
    _HELD.append(fh)
    return out


_CSV = "trial,scenario,value\n0,0,1.0\n"
_TUNE_YAML = "tune: {sampler: {kind: tpe, seed: 0}}\n"

TUNE_FOLDER_CASES = [
    ("tune-db-random-bytes",
     lambda d, s: _tune_argv(d, _tune_dir(d, db_bytes=bytes(range(256)) * 64)),
     "study.db is not an SQLite database"),
    ("tune-db-truncated", lambda d, s: _tune_argv(d, _truncated_db(d, s)),
     "study.db is a damaged SQLite database"),
    ("tune-db-pages-overwritten", lambda d, s: _tune_argv(d, _overwritten(d, s)),
     "study.db is a damaged SQLite database"),
    ("tune-db-empty-beside-tables",
     lambda d, s: _tune_argv(d, _tune_dir(d, db_bytes=b"", files={"trials.csv": _CSV})),
     "study.db is empty (0 bytes)"),
    ("tune-db-missing-beside-tables",
     lambda d, s: _tune_argv(d, _tune_dir(d, files={"trials.csv": _CSV, "tune.yaml": _TUNE_YAML})),
     "study.db is missing beside the tune's trials.csv"),
    ("tune-db-missing-beside-its-wal",
     lambda d, s: _tune_argv(d, _tune_dir(d, files={"study.db-wal": "x", "study.db-shm": "x"})),
     "study.db is missing beside the tune's study.db-wal, study.db-shm"),
    ("tune-wal-link-out-of-folder",
     lambda d, s: _tune_argv(d, _linked(d, d / "elsewhere", "study.db-wal")),
     "study.db-wal is a dangling symbolic link"),
    ("tune-db-is-a-folder",
     lambda d, s: _tune_argv(d, (lambda o: ((o / "study.db").mkdir(), o)[1])(_tune_dir(d))),
     "study.db is a folder, not a file"),
    ("tune-db-dangling-link",
     lambda d, s: _tune_argv(d, _linked(d, d / "nowhere.db")),
     "study.db is a dangling symbolic link"),
    ("tune-db-link-out-of-folder",
     lambda d, s: _tune_argv(d, _linked(d, s)),
     "study.db is a symbolic link"),
    ("tune-lock-link-out-of-folder",
     lambda d, s: _tune_argv(d, (lambda o: (os.symlink(d / "elsewhere", o / ".lock"), o)[1])(
         _tune_dir(d, s))),
     ".lock is a dangling symbolic link"),
    ("tune-db-read-only",
     lambda d, s: _tune_argv(d, (lambda o: (_read_only(o / "study.db", 0o444), o)[1])(
         _tune_dir(d, s))),
     "study.db is read-only"),
    ("tune-folder-read-only",
     lambda d, s: _tune_argv(d, _read_only(_tune_dir(d, s), 0o555)),
     "is read-only (the tune folder must be writable"),
    ("tune-db-not-optuna",
     lambda d, s: _tune_argv(d, _sqlite_of(d, "CREATE TABLE notes (x TEXT);")),
     "study.db is an SQLite database but not an Optuna study"),
    ("tune-db-other-study-name",
     lambda d, s: _tune_argv(d, _db_with(d, s, "UPDATE studies SET study_name = 'other';")),
     "holds no study named 'tune' (its studies: 'other')"),
    ("tune-db-without-fingerprint",
     lambda d, s: _tune_argv(d, _db_with(d, s, "DELETE FROM study_user_attributes;")),
     "holds 2 trials but no fingerprint"),
    ("tune-yaml-corrupt",
     lambda d, s: _tune_argv(d, _tune_dir(d, s, files={"tune.yaml": "tune: [\n"})),
     "tune.yaml is damaged (not readable YAML"),
    ("tune-yaml-a-list",
     lambda d, s: _tune_argv(d, _tune_dir(d, s, files={"tune.yaml": "- 1\n- 2\n"})),
     "tune.yaml is damaged (expected a mapping with 'tune:' and 'fingerprint:', got a list)"),
    ("tune-foreign-file-in-folder",
     lambda d, s: _tune_argv(d, _tune_dir(d, s, files={"notes.txt": "mine"})),
     "notes.txt is not a file a tune writes"),
    ("tune-fingerprint-base-config-edited",
     lambda d, s: _tune_argv(d, _edited_fingerprint(
         d, s, lambda fp: fp["config"]["task"].update(duration=0.3))),
     "is another experiment: config.task.duration differs (0.3 there, 0.2 now)"),
    ("tune-fingerprint-space-edited",
     lambda d, s: _tune_argv(d, _edited_fingerprint(
         d, s, lambda fp: fp["tune"]["params"]["controller.Lambda"].update(high=80.0))),
     "tune.params.controller.Lambda.high differs (80.0 there, 60.0 now)"),
    ("tune-fingerprint-other-seed",
     lambda d, s: _tune_argv(d, _tune_dir(d, s), "--seed", "7"),
     "tune.sampler.seed differs (0 there, 7 now)"),
    ("tune-fingerprint-other-version",
     lambda d, s: _tune_argv(d, _edited_fingerprint(
         d, s, lambda fp: fp.update(impedance_lab="0.0.1"))),
     "impedance_lab differs (\"0.0.1\" there"),
    ("tune-fingerprint-other-scenarios",
     lambda d, s: _tune_argv(d, _edited_fingerprint(
         d, s, lambda fp: fp["tune"]["scenarios"].append({"simulation.dt": 0.002}))),
     "tune.scenarios differs"),
    ("tune-other-in-flight",
     lambda d, s: _tune_argv(d, _tune_dir(d, s), "--in-flight", "3"),
     "in_flight differs (1 there, --in-flight 3 now"),
    ("tune-in-flight-zero",
     lambda d, s: _tune_argv(d, _tune_dir(d, s), "--in-flight", "0"),
     "--in-flight: must be at least 1"),
    ("tune-restart-through-a-linked-lock",
     lambda d, s: _tune_argv(d, (lambda o: (os.symlink(d / "elsewhere", o / ".lock"), o)[1])(
         _tune_dir(d, s)), "--restart"),
     ".lock is a dangling symbolic link"),
    ("tune-restart-of-a-foreign-folder",
     lambda d, s: _tune_argv(d, _tune_dir(d, s, files={"notes.txt": "mine"}), "--restart"),
     "notes.txt is not a file a tune writes"),
    ("tune-folder-in-use",
     lambda d, s: _tune_argv(d, _locked_tune(d, s)),
     "is in use by another tune (process 4242)"),
]  # fmt: skip


def test_tune_folder_corpus_is_large():
    """At least 15 distinct damaged-folder, fingerprint and busy cases."""
    ids = [c[0] for c in TUNE_FOLDER_CASES]
    assert len(ids) >= 15 and len(set(ids)) == len(ids)


@pytest.mark.parametrize(
    ("case", "make", "expected"), TUNE_FOLDER_CASES, ids=[c[0] for c in TUNE_FOLDER_CASES]
)
def test_damaged_tune_folder_is_one_line_exit_2_and_untouched(
    case, make, expected, tmp_path, good_study, monkeypatch, capsys
):
    """Exit code 2; exactly one stderr line naming the file (or the key that changed); no
    traceback, never "internal error"; the tune folder and every input byte for byte as they
    were (nothing written, moved or rebuilt); the working folder empty; within 10 s."""
    inputs, work = tmp_path / "inputs", tmp_path / "work"
    inputs.mkdir()
    work.mkdir()
    monkeypatch.delenv("DASK_SCHEDULER_ADDRESS", raising=False)
    try:
        argv = make(inputs, good_study)
        before = _snapshot(inputs)
        modes = {p: p.lstat().st_mode for p in inputs.rglob("*")}
        monkeypatch.chdir(work)
        previous = signal.signal(signal.SIGALRM, _alarm)
        signal.alarm(10)
        start = time.monotonic()
        try:
            try:
                code = main(argv)
            except SystemExit as exc:  # argparse usage errors
                code = exc.code
        finally:
            signal.alarm(0)
            signal.signal(signal.SIGALRM, previous)
        elapsed = time.monotonic() - start
    finally:
        while _HELD:
            _HELD.pop().close()
    err = capsys.readouterr().err
    lines = err.strip().splitlines()
    assert code == 2, err
    assert len(lines) == 1, lines
    assert lines[0].startswith("impedance-lab: error:") and "Traceback" not in err
    assert "internal error" not in err
    assert expected in lines[0], lines[0]
    assert elapsed < 10
    assert _snapshot(work) == {}, "something was written"
    assert _snapshot(inputs) == before
    assert {p: p.lstat().st_mode for p in inputs.rglob("*")} == modes
    for p in inputs.rglob("*"):  # let pytest clean up the read-only cases
        if not p.is_symlink():
            p.chmod(p.stat().st_mode | 0o700)
_CONTROLLER_INIT_RAISES = """
from pydantic import Field
from impedance_lab.controllers import Controller
from impedance_lab.plugins import PluginConfig


class BadConfig(PluginConfig):
    gain: float = Field(1.0, description="[-]")


class Bad(Controller):
    name = "bad"
    Config = BadConfig

    def __init__(self, robot, dt, gain=1.0):
        super().__init__(robot, dt)
        self.gain = gain / (gain - gain)

    def compute(self, sample, target):
        return self.robot.gravity_torque(sample.q)
"""


def test_tune_plugin_failing_while_checked_is_exit_4(tmp_path, monkeypatch, capsys):
    """A user's controller whose ``__init__`` raises while the tune checks its configs is the
    plug-in's error, as on ``run``: exit 4, a first line naming the plug-in and the exception,
    then only the user's own frames; nothing written (no --out folder, no default one)."""
    inputs, work = tmp_path / "inputs", tmp_path / "work"
    inputs.mkdir()
    work.mkdir()
    config = _plugin_config(inputs, "controller", "Bad", _CONTROLLER_INIT_RAISES, ", gain: 2.0")
    tune = _tune27(
        inputs, config=config, params="  controller.gain: {low: 1.0, high: 3.0}\n", sets="[]"
    )
    before = _snapshot(inputs)
    monkeypatch.chdir(work)
    monkeypatch.setattr(sys, "dont_write_bytecode", True)
    for argv in (["tune", tune, "--out", str(work / "t")], ["tune", tune]):
        code = main(argv)
        lines = capsys.readouterr().err.rstrip("\n").splitlines()
        assert code == 4, lines
        assert lines[0].startswith("impedance-lab: error: ") and "plug.py:Bad" in lines[0]
        assert "ZeroDivisionError" in lines[0], lines[0]
        user_file = f'  File "{(inputs / "plug.py").resolve()}", line '
        assert lines[1].startswith(user_file), lines
        assert all(x.startswith(user_file) or x.startswith("    ") for x in lines[1:]), lines
        assert _snapshot(work) == {} and _snapshot(inputs) == before




# =========================================================================== issue 27: signals,
# read-only controller inputs, nonsense refused, runs too big for memory. Same rules: one line,
# the documented exit code (2, or 4 for a user's plug-in), nothing written.
def _limit(lower: str | None, upper: str | None):
    attrs = "".join(f' {k}="{v}"' for k, v in (("lower", lower), ("upper", upper)) if v)
    return _edit_joint(
        "joint2",
        '<limit lower="-3.14159265" upper="3.14159265" effort="200" velocity="5"/>',
        f'<limit{attrs} effort="200" velocity="5"/>',
    )


def _list_results(d: Path) -> str:
    """A sweep folder whose swept ``controller.K1`` holds lists (one per cell)."""
    import pyarrow as pa
    import pyarrow.parquet as pq

    cells = [([4000.0, 4000.0], 0.001), ([5000.0, 5000.0], 0.001), ([4000.0, 4000.0], 0.002)]
    rows = [
        {"config": "paper/dac_1ms", "controller.K1": k, "simulation.dt": dt, "repeat": 0,
         "status": "ok", "reason": "", "sse_force": dt * k[0], "cell": i, "key": f"k{i}"}
        for i, (k, dt) in enumerate(cells)
    ]  # fmt: skip
    folder = d / "sw"
    folder.mkdir()
    pq.write_table(pa.Table.from_pylist(rows), folder / "results.parquet")
    return str(folder)


_SINE = "{kind: sine, amplitude: [1.0, 0.0, 0.0], frequency: %s}"
_TWO_DYNAMICS = '<dynamics damping="0.1"/><dynamics damping="-0.5"/><axis'
_BIG = ["--set", "simulation.dt=1e-9", "--set", "simulation.max_steps=1000000000000"]
_OFF = ["--set", "initial_state.on_wall=false"]

CASES_27 = [
    # ---- 8: URDF joints: an inverted range, a second <dynamics> or <limit>
    ("urdf-limit-lower-above-upper", lambda d, w, g: ["run", _urdf(d, _limit("1.0", "-1.0"))],
     "joint 'joint2': <limit lower=\"1.0\" upper=\"-1.0\"> has its lower limit above its upper "
     "(1 > -1 rad"),
    ("urdf-limit-lower-above-absent-upper", lambda d, w, g: ["run", _urdf(d, _limit("0.5", None))],
     "(0.5 > 0 rad; an absent one is 0)"),
    ("urdf-limit-absent-lower-above-upper",
     lambda d, w, g: ["run", _urdf(d, _limit(None, "-0.5"))], "lower limit above its upper"),
    ("urdf-second-negative-dynamics",
     lambda d, w, g: ["run", _urdf(d, _edit_joint("joint2", "<axis", _TWO_DYNAMICS))],
     "joint 'joint2' has 2 <dynamics> elements (damping=\"0.1\"; damping=\"-0.5\"): the URDF "
     "parser reads the first and silently ignores the others"),
    ("urdf-two-equal-dynamics", lambda d, w, g: ["run", _urdf(d, _edit_joint(
        "joint1", "<axis", '<dynamics damping="0.1"/><dynamics damping="0.1"/><axis'))],
     "joint 'joint1' has 2 <dynamics> elements"),
    ("urdf-two-limits", lambda d, w, g: ["run", _urdf(d, _edit_joint(
        "joint1", "<axis", '<limit lower="-1" upper="1" effort="1" velocity="1"/><axis'))],
     "joint 'joint1' has 2 <limit> elements"),
    # ---- 8: disturbances: a wrench of nothing, a sine above Nyquist
    ("disturbance-neither-force-nor-torque", lambda d, w, g: ["run", DAC, "--set",
     "environment.disturbances=[{kind: wrench, frame: tool}]"],
     "environment.disturbances[0]: a wrench at 'tool' with neither force nor torque pushes "
     "nothing"),
    ("disturbance-force-and-torque-null", lambda d, w, g: ["run", DAC, "--set",
     "environment.disturbances=[{kind: wrench, frame: tool, force: null, torque: null}]"],
     "neither force nor torque"),
    ("disturbance-second-of-two-empty", lambda d, w, g: ["run", DAC, "--set",
     "environment.disturbances=[{kind: wrench, frame: tool, force: {kind: constant, value: "
     "[1, 0, 0]}}, {kind: wrench, frame: link2}]"],
     "environment.disturbances[1]: a wrench at 'link2' with neither"),
    ("disturbance-sine-1ghz", lambda d, w, g: ["run", DAC, "--set", _PUSH % ("tool", _SINE % "1e9")],
     "environment.disturbances[0].force.frequency: 1e+09 Hz is above the Nyquist frequency "
     "1/(2 T_s) = 500 Hz of simulation.dt = 0.001 s"),
    ("disturbance-sine-just-above-nyquist",
     lambda d, w, g: ["run", DAC, "--set", _PUSH % ("tool", _SINE % "500.5")],
     "500.5 Hz is above the Nyquist frequency"),
    ("disturbance-sine-torque-above-nyquist", lambda d, w, g: ["run", DAC, "--set",
     "environment.disturbances=[{kind: wrench, frame: tool, torque: " + _SINE % "2000" + "}]"],
     "environment.disturbances[0].torque.frequency: 2000 Hz"),
    ("disturbance-sine-nyquist-of-a-slower-loop", lambda d, w, g: [
        "run", DAC, "--set", "simulation.dt=0.002", "--set", _PUSH % ("tool", _SINE % "300")],
     "1/(2 T_s) = 250 Hz of simulation.dt = 0.002 s"),
    # ---- 8: surfaces the tool can never touch (beyond the arm's reach)
    ("surface-sphere-beyond-reach", lambda d, w, g: [
        "run", SPHERE, *_OFF, "--set", "environment.surface.center=[5.0, 0.0, 0.1]"],
     "environment.surface: the sphere's nearest point is 4.801 m from the robot's base, beyond "
     "the arm's reach"),
    ("surface-sphere-tiny-out-of-reach", lambda d, w, g: [
        "run", SPHERE, *_OFF, "--set", "environment.surface.center=[1.5, 0.0, 0.3]",
        "--set", "environment.surface.radius=1e-9"],
     "the tool can never touch it"),
    ("surface-cylinder-beyond-reach", lambda d, w, g: [
        "run", CYLINDER, *_OFF, "--set", "environment.surface.point=[3.0, 0.0, 0.0]"],
     "environment.surface: the cylinder's nearest point is 2.85 m"),
    ("surface-plane-beyond-reach", lambda d, w, g: [
        "run", DAC, *_OFF, "--set", "environment.wall=null", "--set",
        "environment.surface={kind: plane, point: [3.0, 0.0, 0.0], normal: [-1.0, 0.0, 0.0]}"],
     "environment.surface: the plane's nearest point is 3 m"),
    ("surface-cylinder-axis-not-finite", lambda d, w, g: [
        "run", CYLINDER, "--set", "environment.surface.axis=[0.0, 0.0, .inf]"],
     "environment.surface.axis[2]: Input should be a finite number (got inf)"),
    # ---- 9: a run too big for memory, refused before anything is allocated
    ("run-too-big-for-memory-compiled", lambda d, w, g: ["run", DAC, *_BIG],
     "simulation.dt: task.duration / simulation.dt = 3e+09 control periods: the log would need "
     "about"),
    ("run-too-big-for-memory-python",
     lambda d, w, g: ["run", DAC, *_BIG, "--set", "simulation.engine=python"],
     "GB on the python engine, more than the"),
    ("run-too-big-with-substeps", lambda d, w, g: [
        "run", DAC, "--set", "simulation.dt=1e-6", "--set", "simulation.substeps=1000", "--set",
        "simulation.max_steps=1000000000000"],
     "3e+06 control periods: the log would need about 195 GB on the compiled engine"),
    ("run-too-big-redundant-arm", lambda d, w, g: ["run", PLANAR3, *_BIG],
     "control periods: the log would need"),
    ("run-too-long-for-max-steps-says-estimate", lambda d, w, g: [
        "run", DAC, "--set", "simulation.dt=1e-8"],
     "simulation.max_steps: task.duration / simulation.dt = 3e+08 control periods exceeds "
     "max_steps 1e+07 (the log alone would need about"),
    # ---- 8: sweep-plot of a list-valued swept key
    ("sweep-plot-x-list", lambda d, w, g: [
        "sweep-plot", _list_results(d), "--x", "controller.K1", "--where", "simulation.dt=0.001"],
     "--x 'controller.K1' holds lists (e.g. [4000.0, 4000.0]): an axis or a line needs one "
     "number or name per cell"),
    ("sweep-plot-y-list", lambda d, w, g: [
        "sweep-plot", _list_results(d), "--x", "simulation.dt", "--y", "controller.K1"],
     "--y 'controller.K1' holds lists"),
    ("sweep-plot-by-list", lambda d, w, g: [
        "sweep-plot", _list_results(d), "--x", "simulation.dt", "--by", "controller.K1"],
     "--by 'controller.K1' holds lists"),
    ("sweep-plot-where-list-other-value", lambda d, w, g: [
        "sweep-plot", _list_results(d), "--x", "simulation.dt", "--where",
        "controller.K1=[4000, 4001]"],
     "--where 'controller.K1=[4000, 4001]' leaves no rows"),
    ("sweep-plot-where-list-shorter", lambda d, w, g: [
        "sweep-plot", _list_results(d), "--x", "simulation.dt", "--where", "controller.K1=[4000]"],
     "leaves no rows"),
]  # fmt: skip


def test_issue27_corpus_block_is_large():
    """At least 25 new exit-2 inputs (with the exit-4 block below, at least 30 new cases), ids
    distinct from each other and from the earlier corpora."""
    ids = [c[0] for c in CASES_27]
    assert len(ids) >= 25 and len(set(ids)) == len(ids)
    assert not set(ids) & {c[0] for c in [*CASES, *CASES_21B]}
    assert len(ids) + len(PLUGIN_CASES_27) >= 30


@pytest.mark.parametrize(("case", "make", "expected"), CASES_27, ids=[c[0] for c in CASES_27])
def test_issue27_nonsense_is_one_line_exit_2_and_leaves_nothing(
    case, make, expected, tmp_path, good_run, monkeypatch, capsys
):
    """The same property as the corpus above: exit 2, one stderr line saying what was wrong
    (naming the key), no traceback, nothing written, inputs untouched, within 10 s."""
    test_malformed_input_is_one_line_exit_2_and_leaves_nothing(
        case, make, expected, tmp_path, good_run, monkeypatch, capsys
    )


_CONTROLLER_WRITES = """
import numpy as np
from impedance_lab.controllers import Controller


class Bad(Controller):
    name = "bad"

    def compute(self, sample, target):
        tau = self.robot.gravity_torque(sample.q)
        if sample.t > 0.0025:
            {write}
        return tau
"""

_CONTROLLER_NORMS = """
import math
from impedance_lab.controllers import Controller


class Bad(Controller):
    name = "bad"

    def compute(self, sample, target):
        self.t = sample.t
        return self.robot.gravity_torque(sample.q)

    def state_norms(self):
        return {result} if getattr(self, "t", 0.0) > 0.0025 else {{"p": 1.0}}
"""

_READ_ONLY = "is read-only (the sample and target a controller receives are read-only, on both"


def _writes(write: str, engine: str) -> tuple:
    when = "at step 3 (t = 0.0030 s)" if engine == "python" else "at t = 0.0030 s (step 3)"
    return ("controller", _CONTROLLER_WRITES.format(write=write), "", engine,
            [f"failed {when} in compute()", _READ_ONLY, "np.array(sample.q)"], True)  # fmt: skip


# (id, then the fields of PLUGIN_CASES): a controller writing into its inputs is refused the
# same way on both engines; a state_norms() that is not finite numbers is the plug-in's error.
PLUGIN_CASES_27 = [
    ("controller-writes-sample-q-python", *_writes("sample.q[0] += 0.5", "python")),
    ("controller-writes-sample-q-compiled", *_writes("sample.q[0] += 0.5", "compiled")),
    ("controller-writes-sample-dq-python", *_writes("sample.dq[:] = 0.0", "python")),
    ("controller-writes-sample-dq-compiled", *_writes("sample.dq[:] = 0.0", "compiled")),
    ("controller-writes-jacobian-python",
     *_writes("sample.kinematics.jacobian[0, 0] = 1.0", "python")),
    ("controller-writes-jacobian-compiled",
     *_writes("sample.kinematics.jacobian[0, 0] = 1.0", "compiled")),
    ("controller-writes-force-in-place-python",
     *_writes("np.multiply(sample.force, 2.0, out=sample.force)", "python")),
    ("controller-writes-target-x-python", *_writes("target.x[1] = 0.0", "python")),
    ("controller-writes-target-x-compiled", *_writes("target.x[1] = 0.0", "compiled")),
    ("controller-writes-selection-python", *_writes("target.selection[0, 0] = 1.0", "python")),
    ("controller-writes-desired-python", *_writes("target.x_d[0] = 0.0", "python")),
    ("controller-state-norms-nan-python", "controller",
     _CONTROLLER_NORMS.format(result='{"p": math.nan}'), "", "python",
     ["in state_norms()", "'p': got nan", "a dict {name: one finite real number}"], True),
    ("controller-state-norms-nan-compiled", "controller",
     _CONTROLLER_NORMS.format(result='{"p": math.nan}'), "", "compiled",
     ["in state_norms()", "'p': got nan"], True),
    ("controller-state-norms-list", "controller",
     _CONTROLLER_NORMS.format(result="[1.0]"), "", "python",
     ["in state_norms()", "got a list [1.0]"], True),
    ("controller-state-norms-text", "controller",
     _CONTROLLER_NORMS.format(result='{"p": "big"}'), "", "python",
     ["'p': got a str 'big'"], True),
]  # fmt: skip


@pytest.mark.parametrize(
    ("case", "section", "source", "extra", "engine", "expected", "frame"),
    PLUGIN_CASES_27,
    ids=[c[0] for c in PLUGIN_CASES_27],
)
def test_issue27_controller_input_writes_and_bad_norms_exit_4(
    case, section, source, extra, engine, expected, frame, tmp_path, monkeypatch, capsys
):
    """The property of the plug-in failures above: exit 4, one line naming the plug-in, the
    step and what was wrong, then only the user's own frames; nothing written."""
    test_user_plugin_failure_is_its_own_error_exit_4(
        case, section, source, extra, engine, expected, frame, tmp_path, monkeypatch, capsys
    )


_SLOW_CONTROLLER = """
import sys, time
from pathlib import Path
from impedance_lab.controllers import Controller


class Slow(Controller):
    name = "slow"

    def compute(self, sample, target):
        marker = Path(__file__).with_name("computing")
        if not marker.exists():  # who called: the Python loop, or the compiled loop's host
            marker.write_text(sys._getframe(2).f_code.co_qualname)
        time.sleep(0.05)
        return self.robot.gravity_torque(sample.q)
"""


@pytest.mark.parametrize("engine", ["python", "compiled"])
def test_sigterm_inside_a_user_controller_is_143_not_the_plugins_fault(tmp_path, engine):
    """SIGTERM while a user's controller runs compute() (on the Python engine, or hosted in the
    compiled loop) ends the run with exit 143 and the one line 'impedance-lab: terminated',
    as anywhere else (not exit 4 blaming the plug-in); as for any run a signal stops, nothing
    is kept (no run or staging folder)."""
    inputs, work = tmp_path / "inputs", tmp_path / "work"
    inputs.mkdir()
    work.mkdir()
    _file(inputs, "plug.py", _SLOW_CONTROLLER)
    cfg = _file(
        inputs,
        "exp.yaml",
        f"extends: {CONFIGS / 'paper' / '_base.yaml'}\n"
        f"controller: {{kind: '{inputs / 'plug.py'}:Slow'}}\n"
        "task: {duration: 5.0, position: {duration: 3.0}, force: {duration: 3.0}}\n"
        f"simulation: {{engine: {engine}}}\n",
    )
    env = {**os.environ, "PYTHONDONTWRITEBYTECODE": "1"}
    args = [sys.executable, "-m", "impedance_lab.cli", "run", cfg]
    proc = subprocess.Popen(args, cwd=work, stderr=subprocess.PIPE, text=True, env=env)
    marker = inputs / "computing"
    deadline = time.monotonic() + 120
    while not marker.exists() and time.monotonic() < deadline and proc.poll() is None:
        time.sleep(0.05)
    time.sleep(0.3)  # a few periods in: inside compute() (asleep) nearly all the time
    proc.send_signal(signal.SIGTERM)
    _, err = proc.communicate(timeout=60)
    caller = marker.read_text()
    assert caller == ("_Run.control" if engine == "python" else "_host_class.<locals>.Hosted.compute")
    assert proc.returncode == 143, err
    assert err.strip().splitlines() == ["impedance-lab: terminated"], err
    assert list(work.rglob("*")) == []


def test_terminated_passes_through_the_plugin_guard():
    """The CLI's own exit (Terminated) raised inside a guarded hook reaches the caller as
    itself, while a plug-in's own sys.exit is still its failure (PluginFailure)."""
    from impedance_lab.controllers import Controller
    from impedance_lab.exceptions import PluginFailure, Terminated
    from impedance_lab.plugin_guard import GuardInfo, _guard_object

    class User:
        def __init__(self, exc):
            self.exc = exc

        def compute(self, sample, target):
            raise self.exc

    User.__module__ = "users_module"
    info = GuardInfo("plug.py:User", "controller", "controller", 1e-3, 2)
    with pytest.raises(Terminated) as caught:
        _guard_object(User(Terminated(143)), info, Controller.contract, Controller).compute(None, None)
    assert caught.value.code == 143
    with pytest.raises(PluginFailure, match=r"it called sys.exit\(143\)"):
        _guard_object(User(SystemExit(143)), info, Controller.contract, Controller).compute(None, None)


# --------------------------------------------------------------------------- MuJoCo's plant
SPHERE = str(CONFIGS / "surface" / "sphere_iac.yaml")
_BALL = """
import numpy as np
from pydantic import Field
from impedance_lab.environment.surfaces import Surface
from impedance_lab.plugins import PluginConfig


class BallConfig(PluginConfig):
    center: list[float] = Field(description="[m]")
    radius: float = Field(description="[m]")


class Ball(Surface):
    Config = BallConfig

    def __init__(self, center, radius):
        self.c, self.r = np.asarray(center, float), float(radius)

    @property
    def point(self):
        return self.c + [self.r, 0.0, 0.0]

    def signed_distance(self, position):
        return float(np.linalg.norm(np.asarray(position, float) - self.c)) - self.r

    def normal_at(self, position):
        v = np.asarray(position, float) - self.c
        return v / np.linalg.norm(v)
"""


def _mujoco_user_surface(d: Path) -> str:
    """surface/sphere_iac with its ball as a user's surface plug-in (``./plug.py:Ball``)."""
    _file(d, "plug.py", _BALL)
    surface = "{kind: './plug.py:Ball', center: [0.5, 0.0, 0.1], radius: 0.2}"
    return _file(d, "exp.yaml", f"extends: {SPHERE}\nenvironment:\n  surface: {surface}\n")


CASES_31 = [
    (
        "plant-unknown",
        lambda d, w, g: ["run", DAC, "--set", "simulation.plant=bullet"],
        "simulation.plant: Input should be 'pinocchio' or 'mujoco'",
    ),
    (
        "solref-length",
        lambda d, w, g: [
            "run", DAC, "--set", "simulation.plant=mujoco", "--set",
            "simulation.mujoco={contact: native, solref: [0.02, 1, 3]}",
        ],
        "simulation.mujoco.solref",
    ),
    (
        "solref-sign",
        lambda d, w, g: [
            "run", DAC, "--set", "simulation.plant=mujoco", "--set",
            "simulation.mujoco={contact: native, solref: [-1000, 5]}",
        ],
        "both positive (timeconst [s], dampratio) or both negative",
    ),
    (
        "solref-with-matched",
        lambda d, w, g: [
            "run", DAC, "--set", "simulation.plant=mujoco", "--set",
            "simulation.mujoco.solref=[0.02, 1]",
        ],
        "give it with contact: native",
    ),
    (
        "solimp-range",
        lambda d, w, g: [
            "run", DAC, "--set", "simulation.plant=mujoco", "--set",
            "simulation.mujoco={contact: native, solimp: [1.5, 0.95, 0.001, 0.5, 2]}",
        ],
        "d0 and dwidth in (0, 1)",
    ),
    (
        "mujoco-contact-word",
        lambda d, w, g: ["run", DAC, "--set", "simulation.mujoco.contact=soft"],
        "simulation.mujoco.contact",
    ),
    (
        "mujoco-integrator-word",
        lambda d, w, g: ["run", DAC, "--set", "simulation.mujoco.integrator=euler"],
        "simulation.mujoco.integrator",
    ),
    (
        "mujoco-unknown-key",
        lambda d, w, g: ["run", DAC, "--set", "simulation.mujoco.timestep=0.001"],
        "simulation.mujoco.timestep",
    ),
    (
        "mujoco-meshes-word",
        lambda d, w, g: ["run", DAC, "--set", "simulation.mujoco.meshes=some"],
        "simulation.mujoco.meshes",
    ),
    (
        "mujoco-user-surface",
        lambda d, w, g: [
            "run", _mujoco_user_surface(d), "--set", "simulation.plant=mujoco",
        ],
        "environment.surface: with simulation.plant: mujoco, a Ball surface: MuJoCo's plant "
        "takes a plane, a sphere or a cylinder",
    ),
    (
        "mujoco-surface-radius",
        lambda d, w, g: [
            "run", SPHERE, "--set", "simulation.plant=mujoco", "--set",
            "environment.surface.radius=0.0005", "--set", "initial_state.on_wall=false",
        ],
        "environment.surface.radius: with simulation.plant: mujoco, 0.0005 m must exceed the "
        "tool sphere's radius 0.001 m",
    ),
]  # fmt: skip


@pytest.mark.parametrize(("case", "make", "expected"), CASES_31, ids=[c[0] for c in CASES_31])
def test_mujoco_plant_bad_input(case, make, expected, tmp_path, capsys, monkeypatch):
    """A bad MuJoCo-plant setting: exit 2, one line naming the key, nothing written (the
    working folder stays empty; a case's own inputs are written beside it)."""
    pytest.importorskip("mujoco", reason="the mujoco extra is not installed")
    inputs, work = tmp_path / "inputs", tmp_path / "work"
    inputs.mkdir()
    work.mkdir()
    argv = make(inputs, work, None)
    before = _snapshot(inputs)
    monkeypatch.chdir(work)
    code = main(argv)
    err = capsys.readouterr().err.strip().splitlines()
    assert code == 2 and len(err) == 1, err
    assert expected in err[0], err[0]
    assert list(work.iterdir()) == [] and _snapshot(inputs) == before


def test_mujoco_plant_without_the_extra(tmp_path, capsys, monkeypatch):
    """plant: mujoco without the mujoco package: exit 2, one line saying how to install it."""
    monkeypatch.setitem(sys.modules, "mujoco", None)  # `import mujoco` raises ImportError
    monkeypatch.chdir(tmp_path)
    code = main(["run", DAC, "--set", "simulation.plant=mujoco"])
    err = capsys.readouterr().err.strip().splitlines()
    assert code == 2 and len(err) == 1, err
    assert "simulation.plant" in err[0] and "pip install 'impedance_lab[mujoco]'" in err[0]
    assert list(tmp_path.iterdir()) == []
