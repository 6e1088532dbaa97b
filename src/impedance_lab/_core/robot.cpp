// The controller's robot and the model builder (see model.hpp).
#include <string>

#include <pinocchio/spatial.hpp>
#include <pinocchio/algorithm/frames.hpp>
#include <pinocchio/algorithm/jacobian.hpp>

#include "model.hpp"

namespace impedance_lab {
namespace detail {

namespace {
constexpr auto kLWA = pin::LOCAL_WORLD_ALIGNED;
// The argument type the pin library instantiates computeJointJacobiansTimeVariation with.
using CRef = Eigen::Ref<const Vec>;
}  // namespace

pin::Model build_model(const RobotSpec& spec, bool with_gravity) {
  pin::Model model;
  const int nj = static_cast<int>(spec.parents.size());
  for (int j = 0; j < nj; ++j) {
    const pin::SE3 placement(Mat3(spec.rotations.block<3, 3>(3 * j, 0)),
                             Vec3(spec.translations.row(j).transpose()));
    const Vec3 axis = spec.axes.row(j).transpose();
    const auto parent = static_cast<pin::JointIndex>(spec.parents[j]);
    const std::string name = "joint" + std::to_string(j + 1);
    switch (spec.kinds[j]) {
      case kRX: model.addJoint(parent, pin::JointModelRX(), placement, name); break;
      case kRY: model.addJoint(parent, pin::JointModelRY(), placement, name); break;
      case kRZ: model.addJoint(parent, pin::JointModelRZ(), placement, name); break;
      case kPX: model.addJoint(parent, pin::JointModelPX(), placement, name); break;
      case kPY: model.addJoint(parent, pin::JointModelPY(), placement, name); break;
      case kPZ: model.addJoint(parent, pin::JointModelPZ(), placement, name); break;
      case kRevoluteUnaligned:
        model.addJoint(parent, pin::JointModelRevoluteUnaligned(axis), placement, name);
        break;
      default:
        model.addJoint(parent, pin::JointModelPrismaticUnaligned(axis), placement, name);
        break;
    }
  }
  const pin::SE3 tool(Mat3(spec.tool_rotation), Vec3(spec.tool_translation));
  model.addFrame(pin::Frame("tool", static_cast<pin::JointIndex>(spec.tool_joint), 0, tool,
                            pin::OP_FRAME),
                 false);
  // The inertias are set last, exactly as Python holds them (no sum with a zero inertia).
  for (int j = 0; j < nj; ++j) {
    model.inertias[j + 1] =
        pin::Inertia(spec.masses[j], Vec3(spec.levers.row(j).transpose()),
                     pin::Symmetric3(Mat3(spec.inertias.block<3, 3>(3 * j, 0))));
  }
  model.armature = spec.armature;
  model.gravity = pin::Motion(with_gravity ? Vec3(spec.gravity) : Vec3::Zero(), Vec3::Zero());
  return model;
}

Mat3 jl_inv(const Vec3& phi) {  // robot/model.py _jl_inv: Jlog3(exp3(φ))ᵀ
  Mat3 J;
  pin::Jlog3(pin::exp3(phi), J);
  return J.transpose();
}

// A robot as the controller sees it: model.py RobotModel.kinematics and task_difference.
Robot::Robot(const RobotSpec& s)
    : spec(s), model(build_model(s, true)), model0(build_model(s, false)), data(model),
      data0(model0), fid(model.getFrameId("tool")), nv(model.nv),
      nl(static_cast<int>(s.lin_rows.size())), na(static_cast<int>(s.ang_rows.size())),
      n(nl + na), J6(pin::Data::Matrix6x::Zero(6, model.nv)),
      dJ6(pin::Data::Matrix6x::Zero(6, model.nv)), R_ref_T(s.rotation_reference.transpose()) {}


void Robot::kinematics(const Vec& q, const Vec& dq, Vec& x, Mat& J, Mat& dJ) {
  pin::computeJointJacobiansTimeVariation(model, data, CRef(q), CRef(dq));
  pin::updateFramePlacement(model, data, fid);
  J6.setZero();
  dJ6.setZero();
  pin::getFrameJacobian(model, data, fid, kLWA, J6);
  pin::getFrameJacobianTimeVariation(model, data, fid, kLWA, dJ6);
  const pin::SE3& oMf = data.oMf[fid];
  for (int i = 0; i < nl; ++i) {
    const int r = spec.lin_rows[i];
    x[i] = oMf.translation()[r];
    J.row(i) = J6.row(r);
    dJ.row(i) = dJ6.row(r);
  }
  if (na == 0) return;
  const Mat3 R_rel = oMf.rotation() * R_ref_T;
  const Vec3 phi = pin::log3(R_rel);
  Mat3 jlog;
  pin::Jlog3(R_rel, jlog);
  const Mat3 jli = jlog.transpose();
  const Mat Jw = J6.bottomRows(3);
  const Vec3 dphi = jli * (Jw * dq);
  const double h = 1e-6;
  const Mat3 djli = (jl_inv(phi + h * dphi) - jl_inv(phi - h * dphi)) / (2 * h);
  const Mat Jphi = jli * Jw;
  const Mat dJphi = djli * Jw + jli * dJ6.bottomRows(3);
  for (int i = 0; i < na; ++i) {
    const int r = spec.ang_rows[i];
    x[nl + i] = phi[r];
    J.row(nl + i) = Jphi.row(r);
    dJ.row(nl + i) = dJphi.row(r);
  }
}


Vec Robot::difference(const Vec& a, const Vec& b) const {
  Vec d = a - b;
  if (na == 3) {
    const Vec3 pa = a.tail<3>(), pb = b.tail<3>();
    const Mat3 Ra = pin::exp3(pa), Rb = pin::exp3(pb);
    d.tail<3>() = jl_inv(pb) * pin::log3(Mat3(Ra * Rb.transpose()));
  }
  return d;
}


}  // namespace detail
}  // namespace impedance_lab
