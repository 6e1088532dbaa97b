"""meshcat replay, live view and HTML export; rendering checked in headless Chromium."""

from __future__ import annotations

import base64
import os
import re
import shutil
import subprocess
import sys
import threading

import numpy as np
import pytest

pytest.importorskip("meshcat", reason="the viz extra (meshcat) is not installed")

from impedance_lab.cli import main
from impedance_lab.runner import run_config
from impedance_lab.viz import MeshcatScene, export_html, load_run, replay

from ._proc import _children, _listening
from .conftest import CONFIGS


@pytest.fixture(scope="module")
def run_dir(tmp_path_factory):
    """A 1.5 s paper run (IAC, T_s = 2 ms) written to disk."""
    out = tmp_path_factory.mktemp("viz") / "iac"
    run_config(
        CONFIGS / "paper" / "iac_2ms.yaml",
        ["task.duration=1.5", "task.position.duration=3.0", "task.force.duration=3.0"],
        out_dir=out,
    )
    return out


@pytest.fixture(scope="module")
def html_file(run_dir, tmp_path_factory):
    return export_html(run_dir, tmp_path_factory.mktemp("html") / "run.html", fps=30)


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    with open(f"/proc/{pid}/stat") as fh:  # a zombie is not alive
        return fh.read().split()[2] != "Z"


def _commands(html: str) -> list[dict]:
    import umsgpack

    blobs = re.findall(r"data:application/octet-binary;base64,([A-Za-z0-9+/=]+)", html)
    return [umsgpack.unpackb(base64.b64decode(b)) for b in blobs]


def test_html_export_holds_the_whole_animation(html_file):
    """The HTML is self-contained (meshcat's JS inlined, no http(s) fetches) and carries one
    set_animation command with a track per robot visual and the force arrow, 46 frames for
    1.5 s at 30 fps (frame times 0 … 45)."""
    html = html_file.read_text()
    assert "MeshCat.Viewer" in html and "http://" not in html.split("<script>")[0]
    cmds = _commands(html)
    anims = [c for c in cmds if c["type"] == "set_animation"]
    assert len(anims) == 1
    clips = {a["path"]: a["clip"] for a in anims[0]["animations"]}
    assert any(p.endswith("/force") for p in clips)
    assert any("/robot/visuals/" in p for p in clips)
    force_clip = next(c for p, c in clips.items() if p.endswith("/force/shaft"))
    scale = next(t for t in force_clip["tracks"] if t["name"] == ".scale")
    times = [k["time"] for k in scale["keys"]]
    assert times[0] == 0 and times[-1] == 45 and len(times) == 46
    lengths = [k["value"][1] for k in scale["keys"]]
    assert lengths[0] < 1e-3 < lengths[-1]  # the arrow grows with the contact force
    objects = {c["path"] for c in cmds if c["type"] == "set_object"}
    assert any(p.endswith("/wall") for p in objects)
    assert any(p.endswith("/paths/tool") for p in objects)


def _caption(html: str) -> list[dict]:
    """The caption data (``/hud``'s userdata) each set_property of the export carries."""
    return [
        c["value"]
        for c in _commands(html)
        if c["type"] == "set_property" and c["path"] == "/hud" and c["property"] == "userdata"
    ]


def test_html_export_carries_the_caption_name_time_and_legend(html_file, still_file):
    """The export holds the caption box (run name, time, legend) and its data: the run's name
    iac_2ms, t0 = 0 s, the still's time (1.2 s for the --at 1.2 export), and a legend whose
    colours are the scene's own (tool path, desired path, wall, force arrow)."""
    from impedance_lab.viz import SceneStyle
    from impedance_lab.viz.hud import HUD_ID

    style = SceneStyle()
    for page, t in ((html_file, 0.0), (still_file, 1.2)):
        html = page.read_text()
        assert f'<div id="{HUD_ID}"' in html
        info = _caption(html)[-1]
        assert (info["name"], info["t0"], info["t"]) == ("iac_2ms", 0.0, t)
        colours = {label: colour for label, colour, _ in info["legend"]}
        assert colours == {
            "tool path": f"#{style.path_rgb:06x}",
            "desired path": f"#{style.desired_rgb:06x}",
            "wall": f"#{style.wall_rgb:06x}",
            "contact force on the tool": f"#{style.force_rgb:06x}",
        }


