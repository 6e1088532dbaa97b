"""Every choice the paper leaves open, as data: the key, its values, ours, and why it is open.

This one table is the list of reconstruction choices. ``docs/reproduction.md`` shows it
(generated at each docs build by ``docs/_ext/config_reference.py`` through :func:`markdown`),
and the reconstruction study (:mod:`.reconstruction`) reads its axes, labels and units from it.
``docs/experiment.md``'s table of reconstruction choices is its other view
(:func:`experiment_markdown`: the quantity, our value and why we chose it).
``tests/test_reconstruction.py`` fails when a listed choice has no axis in the study and is
not pinned in the one explicit form (:class:`Pinned`, of a kind in :data:`PIN_KINDS`), or
when a study axis is not listed.

Entries with ``source == "paper"`` are values the paper states; the study sweeps them too, to
measure how sensitive its criterion is to them.
"""

from __future__ import annotations

from dataclasses import dataclass

__all__ = [
    "CHOICES",
    "PIN_KINDS",
    "Axis",
    "Choice",
    "Pinned",
    "axes",
    "experiment_markdown",
    "markdown",
]

#: Why a choice may have no axis in the study: kind -> what it means.
PIN_KINDS: dict[str, str] = {
    "no key": "no config key selects another value, so no sweep can vary it",
    "no paper values": "the paper's values exist for this reading only; another has none",
    "same run": "every reading gives the same run on the paper's task",
    "table reading": "a reading of the printed table, not a choice of the simulation",
}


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
class Pinned:
    """Why a choice has no axis in the study: a kind of :data:`PIN_KINDS` and the detail."""

    kind: str
    reason: str

    def text(self) -> str:
        """``pinned (kind): reason``, as the tables print it."""
        return f"pinned ({self.kind}): {self.reason}"


@dataclass(frozen=True)
class Choice:
    """One choice the paper leaves open (or one stated value the study also sweeps).

    Attributes:
        key: The config key (dotted), or a short name when no key holds it.
        values: The values it can take / the study sweeps (text).
        default: Ours, as ``configs/paper/`` sets it (text).
        why: Why the paper leaves it open (or, for a stated value, why it is swept).
        axes: The study's axes that vary it (empty: pinned, see ``pinned``).
        pinned: Why no axis varies it (None when ``axes`` is not empty).
        source: ``reconstruction`` (the paper leaves it open) or ``paper`` (stated, swept).
        quantity: Its name in docs/experiment.md's table (empty: not in that table).
        rationale: Why we chose ours (docs/experiment.md's "why" column).
    """

    key: str
    values: str
    default: str
    why: str
    axes: tuple[Axis, ...] = ()
    pinned: Pinned | None = None
    source: str = "reconstruction"
    quantity: str = ""
    rationale: str = ""


