// simulation/mujoco_plant.py MujocoPlant: the arm and the wall in MuJoCo, stepped from C++.
//
// The engine does not link against MuJoCo: it is built with MuJoCo's headers (those of the
// mujoco wheel in the build environment, when there is one) and, at run time, takes MuJoCo's
// functions from the libmujoco that Python's mujoco package has loaded (dlopen with
// RTLD_NOLOAD, then dlsym). The mjModel and mjData are Python's (a copy of the Python plant's,
// made for this run); this stage makes the Python plant's calls, in its order, with its
// arithmetic, so the two agree to rounding (tests/test_compiled.py).
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "impedance_lab/plant.hpp"

namespace impedance_lab {

// Built with MuJoCo's headers: their mjVERSION_HEADER; 0 without them (no MujocoPlant).
int mujoco_header_version();

struct MujocoPlantOptions {
  std::string library;              // the libmujoco Python's mujoco loaded (a file path)
  std::uintptr_t model = 0;         // mjModel* (Python's MjModel._address)
  std::uintptr_t data = 0;          // mjData* (Python's MjData._address)
  std::uintptr_t qpos = 0;          // data.qpos's address, to check the headers' layout
  int substeps = 1;                 // MuJoCo steps per control period
  double dt = 0.0;                  // T_s [s]: sample k is at t_k = k T_s
  int site = 0;                     // the tool site's id
  int plane = -1;                   // the wall geom's id (-1: no wall)
  bool matched = false;             // write solref = (stiffness[k], damping) at each sample
  Vec stiffness;                    // −K_e(t_k)(1 − d)Â per sample, (N + 1,) (matched)
  double damping = 0.0;             // −B_e(1 − d)Â (matched)
  RowMat plane_pos;                 // the plane geom's position per sample [m], (N + 1, 3); 0 rows: fixed
  bool fixed_normal = true;         // a plane: n is `normal`; else the contact law's n(p)
  Vec3 normal = Vec3::Zero();       // the plane's outward unit normal [-]
  IVec coord_q, coord_nq;           // per joint: its idx_q in Pinocchio's q and its nq (1 or 2)
  IVec push_bodies;                 // MuJoCo body ids of the disturbed frames
  RowMat pushes;                    // their summed (f, m) per MuJoCo step start t_k + i h [N, N·m],
                                    // ((N + 1)·substeps, 6·bodies)
};

class MujocoPlant : public Plant {
 public:
  // `robot`: the simulated robot (its sizes); `contact`: the wall's compiled law (its normal
  // on a curved surface and whether it logs friction; MuJoCo computes the force).
  MujocoPlant(std::shared_ptr<Robot> robot, std::shared_ptr<ContactLaw> contact,
              const MujocoPlantOptions& options);
  ~MujocoPlant() override;
  // MujocoPlant.contact at t_k = k T_s.
  ContactForce sample(int k, const Vec& q, const Vec& dq) override;
  // MujocoPlant.step from t_k over dt.
  void step(int k, double dt, Vec& q, Vec& v, const Vec& tau) override;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace impedance_lab
