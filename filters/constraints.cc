#include "filters/constraints.h"

#include <algorithm>
#include <cmath>

#include "core/earth.h"
#include "core/rotation.h"
#include "core/run_config.h"
#include "core/types.h"
#include "filters/chi_square.h"

namespace bridgenav::filters {

Status ConstraintOptions::Validate() const {
  if (!(nhc_interval_s > 0.0)) return Status::Error("constraints: nhc_interval_s must be > 0");
  if (!(nhc_std_mps > 0.0)) return Status::Error("constraints: nhc_std_mps must be > 0");
  if (!(nhc_aided_interval_s >= 0.0) || !std::isfinite(nhc_aided_interval_s)) {
    return Status::Error("constraints: nhc_aided_interval_s must be >= 0");
  }
  if (!(nhc_aided_std_mps >= 0.0) || !std::isfinite(nhc_aided_std_mps)) {
    return Status::Error("constraints: nhc_aided_std_mps must be >= 0");
  }
  if (!nhc_lever_arm_b_m.allFinite()) {
    return Status::Error("constraints: nhc_lever_arm_m must be finite");
  }
  if (!(zupt_window_s > 0.0)) return Status::Error("constraints: zupt_window_s must be > 0");
  if (!(zupt_threshold_scale > 0.0)) {
    return Status::Error("constraints: zupt_threshold_scale must be > 0");
  }
  if (!(zupt_std_mps > 0.0)) return Status::Error("constraints: zupt_std_mps must be > 0");
  if (!(zupt_max_speed_mps > 0.0)) {
    return Status::Error("constraints: zupt_max_speed_mps must be > 0");
  }
  if (!(zaru_std_scale > 0.0)) return Status::Error("constraints: zaru_std_scale must be > 0");
  if (!(auto_mounting_s > 0.0)) return Status::Error("constraints: auto_mounting_s must be > 0");
  if (!(odo_std_mps > 0.0)) return Status::Error("constraints: odo_std_mps must be > 0");
  if (!odo_lever_arm_b_m.allFinite()) {
    return Status::Error("constraints: odo_lever_arm_m must be finite");
  }
  if (!(odo_max_interval_s > 0.0)) {
    return Status::Error("constraints: odo_max_interval_s must be > 0");
  }
  return Status::Ok();
}

Status ParseConstraintList(const std::string& list, ConstraintOptions* o) {
  ConstraintNames names;
  const Status s = ParseConstraintNames(list, &names);
  if (!s.ok()) return Status::Error("constraints: " + s.message());
  o->nhc = names.nhc;
  o->zupt = names.zupt;
  o->zaru = names.zaru;
  o->odo = names.odo;
  return s;
}

std::string ConstraintListName(const ConstraintOptions& o) {
  std::string s;
  auto add = [&](bool on, const char* name) {
    if (!on) return;
    if (!s.empty()) s += ",";
    s += name;
  };
  add(o.nhc, "nhc");
  add(o.zupt, "zupt");
  add(o.zaru, "zaru");
  add(o.odo, "odo");
  return s.empty() ? "none" : s;
}

Eigen::Matrix3d VehicleFrame::residual_rotation() const {
  return AttitudeToCnb(0.0, estimate.mount_pitch, estimate.mount_yaw);
}

namespace {

// The velocity of the point at lever_b in the vehicle frame, `back_s`
// seconds ago to first order (v - a back_s with the acceleration a = f_b +
// C_bn g_n in body axes: the odometer's interval mean), and its Jacobians
// (the NHC and odometer header comments): rows of the 15-state H and of the
// mounting columns, before selecting rows. With v' = v_n - back_s g_n:
//   u0 = C_vb (C_bn v' + w x l - back_s f_b),  u = C_m u0,
//   d/dv = C_v C_bn, d/dpsi = -C_v C_bn [v' x], d/dbg = C_v [l x],
//   d/dba = back_s C_v (f_b = f_raw - ba).
struct VehicleVelocity {
  Eigen::Vector3d u0, u;               // base vehicle frame, vehicle frame
  Eigen::Matrix3d Hv, Hpsi, Hbg, Hba;  // d u / d(dv, psi, dbg, dba)
  Eigen::Matrix3d Hm;                  // d u / d(dm_pitch, dm_yaw, -): column 2 zero
};

VehicleVelocity VehicleVelocityAt(const NavState<double>& x, const Eigen::Vector3d& w_b,
                                  const Eigen::Vector3d& lever_b, const VehicleFrame& frame,
                                  const Eigen::Vector3d& f_b = Eigen::Vector3d::Zero(),
                                  double back_s = 0.0) {
  const Eigen::Matrix3d C_bn = x.q_nb.conjugate().toRotationMatrix();
  const Eigen::Matrix3d C_m = frame.residual_rotation();
  const Eigen::Matrix3d C_v = C_m * frame.C_vb;
  Eigen::Vector3d v = x.v_n;
  if (back_s != 0.0) v.z() += back_s * NormalGravity<double>(x.lla.x(), x.lla.z());
  VehicleVelocity r;
  r.u0 = frame.C_vb * (C_bn * v + w_b.cross(lever_b) - back_s * f_b);
  r.u = C_m * r.u0;
  r.Hv = C_v * C_bn;
  r.Hpsi = -r.Hv * Skew<double>(v);
  r.Hbg = C_v * Skew<double>(lever_b);
  r.Hba = back_s * C_v;
  r.Hm.col(0) = C_m * Eigen::Vector3d::UnitX().cross(r.u0);
  r.Hm.col(1) = -Eigen::Vector3d::UnitZ().cross(r.u);
  r.Hm.col(2).setZero();
  return r;
}

PseudoMeasurement SizedMeasurement(int dim) {
  PseudoMeasurement m;
  m.dim = dim;
  m.z.resize(dim);
  m.H = MeasJacobian::Zero(dim, kErrorStateDim);
  m.H_vehicle = VehicleJacobian::Zero(dim, 3);
  return m;
}

}  // namespace

PseudoMeasurement NhcMeasurement(const NavState<double>& x, const Eigen::Vector3d& w_b,
                                 const Eigen::Vector3d& lever_b, double std_mps,
                                 const VehicleFrame& frame) {
  const VehicleVelocity vv = VehicleVelocityAt(x, w_b, lever_b, frame);
  PseudoMeasurement m = SizedMeasurement(2);
  m.R = MeasMatrix::Identity(2, 2) * (std_mps * std_mps);
  const int rows[2] = {0, 2};  // vehicle x (right) and z (up)
  for (int i = 0; i < 2; ++i) {
    m.z(i) = vv.u(rows[i]);
    m.H.block<1, 3>(i, kVel) = vv.Hv.row(rows[i]);
    m.H.block<1, 3>(i, kAtt) = vv.Hpsi.row(rows[i]);
    m.H.block<1, 3>(i, kBg) = vv.Hbg.row(rows[i]);
    m.H_vehicle.row(i) = vv.Hm.row(rows[i]);
  }
  return m;
}

PseudoMeasurement OdometerMeasurement(const NavState<double>& x, const Eigen::Vector3d& w_b,
                                      const Eigen::Vector3d& f_b, double speed_mps,
                                      double interval_s, const Eigen::Vector3d& lever_b,
                                      double std_mps, const VehicleFrame& frame) {
  const VehicleVelocity vv = VehicleVelocityAt(x, w_b, lever_b, frame, f_b, 0.5 * interval_s);
  const double mean_forward = vv.u.y();
  const double s = 1.0 + frame.estimate.odo_scale;
  PseudoMeasurement m = SizedMeasurement(1);
  m.R = MeasMatrix::Identity(1, 1) * (std_mps * std_mps);
  m.z(0) = s * mean_forward - speed_mps;
  m.H.block<1, 3>(0, kVel) = s * vv.Hv.row(1);
  m.H.block<1, 3>(0, kAtt) = s * vv.Hpsi.row(1);
  m.H.block<1, 3>(0, kBg) = s * vv.Hbg.row(1);
  m.H.block<1, 3>(0, kBa) = s * vv.Hba.row(1);
  m.H_vehicle.row(0) = s * vv.Hm.row(1);
  m.H_vehicle(0, 2) = mean_forward;
  return m;
}

PseudoMeasurement ZuptMeasurement(const NavState<double>& x, double std_mps) {
  PseudoMeasurement m = SizedMeasurement(3);
  m.z = x.v_n;
  m.H.block<3, 3>(0, kVel).setIdentity();
  m.R = MeasMatrix::Identity(3, 3) * (std_mps * std_mps);
  return m;
}

PseudoMeasurement ZaruMeasurement(const NavState<double>& x, const Eigen::Vector3d& mean_rate_b,
                                  double std_radps) {
  const Eigen::Matrix3d C_bn = x.q_nb.conjugate().toRotationMatrix();
  const Eigen::Vector3d w_ie_n = EarthRateEnu<double>(x.lla.x());
  PseudoMeasurement m = SizedMeasurement(3);
  m.z = mean_rate_b - C_bn * w_ie_n;
  m.H.block<3, 3>(0, kBg) = -Eigen::Matrix3d::Identity();
  m.H.block<3, 3>(0, kAtt) = C_bn * Skew<double>(w_ie_n);
  m.R = MeasMatrix::Identity(3, 3) * (std_radps * std_radps);
  return m;
}

StationaryDetector::StationaryDetector(const ImuNoiseModel& noise, double rate_hz,
                                       double window_s, double threshold_scale) {
  n_ = std::max(2, static_cast<int>(std::lround(window_s * rate_hz)));
  double nf = 0.0, nw = 0.0;
  for (int i = 0; i < 3; ++i) {
    nf = std::max(nf, noise.accel[i].white_noise_density);
    nw = std::max(nw, noise.gyro[i].white_noise_density);
  }
  sigma_f_ = nf * std::sqrt(rate_hz);
  sigma_w_ = nw * std::sqrt(rate_hz);
  threshold_ = threshold_scale * ChiSquareQuantile(6 * n_, 0.99) / n_;
}

void StationaryDetector::Push(const Eigen::Vector3d& f_b, const Eigen::Vector3d& w_b) {
  f_.push_back(f_b);
  w_.push_back(w_b);
  sum_f_ += f_b;
  sum_w_ += w_b;
  sum_f2_ += f_b.squaredNorm();
  sum_w2_ += w_b.squaredNorm();
  if (static_cast<int>(f_.size()) > n_) {
    sum_f_ -= f_.front();
    sum_w_ -= w_.front();
    sum_f2_ -= f_.front().squaredNorm();
    sum_w2_ -= w_.front().squaredNorm();
    f_.pop_front();
    w_.pop_front();
  }
  if (++pushes_since_exact_ >= n_) {
    pushes_since_exact_ = 0;
    sum_f_.setZero();
    sum_w_.setZero();
    sum_f2_ = sum_w2_ = 0.0;
    for (size_t k = 0; k < f_.size(); ++k) {
      sum_f_ += f_[k];
      sum_w_ += w_[k];
      sum_f2_ += f_[k].squaredNorm();
      sum_w2_ += w_[k].squaredNorm();
    }
  }
}

void StationaryDetector::SetGravity(double g) { gravity_ = g; }

double StationaryDetector::statistic() const {
  if (!full() || !(sigma_f_ > 0.0) || !(sigma_w_ > 0.0)) return kNaN;
  const Eigen::Vector3d mean_f = sum_f_ / n_;
  const double norm = mean_f.norm();
  if (!(norm > 0.0)) return kNaN;
  const Eigen::Vector3d g_u = gravity_ * mean_f / norm;
  // sum |f_k - g_u|^2 = sum |f_k|^2 - 2 g_u . sum f_k + N |g_u|^2 (at rest
  // about 0.3 m^2/s^4 out of sum |f_k|^2 ~ 1e4: ~1e-11 relative rounding).
  const double sf = std::max(0.0, sum_f2_ - 2.0 * g_u.dot(sum_f_) + n_ * gravity_ * gravity_);
  const double t = sf / (sigma_f_ * sigma_f_) + std::max(0.0, sum_w2_) / (sigma_w_ * sigma_w_);
  return t / n_;
}

Eigen::Vector3d StationaryDetector::mean_rate() const {
  return f_.empty() ? Eigen::Vector3d::Zero() : Eigen::Vector3d(sum_w_ / f_.size());
}

void MountingEstimator::Add(const Eigen::Vector3d& v_b) {
  const double s = v_b.norm();
  if (!(s > 0.0)) return;
  const Eigen::Vector3d u = v_b / s;
  sum_u_ += u;
  const double p = std::atan2(-u.z(), u.y());
  const double y = std::atan2(-u.x(), std::hypot(u.y(), u.z()));
  sum_p_ += p;
  sum_p2_ += p * p;
  sum_y_ += y;
  sum_y2_ += y * y;
  ++n_;
}

double MountingEstimator::pitch() const {
  const Eigen::Vector3d u = sum_u_.normalized();
  return std::atan2(-u.z(), u.y());
}

double MountingEstimator::yaw() const {
  const Eigen::Vector3d u = sum_u_.normalized();
  return std::atan2(-u.x(), std::hypot(u.y(), u.z()));
}

namespace {
double StandardError(double sum, double sum2, int n) {
  if (n < 2) return kNaN;
  const double mean = sum / n;
  const double var = std::max(0.0, (sum2 - n * mean * mean) / (n - 1));
  return std::sqrt(var / std::max(1.0, n / 10.0));
}
}  // namespace

double MountingEstimator::pitch_std() const { return StandardError(sum_p_, sum_p2_, n_); }
double MountingEstimator::yaw_std() const { return StandardError(sum_y_, sum_y2_, n_); }

Eigen::Matrix3d MountingEstimator::C_vb() const { return AttitudeToCnb(0.0, pitch(), yaw()); }

double ConstraintStats::stationary_s() const {
  double s = 0.0;
  for (const auto& iv : stationary) s += iv.second - iv.first;
  return s;
}

}  // namespace bridgenav::filters
