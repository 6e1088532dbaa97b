"""Stability of the sampled-data loop from its one-period map (docs/stability.md).

The loop is a sampled-data system: every period T_s the controller, the outer loop, the
adaptation and the filters update once and the plant is integrated over T_s under the held
torque. Its one-period map z_{k+1} = F(z_k, t_k) (:class:`~impedance_lab.simulation.PeriodMap`)
is linearized here at states along the run's own trajectory:

* **Jacobian** J(t_k) = ∂F/∂z by central differences, column i from F(z ± h_i e_i). The step is
  per entry and relative: h_i = ε^(1/3) · max(|z_i|, s_i), ε the float64 machine epsilon
  (ε^(1/3) ≈ 6.1e-6) and s_i the largest |z_i| over the analysed states (1 when that is below
  :data:`ZERO_SCALE` = 1e-9 in the entry's SI unit: an entry that is zero up to rounding all
  along, such as a speed at rest, whose own size would give a step of pure rounding). ε^(1/3) balances the O(h²) truncation error of the central difference against its
  O(ε/h) rounding error; scaling by the entry's own size makes the step the same *relative*
  perturbation for an angle [rad], a speed [rad/s] or an adaptive estimate (whose sizes differ
  by 10⁶ on the paper's arm), so no entry is perturbed below its rounding or far beyond its
  linear range. Each h_i is rounded so that z_i ± h_i is exact in floating point.
* **Frozen-time eigenvalues** λ_j(t) of J(t) and the spectral radius ρ(t) = max |λ_j|; the
  dominant mode's frequency f = |Im s| / 2π [Hz] and damping ratio ζ = −Re s / |s| [-] of
  s = log λ / T_s (the principal logarithm: a real negative λ is a ring at the Nyquist
  frequency 1 / (2 T_s)).
* **Neutral modes.** An adaptive estimate that the regressor does not see this period (the IAC's
  p̂ has 5 entries, the torque 2) is a pure integrator: its eigenvalue is 1 up to rounding. Such
  a mode neither grows nor decays on the time scale of any run, so eigenvalues with
  ``|λ − 1| ≤ ν T_s``, ν = :data:`NEUTRAL_RATE` = 0.01 1/s (a time constant beyond 100 s), are
  *neutral*: counted (``FrozenPoint.neutral``), left out of ρ, the dominant mode and the margin.
* **Participation** of each state group in a mode: the Pérez-Arriaga participation factors
  p_i = |w_i v_i| of the right eigenvector v and left eigenvector w (wᴴ v = 1), normalized to
  sum 1, summed per group. Unlike |v_i| alone they do not depend on the units of the states.
* **Finite-time growth rate** over a window of W consecutive periods: log ρ(Π) / (W T_s) [1/s]
  of the product Π = J(t_{k+W−1}) ··· J(t_k), accumulated by QR with its scale carried apart
  (:func:`growth_rate`: well-conditioned for any W, independent of the states' units; its
  neutral eigenvalues left out as below). For a frozen J it is log ρ / T_s; for a
  time-varying loop it is the honest measure (frozen eigenvalues inside the unit circle do not
  prove a time-varying loop stable). Below ν = :data:`NEUTRAL_RATE` is stable.
* **Contact modes.** Contact is nonsmooth: a state out of contact, or within one period of a
  contact change, is linearized in its own mode (the differences stay on one side when the
  perturbation is small) and is *marked* (``FrozenPoint.marked``); the margin is taken over all
  analysed times and says whether its worst time is marked.

Numbers here are pure functions of a :class:`PeriodMapLike` (anything with the protocol's
``names``, ``groups``, ``dt``, ``size``, ``step_from``, ``states_at`` and ``contact_at``), so
the numeric core is tested on closed forms as well as on the simulator's own map.
"""

from __future__ import annotations

import cmath
import math
from collections.abc import Callable, Sequence
from typing import Any, Protocol

import numpy as np

from .results import (
    GROUPS,
    NEUTRAL_RATE,
    RELATIVE_STEP,
    FrozenPoint,
    GrowthWindow,
    Mode,
    StabilityError,
    StabilityReport,
)

__all__ = [
    "GROUPS",
    "FrozenPoint",
    "GrowthWindow",
    "Mode",
    "PeriodMapLike",
    "PeriodVerdict",
    "StabilityError",
    "StabilityReport",
    "StablePeriod",
    "analyse",
    "check_periods",
    "check_times",
    "every",
    "growth_rate",
    "jacobian",
    "largest_stable_period",
    "mode_of",
    "participation",
    "step_sizes",
    "verdict_of",
]


