"""Every choice the paper leaves open, as data: the key, its values, ours, and why it is open.

This one table is the list of reconstruction choices. ``docs/reproduction.md`` shows it
(generated at each docs build by ``docs/_ext/config_reference.py`` through :func:`markdown`),
and the reconstruction study (:mod:`.reconstruction`) reads its axes, labels and units from it.
``tests/test_reconstruction.py`` fails when a listed choice has no axis in the study (unless
the entry says why it cannot have one) or when a study axis is not listed.

Entries with ``source == "paper"`` are values the paper states; the study sweeps them too, to
measure how sensitive its criterion is to them.
"""

from __future__ import annotations

from dataclasses import dataclass

__all__ = ["CHOICES", "Axis", "Choice", "axes", "markdown"]


@dataclass(frozen=True)
class Axis:
    """One swept key of the reconstruction study.

    Attributes:
        parameter: The swept key as the study's sweep files name it (``noise_density`` is the
            study's pairing of σ at 1 ms with σ/√2 at 2 ms, not a key of its own).
        label: Its name in the study's figure.
        unit: Its SI unit (``-`` for none).
    """

    parameter: str
    label: str
    unit: str


@dataclass(frozen=True)
class Choice:
    """One choice the paper leaves open (or one stated value the study also sweeps).

    Attributes:
        key: The config key (dotted), or a short name when no key holds it.
        values: The values it can take / the study sweeps (text).
        default: Ours, as ``configs/paper/`` sets it (text).
        why: Why the paper leaves it open (or, for a stated value, why it is swept).
        axes: The study's axes that vary it (empty: not swept, see ``not_swept``).
        not_swept: Why no axis varies it (empty when ``axes`` is not).
        source: ``reconstruction`` (the paper leaves it open) or ``paper`` (stated, swept).
    """

    key: str
    values: str
    default: str
    why: str
    axes: tuple[Axis, ...] = ()
    not_swept: str = ""
    source: str = "reconstruction"


