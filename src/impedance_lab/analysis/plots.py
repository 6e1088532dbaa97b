"""The stability command's figures: ρ over time (rho.png) and the worst time's spectrum
(spectrum.png). Matplotlib is imported here only (never on the core import path)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from .stability import StabilityReport

__all__ = ["plot_rho", "plot_spectrum"]


def _figure():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _spans(times: np.ndarray, flags: np.ndarray) -> list[tuple[float, float]]:
    """Intervals [t_a, t_b] of consecutive analysed times where ``flags`` holds."""
    spans, start = [], None
    for t, f in zip(times, flags, strict=True):
        if f and start is None:
            start = t
        if not f and start is not None:
            spans.append((start, t))
            start = None
    if start is not None:
        spans.append((start, times[-1]))
    return spans


def plot_rho(report: StabilityReport, path: Path) -> None:
    """ρ(t) at every analysed time, the unit line, and the times out of contact (or near a
    contact change) shaded; the growth windows' factor per period when there are windows."""
    plt = _figure()
    t = np.array([p.time for p in report.points])
    rho = np.array([p.rho for p in report.points])
    marked = np.array([p.marked for p in report.points])
    fig, ax = plt.subplots(figsize=(7, 3.5))
    dt = report.dt
    for a, b in _spans(t, marked):
        ax.axvspan(a - dt / 2, b + dt / 2, color="tab:orange", alpha=0.25, lw=0)
    if marked.any():
        ax.plot([], [], color="tab:orange", alpha=0.4, lw=6, label="out of contact / near a change")
    ax.plot(t, rho, "o-", ms=3, label="ρ(t) = max |λ|")
    if report.windows:
        ax.plot(
            [w.start for w in report.windows],
            [w.factor_per_period for w in report.windows],
            "s--", ms=3, label=f"growth over {report.windows[0].periods} periods (per period)",
        )  # fmt: skip
    ax.axhline(1.0, color="k", lw=0.8)
    ax.set_xlabel("t [s]")
    ax.set_ylabel("spectral radius [-]")
    ax.set_title(f"frozen-time spectral radius, T_s = {dt * 1e3:g} ms")
    ax.legend(loc="best", fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def plot_spectrum(report: StabilityReport, path: Path) -> None:
    """Every eigenvalue at the worst time, the unit circle, the dominant one marked."""
    plt = _figure()
    worst = report.worst
    w = np.asarray(worst.eigenvalues)
    fig, ax = plt.subplots(figsize=(4.8, 4.8))
    th = np.linspace(0.0, 2.0 * np.pi, 361)
    ax.plot(np.cos(th), np.sin(th), "k-", lw=0.8)
    ax.plot(w.real, w.imag, "x", color="tab:blue", label="λ")
    lam = worst.dominant.eigenvalue
    ax.plot([lam.real], [lam.imag], "o", mfc="none", color="tab:red", ms=10,
            label=f"|λ| = {worst.dominant.modulus:.4f}, {worst.dominant.frequency_hz:.1f} Hz")  # fmt: skip
    ax.set_aspect("equal")
    ax.set_xlabel("Re λ")
    ax.set_ylabel("Im λ")
    ax.set_title(f"eigenvalues at t = {worst.time:.3f} s" + (" (marked)" if worst.marked else ""))
    ax.legend(loc="lower left", fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
