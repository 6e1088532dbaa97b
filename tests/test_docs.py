"""The documentation: the generated config reference, the Sphinx build, and its pages in a
real browser (headless Chromium: no broken image, no console error)."""

from __future__ import annotations

import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from impedance_lab.reference import config_keys, config_reference_markdown, plugin_sections

ROOT = Path(__file__).resolve().parents[1]
DOCS = ROOT / "docs"


def _all_schema_keys() -> set[str]:
    """Every dotted key of the static schema, walked independently of the generator."""
    from pydantic import BaseModel

    from impedance_lab.config.schema import ExperimentConfig

    keys: set[str] = set()

    def walk(model: type[BaseModel], prefix: str) -> None:
        for name, field in model.model_fields.items():
            keys.add(prefix + name)
            for sub in _models(field.annotation):
                walk(sub, f"{prefix}{name}.")

    def _models(annotation) -> list:
        import typing

        if isinstance(annotation, type) and issubclass(annotation, BaseModel):
            return [annotation]
        return [m for a in typing.get_args(annotation) for m in _models(a)]

    walk(ExperimentConfig, "")
    return keys


def test_reference_lists_every_schema_key_once_with_its_default():
    """Every key of the schema appears exactly once in the reference, and a key with a
    default shows that default (simulation.max_steps: 10000000)."""
    documented = [k.key for k in config_keys()]
    assert len(documented) == len(set(documented))
    plugin_sections_keys = {s.removesuffix("[]") for s, _ in plugin_sections()}
    expected = {
        k
        for k in _all_schema_keys()
        if not any(k.startswith(p + ".") for p in plugin_sections_keys)
    }
    assert set(documented) == expected
    by_key = {k.key: k for k in config_keys()}
    assert by_key["simulation.max_steps"].default == "10000000"
    assert by_key["simulation.dt"].default == "required"
    assert by_key["simulation.dt"].unit == "s" and "> 0" in by_key["simulation.dt"].type


def test_reference_lists_every_registered_kind_with_all_its_keys():
    """Each plug-in section names every registered kind, and each kind's table holds each
    of its config keys (so a new plug-in or key shows up without editing the docs); a kind
    named by a file or import path that this process loaded is not a registered one."""
    from impedance_lab.reference import registered_kinds

    text = config_reference_markdown()
    for dotted, registry in plugin_sections():
        section = dotted.removesuffix("[]")
        for kind in (item["kind"] for item in registered_kinds(registry)):
            heading = f"#### `{section}` kind `{kind}`"
            assert heading in text, heading
            block = text.split(heading, 1)[1].split("\n#### ", 1)[0]
            for key in registry.get(kind).Config.model_fields:
                assert f"\n`{key}`\n: type " in block, (section, kind, key)


def test_reference_units_come_from_the_descriptions():
    """A unit is the trailing [...] of a field's description, removed from the meaning."""
    by_key = {k.key: k for k in config_keys()}
    assert by_key["environment.damping"].unit == "N·s/m"
    assert "[" not in by_key["environment.damping"].description


def test_reference_lists_only_registered_kinds_whatever_the_process_loaded():
    """A kind named by a file path that this process loaded (the gallery runs
    examples/custom_controller.py while the docs build) appears nowhere in the reference: not
    as a kind, not in a section's list of kinds, and no absolute path of this machine."""
    from impedance_lab.plugins import REGISTRIES

    registry = REGISTRIES["controller"]
    path = f"{ROOT / 'examples' / 'custom_controller.py'}:TaskPD"
    registry.get(path)  # loaded, as a config naming ./custom_controller.py:TaskPD would
    try:
        assert path in registry.kinds()
        text = config_reference_markdown()
        from impedance_lab.reference import plugin_kinds_markdown

        for part in (text, plugin_kinds_markdown("controller", level=3)):
            assert str(ROOT) not in part and "TaskPD" not in part
        for kind in registry.builtin_kinds():
            assert f"#### `controller` kind `{kind}`" in text
    finally:
        registry.reload()


# --------------------------------------------------------------------------- the build
def _sphinx_available() -> bool:
    try:
        import furo  # noqa: F401
        import myst_parser  # noqa: F401
        import sphinx  # noqa: F401
        import sphinx_gallery  # noqa: F401
    except ImportError:
        return False
    return True


