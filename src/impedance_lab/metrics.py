"""Table 1's error measures and the run's cost (docs/experiment.md, "The metrics").

Over the samples k = 0 … N at t_k = k·T_s:

    SSE(y)   = Σ ‖(I − S)(x_d − x)‖²   over translational rows (paper: Σ (y_d − y)²)   [m²]
    SSE(ẏ)   = Σ ‖(I − S)(ẋ_d − ẋ)‖²                                               [m²/s²]
    SSE(f_e) = Σ (f_d − f_e)²          normal force                                 [N²]

and, on every task axis a (for every run, on a wall as in free space), the deflection
abs(x_d − x): its largest value ``deflection_max_<a>`` and its RMS over the samples
``deflection_rms_<a>`` (in m on x, y, z and rad on rx, ry, rz; the quantity impedance benchmarks
report under a push). In
free space (no wall) the force metrics are left out of :meth:`Metrics.as_dict`, not zero.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass, field, fields

import numpy as np

from .simulation.result import Result

__all__ = [
    "DEFLECTION_METRICS",
    "FORCE_METRICS",
    "ON_REQUEST_METRICS",
    "Metrics",
    "compute_metrics",
    "contact_events",
    "deflections",
    "metric_names",
    "requested_metrics",
    "tangent_errors",
]

#: Every key ``as_dict()`` may give the deflection: max and RMS on each task axis a task can
#: have ([m] on x, y, z; [rad] on rx, ry, rz); a run has those of its own task axes.
DEFLECTION_METRICS = tuple(
    f"deflection_{stat}_{axis}"
    for axis in ("x", "y", "z", "rx", "ry", "rz")
    for stat in ("max", "rms")
)

#: The keys of :class:`Metrics` about the contact force: absent from ``as_dict()`` in free space.
FORCE_METRICS = (
    "sse_force",
    "max_abs_force_error",
    "peak_force",
    "first_contact_t",
    "contact_losses",
    "settling_time",
)


#: Metrics a run computes only when asked (a sweep's ``metrics: [stability_margin]``, a tune's
#: objective or constraint naming it): they cost more than the run. Name -> the columns it
#: adds, each with its meaning and unit.
ON_REQUEST_METRICS: dict[str, dict[str, str]] = {
    "stability_margin": {
        "stability_margin": "1 − max ρ of the loop's frozen one-period Jacobians over ten times "
        "spread over the run (impedance_lab.analysis.runs.default_times) [-]; > 0 when every "
        "frozen mode decays",
        "stability_margin_t": "the analysed time of that max ρ [s]",
        "stability_rho": "that max ρ [-] (a tune minimizes it: every objective is minimized)",
    },
}


def requested_metrics(experiment, names) -> dict[str, float]:
    """The :data:`ON_REQUEST_METRICS` ``names`` of ``experiment`` (built, run or not): its
    columns -> values. ``stability_margin``: :func:`impedance_lab.analysis.runs.margin_of`
    (one more run of the experiment for its states, then 2n one-period steps per analysed
    time, n the size of the loop's state) on the experiment's own engine."""
    out: dict[str, float] = {}
    for name in names:
        if name == "stability_margin":
            from .analysis.runs import margin_of

            margin, at = margin_of(experiment)
            out["stability_margin"], out["stability_margin_t"] = margin, at
            out["stability_rho"] = 1.0 - margin
        else:  # the specs refuse any other name before a run
            raise KeyError(name)
    return out


@dataclass(frozen=True)
class Metrics:
    """The numbers of one run (the keys of ``metrics.json``).

    Attributes:
        status: ``ok`` or ``diverged``.
        reason: Why it stopped early ("" when ok).
        controller: Controller name.
        dt: Control period [s].
        steps: Samples logged.
        t_end: Time of the last sample [s].
        sse_position: SSE of the tangent (impedance-subspace) position error [m²].
        sse_velocity: SSE of the tangent velocity error [m²/s²].
        sse_force: SSE of the normal force error [N²].
        max_abs_position_error_mm: Largest tangent position error [mm].
        max_abs_force_error: Largest |f_d − f_e| [N].
        sse_orientation: SSE of rotational task errors [rad²] (0 for position-only tasks).
        controller_us_per_step: Median wall time of one controller call [µs].
        controller_us_mean: Mean wall time of one controller call [µs].
        sim_wall_s: Wall time of the simulation loop alone [s].
        real_time_factor: Simulated time / wall time.
        peak_force: Largest true normal force [N] (the impact peak when approaching).
        first_contact_t: Time of the first sample in contact (f_e > 0) [s]; NaN if never.
        contact_losses: Times contact was lost after the first touch (bounces, gaps) [-].
        settling_time: From the first contact to the last sample with |f_d − f_e| above
            max(1 N, 5 % of max |f_d|) [s]; 0 when it never leaves that band.
        deflection: ``deflection_max_<axis>`` and ``deflection_rms_<axis>``
            of abs(x_d − x) per task axis (see :func:`deflections`).
        free_space: No wall: the force metrics above are meaningless and left out of
            :meth:`as_dict`.
    """

    status: str
    reason: str
    controller: str
    dt: float
    steps: int
    t_end: float
    sse_position: float
    sse_velocity: float
    sse_force: float
    max_abs_position_error_mm: float
    max_abs_force_error: float
    sse_orientation: float
    controller_us_per_step: float
    controller_us_mean: float
    sim_wall_s: float
    real_time_factor: float
    peak_force: float = float("nan")
    first_contact_t: float = float("nan")
    contact_losses: int = 0
    settling_time: float = float("nan")
    deflection: dict[str, float] = field(default_factory=dict)
    free_space: bool = False

    def as_dict(self) -> dict:
        """Plain dict for JSON: the deflections flattened into their own keys; in free space
        without the force metrics (:data:`FORCE_METRICS`)."""
        data = asdict(self)
        data.update(data.pop("deflection"))
        if self.free_space:
            for key in FORCE_METRICS:
                del data[key]
        return data

    def __repr__(self) -> str:
        """One line: status, controller, T_s and Table 1's numbers (``as_dict()`` has all)."""
        head = f"Metrics({self.controller}, {self.status}, dt={self.dt:g} s, steps={self.steps}"
        if self.status != "ok":
            return f"{head}, t_end={self.t_end:g} s, reason={self.reason!r})"
        if self.free_space:
            return f"{head}, free space, sse_position={self.sse_position:.4g} m²)"
        return (
            f"{head}, sse_position={self.sse_position:.4g} m², "
            f"sse_force={self.sse_force:.4g} N², "
            f"max_abs_position_error_mm={self.max_abs_position_error_mm:.4g}, "
            f"max_abs_force_error={self.max_abs_force_error:.4g} N)"
        )


def metric_names() -> list[str]:
    """The keys of ``Metrics.as_dict()`` in order, with ``deflection`` spelled out as its
    :data:`DEFLECTION_METRICS` (the columns of sweep and tune tables)."""
    names: list[str] = []
    for f in fields(Metrics):
        names.extend(DEFLECTION_METRICS if f.name == "deflection" else [f.name])
    return names


def tangent_errors(result: Result) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(I − S)(x_d − x) and (I − S)(ẋ_d − ẋ) on translational rows, each (K+1, n) [m, m/s],
    and the rotational rows of x_d − x, (K+1, n_rot) [rad]."""
    n = len(result.task_axes)
    nl = sum(1 for a in result.task_axes if a in ("x", "y", "z"))
    eo = (result.x_d - result.x)[:, nl:]
    if result.push is not None:  # S_k = d_k d_kᵀ turned with the surface: P_k = I − S_k
        e, de = (result.x_d - result.x).copy(), (result.dx_d - result.dx).copy()
        e[:, nl:] = 0.0
        de[:, nl:] = 0.0
        d = result.push
        e -= np.sum(e * d, axis=1, keepdims=True) * d
        de -= np.sum(de * d, axis=1, keepdims=True) * d
        return e, de, eo
    P = np.eye(n) - result.selection
    P[nl:, :] = 0.0
    P[:, nl:] = 0.0
    e = (result.x_d - result.x) @ P.T
    de = (result.dx_d - result.dx) @ P.T
    return e, de, eo


def deflections(result: Result) -> dict[str, float]:
    """max and RMS over the samples of abs(x_d − x) on each task axis (the task coordinates'
    difference, as the SSEs take it), in m on x, y, z and rad on rx, ry, rz:
    ``deflection_max_<axis>``,
    ``deflection_rms_<axis>``; empty when nothing was logged."""
    if result.steps == 0:
        return {}
    e = np.abs(result.x_d - result.x)  # [m | rad], (K+1, n)
    out: dict[str, float] = {}
    for i, axis in enumerate(result.task_axes):  # [m] on x, y, z; [rad] on rx, ry, rz
        out[f"deflection_max_{axis}"] = float(np.max(e[:, i]))
        out[f"deflection_rms_{axis}"] = float(np.sqrt(np.mean(e[:, i] ** 2)))
    return out


def contact_events(result: Result) -> tuple[float, float, int, float]:
    """(peak force [N], first contact time [s], contact losses, settling time [s]).

    In contact means a true normal force f_e > 0 at the sample.
    """
    f = result.f_e
    if len(f) == 0:
        return float("nan"), float("nan"), 0, float("nan")
    touching = f > 0.0
    peak = float(np.max(f))
    if not touching.any():
        return peak, float("nan"), 0, float("nan")
    first = int(np.argmax(touching))
    after = touching[first:]
    losses = int(np.count_nonzero(after[:-1] & ~after[1:]))
    band = max(1.0, 0.05 * float(np.max(np.abs(result.f_d))))
    outside = np.nonzero(np.abs(result.f_d - f)[first:] > band)[0]
    settle = float(result.t[first + outside[-1]] - result.t[first]) if len(outside) else 0.0
    return peak, float(result.t[first]), losses, settle


def compute_metrics(result: Result) -> Metrics:
    """Table 1's SSEs, the largest errors and the cost of ``result``."""
    e, de, eo = tangent_errors(result)
    ef = result.f_d - result.f_e
    ctrl_us = result.controller_seconds * 1e6
    t_end = float(result.t[-1]) if result.steps else 0.0
    pos_norm = np.sqrt(np.sum(e**2, axis=1))
    peak, first_contact, losses, settle = contact_events(result)
    return Metrics(
        status=result.status,
        reason=result.reason,
        controller=result.controller,
        dt=result.dt,
        steps=result.steps,
        t_end=t_end,
        sse_position=float(np.sum(e**2)),
        sse_velocity=float(np.sum(de**2)),
        sse_force=float(np.sum(ef**2)),
        max_abs_position_error_mm=float(np.max(pos_norm) * 1e3) if result.steps else float("nan"),
        max_abs_force_error=float(np.max(np.abs(ef))) if result.steps else float("nan"),
        sse_orientation=float(np.sum(eo**2)),
        controller_us_per_step=float(np.median(ctrl_us)) if result.steps else float("nan"),
        controller_us_mean=float(np.mean(ctrl_us)) if result.steps else float("nan"),
        sim_wall_s=result.sim_wall_s,
        real_time_factor=(t_end / result.sim_wall_s) if result.sim_wall_s > 0 else float("nan"),
        peak_force=peak,
        first_contact_t=first_contact,
        contact_losses=losses,
        settling_time=settle,
        deflection=deflections(result),
        free_space=result.free_space,
    )
