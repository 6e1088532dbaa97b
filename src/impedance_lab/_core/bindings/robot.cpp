// impedance_lab._engine.robot: RobotSpec and Robot.
#include "impedance_lab/robot.hpp"

#include <nanobind/stl/map.h>
#include <nanobind/stl/tuple.h>

#include "bindings.hpp"

namespace impedance_lab {

void init_robot(nb::module_& m) {
  nb::class_<RobotSpec>(m, "RobotSpec",
                        "A robot as Pinocchio's model field by field, its tool frame and task "
                        "rows (RobotModel.compiled_spec).")
      .def(nb::init<>())
      IL_RW(RobotSpec, name) IL_RW(RobotSpec, joint_names) IL_RW(RobotSpec, joint_types)
      IL_RW(RobotSpec, parents) IL_RW(RobotSpec, joint_axes) IL_RW(RobotSpec, joint_placements)
      IL_RW(RobotSpec, inertias) IL_RW(RobotSpec, nbodies) IL_RW(RobotSpec, vectors)
      IL_RW(RobotSpec, gravity) IL_RW(RobotSpec, frame_names) IL_RW(RobotSpec, frame_types)
      IL_RW(RobotSpec, frame_parent_joints) IL_RW(RobotSpec, frame_parent_frames)
      IL_RW(RobotSpec, frame_placements) IL_RW(RobotSpec, frame_inertias)
      IL_RW(RobotSpec, tool_frame) IL_RW(RobotSpec, lin_rows) IL_RW(RobotSpec, ang_rows)
      IL_RW(RobotSpec, rotation_reference);

  nb::class_<Robot>(m, "Robot", "Pinocchio's model rebuilt from a RobotSpec (SI units).")
      .def(nb::init<const RobotSpec&>(), nb::arg("spec"))
      .def(
          "copy", [](const Robot& r) { return std::make_shared<Robot>(r); },
          "An independent robot of the same model (the model copied, its data fresh), as "
          "Robot(spec) of the spec it was built from gives.")
      .def_prop_ro("nq", &Robot::nq)
      .def_prop_ro("nv", &Robot::nv)
      .def_prop_ro("n", &Robot::n, "task dimension")
      .def(
          "kinematics",
          [](Robot& r, const Vec& q, const Vec& dq) {
            require(q.size() == r.nq() && dq.size() == r.nv(), "q or dq has the wrong size");
            Vec x(r.n());
            Mat J(r.n(), r.nv()), dJ(r.n(), r.nv());
            r.kinematics(q, dq, x, J, dJ);
            return std::make_tuple(x, J, dJ);
          },
          nb::arg("q"), nb::arg("dq"), "Task x, J, J̇ at (q, q̇).")
      .def("aba", &Robot::aba, nb::arg("q"), nb::arg("v"), nb::arg("tau"), "q̈ [rad/s²].")
      .def("rnea", &Robot::rnea, nb::arg("q"), nb::arg("dq"), nb::arg("ddq"), "τ [N·m].")
      .def("mass_matrix", &Robot::mass_matrix, nb::arg("q"))
      .def("coriolis_matrix", &Robot::coriolis_matrix, nb::arg("q"), nb::arg("dq"))
      .def("gravity_torque", &Robot::gravity_torque, nb::arg("q"))
      .def("inertial_regressor", &Robot::inertial_regressor, nb::arg("q"), nb::arg("v"),
           nb::arg("w"), nb::arg("a"), "M a + C(q, v) w as a regressor, gravity off.")
      .def("gravity_regressor", &Robot::gravity_regressor, nb::arg("q"))
      .def("difference", &Robot::difference, nb::arg("a"), nb::arg("b"), "a ⊖ b in task space.")
      .def("model_spec", &Robot::model_spec,
           "The C++ model read back field by field (for the tests' comparison).")
      .def("model_structure", &Robot::model_structure,
           "What Model::addJoint derived (idx_qs, children, supports, …; a scalar as [[n]]).");
}

}  // namespace impedance_lab
