"""The documentation runs as written: every fenced ``python``, ``bash`` and ``yaml`` block of
README.md and docs/*.md, its relative links, and the facts it states about the tool.

* **Blocks.** Each page's blocks run in order in a scratch folder of their own, outside the
  checkout, against the installed package: Python blocks with this interpreter
  (``sys.executable``), shell blocks with ``bash -e`` and this interpreter's ``bin`` folder
  first on ``PATH`` (so ``impedance-lab`` and ``python`` are the installed ones). A block whose
  first line is ``# NAME.py`` or ``# NAME.yaml`` is also written to that file there, for the
  blocks after it. YAML blocks are validated with their loader: a sweep file (it has
  ``configs:``) by ``load_sweep`` and ``expand_cells``, a tune file (``params:``) by
  ``load_tune``, a config by ``load_config`` and ``build_experiment``; a config fragment
  carries ``<!-- snippet: fragment of NAME -->`` before it and is validated inside the
  shipped config NAME.
* **Not run.** A block that cannot run here (your own cluster, a live browser, a build that
  compiles the engine again) has a visible line right before it, ``*Not run by the tests:
  REASON.*``; those are few, and each has its reason.
* **Links.** Every relative link and image of those pages names a file of the repository
  (the pages read well on a repository browser before any build), and an anchor names a
  heading of its page.
* **Facts.** Each fact the pages state about the tool is checked against the tool.
"""

from __future__ import annotations

import os
import re
import subprocess
import sys
import unicodedata
from dataclasses import dataclass
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
PAGES = [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]
LANGS = ("python", "bash", "yaml")
#: The visible marker of a block the tests do not run, on the line before it.
NOT_RUN = re.compile(r"^\*Not run by the tests: (?P<reason>.+)\.\*$")
#: A YAML config fragment and the shipped config it belongs to.
FRAGMENT = re.compile(r"^<!-- snippet: fragment of (?P<base>[\w/.-]+) -->$")
_FENCE = re.compile(r"^(?P<indent> *)(?P<fence>```+|~~~+)\s*(?P<info>[^\s`]*)")


@dataclass
class Block:
    """One fenced block of a page."""

    page: Path
    line: int  # 1-based line of its opening fence
    lang: str
    text: str
    marker: str  # the line before it (blank lines skipped), "" if none

    @property
    def where(self) -> str:
        return f"{self.page.relative_to(ROOT)}:{self.line}"

    @property
    def skip_reason(self) -> str | None:
        m = NOT_RUN.match(self.marker)
        return m["reason"] if m else None

    @property
    def file_name(self) -> str | None:
        """``NAME`` of a first line ``# NAME.py`` / ``# NAME.yaml`` (the block is that file)."""
        first = self.text.splitlines()[0] if self.text.strip() else ""
        m = re.match(r"^# ([\w.-]+\.(?:py|yaml))\b", first)
        return m[1] if m else None


def blocks(page: Path) -> list[Block]:
    """Every fenced block of ``page``, in order (nested fences are not used in these pages)."""
    lines = page.read_text(encoding="utf-8").splitlines()
    out, i = [], 0
    while i < len(lines):
        m = _FENCE.match(lines[i])
        if not m:
            i += 1
            continue
        fence, indent = m["fence"], len(m["indent"])
        j = i + 1
        while j < len(lines) and not lines[j].strip().startswith(fence):
            j += 1
        k = i - 1
        while k >= 0 and not lines[k].strip():
            k -= 1
        body = "\n".join(ln[indent:] for ln in lines[i + 1 : j]) + "\n"
        out.append(Block(page, i + 1, m["info"], body, lines[k].strip() if k >= 0 else ""))
        i = j + 1
    return out


def _pages_with_blocks() -> list[Path]:
    return [p for p in PAGES if any(b.lang in LANGS for b in blocks(p))]


def _env() -> dict[str, str]:
    """The installed package's interpreter and scripts first; no Dask scheduler of the
    caller's; figures without a display."""
    env = {k: v for k, v in os.environ.items() if k != "DASK_SCHEDULER_ADDRESS"}
    env["PATH"] = str(Path(sys.executable).parent) + os.pathsep + env.get("PATH", "")
    env["MPLBACKEND"] = "Agg"
    return env


