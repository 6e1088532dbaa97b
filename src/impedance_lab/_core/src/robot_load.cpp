// The robot as Pinocchio's own model, field by field (RobotSpec, robot/model.py
// RobotModel.compiled_spec): Model::addJoint in joint order (the pin library's instantiation)
// derives the structure (idx_q, idx_v, children, supports, subtrees, sparsity), then every
// numeric field is set to the Python model's values as they are, so the two models are equal
// bit for bit. No Boost.Serialization here: its instantiation for every joint type was most
// of the engine's compile. CMakeLists.txt compiles src/robot*.cpp as one unit, so Pinocchio
// is parsed once.
#include <array>
#include <stdexcept>
#include <string>
#include <utility>

#include "robot_impl.hpp"

namespace impedance_lab {

namespace {

using VectorXs = pin::Model::VectorXs;

// The model's vectors over q or v that RobotSpec.vectors carries, by Pinocchio's (and
// pinocchio.Model's) names. The acceleration and jerk limits are not among them: the Python
// bindings do not expose them, the URDF parser leaves them ±inf as addJoint does, and no
// algorithm the engine calls reads them (the test reads them from Python's XML archive).
const std::array<std::pair<const char*, VectorXs pin::Model::*>, 13> kVectors{{
    {"armature", &pin::Model::armature},
    {"rotorInertia", &pin::Model::rotorInertia},
    {"rotorGearRatio", &pin::Model::rotorGearRatio},
    {"lowerDryFrictionLimit", &pin::Model::lowerDryFrictionLimit},
    {"upperDryFrictionLimit", &pin::Model::upperDryFrictionLimit},
    {"damping", &pin::Model::damping},
    {"lowerEffortLimit", &pin::Model::lowerEffortLimit},
    {"upperEffortLimit", &pin::Model::upperEffortLimit},
    {"lowerVelocityLimit", &pin::Model::lowerVelocityLimit},
    {"upperVelocityLimit", &pin::Model::upperVelocityLimit},
    {"lowerPositionLimit", &pin::Model::lowerPositionLimit},
    {"upperPositionLimit", &pin::Model::upperPositionLimit},
    {"positionLimitMargin", &pin::Model::positionLimitMargin},
}};

// The read-back only (model_spec): the ones Python does not pass.
const std::array<std::pair<const char*, VectorXs pin::Model::*>, 4> kDefaultVectors{{
    {"lowerAccelerationLimit", &pin::Model::lowerAccelerationLimit},
    {"upperAccelerationLimit", &pin::Model::upperAccelerationLimit},
    {"lowerJerkLimit", &pin::Model::lowerJerkLimit},
    {"upperJerkLimit", &pin::Model::upperJerkLimit},
}};

pin::SE3 se3(const RowMat& rows, Eigen::Index i) {
  const Eigen::Matrix<double, 3, 4, Eigen::RowMajor> Rp =
      Eigen::Map<const Eigen::Matrix<double, 3, 4, Eigen::RowMajor>>(rows.row(i).data());
  return pin::SE3(Mat3(Rp.leftCols<3>()), Vec3(Rp.col(3)));
}

void put_se3(RowMat& rows, Eigen::Index i, const pin::SE3& M) {
  Eigen::Map<Eigen::Matrix<double, 3, 4, Eigen::RowMajor>> Rp(rows.row(i).data());
  Rp.leftCols<3>() = M.rotation();
  Rp.col(3) = M.translation();
}

pin::Inertia inertia(const RowMat& rows, Eigen::Index i) {
  const auto r = rows.row(i);
  return pin::Inertia(r[0], Vec3(r[1], r[2], r[3]),
                      pin::Symmetric3(r[4], r[5], r[6], r[7], r[8], r[9]));
}

void put_inertia(RowMat& rows, Eigen::Index i, const pin::Inertia& Y) {
  rows(i, 0) = Y.mass();
  rows.row(i).segment<3>(1) = Y.lever().transpose();
  rows.row(i).tail<6>() = Y.inertia().data().transpose();
}

// The joint types a fixed-base arm from URDF has (and the other parameter-free ones).
pin::JointModel joint_model(const std::string& type, const Vec3& axis) {
  using namespace pinocchio;
  if (type == "JointModelRX") return JointModelRX();
  if (type == "JointModelRY") return JointModelRY();
  if (type == "JointModelRZ") return JointModelRZ();
  if (type == "JointModelRUBX") return JointModelRUBX();
  if (type == "JointModelRUBY") return JointModelRUBY();
  if (type == "JointModelRUBZ") return JointModelRUBZ();
  if (type == "JointModelPX") return JointModelPX();
  if (type == "JointModelPY") return JointModelPY();
  if (type == "JointModelPZ") return JointModelPZ();
  // The axis as it is (this constructor does not normalize it).
  if (type == "JointModelRevoluteUnaligned") return JointModelRevoluteUnaligned(axis);
  if (type == "JointModelRevoluteUnboundedUnaligned")
    return JointModelRevoluteUnboundedUnaligned(axis);
  if (type == "JointModelPrismaticUnaligned") return JointModelPrismaticUnaligned(axis);
  if (type == "JointModelFreeFlyer") return JointModelFreeFlyer();
  if (type == "JointModelPlanar") return JointModelPlanar();
  if (type == "JointModelSpherical") return JointModelSpherical();
  if (type == "JointModelSphericalZYX") return JointModelSphericalZYX();
  if (type == "JointModelTranslation") return JointModelTranslation();
  throw std::invalid_argument("impedance_lab._engine: the robot has a joint of type " + type +
                              ", which the compiled engine does not build");
}

Vec3 joint_axis(const pin::JointModel& j) {
  if (auto* r = boost::get<pin::JointModelRevoluteUnaligned>(&j)) return r->axis;
  if (auto* u = boost::get<pin::JointModelRevoluteUnboundedUnaligned>(&j)) return u->axis;
  if (auto* p = boost::get<pin::JointModelPrismaticUnaligned>(&j)) return p->axis;
  return Vec3::Zero();
}

}  // namespace

pin::Model build_model(const RobotSpec& s) {
  const Eigen::Index n = s.parents.size();
  require(n >= 1 && s.joint_names.size() == static_cast<std::size_t>(n) &&
              s.joint_types.size() == static_cast<std::size_t>(n) && s.joint_axes.rows() == n &&
              s.joint_axes.cols() == 3 && s.joint_placements.rows() == n &&
              s.joint_placements.cols() == 12 && s.inertias.rows() == n && s.inertias.cols() == 10,
          "the robot's joint fields (names, types, parents, axes, placements, inertias) are "
          "not one row per joint");
  const Eigen::Index nf = s.frame_types.size();
  require(nf >= 1 && s.frame_names.size() == static_cast<std::size_t>(nf) &&
              s.frame_parent_joints.size() == nf && s.frame_parent_frames.size() == nf &&
              s.frame_placements.rows() == nf && s.frame_placements.cols() == 12 &&
              s.frame_inertias.rows() == nf && s.frame_inertias.cols() == 10,
          "the robot's frame fields are not one row per frame");
  require(s.gravity.size() == 6, "the robot's gravity is not a 6-vector");
  pin::Model model;
  model.name = s.name;
  for (Eigen::Index i = 1; i < n; ++i) {
    require(s.parents[i] >= 0 && s.parents[i] < i, "a joint's parent is not an earlier joint");
    model.addJoint(static_cast<pin::JointIndex>(s.parents[i]),
                   joint_model(s.joint_types[i], s.joint_axes.row(i).transpose()),
                   se3(s.joint_placements, i), s.joint_names[i]);
  }
  model.names = s.joint_names;  // the universe's name too
  for (Eigen::Index i = 0; i < n; ++i) {
    model.jointPlacements[i] = se3(s.joint_placements, i);
    model.inertias[i] = inertia(s.inertias, i);
  }
  model.nbodies = s.nbodies;
  for (const auto& [name, field] : kVectors) {
    const auto it = s.vectors.find(name);
    require(it != s.vectors.end() && it->second.size() == (model.*field).size(),
            "the robot's vectors (armature, limits, ...) are missing one or have a wrong size");
    model.*field = it->second;
  }
  model.gravity = pin::Motion(Vec3(s.gravity.head<3>()), Vec3(s.gravity.tail<3>()));
  model.frames.clear();
  for (Eigen::Index i = 0; i < nf; ++i) {
    require(s.frame_parent_joints[i] >= 0 && s.frame_parent_joints[i] < n &&
                s.frame_parent_frames[i] >= 0 && s.frame_parent_frames[i] < nf,
            "a frame's parent is not a joint or frame of the model");
    model.frames.emplace_back(s.frame_names[i], static_cast<pin::JointIndex>(s.frame_parent_joints[i]),
                              static_cast<pin::FrameIndex>(s.frame_parent_frames[i]),
                              se3(s.frame_placements, i), static_cast<pin::FrameType>(s.frame_types[i]),
                              inertia(s.frame_inertias, i));
  }
  model.nframes = static_cast<int>(nf);
  return model;
}

RobotSpec Robot::model_spec() const {
  const pin::Model& m = impl_->model;
  RobotSpec s;
  s.name = m.name;
  s.joint_names = m.names;
  const Eigen::Index n = m.njoints;
  s.parents.resize(n);
  s.joint_axes.resize(n, 3);
  s.joint_placements.resize(n, 12);
  s.inertias.resize(n, 10);
  for (Eigen::Index i = 0; i < n; ++i) {
    s.joint_types.push_back(m.joints[i].shortname());
    s.parents[i] = static_cast<int>(m.parents[i]);
    s.joint_axes.row(i) = joint_axis(m.joints[i]).transpose();
    put_se3(s.joint_placements, i, m.jointPlacements[i]);
    put_inertia(s.inertias, i, m.inertias[i]);
  }
  s.nbodies = m.nbodies;
  for (const auto& [name, field] : kVectors) s.vectors[name] = m.*field;
  for (const auto& [name, field] : kDefaultVectors) s.vectors[name] = m.*field;
  s.gravity = m.gravity.toVector();
  const Eigen::Index nf = static_cast<Eigen::Index>(m.frames.size());
  s.frame_types.resize(nf);
  s.frame_parent_joints.resize(nf);
  s.frame_parent_frames.resize(nf);
  s.frame_placements.resize(nf, 12);
  s.frame_inertias.resize(nf, 10);
  for (Eigen::Index i = 0; i < nf; ++i) {
    const pin::Frame& f = m.frames[i];
    s.frame_names.push_back(f.name);
    s.frame_types[i] = static_cast<int>(f.type);
    s.frame_parent_joints[i] = static_cast<int>(f.parentJoint);
    s.frame_parent_frames[i] = static_cast<int>(f.parentFrame);
    put_se3(s.frame_placements, i, f.placement);
    put_inertia(s.frame_inertias, i, f.inertia);
  }
  s.tool_frame = static_cast<int>(impl_->fid);
  s.lin_rows = lin_rows_;
  s.ang_rows = impl_->ang_rows;
  s.rotation_reference = impl_->R_ref_T.transpose();
  return s;
}

std::map<std::string, std::vector<std::vector<long>>> Robot::model_structure() const {
  const pin::Model& m = impl_->model;
  std::map<std::string, std::vector<std::vector<long>>> out;
  const auto ints = [](const auto& v) { return std::vector<long>(v.begin(), v.end()); };
  const auto nested = [&](const auto& vv) {
    std::vector<std::vector<long>> r;
    for (const auto& v : vv) r.push_back(ints(v));
    return r;
  };
  for (const auto& [name, value] :
       {std::pair<const char*, int>{"nq", m.nq}, {"nv", m.nv}, {"nvExtended", m.nvExtended},
        {"njoints", m.njoints}, {"nbodies", m.nbodies}, {"nframes", m.nframes}})
    out[name] = {{value}};
  out["idx_qs"] = {ints(m.idx_qs)};
  out["nqs"] = {ints(m.nqs)};
  out["idx_vs"] = {ints(m.idx_vs)};
  out["nvs"] = {ints(m.nvs)};
  out["idx_vExtendeds"] = {ints(m.idx_vExtendeds)};
  out["nvExtendeds"] = {ints(m.nvExtendeds)};
  out["mimicking_joints"] = {ints(m.mimicking_joints)};
  out["mimicked_joints"] = {ints(m.mimicked_joints)};
  out["children"] = nested(m.children);
  out["supports"] = nested(m.supports);
  out["subtrees"] = nested(m.subtrees);
  out["mimic_joint_supports"] = nested(m.mimic_joint_supports);
  out["span_indexes_vector"] = nested(m.span_indexes_vector);
  out["sparsity_pattern_vector"] = nested(m.sparsity_pattern_vector);
  auto& joints = out["joints"];  // each joint model's own id, idx_q, idx_v, nq, nv (the
  for (const pin::JointModel& j : m.joints)  // universe's id -1)
    joints.push_back({static_cast<long>(j.id()), j.idx_q(), j.idx_v(), j.nq(), j.nv()});
  return out;
}

}  // namespace impedance_lab