@pytest.fixture(scope="module")
def built_docs(tmp_path_factory) -> Path:
    """A built HTML tree: $IMPEDANCE_LAB_DOCS_HTML if set (CI builds the docs once, whole),
    else a build of its own, warnings as errors, running one small example of the gallery."""
    given = os.environ.get("IMPEDANCE_LAB_DOCS_HTML")
    if given:
        html = Path(given)
        assert (html / "index.html").is_file(), f"{html} holds no built docs"
        return html
    if not _sphinx_available():
        # README's test command installs viz and test only; .ci/run then installs the docs
        # extra, builds the docs and reruns this file on that tree.
        pytest.skip("the docs extra is not installed (pip install '.[docs]')")
    work = tmp_path_factory.mktemp("docs")
    src = work / "docs"
    shutil.copytree(
        DOCS, src, ignore=shutil.ignore_patterns("_build", "auto_examples", "_generated")
    )
    # sphinx-gallery reads ../examples relative to the copied source folder.
    shutil.copytree(ROOT / "examples", work / "examples")
    (work / "src").symlink_to(ROOT / "src")  # the README figures the pages show
    html = work / "html"
    # custom_controller loads a controller by file path into the building process: the
    # reference must still list only registered kinds.
    env = {
        **os.environ,
        "IMPEDANCE_LAB_DOCS_EXAMPLES": r"(run_paper_config|custom_controller)\.py$",
    }
    proc = subprocess.run(
        [sys.executable, "-m", "sphinx", "-W", "--keep-going", "-q", str(src), str(html)],
        capture_output=True,
        text=True,
        timeout=900,
        env=env,
        cwd=work,
    )
    assert proc.returncode == 0, proc.stderr[-3000:]
    return html


def test_build_writes_every_page_and_the_generated_reference(built_docs):
    """The build (warnings are errors) writes each page of the index, the generated config
    reference with a row for simulation.dt, and a gallery page per example."""
    for page in (
        "getting-started",
        "reproduction",
        "configs",
        "robots",
        "contact",
        "controllers",
        "plugins",
        "engines",
        "studies",
        "tuning",
        "viewer",
        "performance",
        "architecture",
        "api",
        "changelog",
    ):
        assert (built_docs / f"{page}.html").is_file(), page
    reference = (built_docs / "_generated" / "config.html").read_text(encoding="utf-8")
    assert "simulation.dt" in reference and "seraji_colbert" in reference
    for script in (ROOT / "examples").glob("*.py"):
        assert (built_docs / "auto_examples" / f"{script.stem}.html").is_file(), script.name


def _machine_paths(built: Path) -> list[str]:
    """Absolute paths of the machine that built the docs: the build's source tree, this
    checkout, the interpreter's prefix and the gallery's temporary output folders."""
    import tempfile

    roots = {str(ROOT), sys.prefix, str(Path(sys.prefix).resolve())}
    source = built.parent / "docs"
    if source.is_dir():  # this file's own build: the copied tree beside the html folder
        roots.add(str(built.parent))
    return sorted(roots) + [str(Path(tempfile.gettempdir()) / "impedance-lab-docs-")]


def test_built_pages_name_no_path_of_the_building_machine(built_docs):
    """No built page (the config reference, the controllers page, the gallery's captured
    output) contains an absolute path of the machine that built it, and the reference and the
    controllers page list no kind named by a file (the gallery's custom controller)."""
    hits = []
    needles = _machine_paths(built_docs)
    for page in built_docs.rglob("*.html"):
        text = page.read_text(encoding="utf-8", errors="replace")
        hits += [f"{page.relative_to(built_docs)}: {n}" for n in needles if n in text]
    assert hits == []
    for name in ("_generated/config.html", "controllers.html"):
        text = (built_docs / name).read_text(encoding="utf-8")
        assert "custom_controller.py" not in text and "TaskPD" not in text, name


def _chromium() -> str | None:
    return shutil.which("chromium") or shutil.which("chromium-browser")