def _run(
    argv: list[str], cwd: Path, what: str, timeout: float = 300
) -> subprocess.CompletedProcess:
    proc = subprocess.run(
        argv, cwd=cwd, env=_env(), capture_output=True, text=True, timeout=timeout, check=False
    )
    assert proc.returncode == 0, (
        f"{what} failed (exit {proc.returncode}):\n{proc.stdout[-1500:]}\n{proc.stderr[-3000:]}"
    )
    return proc


def _validate_yaml(block: Block, folder: Path, index: int) -> None:
    """Validate a YAML block with the loader its keys call for (see the module docstring)."""
    import yaml

    data = yaml.safe_load(block.text)
    assert isinstance(data, dict), f"{block.where}: not a mapping"
    path = folder / (block.file_name or f"block{index}.yaml")
    path.write_text(block.text, encoding="utf-8")
    if "configs" in data:  # a sweep file
        from impedance_lab.sweep import expand_cells, load_sweep

        spec, where = load_sweep(path)
        assert expand_cells(spec, where), f"{block.where}: a sweep of no cell"
        return
    if "params" in data:  # a tune file
        from impedance_lab.tune import load_tune

        load_tune(path)
        return
    from impedance_lab.config.build import build_experiment
    from impedance_lab.config.loading import load_config

    fragment = FRAGMENT.match(block.marker)
    if fragment:
        path.write_text(f"extends: {fragment['base']}\n{block.text}", encoding="utf-8")
    else:
        assert "extends" in data or "robot" in data, (
            f"{block.where}: a config fragment needs '<!-- snippet: fragment of NAME -->' "
            "before it, naming the shipped config it belongs to"
        )
    cfg = load_config(path)
    build_experiment(cfg, str(path))


#: (language, text) of the python/bash blocks that already ran, each in its own page's folder:
#: a block repeated word for word on another page (README's and getting started's first
#: steps) is the same program and is not run twice.
_RAN: set[tuple[str, str]] = set()


@pytest.mark.parametrize("page", _pages_with_blocks(), ids=lambda p: p.name)
def test_every_block_of_the_page_runs_or_validates_as_written(page, tmp_path):
    """Each python/bash block of the page exits 0 run in order in one scratch folder outside
    the checkout (a block that already ran word for word on another page excepted), each
    YAML block passes its loader, and each block not run states why."""
    folder = tmp_path / "scratch"
    folder.mkdir()
    assert ROOT not in folder.resolve().parents
    for i, block in enumerate(blocks(page)):
        if block.lang not in LANGS:
            continue
        if block.skip_reason is not None:
            assert len(block.skip_reason) > 10, f"{block.where}: say why it is not run"
            continue
        if block.lang == "yaml":
            _validate_yaml(block, folder, i)
            continue
        if (block.lang, block.text) in _RAN and not block.file_name:
            continue
        if block.lang == "python":
            script = folder / (block.file_name or f"block{i}.py")
            script.write_text(block.text, encoding="utf-8")
            _run([sys.executable, str(script)], folder, block.where)
        else:
            if block.file_name:
                (folder / block.file_name).write_text(block.text, encoding="utf-8")
            _run(["bash", "-e", "-o", "pipefail", "-c", block.text], folder, block.where)
        _RAN.add((block.lang, block.text))


def test_blocks_not_run_are_few_and_each_says_why():
    """At most 12 of the pages' python/bash/yaml blocks carry the not-run marker, each with a
    reason, and no marker line stands anywhere but right before a block."""
    marked = [b for p in PAGES for b in blocks(p) if b.lang in LANGS and b.skip_reason]
    assert 0 < len(marked) <= 12, [b.where for b in marked]
    markers = sum(
        1 for p in PAGES for ln in p.read_text(encoding="utf-8").splitlines()
        if NOT_RUN.match(ln.strip())
    )  # fmt: skip
    assert markers == len([b for p in PAGES for b in blocks(p) if b.skip_reason])


def test_the_sweep_example_runs_as_a_plain_script(tmp_path):
    """``python examples/sweep_results.py --out DIR`` (its steps under the main guard) runs
    its 6 cells from a folder outside the checkout and writes their table."""
    out = tmp_path / "sweep"
    proc = _run(
        [sys.executable, str(ROOT / "examples" / "sweep_results.py"), "--out", str(out)],
        tmp_path,
        "examples/sweep_results.py",
    )
    assert "6 cells, " in proc.stdout
    assert (out / "results" / "results.parquet").is_file()


