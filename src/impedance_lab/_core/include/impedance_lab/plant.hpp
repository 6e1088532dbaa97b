// simulation/plant.py Plant: the arm of eq. 1 against its contact law, RK4 with τ held.
#pragma once

#include <memory>
#include <vector>

#include "impedance_lab/contact_law.hpp"
#include "impedance_lab/external_wrench.hpp"
#include "impedance_lab/joint_force.hpp"
#include "impedance_lab/robot.hpp"

namespace impedance_lab {

struct PlantOptions {
  int substeps = 1;  // RK4 steps per control period
};

// The Pinocchio plant; a subclass may step another physics (MujocoPlant: MuJoCo's), the loop
// calling sample() and step() alone.
class Plant {
 public:
  virtual ~Plant() = default;
  Plant(std::shared_ptr<Robot> robot, std::shared_ptr<ContactLaw> contact,
        std::vector<std::shared_ptr<JointForce>> joint_forces, const PlantOptions& options,
        std::vector<std::shared_ptr<ExternalWrench>> wrenches = {});
  const Robot& robot() const { return *robot_; }
  const ContactLaw* contact() const { return contact_.get(); }
  // The tool origin [m] at the last sample (set by sample()).
  const Vec3& tool_position() const { return p_; }
  // The contact force at sample k and state (q, q̇) (Plant.contact).
  virtual ContactForce sample(int k, const Vec& q, const Vec& dq);
  // `substeps` classic RK4 steps over dt [s] from period k with τ held (Plant.step).
  virtual void step(int k, double dt, Vec& q, Vec& v, const Vec& tau);
  // q̈ [rad/s²] at (q, q̇) with τ held, the contact law at its selected instant.
  Vec acceleration(const Vec& q, const Vec& v, const Vec& tau_held);
  // Select RK4 stage j of substep `row`, at time t [s], in the contact law and every
  // external wrench.
  void at_stage(Eigen::Index row, int j, double t);

 protected:
  Vec3 p_;  // the tool origin at the last sample [m]

 private:
  std::shared_ptr<Robot> robot_;
  std::shared_ptr<ContactLaw> contact_;
  std::vector<std::shared_ptr<JointForce>> joint_forces_;
  std::vector<std::shared_ptr<ExternalWrench>> wrenches_;  // none: no cost in the loop
  int substeps_;
  Mat3X J_lin_;
};

}  // namespace impedance_lab