class PeriodMapLike(Protocol):
    """The one-period map the analysis needs (``impedance_lab.simulation.PeriodMap``)."""

    names: tuple[str, ...]
    groups: tuple[str, ...]
    dt: float
    size: int

    def step_from(self, z: np.ndarray, t: float) -> np.ndarray: ...

    def states_at(self, times: Sequence[float]) -> Any: ...

    def contact_at(self, z: np.ndarray, t: float) -> bool: ...


# --------------------------------------------------------------------------- numeric core
#: An entry's largest size below which it counts as zero up to rounding (its SI unit): its step
#: is then scaled by 1, not by that size (a speed of 1e-17 m/s at rest would give a step of
#: 6e-23 m/s, whose differences are rounding).
ZERO_SCALE = 1e-9


def step_sizes(z: np.ndarray, scale: np.ndarray | None = None) -> np.ndarray:
    """The central-difference steps h_i = ε^(1/3) · max(|z_i|, s_i) [units of each entry].

    Args:
        z: The state the Jacobian is taken at, (n,).
        scale: s_i, each entry's typical size (default 1 for every entry), (n,).
    """
    z = np.asarray(z, float)
    s = np.ones_like(z) if scale is None else np.asarray(scale, float)
    s = np.where(s > ZERO_SCALE, s, 1.0)  # zero up to rounding: a speed at rest, say
    h = RELATIVE_STEP * np.maximum(np.abs(z), s)
    return (z + h) - z  # exactly representable: z ± h are the points evaluated


def jacobian(f: Callable[[np.ndarray], np.ndarray], z: np.ndarray, steps: np.ndarray) -> np.ndarray:
    """∂f/∂z at ``z`` by central differences: column i is (f(z + h_i e_i) − f(z − h_i e_i))
    / (2 h_i). Error O(h²) (f smooth on the segment; a contact change inside it is not).

    Args:
        f: The map, (n,) -> (m,).
        z: The point, (n,).
        steps: h_i > 0, (n,).
    """
    z = np.asarray(z, float)
    n = z.shape[0]
    cols = []
    for i in range(n):
        zp, zm = z.copy(), z.copy()
        zp[i] += steps[i]
        zm[i] -= steps[i]
        cols.append((np.asarray(f(zp), float) - np.asarray(f(zm), float)) / (2.0 * steps[i]))
    return np.stack(cols, axis=1) if cols else np.zeros((0, 0))


def participation(
    right: np.ndarray, left: np.ndarray, groups: Sequence[str]
) -> tuple[np.ndarray, dict[str, float]]:
    """Participation factors p_i = |w_i v_i| / Σ_j |w_j v_j| of one mode, and their sums
    per group (every group of :data:`GROUPS` present, in that order, then any other).

    Args:
        right: v, the mode's right eigenvector, (n,).
        left: w, its left eigenvector, (n,) (any scaling: the factors are normalized).
        groups: Each entry's group, (n,).
    """
    p = np.abs(np.asarray(left) * np.asarray(right))
    total = float(p.sum())
    p = p / total if total > 0 else np.full(len(p), 1.0 / max(len(p), 1))
    order = [g for g in GROUPS if g in groups] + sorted(set(groups) - set(GROUPS))
    shares = {g: 0.0 for g in order}
    for g, share in zip(groups, p, strict=True):
        shares[g] += float(share)
    return p, shares


def mode_of(
    eigenvalue: complex,
    dt: float,
    right: np.ndarray | None = None,
    left: np.ndarray | None = None,
    names: Sequence[str] = (),
    groups: Sequence[str] = (),
) -> Mode:
    """The :class:`Mode` of eigenvalue λ of a period map of period ``dt`` [s] (with its
    participation when the eigenvectors are given)."""
    lam = complex(eigenvalue)
    modulus = abs(lam)
    if modulus == 0.0:
        return Mode(lam, 0.0, 0.0, 1.0, -math.inf, {}, ())
    s = cmath.log(lam) / dt  # principal branch: |Im s| ≤ π / T_s
    freq = abs(s.imag) / (2.0 * math.pi)
    zeta = -s.real / abs(s) if abs(s) > 0 else float("nan")
    shares: dict[str, float] = {}
    states: tuple[str, ...] = ()
    if right is not None and left is not None and len(groups):
        p, shares = participation(right, left, groups)
        top = np.argsort(-p, kind="stable")[:5]
        states = tuple(names[i] for i in top if p[i] > 0.0)
    return Mode(lam, modulus, freq, zeta, s.real, shares, states)