# --------------------------------------------------------------------------- links
_LINK = re.compile(r"!?\[(?:[^\]\[]|\[[^\]]*\])*\]\((?P<target>[^)\s]+)(?:\s+\"[^\"]*\")?\)")
#: Pages the docs build makes: a gallery page per example, and the config reference.
_BUILT = {"auto_examples": ROOT / "examples", "_generated": None}


def slug(heading: str) -> str:
    """The anchor GitHub and MyST (``myst_heading_anchors``) give a heading: lower case,
    punctuation dropped, spaces to hyphens."""
    text = re.sub(r"`([^`]*)`", r"\1", heading.strip()).lower()
    text = "".join(c for c in text if c in " -_" or unicodedata.category(c)[0] in "LN")
    return text.replace(" ", "-")


def _anchors(page: Path) -> set[str]:
    if page.suffix != ".md":
        return set()
    text = re.sub(r"```.*?```", "", page.read_text(encoding="utf-8"), flags=re.S)
    return {slug(m[1]) for m in re.finditer(r"^#{1,6}\s+(.+?)\s*#*$", text, re.M)}


def _links(page: Path) -> list[tuple[int, str]]:
    out = []
    text = page.read_text(encoding="utf-8")
    inside = False
    for n, line in enumerate(text.splitlines(), 1):
        if _FENCE.match(line):
            inside = not inside
            continue
        if inside:
            continue
        out += [(n, m["target"]) for m in _LINK.finditer(re.sub(r"`[^`]*`", "", line))]
    return out


def _generated_anchors() -> set[str]:
    from impedance_lab.reference import config_reference_markdown

    return {
        slug(m[1]) for m in re.finditer(r"^#{1,6}\s+(.+?)\s*$", config_reference_markdown(), re.M)
    }


def test_every_relative_link_names_a_file_of_the_repository_and_a_heading_there():
    """Every relative link and image of README.md and docs/*.md names an existing file of
    the checkout (no ``_build`` output), or a page the docs build makes from one (a gallery
    page ``auto_examples/X`` from ``examples/X.py``, the generated config reference); an
    ``#anchor`` names a heading of the target page."""
    broken = []
    for page in PAGES:
        for line, target in _links(page):
            if re.match(r"^[a-z][a-z0-9+.-]*:", target) or target.startswith("//"):
                continue  # https:, mailto: ...
            path, _, anchor = target.partition("#")
            where = f"{page.relative_to(ROOT)}:{line} -> {target}"
            if "_build" in path:
                broken.append(f"{where} (a build output: link the source)")
                continue
            dest = (page.parent / path).resolve() if path else page
            rel = dest.relative_to(ROOT) if ROOT in dest.parents else None
            if rel is not None and rel.parts[:2] == ("docs", "auto_examples"):
                stem = Path(rel.parts[-1]).stem
                ok = stem == "index" or (ROOT / "examples" / f"{stem}.py").is_file()
                broken += [] if ok else [f"{where} (no examples/{stem}.py)"]
                continue
            if rel is not None and rel.parts[:2] == ("docs", "_generated"):
                ok = rel.name == "config.md" and (not anchor or anchor in _generated_anchors())
                broken += [] if ok else [f"{where} (not in the generated reference)"]
                continue
            if not dest.exists():
                broken.append(f"{where} (no such file)")
            elif anchor and dest.is_file() and anchor not in _anchors(dest):
                broken.append(f"{where} (no such heading)")
    assert broken == []


# --------------------------------------------------------------------------- facts
def _text(*names: str) -> str:
    return "\n".join((ROOT / n).read_text(encoding="utf-8") for n in names)


def _all_text() -> str:
    return "\n".join(
        p.read_text(encoding="utf-8")
        for p in [*PAGES, *sorted((ROOT / "examples").glob("*.py")), ROOT / "examples/README.rst"]
    )


def test_the_custom_controller_runs_compiled_as_the_docs_say():
    """The one-file controller of examples/custom_controller.py runs on the compiled engine
    (its Python compute hosted in the C++ loop), which is what the example and the plug-in
    page say; no page or example says it runs on the Python engine."""
    from impedance_lab.runner import run_config

    run = run_config(ROOT / "examples" / "custom_controller.yaml", overrides=["task.duration=0.2"])
    assert str(run.result.meta["engine"]).startswith("compiled"), run.result.meta["engine"]
    assert "A custom controller runs on the compiled engine" in _text(
        "examples/custom_controller.py"
    )
    assert "It already runs inside the compiled loop" in _text("docs/plugins.md")
    assert "custom controller runs on the Python engine" not in _all_text()


