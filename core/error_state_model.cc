#include "core/error_state_model.h"

#include <cmath>

#include "core/earth.h"
#include "core/rotation.h"

namespace bridgenav {
namespace {

// d(gamma)/dh of NormalGravity (earth.h), differentiated exactly.
double NormalGravityDh(double lat, double h) {
  const double s2 = std::sin(lat) * std::sin(lat);
  const double g0 = wgs84::kGammaA * (1.0 + wgs84::kSomiglianaK * s2) /
                    std::sqrt(1.0 - wgs84::kE2 * s2);
  return g0 * (-(2.0 / wgs84::kA) * (1.0 + wgs84::kF + wgs84::kM - 2.0 * wgs84::kF * s2) +
               6.0 * h / (wgs84::kA * wgs84::kA));
}

}  // namespace

ErrorStateModel LinearizeErrorState(const NavState<double>& x, const Eigen::Vector3d& f_ib_b,
                                    const BiasDecay& decay) {
  const double lat = x.lla.x(), h = x.lla.z();
  double r_m, r_n;
  RadiiOfCurvature(lat, &r_m, &r_n);
  const double M = r_m + h, N = r_n + h;
  const double tn = std::tan(lat), c = std::cos(lat), s = std::sin(lat);
  const Eigen::Vector3d& v = x.v_n;
  const double vE = v.x(), vN = v.y(), vU = v.z();
  const Eigen::Vector3d w_ie = EarthRateEnu(lat);
  const Eigen::Vector3d w_en = TransportRateEnu(lat, h, v, r_m, r_n);
  const Eigen::Matrix3d C_nb = x.q_nb.toRotationMatrix();
  const Eigen::Vector3d f_n = C_nb * f_ib_b;

  Eigen::Matrix3d D_ie = Eigen::Matrix3d::Zero();
  D_ie.col(1) = wgs84::kOmegaIe * Eigen::Vector3d(0.0, -s, c) / M;
  Eigen::Matrix3d D_en_v;
  D_en_v << 0.0, -1.0 / M, 0.0,  //
      1.0 / N, 0.0, 0.0,         //
      tn / N, 0.0, 0.0;
  Eigen::Matrix3d D_en_r = Eigen::Matrix3d::Zero();
  D_en_r.col(1) = Eigen::Vector3d(0.0, 0.0, vE / (N * c * c)) / M;
  D_en_r.col(2) = Eigen::Vector3d(vN / (M * M), -vE / (N * N), -vE * tn / (N * N));
  Eigen::Matrix3d D_g = Eigen::Matrix3d::Zero();
  D_g(2, 2) = -NormalGravityDh(lat, h);

  ErrorStateModel m;
  m.F.setZero();
  Eigen::Matrix3d F_rr;
  F_rr << vU / N - vN * tn / M, vE * tn / M, -vE / N,  //
      0.0, vU / M, -vN / M,                            //
      0.0, 0.0, 0.0;
  m.F.block<3, 3>(kPos, kPos) = F_rr;
  m.F.block<3, 3>(kPos, kVel).setIdentity();
  m.F.block<3, 3>(kVel, kPos) = Skew(v) * (2.0 * D_ie + D_en_r) + D_g;
  m.F.block<3, 3>(kVel, kVel) = Skew(v) * D_en_v - Skew<double>(2.0 * w_ie + w_en);
  m.F.block<3, 3>(kVel, kAtt) = Skew(f_n);
  m.F.block<3, 3>(kVel, kBa) = -C_nb;
  m.F.block<3, 3>(kAtt, kPos) = D_ie + D_en_r;
  m.F.block<3, 3>(kAtt, kVel) = D_en_v;
  m.F.block<3, 3>(kAtt, kAtt) = -Skew<double>(w_ie + w_en);
  m.F.block<3, 3>(kAtt, kBg) = C_nb;
  m.F.block<3, 3>(kBg, kBg) = Eigen::Vector3d(-decay.gyro_beta_per_s).asDiagonal();
  m.F.block<3, 3>(kBa, kBa) = Eigen::Vector3d(-decay.accel_beta_per_s).asDiagonal();

  m.G.setZero();
  m.G.block<3, 3>(kVel, kNoiseAccel) = C_nb;
  m.G.block<3, 3>(kAtt, kNoiseGyro) = -C_nb;
  m.G.block<3, 3>(kBg, kNoiseGyroBias).setIdentity();
  m.G.block<3, 3>(kBa, kNoiseAccelBias).setIdentity();
  return m;
}

NoisePsd ContinuousNoisePsd(const ImuNoiseModel& model) {
  NoisePsd q;
  for (int i = 0; i < 3; ++i) {
    const AxisNoiseModel& g = model.gyro[i];
    const AxisNoiseModel& a = model.accel[i];
    q(kNoiseGyro + i) = g.white_noise_density * g.white_noise_density;
    q(kNoiseAccel + i) = a.white_noise_density * a.white_noise_density;
    // Only the used terms (core/noise_model.h): never the informative
    // Allan random walk, which overlaps the 1GMP.
    auto bias_psd = [](const AxisNoiseModel& m) {
      return 2.0 * m.gm_beta_per_s * m.gm_sigma * m.gm_sigma;
    };
    q(kNoiseGyroBias + i) = bias_psd(g);
    q(kNoiseAccelBias + i) = bias_psd(a);
  }
  return q;
}

BiasDecay BiasDecayFromModel(const ImuNoiseModel& model) {
  BiasDecay d;
  for (int i = 0; i < 3; ++i) {
    d.gyro_beta_per_s[i] = model.gyro[i].gm_sigma > 0.0 ? model.gyro[i].gm_beta_per_s : 0.0;
    d.accel_beta_per_s[i] = model.accel[i].gm_sigma > 0.0 ? model.accel[i].gm_beta_per_s : 0.0;
  }
  return d;
}

void DiscretizeErrorState(const ErrorStateModel& model, const NoisePsd& qc, double dt,
                          ErrorStateMatrix* Phi, ErrorStateMatrix* Qd) {
  const ErrorStateMatrix Fdt = model.F * dt;
  Phi->setIdentity();
  *Phi += Fdt;
  Phi->noalias() += 0.5 * Fdt * Fdt;
  if (Qd != nullptr) {
    const ErrorStateMatrix GQG = model.G * qc.asDiagonal() * model.G.transpose();
    *Qd = 0.5 * dt * ((*Phi) * GQG * Phi->transpose() + GQG);
    *Qd = 0.5 * (*Qd + Qd->transpose()).eval();
  }
}

}  // namespace bridgenav
