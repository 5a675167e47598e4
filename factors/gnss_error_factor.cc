#include "factors/gnss_error_factor.h"

#include <Eigen/Cholesky>

namespace bridgenav::factors {

Status GnssErrorPriorFactor::Conditional(const GnssErrorJointCovariance& P,
                                         Eigen::Matrix<double, 3, kPriorDim>* K,
                                         Eigen::Matrix3d* sqrt_info) {
  const GnssErrorJointCovariance Ps = 0.5 * (P + P.transpose());
  const PriorMatrix P21 = Ps.topLeftCorner<kPriorDim, kPriorDim>();
  const Eigen::Matrix<double, 3, kPriorDim> Pg = Ps.bottomLeftCorner<3, kPriorDim>();
  Eigen::LLT<PriorMatrix> llt(P21);
  if (llt.info() != Eigen::Success) {
    return Status::Error("the prior covariance of the window's first node is not positive "
                         "definite");
  }
  *K = llt.solve(Pg.transpose()).transpose();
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