_NUMBERS = {"seven": 7, "eight": 8, "nine": 9, "ten": 10, "eleven": 11, "twelve": 12}


def test_the_list_sections_the_docs_name_are_the_ones_list_takes():
    """docs/plugins.md names the sections of ``impedance-lab list`` by number and by name,
    and both equal the plug-in registries that ``list`` reads."""
    from impedance_lab.plugins import LIST_REGISTRIES, REGISTRIES

    text = " ".join(_text("docs/plugins.md").split())
    m = re.search(r"for the (\w+) sections (.+?`)\.", text)
    assert m, "docs/plugins.md no longer names the list sections"
    named = re.findall(r"`([\w.]+)`", m[2])
    known = [*REGISTRIES, *LIST_REGISTRIES]
    assert sorted(named) == sorted(known)
    assert _NUMBERS[m[1]] == len(known)


def test_tune_files_live_where_the_docs_say():
    """Shipped tune files are ``impedance_lab/studies/<study>/<file>.yaml``, named
    ``<study>/<file>`` (tuned_comparison/dac), as docs/configs.md says; no page names another
    folder for them."""
    from impedance_lab.resources import data_root, shipped_tunes, tunes_dir

    assert tunes_dir().resolve() == (data_root() / "studies").resolve() or (
        tunes_dir().name == "studies" and tunes_dir().parent.name == "impedance_lab"
    )
    names = {name: path for name, path, _ in shipped_tunes()}
    assert names["tuned_comparison/dac"] == tunes_dir() / "tuned_comparison" / "dac.yaml"
    assert all(p.parent.parent == tunes_dir() for p in names.values())
    text = " ".join(_text("docs/configs.md").split())
    assert "subfolders of the package's `impedance_lab/studies/` folder" in text
    assert "impedance_lab/tunes" not in _all_text()


def test_run_folder_names_with_set_are_the_ones_the_docs_show(tmp_path, monkeypatch):
    """``run paper/dac_2ms --set controller.K1=3000`` writes ``runs/dac_2ms-set-<hash>-<time>``
    (the form README and getting-started show, and ``runs/<name>[-set-<hash>]-<time>`` of the
    run-folder rule); without ``--set`` the folder is ``runs/dac_2ms-<time>``."""
    from impedance_lab.cli import main

    monkeypatch.chdir(tmp_path)
    assert main(["run", "paper/dac_2ms", "--set", "controller.K1=3000", "--no-plot"]) == 0
    (tagged,) = [p.name for p in (tmp_path / "runs").iterdir()]
    assert re.fullmatch(r"dac_2ms-set-[0-9a-f]{6}-\d{8}-\d{6}", tagged), tagged
    for page in ("README.md", "docs/getting-started.md"):
        assert "writes `runs/dac_2ms-set-<hash>-<time>/`" in _text(page), page
    rule = "`runs/<name>[-set-<hash>]-<time>[-k]`"
    assert rule in _text("docs/getting-started.md") and rule in _text("docs/configs.md")
    from impedance_lab.outputs import default_out_dir

    plain = default_out_dir("dac_2ms", root=tmp_path / "plain")
    assert re.fullmatch(r"dac_2ms-\d{8}-\d{6}", plain.name), plain.name


def test_the_scalar_gain_example_sets_every_axis():
    """``--set controller.K1=3000``, the example every page uses, runs exactly the run of
    ``[3000, 3000]`` (every logged joint, force and adaptive state equal): one number means
    that value on each task axis."""
    import numpy as np

    from impedance_lab.runner import run_config

    scalar = run_config("paper/dac_2ms", overrides=["controller.K1=3000"]).result
    vector = run_config("paper/dac_2ms", overrides=["controller.K1=[3000, 3000]"]).result
    assert scalar.status == vector.status == "ok"
    for name in ("q", "dq", "tau", "f_e"):
        assert np.array_equal(getattr(scalar, name), getattr(vector, name)), name
    assert scalar.states.keys() == vector.states.keys()
    for name, values in scalar.states.items():
        assert np.array_equal(values, vector.states[name]), name
    for page in ("README.md", "docs/getting-started.md", "docs/configs.md"):
        assert "--set controller.K1=3000" in _text(page), page
    assert "controller.K1=[3000,3000]" not in _all_text()


