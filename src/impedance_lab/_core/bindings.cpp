// nanobind module impedance_lab._engine: the compiled loop of engine.hpp. Wrapped, validated
// and documented by impedance_lab/simulation/compiled.py; not meant to be called directly.
#include <nanobind/nanobind.h>
#include <nanobind/eigen/dense.h>
#include <nanobind/stl/string.h>

#include <pinocchio/config.hpp>

#include "engine.hpp"

namespace nb = nanobind;
using namespace impedance_lab;

#define RW(Class, field) .def_rw(#field, &Class::field)
#define RO(Class, field) .def_ro(#field, &Class::field)

NB_MODULE(_engine, m) {
  m.doc() = "The compiled closed loop of impedance_lab (C++ over Pinocchio); see "
            "impedance_lab.simulation.compiled.";
  m.attr("PINOCCHIO_VERSION") = PINOCCHIO_VERSION;

  nb::class_<RobotSpec>(m, "RobotSpec", "A fixed-base arm joint by joint, its tool and task rows.")
      .def(nb::init<>())
      RW(RobotSpec, parents) RW(RobotSpec, kinds) RW(RobotSpec, axes) RW(RobotSpec, rotations)
      RW(RobotSpec, translations) RW(RobotSpec, masses) RW(RobotSpec, levers)
      RW(RobotSpec, inertias) RW(RobotSpec, armature) RW(RobotSpec, gravity)
      RW(RobotSpec, tool_joint) RW(RobotSpec, tool_rotation) RW(RobotSpec, tool_translation)
      RW(RobotSpec, lin_rows) RW(RobotSpec, ang_rows) RW(RobotSpec, rotation_reference);

  nb::class_<Settings>(m, "Settings", "One run: tables, gains and bounds (SI units).")
      .def(nb::init<>())
      RW(Settings, steps) RW(Settings, dt) RW(Settings, substeps) RW(Settings, q0)
      RW(Settings, dq0) RW(Settings, has_wall) RW(Settings, normal) RW(Settings, offset)
      RW(Settings, wall_damping) RW(Settings, stiffness_sample) RW(Settings, stiffness_stage)
      RW(Settings, has_joint_friction) RW(Settings, friction_viscous)
      RW(Settings, friction_coulomb) RW(Settings, friction_slip_speed) RW(Settings, sensor_kinds)
      RW(Settings, sensor_params) RW(Settings, sensor_noise) RW(Settings, sensor_uniform)
      RW(Settings, actuator_kinds) RW(Settings, actuator_params) RW(Settings, x_d) RW(Settings, dx_d) RW(Settings, ddx_d)
      RW(Settings, f_d) RW(Settings, push_direction) RW(Settings, M_d) RW(Settings, B_d)
      RW(Settings, K_d) RW(Settings, selection) RW(Settings, controller) RW(Settings, K1)
      RW(Settings, Lambda) RW(Settings, alpha0) RW(Settings, alpha1) RW(Settings, beta)
      RW(Settings, regressor) RW(Settings, map_inertial) RW(Settings, map_gravity)
      RW(Settings, columns) RW(Settings, K_D) RW(Settings, gamma_inv) RW(Settings, p0)
      RW(Settings, lambda1) RW(Settings, lambda2) RW(Settings, adapt) RW(Settings, kd_space)
      RW(Settings, integral_scale) RW(Settings, integral_leak)
      RW(Settings, integral_hold_below) RW(Settings, Kp) RW(Settings, Kv)
      RW(Settings, max_joint_speed) RW(Settings, max_torque) RW(Settings, min_singular_value)
      RW(Settings, check_limits) RW(Settings, lower) RW(Settings, upper) RW(Settings, limited)
      RW(Settings, wall_plain) RW(Settings, point) RW(Settings, friction) RW(Settings, slip_speed)
      RW(Settings, retreat_sample) RW(Settings, retreat_stage) RW(Settings, feature_along)
      RW(Settings, feature_start) RW(Settings, feature_end) RW(Settings, feature_depth)
      RW(Settings, has_null_space) RW(Settings, posture) RW(Settings, null_stiffness)
      RW(Settings, null_damping) RW(Settings, singularity_damping) RW(Settings, K_task)
      RW(Settings, D_task) RW(Settings, coriolis) RW(Settings, force_feedforward) RW(Settings, Kd)
      RW(Settings, KF) RW(Settings, KI) RW(Settings, Kv_force) RW(Settings, Kp_joint)
      RW(Settings, Kv_joint) RW(Settings, admittance_zoh) RW(Settings, ik_gain);

  nb::class_<Log>(m, "Log", "The log of one run and how it ended.")
      RO(Log, q) RO(Log, dq) RO(Log, tau) RO(Log, tau_applied) RO(Log, x) RO(Log, dx) RO(Log, x_t) RO(Log, dx_t)
      RO(Log, f_measured) RO(Log, f_e) RO(Log, f_friction) RO(Log, states) RO(Log, controller_seconds)
      RO(Log, code) RO(Log, last) RO(Log, step) RO(Log, joint) RO(Log, value) RO(Log, q_stop)
      RO(Log, loop_seconds);

  nb::class_<Probe>(m, "Probe", "One-call results of the compiled robot (for tests).")
      RO(Probe, aba) RO(Probe, rnea) RO(Probe, jacobian) RO(Probe, jacobian_dot)
      RO(Probe, position) RO(Probe, regressor);

  m.def(
      "simulate",
      [](const RobotSpec& plant, const RobotSpec& model, const Settings& settings) {
        Log log;
        {
          nb::gil_scoped_release release;  // other Python threads (Dask workers) run meanwhile
          log = simulate(plant, model, settings, [] {
            nb::gil_scoped_acquire acquire;  // run Python's signal handlers (Ctrl-C, SIGTERM)
            return PyErr_CheckSignals() != 0;
          });
        }
        if (log.code == kInterrupted) throw nb::python_error();  // re-raise the handler's
        return log;
      },
      nb::arg("plant"), nb::arg("model"), nb::arg("settings"),
      "Run the closed loop; the inputs must come validated from compiled.py. A signal handler "
      "that raises (KeyboardInterrupt, SystemExit) stops the loop within 1000 periods.");
  m.attr("INTERRUPTED") = static_cast<int>(kInterrupted);
  m.def("probe", &probe, nb::arg("robot"), nb::arg("q"), nb::arg("dq"), nb::arg("tau"),
        "ABA, RNEA, task kinematics and the regressor of the compiled robot at one state.");
}
