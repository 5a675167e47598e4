// The one place that modifies the filter covariance P (STYLE.md: EKF and SOEKF
// share the state and this helper): propagation P = Phi P Phi^T + Qd and the
// Joseph-form measurement update, both symmetrised, with fixed-size Eigen
// and no heap allocation.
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
using MeasJacobian =
    Eigen::Matrix<double, Eigen::Dynamic, kErrorStateDim, 0, kMaxMeasDim, kErrorStateDim>;

void Symmetrize(ErrorStateMatrix* P);

// P = Phi P Phi^T + Qd.
void PropagateCovariance(const ErrorStateMatrix& Phi, const ErrorStateMatrix& Qd,
                         ErrorStateMatrix* P);

// Innovation covariance S = H P H^T + R.
MeasMatrix InnovationCovariance(const ErrorStateMatrix& P, const MeasJacobian& H,
                                const MeasMatrix& R);

// Kalman update with innovation z (= measurement - prediction, z ~ H dx + n):
// K = P H^T S^-1 (S = H P H^T + R, by LDLT), dx = K z, and the Joseph form
// P = (I - K H) P (I - K H)^T + K R K^T (the paper's eq. 7 with its typo
// corrected: P = P^- - K S K^T is the same in exact arithmetic). Returns dx.
ErrorState KalmanUpdate(const MeasVector& z, const MeasJacobian& H, const MeasMatrix& R,
                        const MeasMatrix& S, ErrorStateMatrix* P);

}  // namespace bridgenav::filters

#endif  // BRIDGENAV_FILTERS_COVARIANCE_H_
