#include "factors/gnss_error_factor.h"

#include <Eigen/Cholesky>

namespace bridgenav::factors {

Status GnssErrorPriorFactor::Conditional(const GnssErrorJointCovariance& P,
                                         const PriorMatrix& S21,
                                         Eigen::Matrix<double, 3, kPriorDim>* K,
                                         Eigen::Matrix3d* sqrt_info) {
  const GnssErrorJointCovariance Ps = 0.5 * (P + P.transpose());
  const Eigen::Matrix<double, 3, kPriorDim> Pg = Ps.bottomLeftCorner<3, kPriorDim>();
  *K = (Pg * S21.transpose()) * S21;
  const Eigen::Matrix3d Pc = Ps.bottomRightCorner<3, 3>() - *K * Pg.transpose();
  Eigen::LLT<Eigen::Matrix3d> lc(0.5 * (Pc + Pc.transpose()));
  if (lc.info() != Eigen::Success) {
    return Status::Error("the prior covariance of the window's GNSS error states is not "
                         "positive definite");
  }
  *sqrt_info = lc.matrixL().solve(Eigen::Matrix3d::Identity());
  return Status::Ok();
}

}  // namespace bridgenav::factors
