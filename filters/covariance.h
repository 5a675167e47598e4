// The one place that modifies the filter covariance P (STYLE.md: EKF and SOEKF
// share the state and this helper): propagation P = Phi P Phi^T + Qd and the
// Joseph-form measurement update, both symmetrised, with fixed-size Eigen
// and no heap allocation. Templated on the state dimension N: the filter
// runs the 15 error states of core/nav_state.h, augmented to 33 with the
// turn-on bias constants, the GNSS-error, vehicle and second-1GMP states
// (filters/ins_gnss_filter.h; the leading 27 alone when the second 1GMP
// rows are unused).
#ifndef BRIDGENAV_FILTERS_COVARIANCE_H_
#define BRIDGENAV_FILTERS_COVARIANCE_H_

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include "core/nav_state.h"

namespace bridgenav::filters {

// Measurements of at most 6 components (GNSS position and velocity).
constexpr int kMaxMeasDim = 6;
using MeasVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxMeasDim, 1>;
using MeasMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxMeasDim,
                                 kMaxMeasDim>;
template <int N>
using MeasJacobianN = Eigen::Matrix<double, Eigen::Dynamic, N, 0, kMaxMeasDim, N>;
using MeasJacobian = MeasJacobianN<kErrorStateDim>;
template <int N>
using SquareMatrix = Eigen::Matrix<double, N, N>;

template <int N>
void Symmetrize(SquareMatrix<N>* P) {
  *P = 0.5 * (*P + P->transpose()).eval();
}

// P = Phi P Phi^T + Qd.
template <int N>
void PropagateCovariance(const SquareMatrix<N>& Phi, const SquareMatrix<N>& Qd,
                         SquareMatrix<N>* P) {
  SquareMatrix<N> tmp;
  tmp.noalias() = Phi * (*P);
  P->noalias() = tmp * Phi.transpose();
  *P += Qd;
  Symmetrize(P);
}

// The same for a transition whose last T = N - M states evolve on their own
// with a diagonal Phi and noise (the filter's GNSS-error and vehicle
// states): Phi = [[A, 0], [0, diag(d)]], Qd = [[Q, 0], [0, diag(q)]]. Then
//   P_hh = A P_hh A^T + Q,  P_ht = A P_ht diag(d),  P_tt = diag(d) P_tt diag(d) + diag(q),
// equal to PropagateCovariance of the full matrices (tested) in 2 M^3 + 2 M^2 T
// instead of 4 N^3 flops.
template <int N, int M>
void PropagateCovarianceDiagonalTail(const SquareMatrix<M>& A, const SquareMatrix<M>& Q,
                                     const Eigen::Matrix<double, N - M, 1>& d,
                                     const Eigen::Matrix<double, N - M, 1>& q,
                                     SquareMatrix<N>* P) {
  constexpr int T = N - M;
  SquareMatrix<M> tmp;
  tmp.noalias() = A * P->template topLeftCorner<M, M>();
  P->template topLeftCorner<M, M>().noalias() = tmp * A.transpose();
  P->template topLeftCorner<M, M>() += Q;
  Eigen::Matrix<double, M, T> ht;
  ht.noalias() = A * P->template topRightCorner<M, T>();
  ht = ht * d.asDiagonal();
  P->template topRightCorner<M, T>() = ht;
  P->template bottomLeftCorner<T, M>() = ht.transpose();
  P->template bottomRightCorner<T, T>() =
      (d.asDiagonal() * P->template bottomRightCorner<T, T>() * d.asDiagonal()).eval();
  P->template bottomRightCorner<T, T>().diagonal() += q;
  Symmetrize(P);
}

// P = lambda P (lambda >= 1): a fading factor that keeps every correlation.
template <int N>
void ScaleCovariance(double lambda, SquareMatrix<N>* P) {
  *P *= lambda;
}

// Innovation covariance S = H P H^T + R.
template <int N>
MeasMatrix InnovationCovariance(const SquareMatrix<N>& P, const MeasJacobianN<N>& H,
                                const MeasMatrix& R) {
  MeasMatrix S = H * P * H.transpose();
  S += R;
  return S;
}

// Kalman update with innovation z (= measurement - prediction, z ~ H dx + n):
// K = P H^T S^-1 (S = H P H^T + R, by LDLT), dx = K z, and the Joseph form
// P = (I - K H) P (I - K H)^T + K R K^T (the paper's eq. 7 with its typo
// corrected: P = P^- - K S K^T is the same in exact arithmetic). Returns dx.
template <int N>
Eigen::Matrix<double, N, 1> KalmanUpdate(const MeasVector& z, const MeasJacobianN<N>& H,
                                         const MeasMatrix& R, const MeasMatrix& S,
                                         SquareMatrix<N>* P) {
  const Eigen::LDLT<MeasMatrix> ldlt(S);
  // K^T = S^-1 H P (S and P symmetric).
  const MeasJacobianN<N> Kt = ldlt.solve(H * (*P));
  const Eigen::Matrix<double, N, Eigen::Dynamic, 0, N, kMaxMeasDim> K = Kt.transpose();
  const Eigen::Matrix<double, N, 1> dx = K * z;
  SquareMatrix<N> IKH = SquareMatrix<N>::Identity();
  IKH.noalias() -= K * H;
  SquareMatrix<N> tmp;
  tmp.noalias() = IKH * (*P);
  P->noalias() = tmp * IKH.transpose();
  P->noalias() += K * R * K.transpose();
  Symmetrize(P);
  return dx;
}

}  // namespace bridgenav::filters

#endif  // BRIDGENAV_FILTERS_COVARIANCE_H_
