// impedance_lab._engine.loop.MujocoPlant: MuJoCo's plant stepped from C++ (mujoco_plant.hpp).
#include "impedance_lab/plant/mujoco_plant.hpp"

#include <nanobind/stl/pair.h>

#include "bindings.hpp"

namespace impedance_lab {

void init_mujoco(nb::module_& m) {
  m.def("mujoco_header_version", &mujoco_header_version,
        "The mjVERSION_HEADER of MuJoCo's headers the engine was built with (4002000: 4.2.0); "
        "0: built without them (MujocoPlant then refuses to build).");
  nb::class_<MujocoPlantOptions>(m, "MujocoPlantOptions").def(nb::init<>())
      IL_RW_DOC(MujocoPlantOptions, library, "the libmujoco file Python's mujoco loaded")
      IL_RW_DOC(MujocoPlantOptions, model, "mjModel* (MjModel._address) [-]")
      IL_RW_DOC(MujocoPlantOptions, data, "mjData* (MjData._address) [-]")
      IL_RW_DOC(MujocoPlantOptions, qpos, "the address of data.qpos, to check the layout [-]")
      IL_RW_DOC(MujocoPlantOptions, substeps, "MuJoCo steps per control period [-]")
      IL_RW_DOC(MujocoPlantOptions, dt, "T_s [s]")
      IL_RW_DOC(MujocoPlantOptions, site, "the tool site's id [-]")
      IL_RW_DOC(MujocoPlantOptions, plane, "the wall geom's id, -1 without a wall [-]")
      IL_RW_DOC(MujocoPlantOptions, matched, "write the matched solref at each sample [-]")
      IL_RW_DOC(MujocoPlantOptions, stiffness, "solref[0] = −K_e(t_k)(1 − d)Â per sample, (N + 1,)")
      IL_RW_DOC(MujocoPlantOptions, damping, "solref[1] = −B_e(1 − d)Â")
      IL_RW_DOC(MujocoPlantOptions, plane_pos,
                "the plane geom's position per sample [m], (N + 1, 3); 0 rows: fixed")
      IL_RW_DOC(MujocoPlantOptions, fixed_normal, "n is `normal` (a plane), else n(p) [-]")
      IL_RW_DOC(MujocoPlantOptions, normal, "the plane's outward unit normal [-], (3,)")
      IL_RW_DOC(MujocoPlantOptions, coord_q, "per joint, its idx_q in Pinocchio's q [-]")
      IL_RW_DOC(MujocoPlantOptions, coord_nq, "per joint, its nq in Pinocchio's q (1, 2) [-]")
      IL_RW_DOC(MujocoPlantOptions, push_bodies, "MuJoCo body ids of the disturbed frames [-]")
      IL_RW_DOC(MujocoPlantOptions, pushes,
                "their (f, m) per MuJoCo step start [N, N·m], ((N + 1)·substeps, 6·bodies)");
  nb::class_<MujocoPlant, Plant>(m, "MujocoPlant",
                                 "simulation/mujoco_plant.py: MuJoCo's plant, from C++.")
      .def(
          "__init__",
          [](MujocoPlant* self, std::shared_ptr<Robot> robot,
             std::shared_ptr<ContactLaw> contact, const MujocoPlantOptions& options,
             nb::object) { new (self) MujocoPlant(std::move(robot), std::move(contact), options); },
          nb::arg("robot"), nb::arg("contact").none(), nb::arg("options"), nb::arg("owner"),
          nb::keep_alive<1, 5>(),
          "`owner` holds the MjModel and MjData (kept alive as long as this plant).")
      .def(
          "sample",
          [](MujocoPlant& p, int k, const Vec& q, const Vec& dq) {
            const ContactForce c = p.sample(k, q, dq);
            return nb::make_tuple(c.normal, Vec(c.on_robot), Vec(c.friction));
          },
          nb::arg("k"), nb::arg("q"), nb::arg("dq"),
          "MujocoPlant.contact at t_k: (f_n [N], the force on the robot [N], its tangential "
          "part [N]), world axes.")
      .def(
          "step",
          [](MujocoPlant& p, int k, double dt, Vec q, Vec v, const Vec& tau) {
            p.step(k, dt, q, v, tau);
            return std::make_pair(q, v);
          },
          nb::arg("k"), nb::arg("dt"), nb::arg("q"), nb::arg("dq"), nb::arg("tau"),
          "MujocoPlant.step from t_k over dt [s] with τ [N·m] held: (q, q̇).");
}

}  // namespace impedance_lab