CHOICES: tuple[Choice, ...] = (
    Choice(
        "robot.urdf (inertia, tool frame)",
        "any mass distribution with the stated m₁, m₂, l₁, l₂",
        "uniform slender rods: CoM at l/2, I_zz = m l²/12; a `tool` frame at the tip of link 2",
        "the paper gives the links' masses and lengths only",
        not_swept="another distribution is another URDF and another p_true; no study axis yet",
    ),
    Choice(
        "initial_state.q",
        "elbow branch (−π/2, π/2) or (0, −π/2) rad, at rest",
        "(−π/2, π/2) rad: link 1 down, link 2 towards the wall, touching it with zero force",
        "the paper gives p₁ = (0.432, −0.432) m, which two elbow branches reach",
        axes=(Axis("initial_state.q", "elbow branch q0", "rad"),),
    ),
    Choice(
        "robot.joint_friction",
        "d(q̇) of eq. 1: viscous, Coulomb",
        "none",
        "eq. 1 has a friction term d(q̇) but the paper gives no values",
        not_swept="no study axis yet (the key exists: `robot.joint_friction`)",
    ),
    Choice(
        "task.duration",
        "T = 1.5 … 6 s of s(t) = t/T − sin(2πt/T)/(2π)",
        "T = 3 s, the cycloidal law above",
        "the paper says 'cycloidal' without the law or its duration",
        axes=(Axis("task.duration", "duration T", "s"),),
    ),
    Choice(
        "task.force.magnitude",
        "F = 12.5 … 200 N in f_d = F s(t)",
        "F = 50 N (puts SSE(f_e) in Table 1's range)",
        "the force profile is 'cycloidal'; its magnitude is not printed",
        axes=(Axis("task.force.magnitude", "force magnitude F", "N"),),
    ),
    Choice(
        "target integration",
        "the integrator of ẍ_t and its initial state",
        "semi-implicit Euler once per period (ẋ_t += T_s ẍ_t, then x_t += T_s ẋ_t) from the "
        "measured x(0), ẋ(0)",
        "the paper says 'numerical integration of ẍ_t, with a proper set of initial conditions'",
        not_swept="no config key selects another integrator",
    ),
    Choice(
        "simulation.substeps",
        "RK4 steps of the plant per control period",
        "1 (one RK4 step of T_s, torque held)",
        "the paper says RK4 in SIMULINK without its step",
        not_swept="no study axis yet (the key exists: `simulation.substeps`)",
    ),
    Choice(
        "controller.alpha1",
        "α_i1 ≥ 0 in α_i = α_i0 + α_i1 ‖ẋ‖ (eqs. 11–14)",
        "α_i1 = 0",
        "the paper gives the form of α_i and α_i0 = 0.001, not α_i1",
        axes=(Axis("controller.alpha1", "DAC α_i1", "1/m"),),
    ),
    Choice(
        "controller.parameters",
        "the order and definition of the IAC's 5 parameters p",
        "Spong & Vidyasagar's 2-link set with gravity: p = [m₁l_c1² + m₂(l₁² + l_c2²) + I₁ + I₂, "
        "m₂l₁l_c2, m₂l_c2² + I₂, (m₁l_c1 + m₂l₁)g, m₂l_c2 g]",
        "the paper gives p̂(0) (5 numbers) and Γ but not what p is",
        not_swept="p̂(0) and Γ are given in this order only; another set has no paper values",
    ),
    Choice(
        "controller.kd_space",
        "task (Jᵀ K_D J) | paper (K_D Jᵀ J, as printed) | joint (K_D on q̇_r − q̇)",
        "task",
        "eq. 22 as printed, K_D Jᵀ J (q̇_r − q̇), has inconsistent units",
        axes=(Axis("controller.kd_space", "IAC K_D placement in eq. 22", "-"),),
    ),
    Choice(
        "controller.integral_scale",
        "the weight of ∫Δf in eq. 20 relative to λ₂ (0 … 30)",
        "1 (λ₂ on both eq. 20 and eq. 21, as printed)",
        "λ₂ weighs ∫Δf in eq. 20 and Δf in eq. 21, whose units differ by a second",
        axes=(Axis("controller.integral_scale", "IAC weight of ∫Δf in eq. 20", "-"),),
    ),
    Choice(
        "Δf subspace",
        "Δf = f_d − f_e over every task axis, or S(f_d − f_e)",
        "S(f_d − f_e): the force subspace only",
        "eq. 19 writes Δf = f_d − f_e without a selection",
        not_swept="on the paper's frictionless wall f_e and f_d are zero along the tangent, so "
        "both readings give the same Δf",
    ),
    Choice(
        "controller.integral_rule",
        "forward I_k = Σ_{j<k} T_s Δf_j | backward Σ_{j≤k} | trapezoid Σ_{j<k} T_s (Δf_j + "
        "Δf_{j+1})/2",
        "forward (∫Δf at sample k holds the samples before k)",
        "eq. 20 is written in continuous time; the sampled sum is not stated",
        axes=(Axis("controller.integral_rule", "IAC ∫Δf rule (eq. 20)", "-"),),
    ),
    Choice(
        "controller.adaptation_rule",
        "forward (explicit Euler, after τ_k) | backward (implicit Euler, before τ_k) | trapezoid",
        "forward ('adaptation laws integrated by forward Euler at T_s')",
        "eqs. 11–14 and 23 are written in continuous time; their discretization and whether "
        "τ_k uses the estimate updated with sample k are not stated",
        axes=(Axis("controller.adaptation_rule", "adaptation rule (DAC and IAC)", "-"),),
    ),
    Choice(
        "environment.sensor",
        "force-sensor noise σ (per sample, or of fixed density σ√T_s), a low-pass cutoff",
        "exact, noise-free and unfiltered measurements",
        "f_e is 'measured by the wrist force sensor'; noise and filtering are not mentioned",
        axes=(
            Axis("environment.sensor.noise_std", "sensor noise σ per sample", "N"),
            Axis("noise_density", "sensor noise of fixed density σ·√T_s", "N·√s"),
            Axis("environment.sensor_faults", "low-pass sensor cutoff", "Hz"),
        ),
    ),
    Choice(
        "Table 1's columns",
        "(DAC 1 ms, IAC 1 ms, DAC 2 ms, IAC 2 ms) or (DAC 1, DAC 2, IAC 1, IAC 2)",
        "T_s = 1 ms (DAC, IAC), then 2 ms (DAC, IAC)",
        "the printed header repeats the sample periods; only this reading fits the FLOPS row",
        not_swept="a reading of the table, not a choice of the simulation",
    ),
    Choice(
        "controller.lambda2",
        "λ₂ = 1.5·10⁻⁴ … 15 m/(N·s²) (= 1/kg)",
        "0.15 (the paper's value, read in SI)",
        "stated as 0.15 without a unit: λ₂ Δf is an acceleration in eq. 21, so m/(N·s²)",
        axes=(Axis("controller.lambda2", "IAC λ₂", "m/(N·s²)"),),
        source="paper",
    ),
    Choice(
        "controller.lambda1, controller.gamma",
        "λ₁ = 0.3 … 949 1/s; Γ × 10⁻² … 10²",
        "λ₁ = 30 1/s, Γ = diag(0.02, 0.02, 0.02, 0.002, 0.002)",
        "stated; swept for the criterion's sensitivity to the IAC's gains",
        axes=(
            Axis("controller.lambda1", "IAC λ₁", "1/s"),
            Axis("controller.gamma", "IAC Γ × (paper's)", "-"),
        ),
        source="paper",
    ),
    Choice(
        "controller.Lambda, K1, alpha0, beta",
        "Λ 0.3 … 949 1/s, K₁ 35 … 35 000 N·s/m, α_i0 10⁻⁵ … 10 1/s, β_i 10⁻³ … 10³",
        "Λ = 30 1/s, K₁ = diag(3500, 3500) N·s/m, α_i0 = 0.001 1/s, β_i = 1",
        "stated; swept for the criterion's sensitivity to the DAC's gains",
        axes=(
            Axis("controller.Lambda", "DAC Λ", "1/s"),
            Axis("controller.K1", "DAC K₁", "N·s/m"),
            Axis("controller.alpha0", "DAC α_i0", "1/s"),
            Axis("controller.beta", "DAC β_i", "-"),
        ),
        source="paper",
    ),
)


