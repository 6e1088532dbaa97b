"""Stability of the sampled-data loop from its one-period map (docs/stability.md).

The loop is a sampled-data system: every period T_s the controller, the outer loop, the
adaptation and the filters update once and the plant is integrated over T_s under the held
torque. Its one-period map z_{k+1} = F(z_k, t_k) (:class:`~impedance_lab.simulation.PeriodMap`)
is linearized here at states along the run's own trajectory:

* **Jacobian** J(t_k) = ∂F/∂z by central differences, column i from F(z ± h_i e_i). The step is
  per entry and relative: h_i = ε^(1/3) · max(|z_i|, s_i), ε the float64 machine epsilon
  (ε^(1/3) ≈ 6.1e-6) and s_i the largest |z_i| over the analysed states (1 when the entry is 0
  all along). ε^(1/3) balances the O(h²) truncation error of the central difference against its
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
  |λ − 1| ≤ ν T_s, ν = :data:`NEUTRAL_RATE` = 0.01 1/s (a time constant beyond 100 s), are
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
from dataclasses import dataclass, field
from typing import Any, Protocol

import numpy as np

from ..exceptions import ImpedanceLabError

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
    "growth_rate",
    "jacobian",
    "largest_stable_period",
    "mode_of",
    "participation",
    "step_sizes",
]

#: The state groups of the period map (``PeriodMap.groups`` takes each entry's from these).
GROUPS = ("plant", "outer_loop", "adaptation", "integrals", "filters", "delays")

#: ν [1/s]: an eigenvalue with |λ − 1| ≤ ν T_s is neutral (see the module's docstring).
NEUTRAL_RATE = 0.01

#: ε^(1/3): the relative step of the central differences (see the module's docstring).
RELATIVE_STEP = float(np.finfo(float).eps) ** (1.0 / 3.0)


class StabilityError(ImpedanceLabError):
    """A stability analysis that cannot be done as asked (a time outside the run, a bad list
    of periods, a config without the state the analysis needs): one line, exit 2."""


class PeriodMapLike(Protocol):
    """The one-period map the analysis needs (``impedance_lab.simulation.PeriodMap``)."""

    names: tuple[str, ...]
    groups: tuple[str, ...]
    dt: float
    size: int

    def step_from(self, z: np.ndarray, t: float) -> np.ndarray: ...

    def states_at(self, times: Sequence[float]) -> Any: ...

    def contact_at(self, z: np.ndarray, t: float) -> bool: ...


@dataclass(frozen=True)
class Mode:
    """One eigenvalue of a frozen-time Jacobian and what it means.

    Attributes:
        eigenvalue: λ, a complex number [-] (per period).
        modulus: |λ| [-]; above 1 the mode grows.
        frequency_hz: |Im log λ| / (2π T_s) [Hz]; 1 / (2 T_s) for a real negative λ.
        damping_ratio: ζ = −Re s / |s| of s = log λ / T_s [-]; negative when it grows, NaN for
            λ = 1 exactly.
        growth_per_second: Re s = log |λ| / T_s [1/s].
        participation: State group -> its share of the mode (participation factors, sum 1) [-].
        states: The entries with the largest participation, at most five, largest first.
    """

    eigenvalue: complex
    modulus: float
    frequency_hz: float
    damping_ratio: float
    growth_per_second: float
    participation: dict[str, float]
    states: tuple[str, ...]

    def as_dict(self) -> dict:
        """Plain JSON (the eigenvalue as [re, im]; NaN as None)."""
        return {
            "eigenvalue": [self.eigenvalue.real, self.eigenvalue.imag],
            "modulus": self.modulus,
            "frequency_hz": self.frequency_hz,
            "damping_ratio": _finite(self.damping_ratio),
            "growth_per_second": _finite(self.growth_per_second),
            "participation": dict(self.participation),
            "states": list(self.states),
        }


@dataclass(frozen=True)
class FrozenPoint:
    """The frozen-time linearization at one analysed time.

    Attributes:
        time: t_k, the start of the period [s].
        rho: Spectral radius max |λ| over the modes that are not neutral [-].
        eigenvalues: Every λ of J(t_k), complex, largest modulus first, (n,) [-].
        dominant: The mode of largest modulus that is not neutral.
        in_contact: The tool is in contact at t_k.
        near_change: Contact changes within one period of t_k.
        jacobian: J(t_k), (n, n) [-] (mixed units: ∂z'_i/∂z_j).
        neutral: How many eigenvalues are neutral (|λ − 1| ≤ ν T_s), left out of ρ [-].
    """

    time: float
    rho: float
    eigenvalues: np.ndarray
    dominant: Mode
    in_contact: bool
    near_change: bool
    jacobian: np.ndarray = field(repr=False)
    neutral: int = 0

    @property
    def marked(self) -> bool:
        """Linearized in its own contact mode: out of contact or near a contact change."""
        return (not self.in_contact) or self.near_change


@dataclass(frozen=True)
class GrowthWindow:
    """The finite-time growth rate over W consecutive periods.

    Attributes:
        start: Time of the window's first period [s].
        periods: W, the periods in the window [-].
        rate: log ρ(Π) / (W T_s) of the product Π of the W Jacobians [1/s] (neutral
            eigenvalues left out); below :data:`NEUTRAL_RATE` is stable.
        factor_per_period: exp(rate · T_s) [-], comparable with ρ.
        marked: Some period of the window is out of contact or near a contact change.
    """

    start: float
    periods: int
    rate: float
    factor_per_period: float
    marked: bool


@dataclass(frozen=True)
class StabilityReport:
    """The analysis of one run.

    Attributes:
        dt: T_s [s].
        engine: The engine whose period map was linearized (``python`` or ``compiled``).
        names: The state entries, (n,).
        groups: Each entry's group, (n,).
        points: One frozen linearization per analysed time, in time order.
        windows: The growth windows (one per analysed time, when asked for).
        steps: The central-difference steps h_i, (n,) [units of each entry].
        unreached: Asked times the run did not reach (it stopped, diverged, first) [s].
    """

    dt: float
    engine: str
    names: tuple[str, ...]
    groups: tuple[str, ...]
    points: tuple[FrozenPoint, ...]
    windows: tuple[GrowthWindow, ...]
    steps: np.ndarray = field(repr=False)
    unreached: tuple[float, ...] = ()

    @property
    def worst(self) -> FrozenPoint:
        """The analysed time of largest ρ."""
        return max(self.points, key=lambda p: p.rho)

    @property
    def max_rho(self) -> float:
        """max ρ over the analysed times [-]."""
        return self.worst.rho

    @property
    def margin(self) -> float:
        """The stability margin 1 − max ρ [-]: positive when every frozen mode decays."""
        return 1.0 - self.max_rho

    @property
    def max_growth_rate(self) -> float:
        """Largest finite-time growth rate over the windows [1/s] (NaN without windows)."""
        return max((w.rate for w in self.windows), default=float("nan"))

    def as_dict(self) -> dict:
        """stability.json's analysis part (plain JSON; NaN as None)."""
        worst = self.worst
        return {
            "dt": self.dt,
            "engine": self.engine,
            "size": len(self.names),
            "names": list(self.names),
            "groups": list(self.groups),
            "neutral_rule": (
                f"|lambda - 1| <= {NEUTRAL_RATE:g} 1/s * T_s: neutral (an integrator's "
                "direction), left out of rho and the margin"
            ),
            "step_rule": (
                f"central differences, h_i = eps^(1/3) * max(|z_i|, s_i) = "
                f"{RELATIVE_STEP:.3g} * max(|z_i|, s_i), s_i the largest |z_i| over the "
                "analysed states (1 when 0 throughout)"
            ),
            "steps": self.steps.tolist(),
            "stability_margin": self.margin,
            "max_rho": self.max_rho,
            "worst_time": worst.time,
            "worst_marked": worst.marked,
            "max_growth_rate": _finite(self.max_growth_rate),
            "unreached": list(self.unreached),
            "times": [
                {
                    "time": p.time,
                    "rho": p.rho,
                    "in_contact": p.in_contact,
                    "near_change": p.near_change,
                    "marked": p.marked,
                    "neutral": p.neutral,
                    "dominant": p.dominant.as_dict(),
                }
                for p in self.points
            ],
            "worst_eigenvalues": [[complex(v).real, complex(v).imag] for v in worst.eigenvalues],
            "windows": [
                {
                    "start": w.start,
                    "periods": w.periods,
                    "rate": w.rate,
                    "factor_per_period": w.factor_per_period,
                    "marked": w.marked,
                }
                for w in self.windows
            ],
        }


def _finite(x: float) -> float | None:
    return float(x) if math.isfinite(x) else None


# --------------------------------------------------------------------------- numeric core
def step_sizes(z: np.ndarray, scale: np.ndarray | None = None) -> np.ndarray:
    """The central-difference steps h_i = ε^(1/3) · max(|z_i|, s_i) [units of each entry].

    Args:
        z: The state the Jacobian is taken at, (n,).
        scale: s_i, each entry's typical size (default 1 for every entry), (n,).
    """
    z = np.asarray(z, float)
    s = np.ones_like(z) if scale is None else np.asarray(scale, float)
    s = np.where(s > 0.0, s, 1.0)
    h = RELATIVE_STEP * np.maximum(np.abs(z), s)
    return (z + h) - z  # exactly representable: z ± h are the points evaluated


def jacobian(
    f: Callable[[np.ndarray], np.ndarray], z: np.ndarray, steps: np.ndarray
) -> np.ndarray:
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
    not neutral: |λ − 1| > ``neutral_rate`` · T_s) and how many are neutral."""
    w, vl, vr = _eig(J)
    neutral = np.abs(w - 1.0) <= neutral_rate * dt
    live = np.flatnonzero(~neutral)
    if len(live) == 0:
        return w, mode_of(1.0, dt), int(neutral.sum())
    j = int(live[0])
    return w, mode_of(w[j], dt, vr[:, j], np.conj(vl[:, j]), names, groups), int(neutral.sum())


def growth_rate(
    jacobians: Sequence[np.ndarray], dt: float, neutral_rate: float = 0.0
) -> float:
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
        StabilityError: No time given, or ``window`` negative (a time outside the run is
            refused by ``pmap.states_at``).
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
    samples = pmap.states_at(wanted)
    ts = np.asarray(samples.times, float)
    Z = np.asarray(samples.z, float).reshape(len(ts), pmap.size)
    reached = {round(t / dt) for t in ts}
    unreached = tuple(t for t in asked if round(t / dt) not in reached)
    if not len(ts):
        raise StabilityError(
            f"stability: the run stopped before the first analysed time, t = {asked[0]:g} s"
        )
    scale = np.max(np.abs(Z), axis=0) if len(Z) else np.ones(pmap.size)
    names, groups = tuple(pmap.names), tuple(pmap.groups)
    cache: dict[int, np.ndarray] = {}
    index = {round(t / dt): i for i, t in enumerate(ts)}
    steps_all = step_sizes(np.zeros(pmap.size), scale)

    def jac(i: int) -> np.ndarray:
        if i not in cache:
            z, t = Z[i], float(ts[i])
            cache[i] = jacobian(lambda x: pmap.step_from(x, t), z, step_sizes(z, scale))
        return cache[i]

    points: list[FrozenPoint] = []
    windows: list[GrowthWindow] = []
    firsts = sorted({index[k] for k in (round(t / dt) for t in asked) if k in index})
    for i in firsts:
        J = jac(i)
        w, mode, neutral = dominant_mode(J, dt, names, groups, NEUTRAL_RATE)
        points.append(
            FrozenPoint(
                float(ts[i]), mode.modulus, w, mode,
                bool(samples.in_contact[i]), bool(samples.near_change[i]), J, neutral,
            )
        )  # fmt: skip
        if window >= 1:
            k0 = round(float(ts[i]) / dt)
            members = [index[k0 + j] for j in range(window) if (k0 + j) in index]
            # in coordinates scaled by each entry's size (z̃ = z / s): the same ρ(Π),
            # better conditioned when the units of the states differ by orders of magnitude
            d = np.where(scale > 0.0, scale, 1.0)
            scaled = [jac(m) * d[None, :] / d[:, None] for m in members]
            rate = growth_rate(scaled, dt, NEUTRAL_RATE)
            marked = any(
                (not samples.in_contact[m]) or samples.near_change[m] for m in members
            )
            windows.append(
                GrowthWindow(float(ts[i]), len(members), rate, math.exp(rate * dt), bool(marked))
            )
    return StabilityReport(
        dt, engine or getattr(pmap, "engine", "python"), names, groups,
        tuple(points), tuple(windows), steps_all, unreached,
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
    n = int(math.floor(last / spacing + 1e-9))
    if n < 1:
        raise StabilityError(
            f"--every: {spacing:g} s leaves no time inside the run (T = {duration:g} s)"
        )
    return [k * spacing for k in range(1, n + 1)]


# --------------------------------------------------------------------------- the largest T_s
@dataclass(frozen=True)
class PeriodVerdict:
    """One evaluated T_s.

    Attributes:
        period: T_s [s].
        stable: Every growth window's rate is below ν = :data:`NEUTRAL_RATE` (and the run
            reached every time).
        growth_rate: The largest windowed growth rate [1/s] (+inf: the run diverged first).
        max_rho: The largest frozen ρ [-] (NaN when the run diverged first).
        worst_time: The time of the largest ρ, or of the divergence [s].
        mode: The dominant mode at that time (None when the run diverged first).
        bisection: Evaluated while bisecting (not one of the listed periods).
    """

    period: float
    stable: bool
    growth_rate: float
    max_rho: float
    worst_time: float
    mode: Mode | None
    bisection: bool = False

    def as_dict(self) -> dict:
        """Plain JSON (NaN and inf as None)."""
        return {
            "period": self.period,
            "stable": self.stable,
            "growth_rate": _finite(self.growth_rate),
            "max_rho": _finite(self.max_rho),
            "worst_time": self.worst_time,
            "mode": self.mode.as_dict() if self.mode is not None else None,
            "bisection": self.bisection,
        }


@dataclass(frozen=True)
class StablePeriod:
    """The predicted largest stable T_s.

    Attributes:
        period: The largest T_s found stable [s] (None: none of the listed ones is).
        first_unstable: The smallest T_s found unstable above it [s] (None: all stable).
        crossing_mode: The dominant mode at the first unstable T_s's worst time.
        crossing_time: That time of the task [s].
        verdicts: Every evaluated T_s, in increasing order.
    """

    period: float | None
    first_unstable: float | None
    crossing_mode: Mode | None
    crossing_time: float | None
    verdicts: tuple[PeriodVerdict, ...]

    def as_dict(self) -> dict:
        """stability.json's ``periods`` part."""
        return {
            "largest_stable_period": self.period,
            "first_unstable_period": self.first_unstable,
            "crossing_mode": self.crossing_mode.as_dict() if self.crossing_mode else None,
            "crossing_time": self.crossing_time,
            "verdicts": [v.as_dict() for v in self.verdicts],
        }


