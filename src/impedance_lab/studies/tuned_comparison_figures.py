"""The tuned comparison's figures: every protocol-A tune's best-so-far curve
(:func:`plot_history`) and J against the largest stable T_s (:func:`plot_tradeoff`).
"""

from __future__ import annotations

import io
import math
from pathlib import Path

from .tuned_comparison_report import ORDER, stats

__all__ = ["plot_history", "plot_tradeoff"]


def plot_history(results: dict, path: Path) -> None:
    """Every protocol-A tune's best-so-far curve (seed 0 solid, 1 dashed, 2 dotted)."""
    from matplotlib.figure import Figure

    from impedance_lab.tune.search import best_history

    fig = Figure(figsize=(8, 5))
    ax = fig.add_subplot(1, 1, 1)
    styles = ["-", "--", ":"]
    for i, c in enumerate(c for c in ORDER if c in results["controllers"]):
        e = results["controllers"][c]
        for j, (_seed, data) in enumerate(e.get("A", {"seeds": {}})["seeds"].items()):
            h = [v if math.isfinite(v) else float("nan") for v in best_history(data["history"])]
            ax.plot(range(1, len(h) + 1), h, color=f"C{i}", ls=styles[j % 3],
                    label=e["controller"] if j == 0 else None)  # fmt: skip
    ax.set_yscale("log")
    ax.set_xlabel("trial")
    ax.set_ylabel("best so far, J [N]: max over scenarios of\nmax|Δf| + 1 N/mm · max|Δy|")
    ax.set_title("tuned comparison, protocol A: seed 0 solid, 1 dashed, 2 dotted", fontsize=10)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=7, ncol=2)
    fig.tight_layout()
    _save(fig, path)


def plot_tradeoff(results: dict, path: Path) -> None:
    """J against the largest stable T_s, one point per controller and protocol."""
    from matplotlib.figure import Figure

    fig = Figure(figsize=(7, 5))
    ax = fig.add_subplot(1, 1, 1)
    for i, c in enumerate(c for c in ORDER if c in results["controllers"]):
        e = results["controllers"][c]
        for pr, marker in (("A", "o"), ("B", "s")):
            if pr not in e:
                continue
            st = stats(e[pr])
            if st["best"] is None or st["stable_ts"] is None:
                continue
            ax.scatter([1000 * st["stable_ts"]], [st["best"]], color=f"C{i}", marker=marker,
                       label=f"{e['controller']} ({pr})")  # fmt: skip
    ax.set_yscale("log")
    ax.set_xlabel("largest stable T_s of the tuned gains [ms] (nominal task)")
    ax.set_ylabel("J [N] (its protocol's scenarios)")
    ax.set_title("performance against robustness: ○ protocol A, □ protocol B (+ T_s = 3 ms)",
                 fontsize=10)  # fmt: skip
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=6, ncol=2)
    fig.tight_layout()
    _save(fig, path)


def _save(fig, path: Path) -> None:
    buffer = io.BytesIO()
    fig.savefig(buffer, format="png", dpi=120)
    path.write_bytes(buffer.getvalue())
