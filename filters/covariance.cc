#include "filters/covariance.h"

namespace bridgenav::filters {

void Symmetrize(ErrorStateMatrix* P) { *P = 0.5 * (*P + P->transpose()).eval(); }

void PropagateCovariance(const ErrorStateMatrix& Phi, const ErrorStateMatrix& Qd,
                         ErrorStateMatrix* P) {
  ErrorStateMatrix tmp;
  tmp.noalias() = Phi * (*P);
  P->noalias() = tmp * Phi.transpose();
  *P += Qd;
  Symmetrize(P);
}

MeasMatrix InnovationCovariance(const ErrorStateMatrix& P, const MeasJacobian& H,
                                const MeasMatrix& R) {
  MeasMatrix S = H * P * H.transpose();
  S += R;
  return S;
}

ErrorState KalmanUpdate(const MeasVector& z, const MeasJacobian& H, const MeasMatrix& R,
                        const MeasMatrix& S, ErrorStateMatrix* P) {
  const Eigen::LDLT<MeasMatrix> ldlt(S);
  // K^T = S^-1 H P (S and P symmetric).
  const Eigen::Matrix<double, Eigen::Dynamic, kErrorStateDim, 0, kMaxMeasDim, kErrorStateDim>
      Kt = ldlt.solve(H * (*P));
  const Eigen::Matrix<double, kErrorStateDim, Eigen::Dynamic, 0, kErrorStateDim, kMaxMeasDim>
      K = Kt.transpose();
  const ErrorState dx = K * z;
  ErrorStateMatrix IKH = ErrorStateMatrix::Identity();
  IKH.noalias() -= K * H;
  ErrorStateMatrix tmp;
  tmp.noalias() = IKH * (*P);
  P->noalias() = tmp * IKH.transpose();
  P->noalias() += K * R * K.transpose();
  Symmetrize(P);
  return dx;
}

}  // namespace bridgenav::filters
