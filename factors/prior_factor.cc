#include "factors/prior_factor.h"

#include <Eigen/Cholesky>

namespace bridgenav::factors {

StatusOr<PriorMatrix> PriorSqrtInformation(const PriorMatrix& P) {
  const PriorMatrix Ps = 0.5 * (P + P.transpose());
  Eigen::LLT<PriorMatrix> llt(Ps);
  if (llt.info() != Eigen::Success) {
    return Status::Error("the prior covariance of the window's first node is not positive "
                         "definite");
  }
  return PriorMatrix(llt.matrixL().solve(PriorMatrix::Identity()));
}

}  // namespace bridgenav::factors
