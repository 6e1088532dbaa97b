// impedance_lab._engine.controllers: Sample, Target, the Controller base (subclassable from
// Python: a trampoline) and one class per law with its options.
#include <nanobind/trampoline.h>

#include <deque>
#include <string>
#include <tuple>
#include <utility>

#include "bindings.hpp"
#include "impedance_lab/controllers/admittance.hpp"
#include "impedance_lab/controllers/baseline.hpp"
#include "impedance_lab/controllers/dac.hpp"
#include "impedance_lab/controllers/hybrid.hpp"
#include "impedance_lab/controllers/iac.hpp"
#include "impedance_lab/controllers/impedance.hpp"
#include "impedance_lab/controllers/parallel.hpp"
#include "impedance_lab/controllers/seraji_colbert.hpp"

namespace impedance_lab {

namespace {

// A Controller written in Python: the compiled loop calls its methods (holding the GIL).
struct PyController : Controller {
  NB_TRAMPOLINE(Controller, 5);
  void reset(const Sample& sample, const Target& target) override {
    NB_OVERRIDE(reset, sample, target);
  }
  Vec compute(const Sample& sample, const Target& target) override {
    NB_OVERRIDE_PURE(compute, sample, target);
  }
  Vec states() const override { NB_OVERRIDE(states); }
  Vec state() const override { NB_OVERRIDE(state); }
  void set_state(const Vec& z) override { NB_OVERRIDE(set_state, z); }
  bool needs_gil() const override { return true; }
};

// One option of a law: its Python name, the member it sets and its docstring (meaning, unit).
template <typename Options, typename T>
std::tuple<const char*, T Options::*, const char*> option(const char* name, T Options::*member,
                                                          const char* doc) {
  return {name, member, doc};
}

// A law and its options struct, in one statement: bind_law<Law, LawOptions>(m, "Law", doc,
// option("gain", &LawOptions::gain, "its meaning [unit]"), …) binds LawOptions
// (default-constructible, one documented read-write attribute per option) and
// Law(robot, dt, options).
template <typename Law, typename Options, typename... Fields>
void bind_law(nb::module_& m, const char* name, const char* doc, Fields... fields) {
  static std::deque<std::string> names;  // the options' type names outlive the module's init
  names.push_back(std::string(name) + "Options");
  nb::class_<Options> cls(m, names.back().c_str());
  cls.def(nb::init<>());
  (cls.def_rw(std::get<0>(fields), std::get<1>(fields), std::get<2>(fields)), ...);
  nb::class_<Law, Controller>(m, name, doc)
      .def(nb::init<std::shared_ptr<Robot>, double, const Options&>(), nb::arg("robot"),
           nb::arg("dt"), nb::arg("options"));
}

void init_signals(nb::module_& m) {
  nb::class_<Sample>(m, "Sample", "signals.py Sample (SI units); J and dJ are the task J, J̇.")
      .def(nb::init<>())
      IL_RW(Sample, t) IL_RW(Sample, q) IL_RW(Sample, dq) IL_RW(Sample, x) IL_RW(Sample, dx)
      IL_RW(Sample, force) IL_RW(Sample, J) IL_RW(Sample, dJ) IL_RW(Sample, tool_position)
      IL_RW(Sample, tool_rotation) IL_RW(Sample, J6);
  nb::class_<Target>(m, "Target", "signals.py Target (SI units).")
      .def(nb::init<>())
      IL_RW(Target, x) IL_RW(Target, dx) IL_RW(Target, ddx) IL_RW(Target, x_d)
      IL_RW(Target, dx_d) IL_RW(Target, ddx_d) IL_RW(Target, f_d) IL_RW(Target, selection);
  nb::class_<NullSpace>(m, "NullSpace", "The posture task of a redundant arm.")
      .def(nb::init<>())
      IL_RW_DOC(NullSpace, active, "whether the posture task acts (a redundant arm with null_space set) [-]")
      IL_RW_DOC(NullSpace, posture, "q₀, the posture the null space is pulled to [rad | m], (nq,)")
      IL_RW_DOC(NullSpace, stiffness, "K_n, the posture stiffness [N·m/rad], (nv,)")
      IL_RW_DOC(NullSpace, damping, "D_n, the posture damping [N·m·s/rad], (nv,)");
}

}  // namespace

void init_controllers(nb::module_& m) {
  init_signals(m);
  nb::class_<Parameterization>(m, "Parameterization", "W(q, q̇, q̇_r, q̈_r) p (eq. 16).")
      .def_prop_ro("size", &Parameterization::size);
  nb::class_<PaperParameterization, Parameterization>(m, "PaperParameterization")
      .def(nb::init<RowMat, RowMat>(), nb::arg("map_inertial"), nb::arg("map_gravity"));
  nb::class_<BaseParameterization, Parameterization>(m, "BaseParameterization")
      .def(nb::init<IVec>(), nb::arg("columns"));
  nb::class_<Controller, PyController>(
      m, "Controller",
      "The inner-loop controller. Subclass it in Python (call super().__init__(robot, dt), "
      "define compute(sample, target) -> tau, optionally reset and states) and the compiled "
      "loop runs it; the sample and target it receives are views valid during the call only.")
      .def(nb::init<std::shared_ptr<Robot>, double>(), nb::arg("robot"), nb::arg("dt"))
      .def("reset", &Controller::reset, nb::arg("sample"), nb::arg("target"))
      .def("compute", &Controller::compute, nb::arg("sample"), nb::arg("target"))
      .def("states", &Controller::states)
      .def("state", &Controller::state,
           "The law's memory between periods, as its Python twin's state() (same order).")
      .def("set_state", &Controller::set_state, nb::arg("z"))
      .def_prop_ro("robot", &Controller::robot)
      .def_prop_ro("dt", &Controller::dt);
  nb::enum_<Rule>(m, "Rule", "The discretization rule of a discrete integral or adaptation "
                 "law (controllers/rules.py).")
      .value("forward", Rule::forward).value("backward", Rule::backward)
      .value("trapezoid", Rule::trapezoid);
  using D = DACOptions;
  bind_law<DAC, D>(m, "DAC", "controllers/dac.py, eqs. 8–14.",
                   option("K1", &D::K1, "diag K₁ of eq. 10 [N·s/m], (n,)"),
                   option("Lambda", &D::Lambda, "Λ of eqs. 8, 9 [1/s]"),
                   option("alpha0", &D::alpha0,
                          "α_i0 of eqs. 11–14, for (f_a, A, B, K_a) [1/s], (4,)"),
                   option("alpha1", &D::alpha1,
                          "α_i1 of eqs. 11–14, for (f_a, A, B, K_a) [1/m], (4,)"),
                   option("beta", &D::beta,
                          "β_i of eqs. 11–14, for (f_a, A, B, K_a) [units making each update "
                          "consistent], (4,)"),
                   option("f_a0", &D::f_a0,
                          "f_a(0), the initial adaptive force of eq. 10 [N], (n,) (empty: zero)"),
                   option("A0", &D::A0,
                          "A(0), the initial gain on ẍ_r in eq. 10 [kg], (n, n) (empty: zero)"),
                   option("B0", &D::B0,
                          "B(0), the initial gain on ẋ_r in eq. 10 [N·s/m], (n, n) (empty: zero)"),
                   option("K_a0", &D::K_a0,
                          "K_a(0), the initial gain on σ in eq. 10 [N·s/m], (n, n) (empty: zero)"),
                   option("null_space", &D::null_space, "the posture task of a redundant arm"),
                   option("damping", &D::damping,
                          "λ of the damped least squares J⁺ [m] (0: exact inverse)"),
                   option("adaptation_rule", &D::adaptation_rule,
                          "the discretization of eqs. 11–14 (Rule) [-]"));
  nb::enum_<DampingSpace>(m, "DampingSpace", "Where K_D acts in eq. 22.")
      .value("task", DampingSpace::task).value("paper", DampingSpace::paper)
      .value("joint", DampingSpace::joint);
  using I = IACOptions;
  bind_law<IAC, I>(m, "IAC", "controllers/iac.py, eqs. 15–23.",
                   option("parameterization", &I::parameterization,
                          "W(q, q̇, q̇_r, q̈_r) and its parameter order (eq. 16)"),
                   option("K_D", &I::K_D,
                          "diag K_D of eq. 22 [N·s/m] (per joint [N·m·s/rad] when kd_space is "
                          "joint), (n,)"),
                   option("gamma_inv", &I::gamma_inv,
                          "Γ⁻¹, the inverse of diag Γ of eq. 23 [N·m·rad per unit of p²], (m,)"),
                   option("p0", &I::p0, "p̂(0), the initial parameter estimate [units of p], (m,)"),
                   option("lambda1", &I::lambda1, "λ₁ of eqs. 20, 21 [1/s]"),
                   option("lambda2", &I::lambda2, "λ₂ of eqs. 20, 21 [m/(N·s²) = 1/kg]"),
                   option("adapt", &I::adapt, "false freezes p̂ (eq. 23 off) [-]"),
                   option("kd_space", &I::kd_space, "where K_D acts in eq. 22 (DampingSpace) [-]"),
                   option("integral_scale", &I::integral_scale,
                          "multiplies λ₂ on ∫Δf in eq. 20 [-]"),
                   option("integral_leak", &I::integral_leak, "leak rate of ∫Δf [1/s] (0: none)"),
                   option("integral_hold_below", &I::integral_hold_below,
                          "∫Δf is held while |S f| ≤ this [N] (0: never held)"),
                   option("integral_rule", &I::integral_rule,
                          "the discretization of ∫Δf in eq. 20 (Rule) [-]"),
                   option("adaptation_rule", &I::adaptation_rule,
                          "the discretization of p̂ in eq. 23 (Rule) [-]"),
                   option("null_space", &I::null_space, "the posture task of a redundant arm"),
                   option("damping", &I::damping,
                          "λ of the damped least squares J⁺ [m] (0: exact inverse)"));
  using B = BaselineOptions;
  bind_law<Baseline, B>(m, "Baseline", "controllers/baseline.py.",
                        option("Kp", &B::Kp, "K_p, the task stiffness per unit mass [1/s²], (n,)"),
                        option("Kv", &B::Kv, "K_v, the task damping per unit mass [1/s], (n,)"),
                        option("null_space", &B::null_space, "the posture task of a redundant arm"),
                        option("damping", &B::damping,
                               "λ of the damped least squares J⁺ [m] (0: exact inverse)"));
  using Im = ImpedanceOptions;
  bind_law<Impedance, Im>(m, "Impedance", "controllers/impedance.py.",
                          option("K", &Im::K,
                                 "K, the task stiffness per axis [N/m | N·m/rad], (n,)"),
                          option("D", &Im::D,
                                 "D, the task damping per axis [N·s/m | N·m·s/rad], (n,)"),
                          option("coriolis", &Im::coriolis, "add the believed C(q, q̇) q̇ [-]"),
                          option("force_feedforward", &Im::force_feedforward,
                                 "add Jᵀ f_d [-]"));
  using Ad = AdmittanceOptions;
  bind_law<Admittance, Ad>(m, "Admittance", "controllers/admittance.py.",
                           option("inner_bandwidth", &Ad::inner_bandwidth,
                                  "ω of the inner joint PD [rad/s]"),
                           option("zoh", &Ad::zoh,
                                  "per axis, the exact step z_k = Φ z_{k−1} + Γ u of "
                                  "M ẍ_a + D ẋ_a + K x_a = u held over T_s, z = (x_a [m | rad], "
                                  "ẋ_a [m/s | rad/s]), u = f_d − f_e [N]: "
                                  "(Φ₀₀, Φ₀₁, Φ₁₀, Φ₁₁, Γ₀, Γ₁), (n, 6)"),
                           option("ik_gain", &Ad::ik_gain,
                                  "k_ik, the gain of the inverse kinematics of x_r [1/s]"),
                           option("integral_rule", &Ad::integral_rule,
                                  "the force held over each period (Rule) [-]"));
  using Pa = ParallelOptions;
  bind_law<Parallel, Pa>(m, "Parallel", "controllers/parallel.py.",
                         option("Kp", &Pa::Kp,
                                "K_p, the position stiffness per unit mass [1/s²], (n,)"),
                         option("Kd", &Pa::Kd,
                                "K_d, the position damping per unit mass [1/s], (n,)"),
                         option("KF", &Pa::KF,
                                "K_F, the force error's proportional compliance [m/N]"),
                         option("KI", &Pa::KI,
                                "K_I, the force error's integral compliance [m/(N·s)]"),
                         option("integral_rule", &Pa::integral_rule,
                                "the discretization of ∫Δf (Rule) [-]"));
  using Hy = HybridOptions;
  bind_law<Hybrid, Hy>(m, "Hybrid", "controllers/hybrid.py.",
                       option("Kp", &Hy::Kp, "K_P, the position gain per unit mass [1/s²], (n,)"),
                       option("Kd", &Hy::Kd, "K_D, the position damping per unit mass [1/s], (n,)"),
                       option("KF", &Hy::KF, "K_F, the force error's proportional gain [-]"),
                       option("KI", &Hy::KI, "K_I, the force error's integral gain [1/s]"),
                       option("Kv", &Hy::Kv, "K_v, the active damping along the force direction [1/s]"),
                       option("integral_rule", &Hy::integral_rule,
                              "the discretization of ∫Δf (Rule) [-]"));
  using SC = SerajiColbertOptions;
  bind_law<SerajiColbert, SC>(m, "SerajiColbert", "controllers/seraji_colbert.py.",
                              option("K", &SC::K, "K, the task stiffness per axis [N/m], (n,)"),
                              option("D", &SC::D, "D, the task damping per axis [N·s/m], (n,)"),
                              option("kp", &SC::kp,
                                     "k_p, the force error's proportional compliance [m/N]"),
                              option("ki", &SC::ki,
                                     "k_i, the force error's integral compliance [m/(N·s)]"),
                              option("integral_rule", &SC::integral_rule,
                                     "the discretization of ∫Δf (Rule) [-]"));
}

}  // namespace impedance_lab
