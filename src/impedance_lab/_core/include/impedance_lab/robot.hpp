// A robot as Pinocchio's own model (robot/model.py RobotModel): kinematics of the tool frame,
// task coordinates and the dynamics the controllers and the plant use. Pinocchio stays behind
// the pointer so that the laws compile against Eigen alone.
#pragma once

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "impedance_lab/types.hpp"

namespace impedance_lab {

// What crosses over from Python: Pinocchio's model field by field, as pinocchio.Model holds it
// (robot/model.py RobotModel.compiled_spec), and the task. Robot rebuilds the model with
// Model::addJoint in joint order, then sets every field below to these values as they are, so
// the C++ model equals the Python one bit for bit (tests/test_compiled.py). Rows are per joint
// (njoints, universe first) or per frame (nframes); an SE3 is the 12 numbers of its [R | p]
// row by row [-, m]; an inertia is mass [kg], lever [m], then I_xx I_xy I_yy I_xz I_yz I_zz
// about the lever [kg·m²].
struct RobotSpec {
  std::string name;                      // model.name
  std::vector<std::string> joint_names;  // model.names
  std::vector<std::string> joint_types;  // each joint's shortname(), e.g. "JointModelRZ"
  IVec parents;                          // model.parents
  RowMat joint_axes;                     // (njoints, 3): the axis of an *Unaligned joint, else 0
  RowMat joint_placements;               // (njoints, 12): model.jointPlacements
  RowMat inertias;                       // (njoints, 10): model.inertias
  int nbodies = 1;                       // model.nbodies
  // model's vectors over q or v by Pinocchio's names: armature, damping, the limits, …
  std::map<std::string, Vec> vectors;
  Vec gravity;                           // model.gravity: linear [m/s²], angular [rad/s²], (6,)
  std::vector<std::string> frame_names;  // model.frames[i].name
  IVec frame_types;                      // model.frames[i].type (pinocchio.FrameType)
  IVec frame_parent_joints;              // model.frames[i].parentJoint
  IVec frame_parent_frames;              // model.frames[i].parentFrame
  RowMat frame_placements;               // (nframes, 12)
  RowMat frame_inertias;                 // (nframes, 10)
  int tool_frame = 0;         // index of the tool frame in the model's frames
  IVec lin_rows;              // task rows among x y z (indices 0..2)
  IVec ang_rows;              // task rows among rx ry rz (indices 0..2)
  RowMat rotation_reference;  // R_ref: rotational coordinates are log(R R_refᵀ), (3, 3)
};

class Robot {
 public:
  explicit Robot(const RobotSpec& spec);
  ~Robot();
  // An independent robot of the same model: Pinocchio's model copied (no parsing of the
  // serialized text), its data fresh, as Robot(spec) makes them.
  Robot(const Robot& other);
  Robot& operator=(const Robot&) = delete;

  int nq() const { return nq_; }
  int nv() const { return nv_; }
  int n() const { return nl_ + na_; }  // task dimension
  int nl() const { return nl_; }       // translational task rows
  const IVec& lin_rows() const { return lin_rows_; }

  // Task x, J, J̇ at (q, q̇) in one Pinocchio pass (RobotModel.kinematics).
  void kinematics(const Vec& q, const Vec& dq, Vec& x, Mat& J, Mat& dJ);
  // The tool frame's origin [m], rotation and 6-D world-aligned Jacobian of the last
  // kinematics() call.
  void tool_frame(Vec3& p, Mat3& R, Mat& J6) const;
  // a ⊖ b: geodesic on the rotational rows when all three are tasks (task_difference).
  Vec difference(const Vec& a, const Vec& b) const;
  // Y₀(q, v+w, 2a) − Y₀(q, v−w, −2a) = 4 (M a + C(q, v) w), gravity off, /4.
  Mat inertial_regressor(const Vec& q, const Vec& v, const Vec& w, const Vec& a);
  Mat gravity_regressor(const Vec& q);  // Y(q, 0, 0)
  Vec rnea(const Vec& q, const Vec& dq, const Vec& ddq);  // [N·m]
  Vec gravity_torque(const Vec& q);                       // g(q) [N·m]
  Mat mass_matrix(const Vec& q);                          // M(q), symmetric (CRBA) [kg·m²]
  Mat coriolis_matrix(const Vec& q, const Vec& dq);       // C(q, q̇)
  Vec aba(const Vec& q, const Vec& v, const Vec& tau);    // q̈ [rad/s²]
  // Tool origin p [m] and the linear rows of its world-aligned Jacobian [m/rad], (3, nv).
  void tool_point(const Vec& q, Vec3& p, Mat3X& J_lin);
  // The 6-D LOCAL_WORLD_ALIGNED Jacobian of frame `frame` at q [m/rad; rad/rad], (6, nv),
  // into J6 (resized); forward kinematics of the frame done on the way.
  void frame_jacobian(const Vec& q, int frame, Mat& J6);
  bool has_frame(int frame) const;
  // The model as built, read back field by field into a RobotSpec (the task too), and the
  // structure Model::addJoint derived (idx_qs, nvs, children, supports, subtrees, sparsity
  // patterns, …; a scalar as [[n]]): a test compares both with the Python model.
  RobotSpec model_spec() const;
  std::map<std::string, std::vector<std::vector<long>>> model_structure() const;
  // q ⊕ v·1: pinocchio::integrate (q + v for nq == nv joints).
  Vec integrate(const Vec& q, const Vec& v) const;
  // q1 ⊖ q0 (nv): pinocchio::difference (q1 − q0 for nq == nv joints; RobotModel.difference).
  Vec configuration_difference(const Vec& q0, const Vec& q1) const;

  struct Impl;  // Pinocchio's model and data (robot.cpp)

 private:
  std::unique_ptr<Impl> impl_;
  int nq_ = 0, nv_ = 0, nl_ = 0, na_ = 0;
  IVec lin_rows_;
};

}  // namespace impedance_lab