_SUPERSCRIPT = str.maketrans("⁰¹²³⁴⁵⁶⁷⁸⁹⁻", "0123456789-")


def _number(cell: str) -> float:
    """``5.45×10⁻⁶`` -> 5.45e-6; ``0.0028`` -> 0.0028."""
    mantissa, _, exponent = cell.strip().partition("×10")
    return float(f"{mantissa}e{exponent.translate(_SUPERSCRIPT) or 0}")


def test_the_experiment_page_prints_table1_and_the_gains_the_code_runs():
    """docs/experiment.md's Table 1 (columns read DAC 1 ms, IAC 1 ms, DAC 2 ms, IAC 2 ms)
    equals ``impedance_lab.paper.TABLE1`` cell for cell, FLOPS included, and the gains it
    states are those of the shipped paper configs."""
    from impedance_lab.config.loading import load_config
    from impedance_lab.paper import TABLE1

    text = _text("docs/experiment.md")
    rows = {"SSE(y)": "sse_position", "SSE(ẏ)": "sse_velocity", "SSE(f_e)": "sse_force"}
    rows["# FLOPS"] = "flops"
    columns = [("dac", 0.001), ("iac", 0.001), ("dac", 0.002), ("iac", 0.002)]
    for label, key in rows.items():
        (line,) = [ln for ln in text.splitlines() if ln.startswith(f"| {label} |")]
        cells = [c for c in line.strip("|").split("|")][1:]
        assert [_number(c) for c in cells] == [TABLE1[col][key] for col in columns], label
    dac = load_config("paper/dac_1ms")
    iac = load_config("paper/iac_1ms")
    assert list(dac.controller.K1) == [3500.0] * 2 and dac.controller.Lambda == 30.0
    assert (dac.controller.alpha0, dac.controller.alpha1, dac.controller.beta) == (0.001, 0, 1)
    assert "K₁ = diag(3500, 3500) N·s/m, Λ = 30 1/s, α_i0 = 0.001, β_i = 1" in text
    assert list(iac.controller.K_D) == [1500.0] * 2
    assert list(iac.controller.gamma) == [0.02, 0.02, 0.02, 0.002, 0.002]
    assert list(iac.controller.p0) == [3.0, 1.6, 0.4, 70.0, 12.0]
    assert (iac.controller.lambda1, iac.controller.lambda2) == (30.0, 0.15)
    for stated in ("λ₁ = 30 1/s, λ₂ = 0.15 m/(N·s²) (= 1/kg), K_D = diag(1500, 1500) N·s/m",
                   "Γ = diag(0.02, 0.02, 0.02, 0.002, 0.002), p̂(0) = [3.0, 1.6, 0.4, 70.0, 12.0]",
                   "M_d = diag(2.5, 2.5) kg, K_d = diag(250, 250) N/m", "F = 50 N",
                   "Duration T = 3 s", "B_e = 5 N·s/m"):  # fmt: skip
        assert stated in text, stated
    assert (list(dac.impedance.M_d), list(dac.impedance.K_d)) == ([2.5] * 2, [250.0] * 2)
    assert (dac.task.duration, dac.task.force.magnitude, dac.environment.damping) == (3, 50, 5)


def test_the_experiment_is_cited_by_its_page_never_by_a_file_users_lack():
    """No page, config, URDF, example or source file cites a specification outside the
    repository; ``impedance-lab configs`` describes paper/_base by the experiment page, which
    the toctree and the reproduction page include."""
    from impedance_lab.resources import configs_dir, describe_file

    roots = ["README.md", "docs", "configs", "urdf", "examples", "src/impedance_lab"]
    cited = []
    for root in roots:
        path = ROOT / root
        files = [path] if path.is_file() else [p for p in path.rglob("*") if p.is_file()]
        for f in files:
            if f.suffix in {".so", ".png", ".parquet", ".db", ".pyc"} or "_build" in f.parts:
                continue
            text = f.read_text(encoding="utf-8", errors="replace")
            if "shared/spec" in text or "../shared" in text or "paper-experiment" in text:
                cited.append(str(f.relative_to(ROOT)))
    assert cited == []
    assert "docs/experiment.md" in describe_file(configs_dir() / "paper" / "_base.yaml")
    assert "\nexperiment\n" in _text("docs/index.md")
    assert "(experiment.md)" in _text("docs/reproduction.md")