# Injected at the top of a copy of the page: records console errors, uncaught errors and
# failed resource loads (capture phase), then, after load, every image that did not decode.
_PROBE = """<script>
window.__problems = [];
const __err = console.error.bind(console);
console.error = (...a) => { window.__problems.push('console.error: ' + a.join(' ')); __err(...a); };
window.addEventListener('error', (e) => {
  const t = e.target;
  window.__problems.push(t && t !== window ? 'failed to load ' + (t.src || t.href) : 'error: ' + e.message);
}, true);
window.addEventListener('unhandledrejection', (e) => window.__problems.push('rejection: ' + e.reason));
window.addEventListener('load', () => {
  const imgs = Array.from(document.images);
  for (const i of imgs) if (!(i.complete && i.naturalWidth > 0)) window.__problems.push('broken image ' + i.src);
  const out = document.createElement('pre');
  out.id = '__probe';
  out.textContent = 'IMAGES=' + imgs.length + '\\n' + window.__problems.join('\\n');
  document.body.appendChild(out);
});
</script>"""


def _probe(browser: str, page: Path, profile: Path) -> tuple[int, list[str]]:
    """(number of images, problems) of ``page`` rendered in headless Chromium."""
    html = page.read_text(encoding="utf-8")
    probe_page = page.with_name(f".probe-{page.name}")
    probe_page.write_text(html.replace("<head>", "<head>" + _PROBE, 1), encoding="utf-8")
    try:
        proc = subprocess.run(
            [
                browser,
                "--headless",
                "--no-sandbox",
                "--disable-gpu",
                "--disable-background-networking",
                "--disable-component-update",
                "--disable-sync",
                "--no-first-run",
                f"--user-data-dir={profile}",
                "--virtual-time-budget=5000",
                "--dump-dom",
                probe_page.as_uri(),
            ],
            capture_output=True,
            text=True,
            timeout=120,
            check=False,
        )
    finally:
        probe_page.unlink()
    match = re.search(r'<pre id="__probe">IMAGES=(\d+)\n?(.*?)</pre>', proc.stdout, re.S)
    assert match, f"the probe did not run in {page.name}: {proc.stderr[-500:]}"
    problems = [p for p in match.group(2).split("\n") if p.strip()]
    return int(match.group(1)), problems


@pytest.mark.browser
def test_index_and_a_gallery_page_load_every_figure_without_console_errors(built_docs, tmp_path):
    """In headless Chromium the index and the run_paper_config gallery page (its figure
    rendered at build time) load with no broken image, failed resource or console error."""
    browser = _chromium()
    if browser is None:
        if os.environ.get("CI"):
            pytest.fail("CI must run the browser test: .ci/run installs Debian's chromium")
        pytest.skip("headless Chromium is not installed (Debian package 'chromium')")
    _, problems = _probe(browser, built_docs / "index.html", tmp_path / "p1")
    assert problems == []
    gallery = built_docs / "auto_examples" / "run_paper_config.html"
    n_gallery, problems = _probe(browser, gallery, tmp_path / "p2")
    assert problems == []
    assert n_gallery >= 1  # the example's figure is on its page, and it decoded


def test_every_internal_link_and_image_of_the_built_pages_resolves(built_docs):
    """Offline link check: every relative href/src of every built page names a file of the
    tree (anchors and external addresses aside), so no page links into nothing."""
    broken = []
    for page in built_docs.rglob("*.html"):
        text = page.read_text(encoding="utf-8", errors="replace")
        for target in re.findall(r'(?:href|src)="([^"#?]+)', text):
            if re.match(r"^[a-z][a-z0-9+.-]*:", target) or target.startswith("//"):
                continue  # http:, https:, mailto:, data: ... are not files of the tree
            if not (page.parent / target).exists():
                broken.append(f"{page.relative_to(built_docs)} -> {target}")
    assert broken == []


