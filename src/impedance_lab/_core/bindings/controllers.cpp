// impedance_lab._engine.controllers: Sample, Target, the Controller base (subclassable from
// Python: a trampoline) and one class per law with its options.
#include <nanobind/trampoline.h>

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
  NB_TRAMPOLINE(Controller, 3);
  void reset(const Sample& sample, const Target& target) override {
    NB_OVERRIDE(reset, sample, target);
  }
  Vec compute(const Sample& sample, const Target& target) override {
    NB_OVERRIDE_PURE(compute, sample, target);
  }
  Vec states() const override { NB_OVERRIDE(states); }
  bool needs_gil() const override { return true; }
};

template <typename Law, typename Options>
void bind_law(nb::module_& m, const char* name, const char* doc) {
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

void init_options(nb::module_& m) {
  nb::class_<DACOptions>(m, "DACOptions").def(nb::init<>())
      IL_RW(DACOptions, K1) IL_RW(DACOptions, Lambda) IL_RW(DACOptions, alpha0)
      IL_RW(DACOptions, alpha1) IL_RW(DACOptions, beta) IL_RW(DACOptions, f_a0)
      IL_RW(DACOptions, A0) IL_RW(DACOptions, B0) IL_RW(DACOptions, K_a0) IL_RW(DACOptions, null_space)
      IL_RW(DACOptions, damping);
  nb::enum_<DampingSpace>(m, "DampingSpace", "Where K_D acts in eq. 22.")
      .value("task", DampingSpace::task).value("paper", DampingSpace::paper)
      .value("joint", DampingSpace::joint);
  nb::class_<IACOptions>(m, "IACOptions").def(nb::init<>())
      IL_RW(IACOptions, parameterization) IL_RW(IACOptions, K_D) IL_RW(IACOptions, gamma_inv)
      IL_RW(IACOptions, p0) IL_RW(IACOptions, lambda1) IL_RW(IACOptions, lambda2)
      IL_RW(IACOptions, adapt) IL_RW(IACOptions, kd_space) IL_RW(IACOptions, integral_scale)
      IL_RW(IACOptions, integral_leak) IL_RW(IACOptions, integral_hold_below)
      IL_RW(IACOptions, null_space) IL_RW(IACOptions, damping);
  nb::class_<BaselineOptions>(m, "BaselineOptions").def(nb::init<>())
      IL_RW(BaselineOptions, Kp) IL_RW(BaselineOptions, Kv) IL_RW(BaselineOptions, null_space)
      IL_RW(BaselineOptions, damping);
  nb::class_<ImpedanceOptions>(m, "ImpedanceOptions").def(nb::init<>())
      IL_RW(ImpedanceOptions, K) IL_RW(ImpedanceOptions, D) IL_RW(ImpedanceOptions, coriolis)
      IL_RW(ImpedanceOptions, force_feedforward);
  nb::class_<AdmittanceOptions>(m, "AdmittanceOptions").def(nb::init<>())
      IL_RW(AdmittanceOptions, inner_bandwidth) IL_RW(AdmittanceOptions, zoh)
      IL_RW(AdmittanceOptions, ik_gain);
  nb::class_<ParallelOptions>(m, "ParallelOptions").def(nb::init<>())
      IL_RW(ParallelOptions, Kp) IL_RW(ParallelOptions, Kd) IL_RW(ParallelOptions, KF)
      IL_RW(ParallelOptions, KI);
  nb::class_<HybridOptions>(m, "HybridOptions").def(nb::init<>())
      IL_RW(HybridOptions, Kp) IL_RW(HybridOptions, Kd) IL_RW(HybridOptions, KF)
      IL_RW(HybridOptions, KI) IL_RW(HybridOptions, Kv);
  nb::class_<SerajiColbertOptions>(m, "SerajiColbertOptions").def(nb::init<>())
      IL_RW(SerajiColbertOptions, K) IL_RW(SerajiColbertOptions, D)
      IL_RW(SerajiColbertOptions, kp) IL_RW(SerajiColbertOptions, ki);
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
  init_options(m);
  nb::class_<Controller, PyController>(
      m, "Controller",
      "The inner-loop controller. Subclass it in Python (call super().__init__(robot, dt), "
      "define compute(sample, target) -> tau, optionally reset and states) and the compiled "
      "loop runs it; the sample and target it receives are views valid during the call only.")
      .def(nb::init<std::shared_ptr<Robot>, double>(), nb::arg("robot"), nb::arg("dt"))
      .def("reset", &Controller::reset, nb::arg("sample"), nb::arg("target"))
      .def("compute", &Controller::compute, nb::arg("sample"), nb::arg("target"))
      .def("states", &Controller::states)
      .def_prop_ro("robot", &Controller::robot)
      .def_prop_ro("dt", &Controller::dt);
  bind_law<DAC, DACOptions>(m, "DAC", "controllers/dac.py, eqs. 8–14.");
  bind_law<IAC, IACOptions>(m, "IAC", "controllers/iac.py, eqs. 15–23.");
  bind_law<Baseline, BaselineOptions>(m, "Baseline", "controllers/baseline.py.");
  bind_law<Impedance, ImpedanceOptions>(m, "Impedance", "controllers/impedance.py.");
  bind_law<Admittance, AdmittanceOptions>(m, "Admittance", "controllers/admittance.py.");
  bind_law<Parallel, ParallelOptions>(m, "Parallel", "controllers/parallel.py.");
  bind_law<Hybrid, HybridOptions>(m, "Hybrid", "controllers/hybrid.py.");
  bind_law<SerajiColbert, SerajiColbertOptions>(m, "SerajiColbert",
                                                "controllers/seraji_colbert.py.");
}

}  // namespace impedance_lab