CHOICES: tuple[Choice, ...] = (
    Choice(
        "robot.urdf (inertia, tool frame)",
        "any mass distribution with the stated m₁, m₂, l₁, l₂",
        "uniform slender rods: CoM at l/2, I_zz = m l²/12; a `tool` frame at the tip of link 2",
        "the paper gives the links' masses and lengths only",
        pinned=Pinned("no key", "another distribution is another URDF and another p_true"),
        quantity="mass distribution, tool frame",
        rationale="a uniform link is the least-assuming shape, and it fixes p_true; p₁ and p₂ "
        "are the end-effector's positions, which a two-link arm of these lengths reaches only "
        "with its tip",
    ),
    Choice(
        "initial_state.q",
        "elbow branch (−π/2, π/2) or (0, −π/2) rad, at rest",
        "(−π/2, π/2) rad: link 1 down, link 2 towards the wall, touching it with zero force",
        "the paper gives p₁ = (0.432, −0.432) m, which two elbow branches reach",
        axes=(Axis("initial_state.q", "elbow branch q0", "rad"),),
        quantity="initial state",
        rationale="p₁ has two inverse-kinematics solutions; the other elbow branch gives ~10× "
        "larger DAC position errors",
    ),
    Choice(
        "initial contact",
        "touching the wall at zero force, or off it",
        "touching the wall, zero force",
        "the paper does not say how the task starts",
        pinned=Pinned("no key", "the initial state is set by p₁ and the wall's position"),
        quantity="initial contact",
        rationale="the paper keeps the tool on the wall for the whole task, and f_d(0) = F s(0) = 0",
    ),
    Choice(
        "robot.joint_friction",
        "d(q̇) of eq. 1: viscous b 0 … 3 N·m·s/rad, Coulomb 0 … 3 N·m",
        "none",
        "eq. 1 has a friction term d(q̇) but the paper gives no values",
        axes=(
            Axis("robot.joint_friction.viscous", "joint viscous friction b", "N·m·s/rad"),
            Axis("robot.joint_friction.coulomb", "joint Coulomb friction τ_c", "N·m"),
        ),
        quantity="joint friction",
        rationale="Section 5 gives no values",
    ),
    Choice(
        "task.duration",
        "T = 1.5 … 6 s of s(t) = t/T − sin(2πt/T)/(2π)",
        "T = 3 s, the cycloidal law above",
        "the paper says 'cycloidal' without the law or its duration",
        axes=(Axis("task.duration", "duration T", "s"),),
        quantity="duration T",
        rationale="eq. 24 is defined up to t = 3 s",
    ),
    Choice(
        "cycloidal law",
        "any rest-to-rest profile called cycloidal",
        "s(t) = t/T − sin(2πt/T)/(2π), held in [0, 1]",
        "the paper says 'cycloidal' only",
        pinned=Pinned("no key", "the paper's task configs select this profile; no key changes it"),
        quantity="cycloidal law",
        rationale="the standard cycloidal motion law: zero velocity and acceleration at both ends",
    ),
    Choice(
        "task.force.magnitude",
        "F = 12.5 … 200 N in f_d = F s(t)",
        "F = 50 N (puts SSE(f_e) in Table 1's range)",
        "the force profile is 'cycloidal'; its magnitude is not printed",
        axes=(Axis("task.force.magnitude", "force magnitude F", "N"),),
        quantity="force magnitude F",
        rationale="the paper gives no magnitude; 50 N puts SSE(f_e) in Table 1's range (the "
        "study also fits F to Table 1's DAC 1 ms cell and predicts the other three)",
    ),
    Choice(
        "target integration",
        "the integrator of ẍ_t and its initial state",
        "semi-implicit Euler once per period (ẋ_t += T_s ẍ_t, then x_t += T_s ẋ_t) from the "
        "measured x(0), ẋ(0)",
        "the paper says 'numerical integration of ẍ_t, with a proper set of initial conditions'",
        pinned=Pinned("no key", "no config key selects another integrator"),
        quantity="target integration",
        rationale="starting at the measured state gives no initial jump",
    ),
    Choice(
        "simulation.substeps",
        "RK4 steps of the plant per control period: 1 … 10",
        "1 (one RK4 step of T_s, torque held)",
        "the paper says RK4 in SIMULINK without its step",
        axes=(Axis("simulation.substeps", "RK4 steps per period", "-"),),
        quantity="plant step",
        rationale="one step per period is the simplest reading",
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
        quantity="measurements",
        rationale="exact measurements are the paper's simulation as described",
    ),
    Choice(
        "controller.integral_rule",
        "forward I_k = Σ_{j<k} T_s Δf_j | backward Σ_{j≤k} | trapezoid Σ_{j<k} T_s (Δf_j + "
        "Δf_{j+1})/2",
        "forward (∫Δf at sample k holds the samples before k)",
        "eq. 20 is written in continuous time; the sampled sum is not stated",
        axes=(Axis("controller.integral_rule", "IAC ∫Δf rule (eq. 20)", "-"),),
        quantity="∫Δf (eq. 20)",
        rationale="the discrete update a controller sampled at T_s makes: sample k's own term "
        "enters at k + 1",
    ),
    Choice(
        "controller.adaptation_rule",
        "forward (explicit Euler, updated after τ_k: τ_k uses the estimate of the samples before "
        "k) | backward (implicit Euler, updated before τ_k: τ_k uses sample k's update) | "
        "trapezoid (before τ_k, half of sample k)",
        "forward ('adaptation laws integrated by forward Euler at T_s')",
        "eqs. 11–14 and 23 are written in continuous time; their discretization and whether "
        "τ_k uses the estimate updated with sample k are not stated. The order is the rule's: "
        "the explicit update applied before τ_k is backward exactly for p̂ (no leak) and within "
        "T_s α_i of it per step for the DAC's gains, so it needs no option of its own",
        axes=(Axis("controller.adaptation_rule", "adaptation rule (DAC and IAC)", "-"),),
        quantity="adaptation (eqs. 11–14, 23)",
        rationale="the discrete update a controller sampled at T_s makes: τ_k uses the estimate "
        "of the samples before k",
    ),
    Choice(
        "controller.alpha1",
        "α_i1 ≥ 0 in α_i = α_i0 + α_i1 ‖ẋ‖ (eqs. 11–14)",
        "α_i1 = 0",
        "the paper gives the form of α_i and α_i0 = 0.001, not α_i1",
        axes=(Axis("controller.alpha1", "DAC α_i1", "1/m"),),
        quantity="DAC α_i1",
        rationale="0 keeps the paper's leak α_i0",
    ),
    Choice(
        "controller.parameters",
        "the order and definition of the IAC's 5 parameters p",
        "Spong & Vidyasagar's 2-link set with gravity: p = [m₁l_c1² + m₂(l₁² + l_c2²) + I₁ + I₂, "
        "m₂l₁l_c2, m₂l_c2² + I₂, (m₁l_c1 + m₂l₁)g, m₂l_c2 g]",
        "the paper gives p̂(0) (5 numbers) and Γ but not what p is",
        pinned=Pinned("no paper values", "p̂(0) and Γ are given in this order only"),
        quantity="IAC parameter vector",
        rationale="this set has five, and its gravity terms (81.9, 24.1) are of the size of "
        "p̂(0)'s last two (70, 12)",
    ),
    Choice(
        "controller.kd_space",
        "task (Jᵀ K_D J) | paper (K_D Jᵀ J, as printed) | joint (K_D on q̇_r − q̇)",
        "task",
        "eq. 22 as printed, K_D Jᵀ J (q̇_r − q̇), has inconsistent units",
        axes=(Axis("controller.kd_space", "IAC K_D placement in eq. 22", "-"),),
        quantity="K_D in eq. 22",
        rationale="the printed K_D Jᵀ J has no consistent unit for a K_D in N·s/m; with K_D = "
        "1500·I both forms are equal",
    ),
    Choice(
        "controller.integral_scale",
        "the weight of ∫Δf in eq. 20 relative to λ₂ (0 … 30)",
        "1 (λ₂ on both eq. 20 and eq. 21, as printed)",
        "λ₂ weighs ∫Δf in eq. 20 and Δf in eq. 21, whose units differ by a second",
        axes=(Axis("controller.integral_scale", "IAC weight of ∫Δf in eq. 20", "-"),),
        quantity="∫Δf weight in eq. 20",
        rationale="as printed",
    ),
    Choice(
        "Δf subspace",
        "Δf = f_d − f_e over every task axis, or S(f_d − f_e)",
        "S(f_d − f_e): the force subspace only",
        "eq. 19 writes Δf = f_d − f_e without a selection",
        pinned=Pinned(
            "same run",
            "on the frictionless wall f_e and f_d are zero along the "
            "tangent, so both readings give the same Δf",
        ),
        quantity="Δf",
        rationale="the impedance subspace has no force to track",
    ),
    Choice(
        "B_e direction",
        "B_e = 5 N·s/m along the normal, or on every axis",
        "along the normal only",
        "eq. 24's damping is given without a direction",
        pinned=Pinned(
            "no key", "the wall applies B_e along its normal; no key adds a tangential one"
        ),
        quantity="B_e",
        rationale="the wall is frictionless, so there is no tangential force",
    ),
    Choice(
        "unilateral contact",
        "f_e = K_e δ + B_e δ̇ always, or 0 when that is negative",
        "f_e = 0 when K_e δ + B_e δ̇ < 0",
        "eq. 24 does not say whether the wall can pull",
        pinned=Pinned("same run", "the tool never leaves the wall in the paper's runs"),
        quantity="unilateral contact",
        rationale="a wall cannot pull",
    ),
    Choice(
        "Table 1's columns",
        "(DAC 1 ms, IAC 1 ms, DAC 2 ms, IAC 2 ms) or (DAC 1, DAC 2, IAC 1, IAC 2)",
        "T_s = 1 ms (DAC, IAC), then 2 ms (DAC, IAC)",
        "the printed header repeats the sample periods; only this reading fits the FLOPS row",
        pinned=Pinned("table reading", "the FLOPS row fits this reading only"),
        quantity="Table 1's columns",
        rationale="the only reading the FLOPS row fits (above)",
    ),
    Choice(
        "controller.lambda2",
        "λ₂ = 1.5·10⁻⁴ … 15 m/(N·s²) (= 1/kg); the readings of the printed 0.15: SI, lengths in "
        "mm, forces in kgf, ∫Δf as a sum of samples",
        "0.15 (the paper's value, read in SI)",
        "stated as 0.15 without a unit: λ₂ Δf is an acceleration in eq. 21, so m/(N·s²)",
        axes=(
            Axis("controller.lambda2", "IAC λ₂", "m/(N·s²)"),
            Axis("lambda2_reading", "reading of λ₂'s unit", "-"),
        ),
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
            axis = ", ".join(f"`{a.parameter}`" for a in c.axes)
            if c.pinned is not None:
                axis = c.pinned.text()
            key = c.key if "." not in c.key or " " in c.key else f"`{c.key}`"
            rows.append(
                f"| {_cell(key)} | {_cell(c.values)} | {_cell(c.default)} | {_cell(c.why)} "
                f"| {_cell(axis)} |"
            )
        out.append(f"{title}\n\n{head}" + "\n".join(rows) + "\n")
    return "\n".join(out)


def experiment_markdown() -> str:
    """docs/experiment.md's view: the quantity, our value, why we chose it, and its axis."""
    rows = [
        "| quantity | our value | why | study axis |",
        "|---|---|---|---|",
    ]
    for c in CHOICES:
        if not c.quantity:
            continue
        axis = ", ".join(f"`{a.parameter}`" for a in c.axes)
        if c.pinned is not None:
            axis = f"pinned ({c.pinned.kind})"
        rows.append(
            f"| {_cell(c.quantity)} | {_cell(c.default)} | {_cell(c.why)}; {_cell(c.rationale)} "
            f"| {_cell(axis)} |"
        )
    return "\n".join(rows) + "\n"
