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
  // F = [[A, B], [0, D]] (navigation x, biases b, D = -diag(beta)): the
  // navigation block to second order, the bias block and its coupling exact
  // in beta dt (see the header).
  constexpr int kNav = kBg;
  const Eigen::Matrix<double, kNav, kNav> A = model.F.topLeftCorner<kNav, kNav>();
  const Eigen::Matrix<double, kNav, 6> B = model.F.topRightCorner<kNav, 6>();
  const Eigen::Matrix<double, kNav, kNav> Adt = A * dt;
  const Eigen::Matrix<double, kNav, 6> AB = A * B;
  Phi->setIdentity();
  Phi->topLeftCorner<kNav, kNav>() += Adt + 0.5 * Adt * Adt;
  // Per bias j (x = beta dt): phi1, phi2 for Phi; for Qd the integrals over
  // the interval of phi1(u)^2 (psi2), phi1(u) e^(-beta u) (psi1) and
  // e^(-2 beta u) (var), u the time since the noise entered.
  Eigen::Matrix<double, 6, 1> psi1, psi2, var;
  for (int j = 0; j < 6; ++j) {
    const double beta = -model.F(kNav + j, kNav + j);
    const double x = beta * dt;
    double phi1, phi2;
    if (std::abs(x) < 1e-3) {  // series: the closed forms cancel digits
      phi1 = dt * (1.0 - x / 2.0 + x * x / 6.0);
      phi2 = dt * dt * (0.5 - x / 6.0 + x * x / 24.0);
      psi1[j] = dt * dt * (0.5 - x / 2.0 + 7.0 * x * x / 24.0);
      psi2[j] = dt * dt * dt * (1.0 / 3.0 - x / 4.0 + 7.0 * x * x / 60.0);
      var[j] = dt * (1.0 - x + 2.0 * x * x / 3.0);
    } else {
      const double e1 = std::exp(-x), e2 = std::exp(-2.0 * x);
      phi1 = (1.0 - e1) / beta;
      phi2 = (x - 1.0 + e1) / (beta * beta);
      var[j] = (1.0 - e2) / (2.0 * beta);
      psi1[j] = (phi1 - var[j]) / beta;
      psi2[j] = (dt - 2.0 * phi1 + var[j]) / (beta * beta);
    }
    Phi->block<kNav, 1>(0, kNav + j) = B.col(j) * phi1 + AB.col(j) * phi2;
    (*Phi)(kNav + j, kNav + j) = std::exp(-x);
  }
  if (Qd != nullptr) {
    // White gyro / accel noise: trapezoidal rule.
    const Eigen::Matrix<double, kErrorStateDim, 6> Gw = model.G.leftCols<6>();
    const ErrorStateMatrix GQG = Gw * qc.head<6>().asDiagonal() * Gw.transpose();
    *Qd = 0.5 * dt * ((*Phi) * GQG * Phi->transpose() + GQG);
    // Bias driving noise (G_b = I), exact in beta dt; its path through A
    // (third order in dt) is left out.
    for (int j = 0; j < 6; ++j) {
      const double q = qc(kNoiseGyroBias + j);
      Qd->topLeftCorner<kNav, kNav>() += (q * psi2[j]) * B.col(j) * B.col(j).transpose();
      Qd->block<kNav, 1>(0, kNav + j) += (q * psi1[j]) * B.col(j);
      Qd->block<1, kNav>(kNav + j, 0) += (q * psi1[j]) * B.col(j).transpose();
      (*Qd)(kNav + j, kNav + j) += q * var[j];
    }
    *Qd = 0.5 * (*Qd + Qd->transpose()).eval();
  }
}

}  // namespace bridgenav
