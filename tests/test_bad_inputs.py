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
    """A tune folder whose tune.yaml records another sampler seed."""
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
    ("tune-unknown-metric", lambda d, w, g: ["tune", _tune(
        d, objective="{metric: max_force}"), "--out", str(w / "t")],
     "objective.metric: unknown metric 'max_force'"),
    ("tune-timing-metric", lambda d, w, g: ["tune", _tune(
        d, objective="{metric: sim_wall_s}"), "--out", str(w / "t")], "unknown metric"),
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
     "holds another tune (its tune.yaml differs at config)"),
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
