// Internal: Pinocchio's algorithms that the engine calls but whose headers define them
// `inline` (or pull in every visitor of every joint type with them). An `extern template` does
// not stop g++ from instantiating an inline function template in every unit that calls it, so
// these are declared here without their headers' definitions: each call below is a call to the
// pin library's explicit instantiation for double, options 0, the default joint collection and
// exactly these Eigen argument types (libpinocchio_default.so exports them). Do not include
// pinocchio/algorithm/{frames,jacobian,regressor}.hpp in src/robot*.cpp: their definitions
// would be instantiated again.
#pragma once

#include <pinocchio/multibody.hpp>

namespace pinocchio {

// frames.hpp
template <typename Scalar, int Options, template <typename, int> class JointCollectionTpl>
const typename DataTpl<Scalar, Options, JointCollectionTpl>::SE3& updateFramePlacement(
    const ModelTpl<Scalar, Options, JointCollectionTpl>& model,
    DataTpl<Scalar, Options, JointCollectionTpl>& data, const FrameIndex frame_id);

template <typename Scalar, int Options, template <typename, int> class JointCollectionTpl,
          typename Matrix6xLike>
void getFrameJacobian(const ModelTpl<Scalar, Options, JointCollectionTpl>& model,
                      DataTpl<Scalar, Options, JointCollectionTpl>& data, const FrameIndex frame_id,
                      const ReferenceFrame reference_frame, const Eigen::MatrixBase<Matrix6xLike>& J);

template <typename Scalar, int Options, template <typename, int> class JointCollectionTpl,
          typename ConfigVectorType, typename Matrix6xLike>
void computeFrameJacobian(const ModelTpl<Scalar, Options, JointCollectionTpl>& model,
                          DataTpl<Scalar, Options, JointCollectionTpl>& data,
                          const Eigen::MatrixBase<ConfigVectorType>& q, const FrameIndex frameId,
                          const ReferenceFrame reference_frame,
                          const Eigen::MatrixBase<Matrix6xLike>& J);

template <typename Scalar, int Options, template <typename, int> class JointCollectionTpl,
          typename Matrix6xLike>
void getFrameJacobianTimeVariation(const ModelTpl<Scalar, Options, JointCollectionTpl>& model,
                                   DataTpl<Scalar, Options, JointCollectionTpl>& data,
                                   const FrameIndex frame_id, const ReferenceFrame rf,
                                   const Eigen::MatrixBase<Matrix6xLike>& dJ);

// jacobian.hpp (the library instantiates the impl:: pass, for Eigen::Ref<const VectorXd>)
namespace impl {
template <typename Scalar, int Options, template <typename, int> class JointCollectionTpl,
          typename ConfigVectorType, typename TangentVectorType>
const typename DataTpl<Scalar, Options, JointCollectionTpl>::Matrix6x&
computeJointJacobiansTimeVariation(const ModelTpl<Scalar, Options, JointCollectionTpl>& model,
                                   DataTpl<Scalar, Options, JointCollectionTpl>& data,
                                   const Eigen::MatrixBase<ConfigVectorType>& q,
                                   const Eigen::MatrixBase<TangentVectorType>& v);
}  // namespace impl

// regressor.hpp
template <typename Scalar, int Options, template <typename, int> class JointCollectionTpl,
          typename ConfigVectorType, typename TangentVectorType1, typename TangentVectorType2>
typename DataTpl<Scalar, Options, JointCollectionTpl>::MatrixXs& computeJointTorqueRegressor(
    const ModelTpl<Scalar, Options, JointCollectionTpl>& model,
    DataTpl<Scalar, Options, JointCollectionTpl>& data, const Eigen::MatrixBase<ConfigVectorType>& q,
    const Eigen::MatrixBase<TangentVectorType1>& v, const Eigen::MatrixBase<TangentVectorType2>& a);

}  // namespace pinocchio
