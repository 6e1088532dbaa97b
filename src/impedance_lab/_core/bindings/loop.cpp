// impedance_lab._engine.loop: the plant, the outer loop, the stop record and the closed loop.
#include "impedance_lab/loop.hpp"

#include "bindings.hpp"

namespace impedance_lab {

namespace {

Log run(Loop& loop) {
  if (loop.controller && loop.controller->needs_gil()) {  // a Python controller: keep the GIL
    Log log = simulate(loop, [] { return PyErr_CheckSignals() != 0; });
    if (log.stop.kind == StopKind::interrupted) throw nb::python_error();
    return log;
  }
  Log log;
  {
    nb::gil_scoped_release release;  // other Python threads (Dask workers) run meanwhile
    log = simulate(loop, [] {
      nb::gil_scoped_acquire acquire;  // run Python's signal handlers (Ctrl-C, SIGTERM)
      return PyErr_CheckSignals() != 0;
    });
  }
  if (log.stop.kind == StopKind::interrupted) throw nb::python_error();  // re-raise the handler's
  return log;
}

void init_parts(nb::module_& m) {
  nb::class_<PlantOptions>(m, "PlantOptions").def(nb::init<>()) IL_RW(PlantOptions, substeps);
  nb::class_<Plant>(m, "Plant", "simulation/plant.py: the arm, its contact law, RK4.")
      .def(nb::init<std::shared_ptr<Robot>, std::shared_ptr<ContactLaw>,
                    std::vector<std::shared_ptr<JointForce>>, const PlantOptions&,
                    std::vector<std::shared_ptr<ExternalWrench>>>(),
           nb::arg("robot"), nb::arg("contact").none(), nb::arg("joint_forces"),
           nb::arg("options"), nb::arg("wrenches") = std::vector<std::shared_ptr<ExternalWrench>>());
  nb::class_<OuterLoopOptions>(m, "OuterLoopOptions").def(nb::init<>())
      IL_RW(OuterLoopOptions, M_d) IL_RW(OuterLoopOptions, B_d) IL_RW(OuterLoopOptions, K_d)
      IL_RW(OuterLoopOptions, selection) IL_RW(OuterLoopOptions, turning);
  nb::class_<OuterLoop>(m, "OuterLoop", "outer_loop.py HybridImpedance, eqs. 4–7.")
      .def(nb::init<std::shared_ptr<Robot>, double, const OuterLoopOptions&>(), nb::arg("robot"),
           nb::arg("dt"), nb::arg("options"));
  nb::class_<Tables>(m, "Tables", "x_d(t), f_d(t) tabulated at the samples.").def(nb::init<>())
      IL_RW(Tables, x_d) IL_RW(Tables, dx_d) IL_RW(Tables, ddx_d) IL_RW(Tables, f_d)
      IL_RW(Tables, push_direction);
  nb::class_<Limits>(m, "Limits", "Divergence bounds and joint ranges.").def(nb::init<>())
      IL_RW(Limits, max_joint_speed) IL_RW(Limits, max_torque) IL_RW(Limits, min_singular_value)
      IL_RW(Limits, check_joint_limits) IL_RW(Limits, lower) IL_RW(Limits, upper)
      IL_RW(Limits, limited);
}

}  // namespace

void init_loop(nb::module_& m) {
  init_parts(m);
  nb::enum_<StopKind>(m, "StopKind", "Why a run ended.")
      .value("ok", StopKind::ok).value("singular", StopKind::singular)
      .value("torque_nonfinite", StopKind::torque_nonfinite)
      .value("torque_bound", StopKind::torque_bound)
      .value("state_nonfinite", StopKind::state_nonfinite)
      .value("speed_bound", StopKind::speed_bound).value("joint_limit", StopKind::joint_limit)
      .value("interrupted", StopKind::interrupted);
  nb::class_<Stop>(m, "Stop", "How a run ended: kind, t [s], joint, value, q [rad].")
      IL_RW(Stop, kind) IL_RW(Stop, t) IL_RW(Stop, joint) IL_RW(Stop, value) IL_RW(Stop, q);
  nb::class_<Loop>(m, "Loop", "The parts of one run, composed.").def(nb::init<>())
      IL_RW(Loop, steps) IL_RW(Loop, dt) IL_RW(Loop, q0) IL_RW(Loop, dq0) IL_RW(Loop, plant)
      IL_RW(Loop, robot) IL_RW(Loop, sensor) IL_RW(Loop, outer) IL_RW(Loop, controller)
      IL_RW(Loop, actuator) IL_RW(Loop, tables) IL_RW(Loop, limits);
  nb::class_<Log>(m, "Log", "The log of one run, one row per sample, and its stop.")
      IL_RW(Log, q) IL_RW(Log, dq) IL_RW(Log, tau) IL_RW(Log, tau_applied) IL_RW(Log, x)
      IL_RW(Log, dx) IL_RW(Log, x_t) IL_RW(Log, dx_t) IL_RW(Log, f_measured) IL_RW(Log, f_e)
      IL_RW(Log, f_friction) IL_RW(Log, push) IL_RW(Log, states) IL_RW(Log, controller_seconds)
      IL_RW(Log, last) IL_RW(Log, stop) IL_RW(Log, loop_seconds);
  m.def("simulate", &run, nb::arg("loop"),
        "Run the closed loop. A signal handler that raises (KeyboardInterrupt, SystemExit) "
        "stops it within 1000 periods.");
}

}  // namespace impedance_lab
