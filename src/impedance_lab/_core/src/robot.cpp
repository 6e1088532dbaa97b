// impedance_lab::Robot: construction, task kinematics (model.py RobotModel.kinematics and
// task_difference) and the tool point of the plant.
#include <stdexcept>
#include <string>

#include <pinocchio/spatial.hpp>

#include "pinocchio_instantiated.hpp"
#include "robot_impl.hpp"

namespace impedance_lab {

namespace {
constexpr auto kLWA = pin::LOCAL_WORLD_ALIGNED;

pin::Model without_gravity(pin::Model model) {
  model.gravity.setZero();
  return model;
}

Mat3 jl_inv(const Vec3& phi) {  // robot/model.py _jl_inv: Jlog3(exp3(φ))ᵀ
  Mat3 J;
  pin::Jlog3(pin::exp3(phi), J);
  return J.transpose();
}
}  // namespace

void require(bool ok, const char* what) {
  if (!ok) throw std::invalid_argument(std::string("impedance_lab._engine: ") + what);
}

Robot::Impl::Impl(pin::Model m, const RobotSpec& spec)
    : model(std::move(m)), model0(without_gravity(model)), data(model), data0(model0),
      fid(static_cast<pin::FrameIndex>(spec.tool_frame)), ang_rows(spec.ang_rows),
      R_ref_T(Mat3(spec.rotation_reference).transpose()),
      J6(pin::Data::Matrix6x::Zero(6, model.nv)), dJ6(pin::Data::Matrix6x::Zero(6, model.nv)) {}

Robot::Robot(const RobotSpec& spec) {
  require(spec.rotation_reference.rows() == 3 && spec.rotation_reference.cols() == 3,
          "rotation_reference must be (3, 3)");
  require(spec.lin_rows.size() + spec.ang_rows.size() >= 1, "an empty task");
  for (const IVec* rows : {&spec.lin_rows, &spec.ang_rows}) {
    require(rows->size() <= 3 && (rows->size() == 0 || (rows->minCoeff() >= 0 && rows->maxCoeff() <= 2)),
            "task rows must be 0, 1 or 2");
  }
  pin::Model model = build_model(spec);
  require(spec.tool_frame >= 0 && spec.tool_frame < static_cast<int>(model.nframes),
          "tool_frame is not a frame of the model");
  impl_ = std::make_unique<Impl>(std::move(model), spec);
  nq_ = impl_->model.nq;
  nv_ = impl_->model.nv;
  nl_ = static_cast<int>(spec.lin_rows.size());
  na_ = static_cast<int>(spec.ang_rows.size());
  lin_rows_ = spec.lin_rows;
}

Robot::Robot(const Robot& other)
    : nq_(other.nq_), nv_(other.nv_), nl_(other.nl_), na_(other.na_), lin_rows_(other.lin_rows_) {
  const Impl& o = *other.impl_;
  RobotSpec spec;  // what Impl reads of a spec besides the model
  spec.tool_frame = static_cast<int>(o.fid);
  spec.ang_rows = o.ang_rows;
  spec.rotation_reference = o.R_ref_T.transpose();
  impl_ = std::make_unique<Impl>(o.model, spec);
}

Robot::~Robot() = default;

void Robot::kinematics(const Vec& q, const Vec& dq, Vec& x, Mat& J, Mat& dJ) {
  Impl& r = *impl_;
  pin::impl::computeJointJacobiansTimeVariation(r.model, r.data, CRef(q), CRef(dq));
  pin::updateFramePlacement(r.model, r.data, r.fid);
  r.J6.setZero();
  r.dJ6.setZero();
  pin::getFrameJacobian(r.model, r.data, r.fid, kLWA, r.J6);
  pin::getFrameJacobianTimeVariation(r.model, r.data, r.fid, kLWA, r.dJ6);
  const pin::SE3& oMf = r.data.oMf[r.fid];
  for (int i = 0; i < nl_; ++i) {
    const int row = lin_rows_[i];
    x[i] = oMf.translation()[row];
    J.row(i) = r.J6.row(row);
    dJ.row(i) = r.dJ6.row(row);
  }
  if (na_ == 0) return;
  const Mat3 R_rel = oMf.rotation() * r.R_ref_T;
  const Vec3 phi = pin::log3(R_rel);
  Mat3 jlog;
  pin::Jlog3(R_rel, jlog);
  const Mat3 jli = jlog.transpose();
  const Mat Jw = r.J6.bottomRows(3);
  const Vec3 dphi = jli * (Jw * dq);
  const double h = 1e-6;
  const Mat3 djli = (jl_inv(phi + h * dphi) - jl_inv(phi - h * dphi)) / (2 * h);
  const Mat Jphi = jli * Jw;
  const Mat dJphi = djli * Jw + jli * r.dJ6.bottomRows(3);
  for (int i = 0; i < na_; ++i) {
    const int row = r.ang_rows[i];
    x[nl_ + i] = phi[row];
    J.row(nl_ + i) = Jphi.row(row);
    dJ.row(nl_ + i) = dJphi.row(row);
  }
}

void Robot::tool_frame(Vec3& p, Mat3& R, Mat& J6) const {
  const pin::SE3& oMf = impl_->data.oMf[impl_->fid];
  p = oMf.translation();
  R = oMf.rotation();
  J6 = impl_->J6;
}

Vec Robot::difference(const Vec& a, const Vec& b) const {
  Vec d = a - b;
  if (na_ == 3) {
    const Vec3 pa = a.tail<3>(), pb = b.tail<3>();
    const Mat3 Ra = pin::exp3(pa), Rb = pin::exp3(pb);
    d.tail<3>() = jl_inv(pb) * pin::log3(Mat3(Ra * Rb.transpose()));
  }
  return d;
}

void Robot::tool_point(const Vec& q, Vec3& p, Mat3X& J_lin) {
  Impl& r = *impl_;
  pin::computeFrameJacobian(r.model, r.data, q, r.fid, kLWA, r.J6);
  p = r.data.oMf[r.fid].translation();
  J_lin = r.J6.topRows(3);
}

void Robot::frame_jacobian(const Vec& q, int frame, Mat& J6) {
  Impl& r = *impl_;
  require(has_frame(frame), "frame index out of range");
  pin::Data::Matrix6x J = pin::Data::Matrix6x::Zero(6, nv_);
  pin::computeFrameJacobian(r.model, r.data, q, static_cast<pin::FrameIndex>(frame), kLWA, J);
  J6 = J;
}

bool Robot::has_frame(int frame) const {
  return frame >= 0 && static_cast<std::size_t>(frame) < impl_->model.frames.size();
}

Vec Robot::integrate(const Vec& q, const Vec& v) const {
  if (nq_ == nv_) return q + v;
  Vec out(nq_);  // the pin library's instantiation: VectorXd arguments, an output argument
  pin::integrate(impl_->model, q, v, out);
  return out;
}

Vec Robot::configuration_difference(const Vec& q0, const Vec& q1) const {
  if (nq_ == nv_) return q1 - q0;
  Vec out(nv_);
  pin::difference(impl_->model, q0, q1, out);
  return out;
}

}  // namespace impedance_lab
