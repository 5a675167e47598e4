#include "factors/imu_factor.h"

#include <algorithm>

#include <Eigen/Cholesky>

#include "core/imu_propagator.h"
#include "core/imu_source.h"
#include "core/time.h"

namespace bridgenav::factors {

StatusOr<ImuSegment> PropagateImuSegment(const NavState<double>& xbar_i,
                                         const ImuIncrement<double>& history,
                                         const ImuSample* begin, const ImuSample* end,
                                         double t_j, const NoisePsd& qc,
                                         double cov_interval_s) {
  ImuSegment seg;
  seg.t_i = xbar_i.t;
  seg.t_j = t_j;
  seg.xbar_i = xbar_i;
  // Skip the samples ending at or before t_i (binary search: every
  // re-linearization calls this once per segment).
  begin = std::upper_bound(begin, end, xbar_i.t,
                           [](double t, const ImuSample& s) { return t < s.t; });
  // A sample straddling t_i is used for its part after t_i (the propagator).
  if (begin > end) begin = end;
  SpanImuSource source(begin, end);
  ImuPropagator propagator(xbar_i, &source);  // biases held: no decay
  propagator.SetHistory(history);
  NoisePsd white = qc;
  white.segment<6>(kNoiseGyroBias).setZero();

  const BiasDecay no_decay;
  ErrorStateMatrix P = ErrorStateMatrix::Zero();
  NavState<double> start = xbar_i;
  double interval_dt = 0.0;
  Eigen::Vector3d interval_dvel = Eigen::Vector3d::Zero();
  auto flush = [&]() {
    if (interval_dt <= 0.0) return;
    const ErrorStateModel model =
        LinearizeErrorState(start, interval_dvel / interval_dt, no_decay);
    ErrorStateMatrix Phi_k, Qd_k;
    DiscretizeErrorState(model, white, interval_dt, &Phi_k, &Qd_k);
    seg.Phi = Phi_k * seg.Phi;
    P = Phi_k * P * Phi_k.transpose() + Qd_k;
    start = propagator.state();
    interval_dt = 0.0;
    interval_dvel.setZero();
  };
  while (propagator.state().t < t_j - 1e-9) {
    BRIDGENAV_ASSIGN_OR_RETURN(const bool more, propagator.StepUntil(t_j));
    if (!more) {
      return Status::Error("IMU segment " + FormatGpst(seg.t_i) + " - " + FormatGpst(t_j) +
                           ": the IMU data end at " + FormatGpst(propagator.state().t));
    }
    const ImuIncrement<double>& inc = propagator.last_increment();
    interval_dt += inc.dt;
    interval_dvel += inc.dvel;
    ++seg.steps;
    if (interval_dt >= cov_interval_s) flush();
  }
  flush();
  seg.xhat_j = propagator.state();
  seg.xhat_j.t = t_j;
  seg.history_j = propagator.last_increment();
  if (seg.history_j.dt > 0.0) seg.rate_j = seg.history_j.dtheta / seg.history_j.dt;
  seg.Q = P.topLeftCorner<9, 9>();
  seg.Q = 0.5 * (seg.Q + seg.Q.transpose()).eval();  // eval: no aliasing
  // Information of the delta: Q^-1 = S^T S with S upper triangular (S = L^-1
  // of Q = L L^T, transposed). A tiny floor keeps zero-noise models finite.
  NavMatrix Qr = seg.Q;
  const double floor = 1e-18 + 1e-12 * Qr.diagonal().maxCoeff();
  Qr.diagonal().array() += floor;
  Eigen::LLT<NavMatrix> llt(Qr);
  if (llt.info() != Eigen::Success) {
    return Status::Error("IMU segment " + FormatGpst(seg.t_i) + " - " + FormatGpst(t_j) +
                         ": the propagated covariance is not positive definite");
  }
  const NavMatrix L_inv = llt.matrixL().solve(NavMatrix::Identity());
  seg.sqrt_info = L_inv;  // r = L^-1 e has covariance I
  return seg;
}

namespace {

// M = dMinus(y, x)/dy at y = x for the lla block (ENU rows; lat, lon, h
// columns) and the attitude block (x y z w columns): the left inverses of
// LlaManifold's and AttitudeManifold's PlusJacobian (imu_factor.h).
Eigen::Matrix3d LlaMinusJacobian(const double* lla) {
  double s_e, s_n;
  CurvilinearScales<double>(Eigen::Vector3d(lla[0], lla[1], lla[2]), &s_e, &s_n);
  Eigen::Matrix3d M = Eigen::Matrix3d::Zero();
  M(0, 1) = s_e;
  M(1, 0) = s_n;
  M(2, 2) = 1.0;
  return M;
}

Eigen::Matrix<double, 3, 4> AttitudeMinusJacobian(const double* q) {
  const Eigen::Vector3d qv(q[0], q[1], q[2]);
  Eigen::Matrix<double, 3, 4> M;
  M.leftCols<3>() = -2.0 * (q[3] * Eigen::Matrix3d::Identity() + Skew<double>(qv));
  M.col(3) = 2.0 * qv;
  return M;
}

}  // namespace

bool ImuCostFunction::Evaluate(double const* const* parameters, double* residuals,
                               double** jacobians) const {
  const double* lla_i = parameters[0];
  const double* v_i = parameters[1];
  const double* q_i = parameters[2];
  const double* lla_j = parameters[7];
  const double* v_j = parameters[8];
  const double* q_j = parameters[9];
  double bg[3], ba[3];
  for (int k = 0; k < 3; ++k) {
    bg[k] = parameters[3][k] + parameters[5][k];
    ba[k] = parameters[4][k] + parameters[6][k];
  }
  const NavState<double> x_i = NavFromBlocks<double>(lla_i, v_i, q_i, bg, ba);
  const ErrorState d_i = Minus<double>(x_i, seg_->xbar_i);
  const ErrorState step = seg_->Phi * d_i;
  const NavState<double> pred = Plus<double>(seg_->xhat_j, step);
  const double zero[3] = {0.0, 0.0, 0.0};
  const NavState<double> x_j = NavFromBlocks<double>(lla_j, v_j, q_j, zero, zero);
  const ErrorState e = Minus<double>(x_j, pred);
  Eigen::Map<Eigen::Matrix<double, 9, 1>> r(residuals);
  r = seg_->sqrt_info * e.head<9>();
  if (jacobians == nullptr) return true;

  ErrorStateMatrix Jy_i, Jd, Jy_j, Jx_pred;
  MinusJacobians(x_i, seg_->xbar_i, &Jy_i, nullptr);
  PlusJacobians(seg_->xhat_j, step, nullptr, &Jd);
  MinusJacobians(x_j, pred, &Jy_j, &Jx_pred);
  const Eigen::Matrix<double, 9, 15> A =
      seg_->sqrt_info * (Jx_pred.topRows<9>() * Jd) * (seg_->Phi * Jy_i);
  const NavMatrix B = seg_->sqrt_info * Jy_j.topLeftCorner<9, 9>();
  using Block3 = Eigen::Map<Eigen::Matrix<double, 9, 3, Eigen::RowMajor>>;
  using Block4 = Eigen::Map<Eigen::Matrix<double, 9, 4, Eigen::RowMajor>>;
  if (jacobians[0]) Block3(jacobians[0], 9, 3) = A.middleCols<3>(kPos) * LlaMinusJacobian(lla_i);
  if (jacobians[1]) Block3(jacobians[1], 9, 3) = A.middleCols<3>(kVel);
  if (jacobians[2]) Block4(jacobians[2], 9, 4) = A.middleCols<3>(kAtt) * AttitudeMinusJacobian(q_i);
  if (jacobians[3]) Block3(jacobians[3], 9, 3) = A.middleCols<3>(kBg);
  if (jacobians[4]) Block3(jacobians[4], 9, 3) = A.middleCols<3>(kBa);
  if (jacobians[5]) Block3(jacobians[5], 9, 3) = A.middleCols<3>(kBg);
  if (jacobians[6]) Block3(jacobians[6], 9, 3) = A.middleCols<3>(kBa);
  if (jacobians[7]) Block3(jacobians[7], 9, 3) = B.middleCols<3>(kPos) * LlaMinusJacobian(lla_j);
  if (jacobians[8]) Block3(jacobians[8], 9, 3) = B.middleCols<3>(kVel);
  if (jacobians[9]) Block4(jacobians[9], 9, 4) = B.middleCols<3>(kAtt) * AttitudeMinusJacobian(q_j);
  return true;
}

}  // namespace bridgenav::factors
