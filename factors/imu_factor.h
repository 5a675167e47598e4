// IMU factor between consecutive smoother nodes i and j: an exact INS
// propagation residual built on the one mechanization (core/mechanization.h
// through core/imu_propagator.h), linearized around the current estimate of
// node i and re-propagated by the smoother between solves.
//
// PROPAGATION (PropagateImuSegment, double). From the linearization point
// xbar_i (node i's state, total biases c + g held constant over the segment)
// the propagator runs the raw IMU samples over (t_i, t_j], splitting the
// sample that straddles t_j, with the coning/sculling history of the drive.
// It gives xhat_j = f(xbar_i) and, over sub-intervals of cov_interval_s with
// the error-state model of core/error_state_model.h (the filter's):
//   Phi = d Minus(f(Plus(xbar_i, e)), xhat_j) / de      (15 x 15),
//   Q   = the covariance of the navigation part of Minus(x_j, xhat_j) from
//         the white gyro and accelerometer noise of the noise model (9 x 9;
//         P <- Phi P Phi^T + Qd from P = 0). The bias driving noise is the
//         1GMP factor's (gm_bias_factor.h), not this factor's.
//
// RESIDUAL (9). With x_i the node state from its blocks,
//   d_i  = Minus(x_i, xbar_i)                  (15: dr dv psi dbg dba)
//   pred = Plus(xhat_j, Phi d_i)
//   r    = S Minus(x_j, pred)[dr dv psi],      S^T S = Q^-1.
// At x_i = xbar_i the residual is the exact nonlinear propagation error
// Minus(x_j, f(x_i)); elsewhere it is first order in d_i. The smoother
// re-propagates every segment from the new estimate after each solve (the
// preintegration papers' "re-integration when the bias moves far", done for
// every state), so at convergence the residuals are exact.
//
// BLOCKS: lla_i [3], v_i [3], q_i [4], bg_i [3], ba_i [3], cg [3], ca [3],
//         lla_j [3], v_j [3], q_j [4] (factors/nav_blocks.h).
//
// JACOBIANS. ImuFactor is the templated residual (the definition, and an
// AutoDiffCostFunction reference in the tests); ImuCostFunction, which the
// smoother uses, evaluates the same residual in double with analytic
// Jacobians from core/nav_state.h's tangent-space MinusJacobians and
// PlusJacobians (every block in the error-state tangent e):
//   dr/de_i = S [Jx(x_j, pred) Jd(xhat_j, Phi d_i) Phi Jy(x_i, xbar_i)]_(9 x 15)
//   dr/de_j = S [Jy(x_j, pred)]_(9 x 9)
// (Jy, Jx of Minus; Jd of Plus). Ceres multiplies the ambient Jacobian by the
// manifold's PlusJacobian P (ambient x tangent), so the ambient Jacobian
// written is J_tangent M, with M = dMinus(y, x)/dy at y = x the manifold's
// left inverse (M P = I): for lla, rows ENU of [0 s_e 0; s_n 0 0; 0 0 1];
// for q = [qv qw], 2 [-qw I - [qv x] | qv]. About 10x cheaper than the
// 32-dimensional Jets of the autodiff version (bench/smoother_bench).
#ifndef BRIDGENAV_FACTORS_IMU_FACTOR_H_
#define BRIDGENAV_FACTORS_IMU_FACTOR_H_

#include <Eigen/Core>
#include <ceres/sized_cost_function.h>

#include "core/error_state_model.h"
#include "core/mechanization.h"
#include "core/nav_state.h"
#include "core/status.h"
#include "core/types.h"
#include "factors/nav_blocks.h"

namespace bridgenav::factors {

using NavMatrix = Eigen::Matrix<double, 9, 9>;

struct ImuSegment {
  double t_i = 0.0, t_j = 0.0;
  NavState<double> xbar_i;  // linearization point (total biases)
  NavState<double> xhat_j;  // f(xbar_i)
  ErrorStateMatrix Phi = ErrorStateMatrix::Identity();
  NavMatrix Q = NavMatrix::Zero();
  NavMatrix sqrt_info = NavMatrix::Identity();  // S = L^-1 of Q = L L^T (S^T S = Q^-1)
  // The last bias-corrected increment before t_j (history of the next
  // segment) and the bias-corrected body rate at t_j [rad/s].
  ImuIncrement<double> history_j;
  Eigen::Vector3d rate_j = Eigen::Vector3d::Zero();
  int steps = 0;
};

// Propagates xbar_i (time t_i = xbar_i.t) to t_j over samples [begin, end)
// (they must cover (t_i, t_j]; samples ending before t_i are skipped).
// `history` is the bias-corrected increment of the interval before t_i (dt
// = 0 for none). qc: the continuous noise PSDs (core/error_state_model.h);
// only the white gyro and accelerometer terms are used. An error when the
// samples end before t_j or Q is not positive definite.
StatusOr<ImuSegment> PropagateImuSegment(const NavState<double>& xbar_i,
                                         const ImuIncrement<double>& history,
                                         const ImuSample* begin, const ImuSample* end,
                                         double t_j, const NoisePsd& qc,
                                         double cov_interval_s);

class ImuFactor {
 public:
  // The segment is read at every evaluation (not owned): re-propagating it
  // in place re-linearizes the factor without rebuilding the problem.
  explicit ImuFactor(const ImuSegment* segment) : seg_(segment) {}

  template <typename T>
  bool operator()(const T* lla_i, const T* v_i, const T* q_i, const T* bg_i, const T* ba_i,
                  const T* cg, const T* ca, const T* lla_j, const T* v_j, const T* q_j,
                  T* residual) const {
    T bg[3], ba[3];
    for (int k = 0; k < 3; ++k) {
      bg[k] = bg_i[k] + cg[k];
      ba[k] = ba_i[k] + ca[k];
    }
    const NavState<T> x_i = NavFromBlocks<T>(lla_i, v_i, q_i, bg, ba);
    const ErrorVector<T> d_i = Minus<T>(x_i, seg_->xbar_i.template Cast<T>());
    const ErrorVector<T> step = seg_->Phi.template cast<T>() * d_i;
    const NavState<T> pred = Plus<T>(seg_->xhat_j.template Cast<T>(), step);
    const T zero[3] = {T(0), T(0), T(0)};
    const NavState<T> x_j = NavFromBlocks<T>(lla_j, v_j, q_j, zero, zero);
    const ErrorVector<T> e = Minus<T>(x_j, pred);
    Eigen::Map<Eigen::Matrix<T, 9, 1>> r(residual);
    r = seg_->sqrt_info.template cast<T>() * e.template head<9>();
    return true;
  }

 private:
  const ImuSegment* seg_;
};

// The smoother's IMU factor: ImuFactor's residual with analytic Jacobians
// (header comment). Same segment ownership rule as ImuFactor.
class ImuCostFunction : public ceres::SizedCostFunction<9, 3, 3, 4, 3, 3, 3, 3, 3, 3, 4> {
 public:
  explicit ImuCostFunction(const ImuSegment* segment) : seg_(segment) {}
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

 private:
  const ImuSegment* seg_;
};

}  // namespace bridgenav::factors

#endif  // BRIDGENAV_FACTORS_IMU_FACTOR_H_