def test_default_camera_frames_every_joint_of_the_run(run_dir):
    """The export's camera looks at the world origin (meshcat's orbit target), where the
    scene is moved so that the centre of every joint's and the tool's positions over the run
    sits; from its distance, the sphere around them fits in the 75° field of view."""
    data = load_run(run_dir)
    with MeshcatScene(data.robot, data.wall) as scene:
        points = scene.arm_points(data.q[::10])
        scene.frame_arm(data.q[::10])
        html = scene.static_html()
    cmds = _commands(html)
    root = [
        c for c in cmds if c["type"] == "set_transform" and c["path"] == "/meshcat/impedance_lab"
    ]
    T = np.array(root[-1]["matrix"]).reshape(4, 4).T  # column-major, as three.js reads it
    shown = (T[:3, :3] @ points.T).T + T[:3, 3]  # the points where meshcat draws them
    centre = 0.5 * (shown.min(axis=0) + shown.max(axis=0))
    np.testing.assert_allclose(centre, 0.0, atol=1e-9)
    (camera,) = [c for c in cmds if c["path"] == "/Cameras/default/rotated/<object>"]
    distance = float(np.linalg.norm(camera["value"]))
    radius = float(np.max(np.linalg.norm(shown, axis=1)))
    assert radius / distance < np.sin(np.radians(37.5))  # all inside the view cone


def test_the_live_viewer_page_carries_the_caption(run_dir):
    """The page the viewer's server serves (its URL) is meshcat's viewer with the caption box
    and its script added."""
    import urllib.request

    from impedance_lab.viz.hud import HUD_ID

    data = load_run(run_dir)
    with MeshcatScene(data.robot, data.wall) as scene:
        with urllib.request.urlopen(scene.url, timeout=20) as response:
            page = response.read().decode("utf-8")
    assert "MeshCat.Viewer" in page and f'<div id="{HUD_ID}"' in page


def test_no_meshcat_server_outlives_its_scene(run_dir):
    """The server process a scene starts is gone (not even a zombie) after close()."""
    data = load_run(run_dir)
    scene = MeshcatScene(data.robot, data.wall)
    pid = scene.server_pid
    assert pid is not None and _alive(pid)
    scene.close()
    assert not _alive(pid)


def test_cli_view_html_and_no_leftover_server(run_dir, tmp_path):
    """`impedance-lab view RUN --html FILE` writes the file and leaves no meshcat-server."""
    before = _meshcat_pids()
    out = tmp_path / "out.html"
    assert main(["view", str(run_dir), "--html", str(out)]) == 0
    assert out.stat().st_size > 100_000
    assert _meshcat_pids() <= before


def _open_page(url: str, stop: threading.Event) -> None:
    """Act as a browser page: open meshcat's websocket at ``url`` and keep it until ``stop``."""
    import asyncio

    from tornado.websocket import websocket_connect

    ws_url = url.replace("http://", "ws://").split("/static")[0] + "/"

    async def hold() -> None:
        conn = await websocket_connect(ws_url)
        while not stop.is_set():
            await asyncio.sleep(0.05)
        conn.close()

    asyncio.run(hold())


def test_replay_waits_for_a_browser_then_plays_once_at_speed_and_stops_its_server(run_dir):
    """Without --loop a replay starts only when a page connects, plays the 1.5 s run once at
    15× real time (≈ 0.1 s), says so, and ends its server."""
    import time

    lines: list[str] = []
    before = _meshcat_pids()
    stop = threading.Event()

    def announce(line: str) -> None:
        lines.append(line)
        if "http://127.0.0.1" in line and len(lines) == 1:
            url = line.split()[1]
            threading.Thread(target=_open_page, args=(url, stop), daemon=True).start()

    t0 = time.perf_counter()
    try:
        replay(run_dir, speed=15.0, announce=announce, exit_after=60.0)
    finally:
        stop.set()
    elapsed = time.perf_counter() - t0
    assert "open it in a browser" in lines[0] and "ends after playing once" in lines[0]
    assert lines[-1] == "replayed once: done"
    assert 0.1 < elapsed < 60.0
    assert _meshcat_pids() <= before


def test_replay_without_a_browser_keeps_serving_until_exit_after(run_dir):
    """With nobody watching, a replay keeps serving (it does not end after one silent play)
    until --exit-after, then says why it ended and leaves no server."""
    import time

    lines: list[str] = []
    before = _meshcat_pids()
    t0 = time.perf_counter()
    replay(run_dir, speed=100.0, announce=lines.append, exit_after=1.0)
    elapsed = time.perf_counter() - t0
    assert elapsed >= 1.0  # a 1.5 s run at 100× would have played in 15 ms
    assert lines[-1].startswith("no browser opened") and "1 s" in lines[-1]
    assert _meshcat_pids() <= before


