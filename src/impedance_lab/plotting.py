"""Figures (matplotlib, Agg backend): one run's errors, and the paper's Figure 4.

Figures are built with matplotlib's object API (``Figure``, saved by the Agg canvas), not
pyplot: no global figure state, safe in sweep workers, and a faster start.
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path

import numpy as np
from matplotlib.figure import Figure

from .metrics import tangent_errors
from .simulation.result import Result

__all__ = ["plot_comparison", "plot_figure4", "plot_joints", "plot_run"]


def _tangent_error_mm(result: Result) -> np.ndarray:
    """Tangent position error [mm]: signed along the single tangent axis when there is one
    (the paper's y), else its norm."""
    e = tangent_errors(result)[0]
    n = len(result.task_axes)
    nl = sum(1 for a in result.task_axes if a in ("x", "y", "z"))
    P = np.eye(n) - result.selection
    tangent = [i for i in range(nl) if abs(P[i, i]) > 0.5]
    if len(tangent) == 1 and result.push is None:
        return e[:, tangent[0]] * 1e3
    return np.linalg.norm(e, axis=1) * 1e3


def _label(result: Result) -> str:
    return f"{result.meta.get('name') or result.controller} (T_s = {result.dt * 1e3:g} ms)"


def plot_run(result: Result, path: str | Path) -> Figure:
    """Tangent position error [mm], contact force vs desired [N] and force error [N] vs t [s]
    (in free space, instead of the forces: the disturbance forces applied [N] and x_d − x on
    each translational axis [mm]).

    Returns:
        The figure, already saved to ``path``.
    """
    fig = Figure(figsize=(7, 8))
    axes = fig.subplots(3, 1, sharex=True)
    t = result.t
    axes[0].plot(t, _tangent_error_mm(result), color="C0")
    axes[0].set_ylabel("tangent error x_d − x [mm]")
    if result.free_space:  # no contact: the pushes applied and the deflection per axis
        axes[0].set_ylabel("position error |x_d − x| [mm]")  # S = 0: the norm over x, y, z
        _plot_free_space(result, axes[1], axes[2])
        axes[2].set_xlabel("t [s]")
        return _finish_run_figure(fig, axes, result, path)
    axes[1].plot(t, result.f_d, "k--", label="f_d")
    axes[1].plot(t, result.f_e, color="C1", label="f_e (true)")
    if result.push is not None:  # along each sample's push direction d_k (a curved surface)
        measured = np.sum(result.f_measured * result.push, axis=1)
    else:
        measured = result.f_measured @ result.push_direction  # [N], along the push direction
    if not np.allclose(measured, result.f_e, rtol=1e-9, atol=1e-9):
        axes[1].plot(t, measured, color="C2", lw=0.8, alpha=0.8, label="f_e measured")
    axes[1].set_ylabel("normal force [N]")
    axes[1].legend(loc="best")
    axes[2].plot(t, result.f_d - result.f_e, color="C3")
    axes[2].set_ylabel("force error f_d − f_e [N]")
    axes[2].set_xlabel("t [s]")
    return _finish_run_figure(fig, axes, result, path)


def _plot_free_space(result: Result, forces, deflection) -> None:
    """Free space: the disturbance forces applied [N] (or a note) and x_d − x on each
    translational task axis [mm]."""
    t = result.t
    pushed = {  # the forces [N] (columns ..._fx, _fy, _fz), not the torques
        k: v for k, v in result.disturbances.items() if k.rsplit("_", 1)[-1] in ("fx", "fy", "fz")
    }
    for name, values in pushed.items():
        if values.any():
            forces.plot(t, values, lw=1.0, label=name)
    if forces.lines:
        forces.legend(loc="best", fontsize=7)
    else:
        forces.text(
            0.5, 0.5, "free space: no contact, no push", ha="center", transform=forces.transAxes
        )
    forces.set_ylabel("disturbance force [N]")
    for i, axis in enumerate(result.task_axes):
        if axis in ("x", "y", "z"):
            deflection.plot(t, (result.x_d[:, i] - result.x[:, i]) * 1e3, lw=1.0, label=axis)
    deflection.legend(loc="best", fontsize=8)
    deflection.set_ylabel("x_d − x per axis [mm]")


def _title_lines(text: str, width: int = 100, most: int = 4) -> list[str]:
    """``text`` wrapped to lines of at most ``width`` characters (about the width of a 7 in
    figure at 9 pt), at most ``most`` of them (the last one ends in … when cut)."""
    import textwrap

    lines = [ln for part in text.split("\n") for ln in textwrap.wrap(part, width) or [""]]
    if len(lines) > most:
        lines = [
            *lines[: most - 1],
            textwrap.shorten(" ".join(lines[most - 1 :]), width, placeholder=" …"),
        ]
    return lines


def _compact_ticks(ax) -> None:
    """y tick labels of a few characters, whatever the values (a diverged run's reach 10⁵ and
    more): scientific notation outside 10⁻³ … 10⁴, its power of ten above the axis."""
    ax.ticklabel_format(axis="y", style="sci", scilimits=(-3, 4), useMathText=True)


def _finish_run_figure(fig: Figure, axes, result: Result, path: str | Path) -> Figure:
    status = "" if result.ok else f" — {result.status}: {result.reason}"
    notes = [*result.meta.get("faults", []), *result.meta.get("disturbances", [])]
    if notes:
        status += "\n" + "; ".join(notes)[:200]
    title = _title_lines(_label(result) + status)
    fig.suptitle("\n".join(title), fontsize=9)
    for ax in axes:
        ax.grid(True, alpha=0.3)
        _compact_ticks(ax)
    # Fixed margins, not tight_layout(): a third of the figure's cost. They leave room for
    # tick labels of up to six characters (_compact_ticks), the y-labels, and each title line.
    top = 0.965 - 0.02 * len(title)
    fig.subplots_adjust(left=0.14, right=0.97, bottom=0.06, top=top, hspace=0.1)
    fig.savefig(path, dpi=110)
    return fig


def plot_figure4(dac: Result, iac: Result, path: str | Path) -> Figure:
    """The paper's Figure 4: a) DAC and b) IAC position and contact-force errors vs time.

    Returns:
        The figure, already saved to ``path``.
    """
    fig = Figure(figsize=(10, 6))
    axes = fig.subplots(2, 2, sharex=True)
    for col, (res, tag) in enumerate(((dac, "a) DAC"), (iac, "b) IAC"))):
        axes[0, col].plot(res.t, _tangent_error_mm(res), color="C0")
        axes[0, col].set_title(f"{tag}, T_s = {res.dt * 1e3:g} ms", fontsize=10)
        axes[0, col].set_ylabel("y_d − y [mm]")
        axes[1, col].plot(res.t, res.f_d - res.f_e, color="C3")
        axes[1, col].set_ylabel("f_d − f_e [N]")
        axes[1, col].set_xlabel("t [s]")
        for ax in axes[:, col]:
            ax.grid(True, alpha=0.3)
            _compact_ticks(ax)
    fig.suptitle("Position and contact force errors (cf. paper Figure 4)", fontsize=11)
    fig.subplots_adjust(left=0.09, right=0.98, bottom=0.09, top=0.89, hspace=0.15, wspace=0.25)
    fig.savefig(path, dpi=110)
    return fig


def plot_comparison(results: Mapping[str, Result], path: str | Path) -> Figure:
    """Several runs on one figure: tangent error [mm] and force error [N] against t [s].

    Returns:
        The figure, already saved to ``path``.
    """
    fig = Figure(figsize=(8, 6))
    axes = fig.subplots(2, 1, sharex=True)
    for label, res in results.items():
        axes[0].plot(res.t, _tangent_error_mm(res), label=label)
        axes[1].plot(res.t, res.f_d - res.f_e, label=label)
    axes[0].set_ylabel("tangent error [mm]")
    axes[1].set_ylabel("f_d − f_e [N]")
    axes[1].set_xlabel("t [s]")
    axes[0].legend(loc="best", fontsize=8)
    for ax in axes:
        ax.grid(True, alpha=0.3)
        _compact_ticks(ax)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    return fig


def plot_joints(result: Result, path: str | Path | None = None) -> Figure:
    """Joint positions [rad], velocities [rad/s] and torques [N·m] against t [s], one line per
    joint (the commanded torque τ, and the applied one dashed where actuator faults alter it).

    Args:
        result: A run's log.
        path: Where to save the PNG; None saves nothing.

    Returns:
        The figure.
    """
    fig = Figure(figsize=(8, 7))
    axes = fig.subplots(3, 1, sharex=True)
    t = result.t
    for j in range(result.q.shape[1]):
        colour = f"C{j % 10}"
        axes[0].plot(t, result.q[:, j], color=colour, label=f"q{j + 1}")
        axes[1].plot(t, result.dq[:, j], color=colour, label=f"dq{j + 1}")
        axes[2].plot(t, result.tau[:, j], color=colour, label=f"τ{j + 1}")
        if result.tau_applied is not None:
            axes[2].plot(t, result.tau_applied[:, j], color=colour, ls="--", lw=0.8)
    axes[0].set_ylabel("q [rad]")
    axes[1].set_ylabel("q̇ [rad/s]")
    axes[2].set_ylabel("τ [N·m]")
    axes[2].set_xlabel("t [s]")
    for ax in axes:
        ax.grid(True, alpha=0.3)
        ax.legend(loc="best", fontsize=7, ncol=min(result.q.shape[1], 4))
        _compact_ticks(ax)
    fig.suptitle(_label(result) + ("" if result.ok else f" — {result.status}"), fontsize=9)
    fig.subplots_adjust(left=0.12, right=0.97, bottom=0.07, top=0.94, hspace=0.12)
    if path is not None:
        fig.savefig(path, dpi=110)
    return fig
