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

}  // namespace bridgenav::factors