def test_cli_view_exit_after_ends_a_looping_replay(run_dir):
    """`view RUN --loop --exit-after 1` ends by itself with exit code 0 (tests never hang)."""
    import time

    t0 = time.perf_counter()
    assert main(["view", str(run_dir), "--loop", "--speed", "100", "--exit-after", "1"]) == 0
    assert 1.0 <= time.perf_counter() - t0 < 30.0


def test_view_of_a_folder_of_runs_lists_them(run_dir, tmp_path, capsys):
    """`view` of a folder holding run folders (a reproduction's) lists the runs inside, one
    `impedance-lab view RUN` line each, and exits 0 (nothing to replay is no mistake); with
    --html, which must write one file, it is a one-line error (exit 2) naming them."""
    import shutil as _sh

    parent = tmp_path / "reproduce-x"
    parent.mkdir()
    for name in ("dac_1ms", "iac_1ms"):
        _sh.copytree(run_dir, parent / name)
    (parent / "table1.md").write_text("| table |\n")
    assert main(["view", str(parent)]) == 0
    out, err = capsys.readouterr()
    assert err == ""
    assert out.splitlines() == [
        f"{parent} holds 2 runs; view one of them:",
        f"  impedance-lab view {parent / 'dac_1ms'}",
        f"  impedance-lab view {parent / 'iac_1ms'}",
    ]
    assert main(["view", str(parent), "--html", str(tmp_path / "x.html")]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "holds 2 run folders" in err
    assert not (tmp_path / "x.html").exists()


def test_live_view_during_a_run(tmp_path):
    """`run --view` simulates with the viewer attached and still writes the same metrics."""
    from impedance_lab.viz import LiveViewer

    cfg = CONFIGS / "paper" / "iac_4ms.yaml"
    overrides = ["task.duration=0.4", "task.position.duration=3.0", "task.force.duration=3.0"]
    viewer = LiveViewer.for_config(cfg, overrides, speed=50.0)
    pid = viewer.scene.server_pid
    try:
        run = run_config(cfg, overrides, observer=viewer.observe)
    finally:
        viewer.close()
    # A live observer runs the Python loop; it must not change that loop's numbers.
    plain = run_config(cfg, [*overrides, "simulation.engine=python"])
    assert run.metrics.sse_force == plain.metrics.sse_force
    assert not _alive(pid)


def test_stock_robot_meshes_resolve_through_package_uris():
    """UR5 of example-robot-data loads with its package:// meshes and is drawn."""
    from impedance_lab.robot import RobotModel

    robot = RobotModel.from_example_robot_data("ur5", "tool0", ("x", "y", "z", "rx", "ry", "rz"))
    with MeshcatScene(robot, None) as scene:
        names = [o.meshPath for o in scene.visual_model.geometryObjects]
        assert len(names) >= 6 and all(os.path.isfile(p) for p in names if p)
        scene.show(np.zeros(robot.nq))


def test_missing_viz_extra_says_how_to_install(monkeypatch, run_dir, capsys):
    """Without meshcat, `view` exits 2 with the pip command of the viz extra."""
    monkeypatch.setitem(sys.modules, "meshcat", None)
    assert main(["view", str(run_dir), "--html", "never.html"]) == 2
    assert "impedance_lab[viz]" in capsys.readouterr().err


def _meshcat_pids() -> set[int]:
    out = subprocess.run(
        ["pgrep", "-f", "meshcat.servers.zmqserver"], capture_output=True, text=True
    )
    return {int(p) for p in out.stdout.split()}


def _chromium() -> str | None:
    return shutil.which("chromium") or shutil.which("chromium-browser")


def _need_browser() -> str:
    browser = _chromium()
    if browser is None:
        if os.environ.get("CI"):
            pytest.fail("CI must run the browser test: .ci/run installs Debian's chromium")
        pytest.skip("headless Chromium is not installed (Debian package 'chromium')")
    return browser


def _screenshot(browser: str, page, shot, profile, budget_ms: int) -> np.ndarray:
    """RGB pixels (0–255) of ``page`` rendered headless after ``budget_ms`` of virtual time."""
    cmd = [
        browser,
        "--headless",
        "--no-sandbox",
        "--disable-gpu",
        "--use-angle=swiftshader",
        "--enable-unsafe-swiftshader",
        "--disable-background-networking",
        "--disable-component-update",
        "--disable-sync",
        "--no-first-run",
        "--disable-quic",
        f"--user-data-dir={profile}",
        "--window-size=900,700",
        f"--virtual-time-budget={budget_ms}",
        f"--screenshot={shot}",
        page.as_uri(),
    ]
    subprocess.run(cmd, capture_output=True, timeout=120, check=False)
    assert shot.is_file(), "Chromium wrote no screenshot"
    import matplotlib.image as mpimg

    return (mpimg.imread(shot)[:, :, :3] * 255).astype(int)


@pytest.fixture(scope="module")
def still_file(run_dir, tmp_path_factory):
    """The export opening paused on the instant t = 1.2 s (f_e ≈ 15 N)."""
    out = tmp_path_factory.mktemp("html") / "still.html"
    return export_html(run_dir, out, fps=30, at=1.2, autoplay=False)


@pytest.mark.browser
def test_headless_chromium_renders_arm_wall_and_force_arrow(still_file, tmp_path):
    """The exported page, opened offline in headless Chromium (WebGL on SwiftShader), renders a
    non-blank canvas showing, at t = 1.2 s, the arm's orange and blue links, the green wall and
    the magenta force arrow; the paused still is the same picture whenever it is taken."""
    browser = _need_browser()
    img = _screenshot(browser, still_file, tmp_path / "a.png", tmp_path / "pa", 1500)
    again = _screenshot(browser, still_file, tmp_path / "b.png", tmp_path / "pb", 3000)
    assert np.abs(img - again).mean() < 1.0
    assert img.std() > 20  # not blank
    assert len(np.unique(img.reshape(-1, 3), axis=0)) > 500
    r, g, b = img[..., 0], img[..., 1], img[..., 2]
    magenta = int(np.sum((r > 150) & (g < 90) & (b > 90) & (b < 220)))
    orange = int(np.sum((r > 180) & (g > 90) & (g < 190) & (b < 80)))
    blue = int(np.sum((b > 170) & (r < 90) & (g > 60) & (g < 170)))
    wall = int(np.sum((g > r + 20) & (g > b - 10) & (r < 140)))
    assert magenta > 150, magenta
    assert orange > 300, orange
    assert blue > 300, blue
    assert wall > 5000, wall


@pytest.mark.browser
def test_headless_chromium_shows_the_caption_and_the_whole_arm(still_file, tmp_path):
    """In headless Chromium the still's caption reads the run's name and t = 1.20 s with its
    four legend entries, and the arm's orange link lies wholly inside the picture (no pixel
    of it on an edge) while the wall covers less than half of it."""
    browser = _need_browser()
    cmd = [
        browser,
        "--headless",
        "--no-sandbox",
        "--disable-gpu",
        "--use-angle=swiftshader",
        "--enable-unsafe-swiftshader",
        "--no-first-run",
        f"--user-data-dir={tmp_path / 'pd'}",
        "--window-size=900,700",
        "--virtual-time-budget=1500",
        "--dump-dom",
        still_file.as_uri(),
    ]
    dom = subprocess.run(cmd, capture_output=True, text=True, timeout=300, check=False).stdout
    box = re.search(r'<div id="impedance-lab-hud">(.*?)</div></div>', dom, re.S)
    assert box, dom[-500:]
    text = re.sub(r"<[^>]+>", "|", box.group(1))
    assert "iac_2ms" in text and "t = 1.20 s" in text
    for label in ("tool path", "desired path", "wall", "contact force on the tool"):
        assert label in text
    img = _screenshot(browser, still_file, tmp_path / "c.png", tmp_path / "pc", 1500)
    r, g, b = img[..., 0], img[..., 1], img[..., 2]
    orange = (r > 180) & (g > 90) & (g < 190) & (b < 80)
    wall = (g > r + 20) & (g > b - 10) & (r < 140)
    assert orange.sum() > 3000
    assert not (orange[0].any() or orange[-1].any() or orange[:, 0].any() or orange[:, -1].any())
    assert wall.mean() < 0.5, wall.mean()


@pytest.mark.browser
def test_headless_chromium_plays_the_animation(html_file, tmp_path):
    """The autoplaying export renders and moves: screenshots at two virtual times differ."""
    browser = _need_browser()
    early = _screenshot(browser, html_file, tmp_path / "a.png", tmp_path / "pa", 300)
    late = _screenshot(browser, html_file, tmp_path / "b.png", tmp_path / "pb", 1000)
    assert early.std() > 20 and late.std() > 20
    assert np.abs(early - late).mean() > 0.05


def test_still_outside_the_run_is_refused(run_dir, tmp_path):
    """--at beyond the run's duration is a one-line user error (exit 2)."""
    assert main(["view", str(run_dir), "--html", str(tmp_path / "x.html"), "--at", "9"]) == 2


def test_html_export_never_overwrites(run_dir, tmp_path, capsys):
    """Exporting onto an existing file is refused (exit 2) and the file is left as it was."""
    out = tmp_path / "keep.html"
    out.write_text("earlier")
    assert main(["view", str(run_dir), "--html", str(out)]) == 2
    assert "already exists" in capsys.readouterr().err
    assert out.read_text() == "earlier"


@pytest.mark.parametrize("host", [None, "127.0.0.2"])
def test_view_server_listens_on_loopback_only(run_dir, host):
    """`impedance-lab view` (and its meshcat server child) listens only on the loopback address
    it was given (127.0.0.1 by default, --host otherwise), never on 0.0.0.0 or [::]; SIGTERM
    then ends the command and its server."""
    import signal
    import time

    args = [sys.executable, "-m", "impedance_lab.cli", "view", str(run_dir), "--speed", "0.01"]
    if host:
        args += ["--host", host]
    proc = subprocess.Popen(args, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        line = proc.stdout.readline()
        assert line.startswith("meshcat: http://" + (host or "127.0.0.1")), line
        servers = _children(proc.pid)
        assert servers, "no meshcat server process"
        addresses = [a for pid in [proc.pid, *servers] for a in _listening(pid)]
        assert addresses, "nothing listening"
        assert set(addresses) == {host or "127.0.0.1"}, addresses
    finally:
        proc.send_signal(signal.SIGTERM)
        proc.wait(timeout=20)
    assert proc.returncode == 128 + signal.SIGTERM
    time.sleep(0.2)
    assert not any(_alive(pid) for pid in servers)


def test_cli_run_view_exit_after_simulates_writes_and_ends(tmp_path, capsys):
    """`run CONFIG --view --exit-after 1` with no browser says what it waits for, simulates
    after the second, writes the run folder and ends its viewer (nothing hangs)."""
    before = _meshcat_pids()
    out = tmp_path / "viewed"
    args = ["run", str(CONFIGS / "paper" / "iac_4ms.yaml"), "--view", "--exit-after", "1"]
    args += ["--out", str(out), "--no-plot", "--set", "task.duration=0.2"]
    args += ["--set", "task.position.duration=3.0", "--set", "task.force.duration=3.0"]
    assert main(args) == 0
    text = capsys.readouterr().out
    assert "the run starts when a page connects" in text
    assert "no browser connected: simulating anyway" in text
    assert (out / "metrics.json").is_file()
    assert _meshcat_pids() <= before


# ------------------------------------------------------------------ continuous joints (nq ≠ nv)
def test_a_kinova_run_replays_from_its_joint_angles(tmp_path):
    """A Jaco2 run's trajectory.csv holds one angle θ per joint (6 columns for nq = 9): the
    viewer rebuilds (cos θ, sin θ) from them, and its tool path equals the logged tool
    position x, y, z to 1e-9 m; the scene draws the same visuals from θ as from q."""
    out = tmp_path / "kinova"
    run = run_config(CONFIGS / "kinova" / "baseline.yaml", ["task.duration=0.2"], out_dir=out)
    data = load_run(out)
    robot = data.robot
    assert (robot.nq, robot.nv) == (9, 6) and data.q.shape == (201, 6)
    np.testing.assert_allclose(data.q, run.result.q, rtol=0, atol=1e-9)
    np.testing.assert_allclose(data.tool_path, run.result.x[:, :3], rtol=0, atol=1e-9)
    with MeshcatScene(robot, data.wall) as scene:
        by_angles = scene.visual_transforms(data.q[-1])
        by_q = scene.visual_transforms(robot.configuration(data.q[-1]))
        assert by_angles.keys() == by_q.keys() and len(by_q) >= 6
        for node, T in by_q.items():
            np.testing.assert_array_equal(by_angles[node], T)
        scene.show(data.q[0])