def _eig(J: np.ndarray):
    from scipy.linalg import eig

    w, vl, vr = eig(J, left=True, right=True)
    order = np.argsort(-np.abs(w), kind="stable")
    return w[order], vl[:, order], vr[:, order]


def dominant_mode(
    J: np.ndarray, dt: float, names=(), groups=(), neutral_rate: float = 0.0
) -> tuple[np.ndarray, Mode, int]:
    """Every eigenvalue of J (largest modulus first), the dominant :class:`Mode` (the largest
    not neutral: ``|λ − 1| > neutral_rate · T_s``) and how many are neutral."""
    w, vl, vr = _eig(J)
    neutral = np.abs(w - 1.0) <= neutral_rate * dt
    live = np.flatnonzero(~neutral)
    if len(live) == 0:
        return w, mode_of(1.0, dt), int(neutral.sum())
    j = int(live[0])
    return w, mode_of(w[j], dt, vr[:, j], np.conj(vl[:, j]), names, groups), int(neutral.sum())


def growth_rate(jacobians: Sequence[np.ndarray], dt: float, neutral_rate: float = 0.0) -> float:
    """The finite-time growth rate of the window J_{W−1} ··· J_0 [1/s]: log ρ(Π) / (W T_s),
    ρ(Π) the largest modulus of the product's eigenvalues that are not neutral
    (|μ − 1| ≤ ``neutral_rate`` · W T_s; 0 when all are).

    The product is accumulated by QR, Π = Q_W R_W ··· R_1 (Q_j R_j = J_{j−1} Q_{j−1}, Q_0 = I),
    each R_j renormalized by its largest diagonal entry and the log of the scale carried
    apart: no overflow or underflow whatever W, and no dependence on the units of the states
    (ρ(Π) is a similarity invariant). For a frozen J it is exactly log ρ(J) / T_s; for a
    time-varying loop it is the growth of the window's own monodromy (frozen eigenvalues
    inside the unit circle do not prove a time-varying loop stable).

    (The Benettin estimate max_i Σ_j log |R_j,ii| / (W T_s) from the same QR factors is not
    used: over windows of a few periods it measures the transient growth of a non-normal
    J in the units of its states — on the paper's DAC at 0.5 ms, 1200 1/s with every frozen
    ρ at 0.996 — not whether the loop grows.)
    """
    if not jacobians:
        return float("nan")
    n = jacobians[0].shape[0]
    Q = np.eye(n)
    T = np.eye(n)  # R_W ··· R_1, renormalized
    log_scale = 0.0
    for J in jacobians:
        Q, R = np.linalg.qr(J @ Q)
        T = R @ T
        c = float(np.max(np.abs(T)))
        if not (c > 0.0 and math.isfinite(c)):
            return -math.inf if c == 0.0 else math.inf
        T /= c
        log_scale += math.log(c)
    mu = np.linalg.eigvals(Q @ T)
    with np.errstate(divide="ignore"):
        log_mod = np.log(np.abs(mu)) + log_scale
    W = len(jacobians)
    live = []
    for lm, m in zip(log_mod, mu, strict=True):
        if abs(lm) < 1.0:  # |μ| near 1: neutral if μ itself is near 1
            full = m * math.exp(log_scale)
            if abs(full - 1.0) <= neutral_rate * W * dt:
                continue
        live.append(lm)
    if not live:
        return 0.0
    return float(max(live)) / (W * dt)


# --------------------------------------------------------------------------- along a run
class _Along:
    """The states of one run at the analysed periods and their Jacobians (each taken once)."""

    def __init__(self, pmap: PeriodMapLike, samples: Any) -> None:
        self.pmap, self.samples, self.dt = pmap, samples, float(pmap.dt)
        self.ts = np.asarray(samples.times, float)
        self.Z = np.asarray(samples.z, float).reshape(len(self.ts), pmap.size)
        self.scale = np.max(np.abs(self.Z), axis=0) if len(self.Z) else np.ones(pmap.size)
        self.index = {round(t / self.dt): i for i, t in enumerate(self.ts)}
        self.cache: dict[int, np.ndarray] = {}

    def jac(self, i: int) -> np.ndarray:
        if i not in self.cache:
            z, t = self.Z[i], float(self.ts[i])
            step = self.pmap.step_from
            self.cache[i] = jacobian(lambda x: step(x, t), z, step_sizes(z, self.scale))
        return self.cache[i]

    def marked(self, i: int) -> bool:
        return bool((not self.samples.in_contact[i]) or self.samples.near_change[i])

    def point(self, i: int) -> FrozenPoint:
        J = self.jac(i)
        w, mode, neutral = dominant_mode(
            J, self.dt, tuple(self.pmap.names), tuple(self.pmap.groups), NEUTRAL_RATE
        )
        s = self.samples
        return FrozenPoint(
            float(self.ts[i]), mode.modulus, w, mode,
            bool(s.in_contact[i]), bool(s.near_change[i]), J, neutral,
        )  # fmt: skip

    def window(self, i: int, periods: int) -> GrowthWindow:
        k0 = round(float(self.ts[i]) / self.dt)
        members = [self.index[k0 + j] for j in range(periods) if (k0 + j) in self.index]
        # in coordinates scaled by each entry's size (z̃ = z / s): the same ρ(Π), better
        # conditioned when the units of the states differ by orders of magnitude
        d = np.where(self.scale > ZERO_SCALE, self.scale, 1.0)
        scaled = [self.jac(m) * d[None, :] / d[:, None] for m in members]
        rate = growth_rate(scaled, self.dt, NEUTRAL_RATE)
        marked = any(self.marked(m) for m in members)
        return GrowthWindow(float(self.ts[i]), len(members), rate, math.exp(rate * self.dt), marked)


