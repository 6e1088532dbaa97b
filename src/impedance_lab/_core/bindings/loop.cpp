// impedance_lab._engine.loop: the plant, the outer loop, the stop record and the closed loop.
#include "impedance_lab/loop.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <exception>
#include <mutex>
#include <set>
#include <thread>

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

// The parts a run writes to (Pinocchio's Data of a robot, a law's, a stage's or the outer
// loop's state): no two loops of a batch may share one.
std::set<const void*> parts(const Loop& L) {
  std::set<const void*> p{L.plant.get(), L.robot.get(), L.outer.get(), L.controller.get()};
  if (L.plant) {
    p.insert(&L.plant->robot());
    p.insert(L.plant->contact());
  }
  if (L.controller) p.insert(L.controller->robot().get());
  for (const auto& s : L.sensor) p.insert(s.get());
  for (const auto& s : L.actuator) p.insert(s.get());
  p.erase(nullptr);
  return p;
}

// simulate() of every loop, on `threads` C++ threads (each loop on one of them, taken in
// order as threads come free), without the GIL: a loop's result does not depend on the
// thread that ran it or on the others, so each log equals simulate(loop) bit for bit. The
// calling thread waits, taking the GIL every 50 ms to run Python's signal handlers; one that
// raises stops every run within 1000 periods and is re-raised here.
std::vector<Log> run_batch(const std::vector<Loop*>& loops, int threads) {
  require(threads >= 1, "threads must be >= 1");
  std::set<const void*> seen;
  for (const Loop* L : loops) {
    require(L != nullptr, "a missing loop in the batch");
    require(!L->controller || !L->controller->needs_gil(),
            "a loop with a Python controller runs with simulate(), not in a batch");
    for (const void* part : parts(*L)) {
      require(seen.insert(part).second,
              "two loops of the batch share a part (a robot, plant, stage or controller): "
              "prepare each experiment apart");
    }
  }
  const std::size_t n = loops.size();
  std::vector<Log> logs(n);
  std::vector<std::exception_ptr> errors(n);
  std::atomic<std::size_t> next{0};
  std::atomic<bool> stop{false};
  std::size_t finished = 0;
  std::mutex mutex;
  std::condition_variable done;
  {
    nb::gil_scoped_release release;
    auto work = [&] {
      for (std::size_t i; (i = next++) < n;) {
        try {
          logs[i] = simulate(*loops[i], [&stop] { return stop.load(); });
        } catch (...) {
          errors[i] = std::current_exception();
        }
        const std::lock_guard<std::mutex> lock(mutex);
        if (++finished == n) done.notify_one();
      }
    };
    std::vector<std::thread> pool;
    const std::size_t count = std::min<std::size_t>(static_cast<std::size_t>(threads), n);
    for (std::size_t t = 0; t < count; ++t) pool.emplace_back(work);
    std::unique_lock<std::mutex> lock(mutex);
    while (finished < n) {
      if (done.wait_for(lock, std::chrono::milliseconds(50), [&] { return finished == n; })) break;
      lock.unlock();
      {
        nb::gil_scoped_acquire acquire;
        if (PyErr_CheckSignals() != 0) stop = true;  // the error stays set until re-raised
      }
      lock.lock();
    }
    lock.unlock();
    for (auto& thread : pool) thread.join();
  }
  if (stop) throw nb::python_error();
  for (const auto& error : errors) {
    if (error) std::rethrow_exception(error);
  }
  return logs;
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
           nb::arg("dt"), nb::arg("options"))
      .def("state", &OuterLoop::state, "x_t, ẋ_t, as HybridImpedance.state().")
      .def("set_state", &OuterLoop::set_state, nb::arg("z"));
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
  nb::class_<Stepper>(m, "Stepper",
                      "One period at a time from any state (simulation/period_map.py).")
      .def(nb::init<const Loop&, bool>(), nb::arg("loop"), nb::arg("bounded"))
      .def_prop_ro("size", &Stepper::size)
      .def("sizes", &Stepper::sizes,
           "The state size of the plant, controller, outer loop, each sensor and actuator stage.")
      .def("state", &Stepper::state)
      .def("set_state", &Stepper::set_state, nb::arg("z"))
      .def("period", &Stepper::period, nb::arg("k"),
           "Period k from the current state; False when it stopped.")
      .def("step", &Stepper::step, nb::arg("k"), nb::arg("z"), "set_state(z), period(k), state().");
  m.def("simulate", &run, nb::arg("loop"),
        "Run the closed loop. A signal handler that raises (KeyboardInterrupt, SystemExit) "
        "stops it within 1000 periods.");
  m.def("simulate_batch", &run_batch, nb::arg("loops"), nb::arg("threads"),
        "Run each loop as simulate() does, on `threads` C++ threads without the GIL; the logs "
        "in the loops' order, each equal to simulate(loop) bit for bit. The loops must share "
        "no part (prepare each experiment apart) and have compiled controllers. A signal "
        "handler that raises stops every run within 1000 periods.");
}

}  // namespace impedance_lab