def axes() -> dict[str, tuple[str, str]]:
    """Every study axis of :data:`CHOICES`: parameter -> (label, unit), in table order."""
    return {a.parameter: (a.label, a.unit) for c in CHOICES for a in c.axes}


def _cell(text: str) -> str:
    return text.replace("|", "\\|")


def markdown() -> str:
    """The choices as two Markdown tables (reconstruction choices, then stated values the study
    sweeps), for ``docs/reproduction.md``."""
    head = (
        "| key | values | ours (default) | why the paper leaves it open | study axis |\n"
        "|---|---|---|---|---|\n"
    )
    out = []
    for source, title in (
        ("reconstruction", "Choices the paper leaves open:"),
        ("paper", "Values the paper states, swept too:"),
    ):
        rows = []
        for c in CHOICES:
            if c.source != source:
                continue
            axis = ", ".join(f"`{a.parameter}`" for a in c.axes) or f"none: {c.not_swept}"
            key = c.key if c.key.startswith(("Δ", "T")) or " " in c.key else f"`{c.key}`"
            rows.append(
                f"| {_cell(key)} | {_cell(c.values)} | {_cell(c.default)} | {_cell(c.why)} "
                f"| {_cell(axis)} |"
            )
        out.append(f"{title}\n\n{head}" + "\n".join(rows) + "\n")
    return "\n".join(out)
