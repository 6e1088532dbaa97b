// impedance_lab._engine.controllers: Sample, Target, the Controller base (subclassable from
// Python: a trampoline) and one class per law with its options.
#include <nanobind/trampoline.h>

#include <deque>
#include <string>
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

// One option of a law: its Python name and the member it sets.
template <typename Options, typename T>
std::pair<const char*, T Options::*> option(const char* name, T Options::*member) {
  return {name, member};
}

// A law and its options struct, in one statement: bind_law<Law, LawOptions>(m, "Law", doc,
// option("gain", &LawOptions::gain), …) binds LawOptions (default-constructible, one
// read-write attribute per option) and Law(robot, dt, options).
template <typename Law, typename Options, typename... Fields>
void bind_law(nb::module_& m, const char* name, const char* doc, Fields... fields) {
  static std::deque<std::string> names;  // the options' type names outlive the module's init
  names.push_back(std::string(name) + "Options");
  nb::class_<Options> cls(m, names.back().c_str());
  cls.def(nb::init<>());
  (cls.def_rw(fields.first, fields.second), ...);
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
      IL_RW(NullSpace, active) IL_RW(NullSpace, posture) IL_RW(NullSpace, stiffness)
      IL_RW(NullSpace, damping);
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
  bind_law<DAC, D>(m, "DAC", "controllers/dac.py, eqs. 8–14.", option("K1", &D::K1),
                   option("Lambda", &D::Lambda), option("alpha0", &D::alpha0),
                   option("alpha1", &D::alpha1), option("beta", &D::beta),
                   option("f_a0", &D::f_a0), option("A0", &D::A0), option("B0", &D::B0),
                   option("K_a0", &D::K_a0), option("null_space", &D::null_space),
                   option("damping", &D::damping),
                   option("adaptation_rule", &D::adaptation_rule));
  nb::enum_<DampingSpace>(m, "DampingSpace", "Where K_D acts in eq. 22.")
      .value("task", DampingSpace::task).value("paper", DampingSpace::paper)
      .value("joint", DampingSpace::joint);
  using I = IACOptions;
  bind_law<IAC, I>(m, "IAC", "controllers/iac.py, eqs. 15–23.",
                   option("parameterization", &I::parameterization), option("K_D", &I::K_D),
                   option("gamma_inv", &I::gamma_inv), option("p0", &I::p0),
                   option("lambda1", &I::lambda1), option("lambda2", &I::lambda2),
                   option("adapt", &I::adapt), option("kd_space", &I::kd_space),
                   option("integral_scale", &I::integral_scale),
                   option("integral_leak", &I::integral_leak),
                   option("integral_hold_below", &I::integral_hold_below),
                   option("integral_rule", &I::integral_rule),
                   option("adaptation_rule", &I::adaptation_rule),
                   option("null_space", &I::null_space), option("damping", &I::damping));
  using B = BaselineOptions;
  bind_law<Baseline, B>(m, "Baseline", "controllers/baseline.py.", option("Kp", &B::Kp),
                        option("Kv", &B::Kv), option("null_space", &B::null_space),
                        option("damping", &B::damping));
  using Im = ImpedanceOptions;
  bind_law<Impedance, Im>(m, "Impedance", "controllers/impedance.py.", option("K", &Im::K),
                          option("D", &Im::D), option("coriolis", &Im::coriolis),
                          option("force_feedforward", &Im::force_feedforward));
  using Ad = AdmittanceOptions;
  bind_law<Admittance, Ad>(m, "Admittance", "controllers/admittance.py.",
                           option("inner_bandwidth", &Ad::inner_bandwidth),
                           option("zoh", &Ad::zoh), option("ik_gain", &Ad::ik_gain),
                           option("integral_rule", &Ad::integral_rule));
  using Pa = ParallelOptions;
  bind_law<Parallel, Pa>(m, "Parallel", "controllers/parallel.py.", option("Kp", &Pa::Kp),
                         option("Kd", &Pa::Kd), option("KF", &Pa::KF), option("KI", &Pa::KI),
                         option("integral_rule", &Pa::integral_rule));
  using Hy = HybridOptions;
  bind_law<Hybrid, Hy>(m, "Hybrid", "controllers/hybrid.py.", option("Kp", &Hy::Kp),
                       option("Kd", &Hy::Kd), option("KF", &Hy::KF), option("KI", &Hy::KI),
                       option("Kv", &Hy::Kv), option("integral_rule", &Hy::integral_rule));
  using SC = SerajiColbertOptions;
  bind_law<SerajiColbert, SC>(m, "SerajiColbert", "controllers/seraji_colbert.py.",
                              option("K", &SC::K), option("D", &SC::D), option("kp", &SC::kp),
                              option("ki", &SC::ki),
                              option("integral_rule", &SC::integral_rule));
}

}  // namespace impedance_lab
