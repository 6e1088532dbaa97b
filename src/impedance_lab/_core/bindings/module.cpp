// nanobind module impedance_lab._engine: the compiled engine's laws and loop. Wrapped and
// validated by impedance_lab/simulation/compiled.py and the plug-ins' to_compiled methods.
#include <pinocchio/config.hpp>

#include "bindings.hpp"

using namespace impedance_lab;

NB_MODULE(_engine, m) {
  m.doc() = "The compiled closed loop of impedance_lab (C++ over Pinocchio): its robot, laws "
            "and loop, one submodule each; see impedance_lab.simulation.compiled.";
  m.attr("PINOCCHIO_VERSION") = PINOCCHIO_VERSION;
  nb::module_ robot = m.def_submodule("robot", "Pinocchio's model of a robot, its task and probes.");
  init_robot(robot);
  nb::module_ controllers = m.def_submodule(
      "controllers", "The inner-loop controllers (controllers/*.py), one class per law.");
  init_controllers(controllers);
  nb::module_ stages = m.def_submodule(
      "stages", "Sensor and actuator stages, the contact law and the joint forces.");
  init_stages(stages);
  nb::module_ loop = m.def_submodule("loop", "The plant, the outer loop and the closed loop.");
  init_loop(loop);
  init_mujoco(loop);
}