def analyse(
    pmap: PeriodMapLike,
    times: Sequence[float],
    window: int = 0,
    engine: str | None = None,
) -> StabilityReport:
    """Linearize ``pmap`` at the run's own states at ``times`` [s] (the starts of the periods
    nearest to them): frozen eigenvalues, ρ, the dominant mode and its participation at each;
    with ``window`` W ≥ 1 also the growth rate over the W periods starting at each time.

    Cost: one run for the states, then 2n one-period steps per Jacobian (n = ``pmap.size``):
    2n per time, W times that with windows.

    Raises:
        StabilityError: No time given, ``window`` negative, or a run that stops before the
            first time (a time outside the run is refused by ``pmap.states_at``).
    """
    times = [float(t) for t in times]
    if not times:
        raise StabilityError("stability: no time to analyse (give --at t1,t2,… or --every S)")
    if window < 0:
        raise StabilityError(f"stability: the growth window must be ≥ 0 periods, got {window}")
    dt = float(pmap.dt)
    asked = sorted(set(times))
    wanted = list(asked)
    if window > 1:  # the W − 1 periods after each time too (the window's own states)
        wanted = sorted({round(t / dt) * dt + j * dt for t in asked for j in range(window)})
    run = _Along(pmap, pmap.states_at(wanted))
    if not len(run.ts):
        raise StabilityError(
            f"stability: the run stopped before the first analysed time, t = {asked[0]:g} s"
        )
    unreached = tuple(t for t in asked if round(t / dt) not in run.index)
    firsts = sorted({run.index[k] for k in (round(t / dt) for t in asked) if k in run.index})
    points = tuple(run.point(i) for i in firsts)
    windows = tuple(run.window(i, window) for i in firsts) if window >= 1 else ()
    return StabilityReport(
        dt, engine or getattr(pmap, "engine", "python"), tuple(pmap.names),
        tuple(pmap.groups), points, windows, step_sizes(np.zeros(pmap.size), run.scale),
        unreached,
    )  # fmt: skip


def check_times(times: Sequence[float], duration: float) -> list[float]:
    """``times`` [s] if every one lies in (0, duration), else one line naming the first not
    (t = 0 is refused: its period resets the outer loop and the controller; t = T has no
    period after it)."""
    out = []
    for t in times:
        if not (math.isfinite(t) and 0.0 < t < duration):
            raise StabilityError(
                f"--at: time {t:g} s is outside the run: 0 < t < {duration:g} s (T = "
                f"task.duration; t = 0 is the loop's reset)"
            )
        out.append(float(t))
    return out


def every(spacing: float, duration: float, dt: float) -> list[float]:
    """Times S, 2S, … up to the last full period before ``duration`` [s] (not t = 0: the
    loop's first period resets the outer loop and the controller, so it is no map of z)."""
    if not (math.isfinite(spacing) and spacing > 0.0):
        raise StabilityError(f"--every must be a positive number of seconds, got {spacing:g}")
    last = duration - dt
    n = math.floor(last / spacing + 1e-9)
    if n < 1:
        raise StabilityError(
            f"--every: {spacing:g} s leaves no time inside the run (T = {duration:g} s)"
        )
    return [k * spacing for k in range(1, n + 1)]


# The largest T_s lives in .periods (imported here for one import path).
from .periods import (  # noqa: E402
    PeriodVerdict,
    StablePeriod,
    check_periods,
    largest_stable_period,
    verdict_of,
)