def check_periods(periods: Sequence[float]) -> list[float]:
    """The listed T_s [s], sorted, if the list is non-empty and every one positive and finite."""
    if not periods:
        raise StabilityError("--periods: give at least one sample period [s], e.g. 0.001,0.002")
    for p in periods:
        if not (math.isfinite(p) and p > 0.0):
            raise StabilityError(f"--periods: each period must be a positive number of s, got {p:g}")
    return sorted(set(float(p) for p in periods))


def largest_stable_period(
    evaluate: Callable[[float], PeriodVerdict],
    periods: Sequence[float],
    bisections: int = 4,
    snap: Callable[[float], float] | None = None,
) -> StablePeriod:
    """Evaluate each of ``periods`` [s] (:func:`check_periods`), then bisect between the last
    stable and the first unstable one above it on the growth rate (``bisections`` halvings,
    each midpoint through ``snap`` when given, e.g. to a period the run's duration allows).

    Args:
        evaluate: T_s -> its :class:`PeriodVerdict` (one run and its Jacobians).
    """
    listed = check_periods(periods)
    verdicts = {p: evaluate(p) for p in listed}
    stable = [p for p in listed if verdicts[p].stable]
    lo = max(stable) if stable else None
    above = [p for p in listed if not verdicts[p].stable and (lo is None or p > lo)]
    hi = min(above) if above else None
    if lo is not None and hi is not None:
        for _ in range(bisections):
            mid = 0.5 * (lo + hi)
            if snap is not None:
                mid = snap(mid)
            if not (lo < mid < hi) or mid in verdicts:
                break
            v = evaluate(mid)
            verdicts[mid] = PeriodVerdict(
                v.period, v.stable, v.growth_rate, v.max_rho, v.worst_time, v.mode, True
            )
            if v.stable:
                lo = mid
            else:
                hi = mid
    crossing = verdicts[hi] if hi is not None else None
    return StablePeriod(
        lo,
        hi,
        crossing.mode if crossing is not None else None,
        crossing.worst_time if crossing is not None else None,
        tuple(verdicts[p] for p in sorted(verdicts)),
    )


def verdict_of(report: StabilityReport, period: float) -> PeriodVerdict:
    """A :class:`PeriodVerdict` from one period's analysis: stable when the run reached every
    analysed time and every growth window's rate is below 0 (without windows, max ρ < 1); a
    run that stopped first is unstable, its worst time the first time it did not reach."""
    worst = report.worst
    if report.unreached:
        return PeriodVerdict(
            period, False, math.inf, report.max_rho, report.unreached[0], worst.dominant
        )
    rate = report.max_growth_rate
    stable = rate < NEUTRAL_RATE if not math.isnan(rate) else report.max_rho < 1.0
    if report.windows:
        w = max(report.windows, key=lambda w: w.rate)
        at = min(report.points, key=lambda p: abs(p.time - w.start))
    else:
        at = worst
    return PeriodVerdict(period, bool(stable), rate, report.max_rho, at.time, at.dominant)