# Injected at the top of a copy of the reference page: after load, every key block (dt, dd)
# and every literal inside one is measured against its column and the window.
_MEASURE = """<script>
window.addEventListener('load', () => {
  const bad = [];
  const blocks = Array.from(document.querySelectorAll('.config-keys dt, .config-keys dd'));
  const width = document.documentElement.clientWidth;
  let tallest = 0;
  for (const b of blocks) {
    const r = b.getBoundingClientRect();
    tallest = Math.max(tallest, r.height);
    const column = b.parentElement.getBoundingClientRect();
    const name = b.tagName + ' ' + b.textContent.trim().slice(0, 60);
    if (b.scrollWidth > b.clientWidth + 1) bad.push('overflows: ' + name);
    if (r.right > column.right + 1 || r.right > width) bad.push('past the column: ' + name);
    for (const c of b.querySelectorAll('code')) {
      const cr = c.getBoundingClientRect();
      if (cr.right > r.right + 1 || cr.left < r.left - 1) bad.push('literal sticks out: ' + name);
    }
  }
  if (document.documentElement.scrollWidth > width + 1) bad.push('the page scrolls sideways');
  const out = document.createElement('pre');
  out.id = '__measure';
  out.textContent = 'BLOCKS=' + blocks.length + ' TALLEST=' + Math.round(tallest) + '\\n' + bad.join('\\n');
  document.body.appendChild(out);
});
</script>"""


def _measure(browser: str, page: Path, profile: Path, width: int) -> tuple[int, int, list[str]]:
    """(key blocks, tallest block [px], problems) of ``page`` laid out ``width`` px wide."""
    html = page.read_text(encoding="utf-8")
    probe_page = page.with_name(f".measure-{page.name}")
    probe_page.write_text(html.replace("<head>", "<head>" + _MEASURE, 1), encoding="utf-8")
    try:
        proc = subprocess.run(
            [
                browser,
                "--headless",
                "--no-sandbox",
                "--disable-gpu",
                "--disable-background-networking",
                "--disable-component-update",
                "--disable-sync",
                "--no-first-run",
                f"--user-data-dir={profile}",
                f"--window-size={width},900",
                "--virtual-time-budget=5000",
                "--dump-dom",
                probe_page.as_uri(),
            ],
            capture_output=True,
            text=True,
            timeout=120,
            check=False,
        )
    finally:
        probe_page.unlink()
    match = re.search(
        r'<pre id="__measure">BLOCKS=(\d+) TALLEST=(\d+)\n?(.*?)</pre>', proc.stdout, re.S
    )
    assert match, f"the measurement did not run in {page.name}: {proc.stderr[-500:]}"
    problems = [p for p in match.group(3).split("\n") if p.strip()]
    return int(match.group(1)), int(match.group(2)), problems


@pytest.mark.browser
@pytest.mark.parametrize("page", ["_generated/config.html", "controllers.html"])
def test_every_key_block_of_the_reference_fits_at_1280_px(built_docs, tmp_path, page):
    """At 1280 px in headless Chromium each key of the reference is a block (key, then type,
    default and unit, then meaning) that stays inside its column: no block or literal
    overflows, the page never scrolls sideways, and no block is taller than 160 px."""
    browser = _chromium()
    if browser is None:
        if os.environ.get("CI"):
            pytest.fail("CI must run the browser test: .ci/run installs Debian's chromium")
        pytest.skip("headless Chromium is not installed (Debian package 'chromium')")
    n, tallest, problems = _measure(browser, built_docs / page, tmp_path / "m", 1280)
    assert problems == []
    assert n >= (2 * len(config_keys()) if page.startswith("_generated") else 20)
    assert tallest <= 160, tallest


@pytest.mark.browser
def test_the_replay_example_shows_a_picture_of_its_export(built_docs, tmp_path):
    """Where the build ran the 3-D replay example with Chromium installed, its gallery page
    shows the headless-Chromium picture of the exported page, and it decodes in the browser
    (a build that did not run the example shows no output, and is not checked)."""
    browser = _chromium()
    if browser is None:
        pytest.skip("headless Chromium is not installed (Debian package 'chromium')")
    page = built_docs / "auto_examples" / "replay_in_meshcat.html"
    if "sphx-glr-script-out" not in page.read_text(encoding="utf-8"):
        pytest.skip("this build did not run examples/replay_in_meshcat.py")
    assert (built_docs / "_images" / "sphx_glr_replay_in_meshcat_001.png").is_file()
    n_images, problems = _probe(browser, page, tmp_path / "p")
    assert problems == [] and n_images >= 1
